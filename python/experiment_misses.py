#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""Where the paths of an `lmp experiment paths` run fail, recounted from its report and pairs: the
figures behind the README's "what the pairs say about the misses".

    python3 python/experiment_misses.py experiments/rover-se2-holes [--partial] [--lean 13]

For each model: its solved paths' length (motions, metres) and the pairs where its path is the
longer; the mean prediction of its planned middle motions and their cost -log p; its failed
paths, their failure kinds, what their failed motions were predicted, how many fail at the first
motion and how far those starts lean; the pairs where only the other model's run succeeded;
predicted against observed success after the first motion; motions by place; the sub-path
calibration bins of 50 or more. Then the starts that leave the rover upside down, the executed
success over the pairs within spawn-tilt cut-offs of 10 to 30 degrees, the failed paths on
spawnable ground, and the CNN's failed first motions predicted just above tau that the
spawnable rule leaves out. Standard library only."""
import argparse
import json
import math
import os
import statistics
import sys
from collections import Counter

TAU = {"rover": 0.5, "rover-se2": 0.5}  # the success thresholds of the setups lmp experiment paths runs
CUTOFFS = (10, 15, 20, 25, 30)


class BadInput(Exception):
    """An experiment that cannot be read: the message names the file and what is wrong."""


def read_json(path):
    def not_a_number(constant):
        raise BadInput(f"{path}: {constant} is not a number")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f, parse_constant=not_a_number)
    except FileNotFoundError:
        raise BadInput(f"{path}: no such file")
    except (OSError, UnicodeDecodeError) as e:
        raise BadInput(f"{path}: cannot be read ({e})")
    except json.JSONDecodeError as e:
        raise BadInput(f"{path}: not JSON ({e})")


def check_trial(trial, where):
    """A trial as lmp writes it: a solved one has a prediction per motion and a run that stops at
    its first failed motion."""
    if not isinstance(trial, dict) or not isinstance(trial.get("solved"), bool):
        raise BadInput(f"{where}: expected an object with \"solved\"")
    if not trial["solved"]:
        return
    p, run = trial.get("predicted_success"), trial.get("run")
    if not isinstance(p, list) or not p or not all(isinstance(x, (int, float)) and 0 <= x <= 1 for x in p):
        raise BadInput(f"{where}: \"predicted_success\" must be a non-empty list of probabilities")
    path = trial.get("path")
    if not isinstance(path, list) or len(path) != len(p) + 1 or \
            not all(isinstance(q, list) and len(q) >= 2 and all(isinstance(x, (int, float)) for x in q) for q in path):
        raise BadInput(f"{where}: \"path\" must hold one state (x, y, ...) more than the motions")
    segments = run.get("segments") if isinstance(run, dict) else None
    if not isinstance(segments, list) or not 1 <= len(segments) <= len(p) or not isinstance(run.get("success"), bool):
        raise BadInput(f"{where}: \"run\" must hold \"success\" and 1 to {len(p)} segments")
    if not all(isinstance(s, dict) and isinstance(s.get("success"), bool) and isinstance(s.get("failure", ""), str)
               for s in segments) or \
            any(not s["success"] for s in segments[:-1]) or run["success"] != (segments[-1]["success"] and len(segments) == len(p)):
        raise BadInput(f"{where}: the run's segments do not stop at its first failed motion")


def check_summaries(report, models, where):
    """The parts of the report's own summaries that are printed as they are."""
    def numbers(entry, keys):
        return isinstance(entry, dict) and all(isinstance(entry.get(k), (int, float)) for k in keys)
    for m in models:
        summary = report.get(m)
        if m == "cnn" and summary is None:
            continue
        if not isinstance(summary, dict):
            raise BadInput(f"{where}: \"{m}\" must be an object")
        places = summary.get("motions_by_place", {})
        if not isinstance(places, dict) or not all(numbers(e, ("count", "failures", "mean_predicted_success")) for e in places.values()):
            raise BadInput(f"{where}: \"{m}\".motions_by_place must hold count, failures and mean_predicted_success")
        bins = summary.get("sub_path_calibration", [])
        if not isinstance(bins, list) or not all(numbers(b, ("lower", "count", "mean_predicted", "observed")) for b in bins):
            raise BadInput(f"{where}: \"{m}\".sub_path_calibration must hold lower, count, mean_predicted and observed")
    spawnable = report.get("on_spawnable_ground")
    if spawnable is not None and not (isinstance(spawnable, dict) and isinstance(spawnable.get("pairs"), list)
                                      and all(isinstance(i, int) for i in spawnable["pairs"])):
        raise BadInput(f"{where}: \"on_spawnable_ground\" must be null or list its \"pairs\" by id")


