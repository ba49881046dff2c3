#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""Where the paths of an `lmp experiment paths` run fail, recounted from its report and pairs: the
figures behind the README's "what the pairs say about the misses".

    python3 python/experiment_misses.py experiments/rover-se2-holes [--partial] [--lean 13]

For each model: failed paths and how many fail at their first motion, how far those starts
lean; executed success over the pairs within each spawn-tilt cut-off; the pairs where only the
other model succeeded (where this one failed, what was predicted there); predicted against
observed success after the first motion; the sub-path calibration bins of 50 or more.
Standard library only."""
import argparse
import json
import os
import sys


class Misuse(Exception):
    pass


def read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        raise Misuse(f"{path}: no such file")
    except json.JSONDecodeError as e:
        raise Misuse(f"{path}: not JSON ({e})")


def load(directory, partial):
    """The report and, in its order, each pair's file."""
    report = read_json(os.path.join(directory, "partial" if partial else "", "experiment.json"))
    ends = report.get("start_goal_pairs")
    if not isinstance(ends, list):
        raise Misuse(f"{directory}: the report has no start_goal_pairs: not an lmp experiment paths report")
    ids = report.get("finished_pairs", list(range(len(ends))))
    pairs = [read_json(os.path.join(directory, "pairs", f"pair-{i:06d}.json")) for i in ids]
    for k, (pair, end) in enumerate(zip(pairs, ends)):
        pair["id"] = ids[k]
        pair["tilts"] = (end.get("start_tilt_degrees"), end.get("goal_tilt_degrees"))
    return report, pairs


def failed_at(trial):
    """The index of the motion a run failed at, or None if it succeeded."""
    run = trial["run"]
    return None if run["success"] else len(run["segments"]) - 1


def rate(trials):
    solved = [t for t in trials if t["solved"]]
    return 100 * sum(t["run"]["success"] for t in solved) / len(solved) if solved else float("nan")


def model_misses(name, models, pairs, report, lean, out):
    trials = [p["trials"][name] for p in pairs]
    solved = [t for t in trials if t["solved"]]
    failed = [(p, t) for p, t in zip(pairs, trials) if t["solved"] and not t["run"]["success"]]
    first = [(p, t) for p, t in failed if failed_at(t) == 0]
    out(f"{name}: {len(solved)} of {len(pairs)} pairs solved, {len(failed)} failed paths, {len(first)} at their first motion")
    tilts = [p["tilts"][0] for p, _ in first if p["tilts"][0] is not None]
    if tilts:
        leaning = sorted(t for t in tilts if t >= lean)
        first_ok = [p["tilts"][0] for p, t in zip(pairs, trials) if t["solved"] and failed_at(t) != 0]
        out(f"  their starts leaning >= {lean:g} degrees: {len(leaning)} of {len(tilts)}"
            + (f" ({leaning[0]:.1f}-{leaning[-1]:.1f})" if leaning else "")
            + f"; of the {len(first_ok)} starts whose first motion succeeded: {sum(t >= lean for t in first_ok)}")
    others = [m for m in models if m != name]
    for other in others:
        losses = [(p, p["trials"][name]) for p in pairs if p["trials"][name]["solved"] and p["trials"][other]["solved"]
                  and p["trials"][other]["run"]["success"] and not p["trials"][name]["run"]["success"]]
        out(f"  pairs both solve where only the {other} run succeeded: {len(losses)}")
        for p, t in losses:
            k = failed_at(t)
            out(f"    pair {p['id']}: motion {k + 1} of {len(t['predicted_success'])} failed"
                f" ({t['run']['segments'][-1].get('failure', '?')}), predicted {t['predicted_success'][k]:.3f}")
    after = [t for t in solved if failed_at(t) != 0]
    if after:
        predicted = 0.0
        for t in after:
            product = 1.0
            for p in t["predicted_success"][1:]:
                product *= p
            predicted += product
        out(f"  after a first motion that succeeded ({len(after)} paths): predicted {predicted / len(after):.3f},"
            f" observed {sum(t['run']['success'] for t in after) / len(after):.3f}")
    model = report.get(name) or {}
    if "motions_by_place" in model:
        out(f"  motions by place: {json.dumps(model['motions_by_place'])}")
    for b in model.get("sub_path_calibration", []):
        if b["count"] >= 50:
            out(f"  sub-path bin from {b['lower']:.2f}: {b['count']} sub-paths, predicted {b['mean_predicted']:.3f},"
                f" observed {b['observed']:.3f}")


def misses(directory, partial=False, lean=13.0, cutoffs=(10, 15, 20, 25, 30), out=print):
    report, pairs = load(directory, partial)
    models = [m for m in ("cnn", "geometric") if all(m in p["trials"] for p in pairs)]
    if not models:
        raise Misuse(f"{directory}: no model has a trial in every pair")
    spawnable = report.get("on_spawnable_ground")
    out(f"{len(pairs)} pairs" + (f", {len(spawnable['pairs'])} on spawnable ground" if spawnable else ""))
    for name in models:
        model_misses(name, models, pairs, report, lean, out)
    if all(None not in p["tilts"] for p in pairs):
        for cut in cutoffs:
            kept = [p for p in pairs if max(p["tilts"]) <= cut]
            rates = ", ".join(f"{m} {rate([p['trials'][m] for p in kept]):.1f}%" for m in models)
            out(f"both ends within {cut:g} degrees: {len(kept)} pairs, executed {rates}")
    if spawnable:
        kept_ids = set(spawnable["pairs"])
        for name in models:
            failed = [p["trials"][name] for p in pairs if p["id"] in kept_ids and p["trials"][name]["solved"]
                      and not p["trials"][name]["run"]["success"]]
            out(f"{name} on spawnable ground: {len(failed)} failed paths, {sum(failed_at(t) == 0 for t in failed)} at their first motion")
    if spawnable and "cnn" in models:
        tau = 0.5  # the rover setups' (the report does not record it)
        first = [p for p in pairs if p["trials"]["cnn"]["solved"] and failed_at(p["trials"]["cnn"]) == 0]
        near = lambda ps: sum(tau <= p["trials"]["cnn"]["predicted_success"][0] < tau + 0.1 for p in ps)
        removed = [p for p in first if p["id"] not in kept_ids]
        kept = [p for p in first if p["id"] in kept_ids]
        out(f"cnn first-motion failures left out by the spawnable rule: {len(removed)}, {near(removed)} of them predicted"
            f" {tau:.2f}-{tau + 0.1:.2f} (just above tau); kept: {len(kept)}, {near(kept)}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("directory", help="an experiment's directory (--out of lmp experiment paths)")
    parser.add_argument("--partial", action="store_true", help="read DIR/partial/experiment.json (lmp experiment merge --partial)")
    parser.add_argument("--lean", type=float, default=13.0, help="count starts leaning at least this many degrees (default 13)")
    args = parser.parse_args(argv)
    try:
        misses(args.directory, args.partial, args.lean)
    except Misuse as e:
        print(f"experiment_misses: {e}", file=sys.stderr)
        return 2
    except (KeyError, TypeError, IndexError) as e:
        print(f"experiment_misses: {args.directory}: unexpected contents ({type(e).__name__}: {e}); "
              "is it a report of this lmp's experiment paths?", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
