# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""How repeatable are a rover dataset's outcomes? Drives a sample of its motions again in MuJoCo,
several times each: the rover is put down at the recorded start moved by a little noise, settles
(which moves it too: where it came to rest is recorded) and drives to the same target. Reports
how often the outcome changes and what that allows a model to reach: ranking the recorded
outcomes by each motion's success rate over its repeats gives the "ceiling" AUC (an estimate,
not a bound), next to the model's AUC on the same labels. Only the first motion of each recorded
chain is sampled: it started, like every repeat, with the rover settled at rest.

Resumable: each finished motion is one line of the RUNS file, and a rerun with the same options
(or more --motions) drives only the motions not yet there. Needs the lmp module built with MuJoCo
(PYTHONPATH=build/.../python)."""
import argparse
import concurrent.futures
import json
import math
import os
import sys
import threading
import time

import numpy as np

import lmp

FORMAT = "lmp-repeatability"
STEERING = {"rover": "towards_target", "rover-se2": "along_line"}


def auc(scores, labels):
    """ROC AUC by the Mann-Whitney statistic, ties counted half; nan without both classes."""
    scores, labels = np.asarray(scores, float), np.asarray(labels, bool)
    positives, negatives = int(labels.sum()), int((~labels).sum())
    if positives == 0 or negatives == 0:
        return math.nan
    _, inverse, counts = np.unique(scores, return_inverse=True, return_counts=True)
    ranks = (np.cumsum(counts) - (counts - 1) / 2)[inverse]  # 1-based, averaged over ties
    return float((ranks[labels].sum() - positives * (positives + 1) / 2) / (positives * negatives))


def first_motions(columns, split):
    """Records that start a chain (their start is not the previous record's end) on the split."""
    pose, end = columns["pose"], columns["end_pose"]
    first = np.ones(len(pose), bool)
    first[1:] = np.any(pose[1:] != end[:-1], axis=1)
    return np.flatnonzero(first & (columns["split"] == columns["split_names"].index(split)))


def target_of(pose, motion):
    """The world position of a motion's target (x forward, y left of the start pose)."""
    x, y, theta = pose
    return (x + motion[0] * math.cos(theta) - motion[1] * math.sin(theta),
            y + motion[0] * math.sin(theta) + motion[1] * math.cos(theta))


def parse_run(line, repeats):
    """One finished motion of a RUNS file, or None if the line is not one."""
    try:
        run = json.loads(line)
    except (ValueError, RecursionError):  # not JSON, not UTF-8, or nested past Python's stack
        return None
    ok = (isinstance(run, dict) and type(run.get("record")) is int and run["record"] >= 0
          and all(isinstance(run.get(k), list) and len(run[k]) == repeats for k in ("success", "duration", "failure"))
          and all(type(v) is bool for v in run["success"]) and all(isinstance(v, str) for v in run["failure"])
          and all(type(v) in (int, float) and math.isfinite(v) for v in run["duration"])
          and ("start" not in run or (isinstance(run["start"], list) and len(run["start"]) == repeats and all(
              isinstance(q, list) and len(q) == 3 and all(type(v) in (int, float) and math.isfinite(v) for v in q)
              for q in run["start"]))))
    return run if ok else None


def read_runs(path, options):
    """The finished motions of RUNS (record id -> run). Only the last line may be cut off (by an
    interruption while it was written): it is dropped from the file and driven again. Raises
    SystemExit if RUNS is not such a file or was made with other options."""
    if not os.path.exists(path):
        with open(path, "w") as f:
            f.write(json.dumps({"format": FORMAT, **options}) + "\n")
        return {}
    with open(path, "rb") as f:
        data = f.read()
    lines = data.split(b"\n")
    try:
        header = json.loads(lines[0])
    except (ValueError, RecursionError):
        header = None
    if not isinstance(header, dict) or header.get("format") != FORMAT:
        sys.exit(f"repeatability: {path} is not a repeatability file (its first line is not a {FORMAT} header)")
    differing = [k for k in options if header.get(k) != options[k]]
    if differing:
        sys.exit(f"repeatability: {path} was made with other options ({', '.join(differing)}); "
                 "use those or another --out")
    runs, kept = {}, len(lines[0]) + 1
    for number, line in enumerate(lines[1:], start=2):
        run = parse_run(line, options["repeats"])
        if run is None:
            if any(rest.strip() for rest in lines[number:]):
                sys.exit(f"repeatability: {path}: line {number} is not a finished motion, and lines follow it; "
                         "mend or remove it")
            break
        runs[run["record"]] = run
        kept += len(line) + 1
    if kept != len(data):  # drop a cut-off line, or end a whole last line that lost its newline
        with open(path, "r+b") as f:
            f.truncate(min(kept, len(data)))
            if kept > len(data):
                f.seek(0, os.SEEK_END)
                f.write(b"\n")
    return runs


def drive(dataset, columns, record, repeats, noise, seed, terrain_cache, lock):
    t = int(columns["terrain"][record])
    with lock:
        if t not in terrain_cache:
            terrain_cache.clear()  # motions come sorted by terrain: keep one map
            terrain_cache[t] = dataset.terrain(t)
        terrain = terrain_cache[t]
    pose, motion = columns["pose"][record], columns["motion"][record]
    target = target_of(pose, motion)
    rng = np.random.default_rng([seed, int(record)])
    steering = STEERING[dataset.setup]
    success, duration, failure, rest = [], [], [], []
    for _ in range(repeats):
        start = pose + rng.uniform(-1, 1, 3) * [noise[0], noise[0], noise[1]]
        run = lmp.simulate_rover(terrain, [tuple(start), (target[0], target[1], 0.0)], steering=steering)
        success.append(bool(run["motions_success"][0]))
        duration.append(round(float(run["motions_duration"][0]), 4))
        failure.append(run["motions_failure"][0])
        rest.append([round(float(v), 6) for v in run["start"]])  # where it came to rest, put down at start
    return {"record": int(record), "success": success, "duration": duration, "failure": failure, "start": rest}


def bootstrap_interval(statistic, n, resamples=400, seed=0):
    """The 2.5th and 97.5th percentiles of statistic(rows) over resamples of n rows with replacement."""
    rng = np.random.default_rng(seed)
    values = np.array([statistic(rng.integers(0, n, n)) for _ in range(resamples)])
    values = values[np.isfinite(values)]
    return [float(np.percentile(values, 2.5)), float(np.percentile(values, 97.5))] if len(values) else None


def figures(repeats, recorded, predicted=None, durations=None, start_offsets=None):
    """The figures of n motions: repeats [n, k] and recorded [n] outcomes, the model's predicted
    success [n] (optional), each motion's successful repeats' durations (a list of arrays) and
    the distances (m) from the recorded start to where the repeats came to rest [n, k]."""
    r, rec = np.asarray(repeats, bool), np.asarray(recorded, bool)
    n, k = r.shape
    counts = {j for j in (1, 2, 4, 6, k) if j <= k}

    def ceiling(rows, j=k):
        return auc(r[rows, :j].mean(axis=1), rec[rows])

    def pairs_agree(j):  # how often two of a motion's first j repeats end alike
        if j < 2:
            return None
        s = r[:, :j].sum(axis=1)
        return float(((s * (s - 1) + (j - s) * (j - s - 1)) / 2).sum() / (n * j * (j - 1) / 2))

    out = {"motions": int(n), "recorded_success": float(rec.mean()), "repeat_success": float(r.mean()),
           # Do the recorded outcome and the first j repeats differ? (Compare studies at equal j.)
           "outcome_changes_by_repeats": {str(j): float(np.mean(np.any(r[:, :j] != rec[:, None], axis=1)))
                                          for j in sorted(counts)},
           "repeat_agrees_with_recorded": float(np.mean(r == rec[:, None])),
           "repeat_pairs_agree_by_repeats": {str(j): pairs_agree(j) for j in sorted(counts) if j >= 2},
           # Ranking the recorded outcomes by each motion's repeat success rate: what knowing the
           # rate would give. Fewer repeats estimate the rates worse: how far it still climbs.
           "ceiling_auc_by_repeats": {str(j): ceiling(np.arange(n), j) for j in sorted(counts)},
           "ceiling_auc_ci95": bootstrap_interval(ceiling, n)}
    out["outcome_changes"] = out["outcome_changes_by_repeats"][str(k)]
    out["repeat_pairs_agree"] = pairs_agree(k)
    out["ceiling_auc"] = out["ceiling_auc_by_repeats"][str(k)]
    if predicted is not None:
        p = np.asarray(predicted, float)
        out["model_auc"] = auc(p, rec)
        out["model_auc_ci95"] = bootstrap_interval(lambda rows: auc(p[rows], rec[rows]), n)
        out["ceiling_minus_model_ci95"] = bootstrap_interval(lambda rows: ceiling(rows) - auc(p[rows], rec[rows]), n)
        out["model_brier_on_repeat_rate"] = float(np.mean((p - r.mean(axis=1)) ** 2))
        # The model's misses: recorded failures it was sure of, and recorded successes that the
        # planner's threshold (0.5) would have refused. Do their repeats fail (the model's error)
        # or succeed (the recorded outcome was the unlucky one)?
        for name, wrong in (("confident_failures", (p >= 0.9) & ~rec), ("refused_successes", (p < 0.5) & rec)):
            out[name] = {"motions": int(wrong.sum()), "repeat_success": float(r[wrong].mean()) if wrong.any() else None}
    if durations is not None:
        spreads = [np.std(d, ddof=1) for d in durations if len(d) >= 2]
        out["duration_spread_median_s"] = float(np.median(spreads)) if spreads else None
        out["duration_spread_mean_s"] = float(np.mean(spreads)) if spreads else None
    if start_offsets is not None:
        out["start_offset_m"] = {"median": float(np.median(start_offsets)), "p90": float(np.percentile(start_offsets, 90))}
    return {key: (None if isinstance(v, float) and math.isnan(v) else v) for key, v in out.items()}


def summarise(dataset, columns, runs, network=None):
    """The figures of the finished motions, overall and per terrain family."""
    ids = np.array(sorted(runs))
    repeats = np.array([runs[i]["success"] for i in ids], bool)  # [n, R]
    recorded = columns["success"][ids]
    predicted = None
    if network is not None:
        predicted = network.predict(*dataset.samples(list(ids)))[:, 0].astype(float)
    durations = [np.array(runs[i]["duration"])[np.array(runs[i]["success"])] for i in ids]
    offsets = None
    if all("start" in runs[i] for i in ids):
        offsets = np.array([np.hypot(*(np.array(runs[i]["start"])[:, :2] - columns["pose"][i][:2]).T) for i in ids])
    kinds = np.array([dataset.terrain_kind(int(columns["terrain"][i])) for i in ids])

    def of(rows):
        return figures(repeats[rows], recorded[rows], None if predicted is None else predicted[rows],
                       [durations[i] for i in rows], None if offsets is None else offsets[rows])

    summary = {"all": of(np.arange(len(ids))), "families": {}}
    for kind in sorted(set(kinds)):
        summary["families"][kind] = of(np.flatnonzero(kinds == kind))
    return summary


def json_safe(value):
    """value with every nan replaced by None (JSON has no nan)."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list):
        return [json_safe(v) for v in value]
    return None if isinstance(value, float) and math.isnan(value) else value


def print_summary(summary, repeats):
    a = summary["all"]

    def number(v, form):
        return "n/a" if v is None else format(v, form)

    def interval(v):
        return "" if v is None else f" (95%: {v[0]:.3f}-{v[1]:.3f})"

    print(f"{a['motions']} motions x {repeats} repeats: recorded success {a['recorded_success']:.1%}, "
          f"repeats {a['repeat_success']:.1%}")
    if "start_offset_m" in a:
        print(f"  the repeats came to rest {1000 * a['start_offset_m']['median']:.1f} mm (median; 90%: "
              f"{1000 * a['start_offset_m']['p90']:.1f} mm) from the recorded start")
    print(f"  outcome not always the same: {a['outcome_changes']:.1%} of motions; a repeat agrees with the recorded "
          f"outcome {a['repeat_agrees_with_recorded']:.1%} of the time, two repeats {number(a['repeat_pairs_agree'], '.1%')}")
    climb = ", ".join(f"{j}: {number(v, '.3f')}" for j, v in a["ceiling_auc_by_repeats"].items())
    print(f"  ceiling AUC (the recorded outcomes ranked by each motion's repeat success rate): "
          f"{number(a['ceiling_auc'], '.3f')}{interval(a['ceiling_auc_ci95'])}; from the first j repeats: {climb}")
    if "model_auc" in a:
        print(f"  model AUC on the same labels: {number(a['model_auc'], '.3f')}{interval(a['model_auc_ci95'])}; "
              f"ceiling - model{interval(a['ceiling_minus_model_ci95'])}; Brier against the repeat rate "
              f"{a['model_brier_on_repeat_rate']:.4f}")
        cf, rs = a["confident_failures"], a["refused_successes"]
        print(f"  recorded failures the model predicted >= 0.9: {cf['motions']}, their repeats succeed "
              f"{number(cf['repeat_success'], '.1%')}; recorded successes it predicted < 0.5: {rs['motions']}, "
              f"their repeats succeed {number(rs['repeat_success'], '.1%')}")
    print(f"  duration spread (std of a motion's successful repeats): median {number(a['duration_spread_median_s'], '.2f')} s, "
          f"mean {number(a['duration_spread_mean_s'], '.2f')} s")
    model = "model_auc" in a
    print("family        motions  success  changes  ceiling AUC (95%)" + ("        model AUC (95%)" if model else ""))
    for kind, f in summary["families"].items():
        ci = f["ceiling_auc_ci95"] or [math.nan, math.nan]
        line = (f"{kind:<13} {f['motions']:>7}  {f['repeat_success']:>6.1%}  {f['outcome_changes']:>7.1%}  "
                f"{number(f['ceiling_auc'], '.3f'):>5} ({ci[0]:.2f}-{ci[1]:.2f})")
        if model:
            mi = f["model_auc_ci95"] or [math.nan, math.nan]
            line += f"  {number(f['model_auc'], '.3f'):>9} ({mi[0]:.2f}-{mi[1]:.2f})"
        print(line)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dataset", help="rover dataset directory (lmp collect) whose manifest records end poses")
    parser.add_argument("--out", required=True, help="RUNS file (JSON lines): created, or resumed")
    parser.add_argument("--model", help="network weights (.safetensors) of the dataset's setup: its AUC on the same motions")
    parser.add_argument("--split", default="evaluation", choices=["train", "validation", "evaluation"])
    parser.add_argument("--motions", type=int, default=1200, help="motions to drive again (default: 1200)")
    parser.add_argument("--repeats", type=int, default=6, help="drives of each motion (default: 6; 1 with no noise: "
                        "what putting the rover down again alone changes)")
    parser.add_argument("--position-noise", type=float, default=0.005, help="start position noise, +- m (default: 0.005)")
    parser.add_argument("--heading-noise", type=float, default=0.01, help="start heading noise, +- rad (default: 0.01)")
    parser.add_argument("--seed", type=int, default=0, help="chooses the motions and the noise (default: 0)")
    parser.add_argument("--threads", type=int, default=2, help="simulations at once (default: 2)")
    parser.add_argument("--summary", help="also write the figures as JSON here")
    args = parser.parse_args(argv)
    if args.motions < 1 or args.repeats < 1 or args.threads < 1:
        parser.error("--motions, --repeats and --threads need at least 1")
    for name in ("position_noise", "heading_noise"):
        value = getattr(args, name)
        if not (math.isfinite(value) and value >= 0):
            parser.error(f"--{name.replace('_', '-')} must be finite and >= 0")
    if not hasattr(lmp, "simulate_rover"):
        sys.exit("repeatability: this lmp module was built without MuJoCo")
    try:
        with open(os.path.join(args.dataset, "dataset.json")) as f:
            setup = json.load(f).get("setup")
        if setup not in STEERING:
            sys.exit(f"repeatability: {args.dataset} is a {setup} dataset; this drives the rover setups")
        dataset = lmp.Dataset(args.dataset)
    except (OSError, json.JSONDecodeError, lmp.Error) as e:
        sys.exit(f"repeatability: {args.dataset}: {e}")
    try:  # before hours of driving, not after
        network = lmp.Network(setup, args.model) if args.model else None
    except lmp.Error as e:
        sys.exit(f"repeatability: --model {args.model}: {e}")
    columns = dataset.columns()
    if "end_pose" not in columns:
        sys.exit(f"repeatability: {args.dataset} records no end poses, so its chains cannot be told apart")
    candidates = first_motions(columns, args.split)
    if len(candidates) == 0:
        sys.exit(f"repeatability: {args.dataset} has no motions on its {args.split} terrains")
    chosen = np.random.default_rng(args.seed).permutation(candidates)[:args.motions]
    options = {"dataset": os.path.basename(os.path.normpath(args.dataset)), "split": args.split, "repeats": args.repeats,
               "position_noise": args.position_noise, "heading_noise": args.heading_noise, "seed": args.seed}
    runs = read_runs(args.out, options)
    todo = sorted((int(r) for r in chosen if int(r) not in runs), key=lambda r: (columns["terrain"][r], r))
    cache, lock = {}, threading.Lock()
    started, done = time.monotonic(), 0
    pool = concurrent.futures.ThreadPoolExecutor(args.threads)
    try:
        with open(args.out, "a") as out:
            jobs = [pool.submit(drive, dataset, columns, r, args.repeats, (args.position_noise, args.heading_noise),
                                args.seed, cache, lock) for r in todo]
            for job in concurrent.futures.as_completed(jobs):
                try:
                    run = job.result()
                except lmp.Error as e:
                    sys.exit(f"repeatability: record {todo[jobs.index(job)]}: {e} ({done} motions of this run kept in {args.out})")
                out.write(json.dumps(run) + "\n")
                out.flush()
                runs[run["record"]] = run
                done += 1
                left = (time.monotonic() - started) / done * (len(todo) - done)
                bar = "#" * (30 * done // len(todo))
                print(f"\r[{bar:<30}] {done}/{len(todo)} motions, {left / 60:.0f} min left", end="", file=sys.stderr)
    except KeyboardInterrupt:
        pool.shutdown(wait=False, cancel_futures=True)
        print(f"\nrepeatability: interrupted; {len(runs)} motions kept in {args.out}: run the same command to go on",
              file=sys.stderr)
        os._exit(130)  # without waiting for the simulations under way (their motions are driven again)
    finally:
        pool.shutdown(cancel_futures=True)
    if todo:
        print(file=sys.stderr)
    runs = {r: runs[r] for r in map(int, chosen)}  # the chosen ones only, if fewer are asked than are kept
    summary = summarise(dataset, columns, runs, network)
    summary["options"] = {**options, "motions": len(runs)}
    print_summary(summary, args.repeats)
    if args.summary:
        with open(args.summary, "w") as f:
            json.dump(json_safe(summary), f, indent=1, allow_nan=False)
            f.write("\n")


if __name__ == "__main__":
    main()