def load(directory, partial):
    """The report, the models it holds and, in its order, each pair's file."""
    report_file = os.path.join(directory, "partial" if partial else "", "experiment.json")
    report = read_json(report_file)
    ends = report.get("start_goal_pairs") if isinstance(report, dict) else None
    if not isinstance(ends, list) or not ends:
        raise BadInput(f"{report_file}: no start_goal_pairs: not the report of an lmp experiment paths run")
    ids = report.get("finished_pairs", list(range(len(ends))))
    if not isinstance(ids, list) or len(ids) != len(ends) or not all(isinstance(i, int) and i >= 0 for i in ids):
        raise BadInput(f"{report_file}: \"finished_pairs\" must list one pair id per start/goal pair")
    models = ["cnn"] + (["geometric"] if report.get("geometric") is not None else [])
    check_summaries(report, models, report_file)
    pairs = []
    for i, end in zip(ids, ends):
        file = os.path.join(directory, "pairs", f"pair-{i:06d}.json")
        pair = read_json(file)
        for m in models:
            if not isinstance(pair, dict) or not isinstance(pair.get("trials"), dict) or m not in pair["trials"]:
                raise BadInput(f"{file}: has no trial of the {m} model, which the report holds")
            check_trial(pair["trials"][m], f"{file}, trial {m}")
        tilts = (end.get("start_tilt_degrees"), end.get("goal_tilt_degrees")) if isinstance(end, dict) else (None, None)
        if not all(t is None or isinstance(t, (int, float)) for t in tilts):
            raise BadInput(f"{report_file}: the tilts of pair {i} must be numbers")
        pairs.append({"id": i, "file": file, "trials": pair["trials"], "tilts": tilts})
    if len({t is None for p in pairs for t in p["tilts"]}) > 1:  # lmp lists both for every pair, or none without MuJoCo
        raise BadInput(f"{report_file}: some start/goal pairs lack their tilts")
    return report, models, pairs


def failed(trial):
    return trial["solved"] and not trial["run"]["success"]


def failed_at(trial):
    """The index of the motion a failed run stopped at."""
    return len(trial["run"]["segments"]) - 1


def metres(trial):
    return sum(math.dist(a[:2], b[:2]) for a, b in zip(trial["path"], trial["path"][1:]))


def rate(trials):
    solved = [t for t in trials if t["solved"]]
    return f"{100 * sum(t['run']['success'] for t in solved) / len(solved):.1f}%" if solved else "none solved"


def model_misses(name, models, pairs, report, lean, out):
    trials = [p["trials"][name] for p in pairs]
    solved = [t for t in trials if t["solved"]]
    out(f"{name}: {len(solved)} of {len(pairs)} pairs solved")
    if not solved:
        return
    out(f"  solved paths: {statistics.mean(len(t['predicted_success']) for t in solved):.1f} motions,"
        f" {statistics.mean(metres(t) for t in solved):.2f} m on average")
    middle = [p for t in solved for p in t["predicted_success"][1:-1]]
    if middle:
        mean = statistics.mean(middle)
        out(f"  planned middle motions: {len(middle)}, predicted {mean:.4f} on average (-log p {-math.log(mean) if mean > 0 else math.inf:.4f} a motion)")
    failures = [(p, t) for p, t in zip(pairs, trials) if failed(t)]
    at_first = [(p, t) for p, t in failures if failed_at(t) == 0]
    out(f"  failed paths: {len(failures)}, {len(at_first)} at their first motion")
    if failures:
        kinds = Counter(t["run"]["segments"][-1].get("failure", "?") for _, t in failures)
        predicted = [t["predicted_success"][failed_at(t)] for _, t in failures]
        out(f"  how they fail: {', '.join(f'{n} {kind}' for kind, n in kinds.most_common())}; the failed motions"
            f" predicted {statistics.median(predicted):.3f} (median), {sum(x >= 0.95 for x in predicted)} of them 0.95 or more")
    tilts = [p["tilts"][0] for p, _ in at_first if p["tilts"][0] is not None]
    if tilts:
        leaning = sorted(t for t in tilts if t >= lean)
        first_ok = [p["tilts"][0] for p, t in zip(pairs, trials) if t["solved"] and not (failed(t) and failed_at(t) == 0)]
        level = [t for t in tilts if t < lean]
        out(f"  their starts leaning >= {lean:g} degrees: {len(leaning)} of {len(tilts)}"
            + (f" ({leaning[0]:.1f}-{leaning[-1]:.1f})" if leaning else "")
            + (f", the others within {max(level):.1f}" if level else "")
            + f"; of the {len(first_ok)} starts whose first motion succeeded: {sum(t >= lean for t in first_ok)}")
    for other in (m for m in models if m != name):
        both = [p for p in pairs if p["trials"][name]["solved"] and p["trials"][other]["solved"]]
        mine = lambda p: p["trials"][name]
        theirs = lambda p: p["trials"][other]
        out(f"  of the {len(both)} pairs both solve, its path has more motions in"
            f" {sum(len(mine(p)['predicted_success']) > len(theirs(p)['predicted_success']) for p in both)},"
            f" more metres in {sum(metres(mine(p)) > metres(theirs(p)) for p in both)}")
        losses = [p for p in both if theirs(p)["run"]["success"] and not mine(p)["run"]["success"]]
        out(f"  pairs both solve where only the {other} run succeeded: {len(losses)}")
        for p in losses:
            t = mine(p)
            k = failed_at(t)
            out(f"    pair {p['id']}: motion {k + 1} of {len(t['predicted_success'])} failed"
                f" ({t['run']['segments'][-1].get('failure', '?')}), predicted {t['predicted_success'][k]:.3f}")
    after = [t for t in solved if not (failed(t) and failed_at(t) == 0)]
    if after:
        predicted = statistics.mean(math.prod(t["predicted_success"][1:]) for t in after)
        out(f"  after a first motion that succeeded ({len(after)} paths): predicted {predicted:.3f},"
            f" observed {sum(t['run']['success'] for t in after) / len(after):.3f}")
    model = report.get(name) or {}
    for place, m in (model.get("motions_by_place") or {}).items():
        out(f"  {place} motions: {m['failures']} of {m['count']} failed, predicted {m['mean_predicted_success']:.4f} on average"
            f" (about {m['count'] * (1 - m['mean_predicted_success']):.1f} failures expected)")
    for b in model.get("sub_path_calibration", []):
        if b["count"] >= 50:
            out(f"  sub-path bin from {b['lower']:.2f}: {b['count']} sub-paths, predicted {b['mean_predicted']:.3f},"
                f" observed {b['observed']:.3f}")


def misses(directory, partial=False, lean=13.0, out=print):
    report, models, pairs = load(directory, partial)
    spawnable = report.get("on_spawnable_ground")
    out(f"{len(pairs)} pairs" + (f", {len(spawnable['pairs'])} on spawnable ground" if spawnable else ""))
    for name in models:
        model_misses(name, models, pairs, report, lean, out)
    if any(p["tilts"][0] is not None for p in pairs):
        upside_down = [p for p in pairs if p["tilts"][0] is not None and p["tilts"][0] > 90]
        out(f"starts that leave the rover upside down: {len(upside_down)}; solved by no model:"
            f" {sum(not any(p['trials'][m]['solved'] for m in models) for p in upside_down)}")
        for p in upside_down:
            for m in models:
                t = p["trials"][m]
                if t["solved"]:
                    out(f"  pair {p['id']}, {m}: " + ("succeeded" if t["run"]["success"] else
                        f"failed at motion {failed_at(t) + 1} ({t['run']['segments'][-1].get('failure', '?')})"))
    if all(None not in p["tilts"] for p in pairs):
        for cut in CUTOFFS:
            kept = [p for p in pairs if max(p["tilts"]) <= cut]
            rates = ", ".join(f"{m} {rate([p['trials'][m] for p in kept])}" for m in models)
            out(f"both ends within {cut:g} degrees: {len(kept)} pairs, executed {rates}")
    if spawnable:
        kept_ids = set(spawnable["pairs"])
        for name in models:
            failures = [p["trials"][name] for p in pairs if p["id"] in kept_ids and failed(p["trials"][name])]
            out(f"{name} on spawnable ground: {len(failures)} failed paths,"
                f" {sum(failed_at(t) == 0 for t in failures)} at their first motion")
        setup = report.get("setup")
        if not isinstance(setup, str) or setup not in TAU:
            raise BadInput(f"{directory}: the report's setup {json.dumps(setup)} is none whose tau this script knows ({', '.join(TAU)})")
        tau = TAU[setup]
        first_failures = [p for p in pairs if failed(p["trials"]["cnn"]) and failed_at(p["trials"]["cnn"]) == 0]

        def just_above_tau(ps):
            return sum(tau <= p["trials"]["cnn"]["predicted_success"][0] < tau + 0.1 for p in ps)
        left_out = [p for p in first_failures if p["id"] not in kept_ids]
        kept = [p for p in first_failures if p["id"] in kept_ids]
        out(f"cnn first-motion failures left out by the spawnable rule: {len(left_out)}, {just_above_tau(left_out)} of them"
            f" predicted in [{tau:.2f}, {tau + 0.1:.2f}); kept: {len(kept)}, {just_above_tau(kept)}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directory", help="an experiment's directory (--out of lmp experiment paths)")
    parser.add_argument("--partial", action="store_true", help="read DIR/partial/experiment.json (lmp experiment merge --partial)")
    parser.add_argument("--lean", type=float, default=13.0, help="count starts leaning at least this many degrees (default 13)")
    args = parser.parse_args(argv)
    if not 0 <= args.lean <= 180:
        parser.error(f"--lean must be in [0, 180] degrees, got {args.lean}")
    return exit_status("experiment_misses", lambda: misses(args.directory, args.partial, args.lean))


def exit_status(program, run):
    """Runs run(): 0, or 2 after naming what is wrong with the experiment it read."""
    try:
        run()
    except BadInput as e:
        print(f"{program}: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (| head): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    return 0


if __name__ == "__main__":
    sys.exit(main())
