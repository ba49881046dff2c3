#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""What a perfectly calibrated model would show on an experiment's plans: the sub-path calibration
of an `lmp experiment paths` run against simulations in which every planned motion succeeds with
exactly its predicted probability.

    python3 python/calibration_null.py experiments/rover-se2-holes [--partial] [--spawnable]
                                       [--simulations 10000] [--seed 1]

The sub-paths of one path rise and fall together (a path that fails early fails all the sub-paths
that reach past its failure), so a calibration bin of 50 sub-paths may hold a handful of paths. The
simulations keep the plans and the experiment's rules (the run stops at the first failed motion;
every sub-path that starts at the start or after a motion that succeeded; 20 bins; the worst gap
over bins of >= 50 sub-paths) and redraw only the outcomes. They give, for each model, how large
the worst gap and the ECE come out when the predictions are exactly right, how often such a model
meets the rover issue's target (worst gap <= 0.1), and how often its worst gap and ECE reach those
observed (a p-value: small when the model is miscalibrated beyond what these plans can hide)."""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from experiment_misses import BadInput, exit_status, load  # noqa: E402 (the directory of this script)

BINS, MIN_COUNT, TARGET_GAP = 20, 50, 0.1


def first_failure(trial):
    """The index of the first failed motion, or the number of motions that ran if none failed."""
    ok = [s["success"] for s in trial["run"]["segments"]]
    return ok.index(False) if False in ok else len(ok)


class PathTable:
    """One planned path's sub-paths, binned by their predicted success, with per bin and per
    outcome the sub-paths that exist, those that succeed and the sum of their predictions. The
    outcome f is the index of the first failed motion (n: none failed): sub-path [a, b] exists
    when a < f + 1 (a motion ran only after successes) and succeeds when b < f."""

    def __init__(self, predicted):
        p = np.asarray(predicted, dtype=float)
        n = len(p)
        a, b = np.triu_indices(n)  # every sub-path [a, b], a <= b, in the order lmp lists them
        # products factor by factor from each start, in float64 as lmp forms them, so the bins match its own
        product = np.concatenate([np.cumprod(p[first:]) for first in range(n)])
        bins = np.minimum(BINS - 1, (product * BINS).astype(int))
        self.n, self.predicted = n, p
        self._a, self._b, self._bins, self._product = a, b, bins, product
        # outcome, bin, (count, successes, sum of predictions); motions ran up to the first failure
        self.table = np.stack([self.observed(min(f + 1, n), f) for f in range(n + 1)])

    def outcome_probabilities(self):
        """P(first failure at k) for k < n, then P(no failure)."""
        survive = np.concatenate([[1.0], np.cumprod(self.predicted)])  # P(the first k motions succeed)
        return np.concatenate([survive[:-1] * (1 - self.predicted), [survive[-1]]])

    def draw(self, rng, count):
        """`count` outcomes of a model whose every motion succeeds with its predicted probability."""
        cdf = np.cumsum(self.outcome_probabilities())
        return np.minimum(np.searchsorted(cdf, rng.random(count) * cdf[-1], side="right"), self.n)

    def observed(self, ran, f):
        """The table of the run that ran `ran` motions with its first failure at f (or f = ran)."""
        exists = self._a < ran
        success = exists & (self._b < f)
        return np.stack([np.bincount(self._bins[exists], minlength=BINS),
                         np.bincount(self._bins[success], minlength=BINS),
                         np.bincount(self._bins[exists], weights=self._product[exists], minlength=BINS)], axis=-1)


def figures(totals):
    """ECE and the worst gap over bins of >= 50 sub-paths, from summed (count, successes, sum of
    predictions) tables: the last two axes are bin and those three."""
    count, successes, predicted = totals[..., 0], totals[..., 1], totals[..., 2]
    gap = np.abs(successes - predicted) / np.maximum(count, 1)
    ece = np.abs(successes - predicted).sum(axis=-1) / np.maximum(count.sum(axis=-1), 1)
    worst = np.where(count >= MIN_COUNT, gap, 0.0).max(axis=-1)
    return ece, worst


def null_study(trials, simulations, seed):
    """The observed figures of `trials` (solved ones: predicted_success, run) and their
    distribution over `simulations` in which each motion succeeds with its predicted probability."""
    for t in trials:
        if first_failure(t) == len(t["run"]["segments"]) < len(t["predicted_success"]):
            raise BadInput("a run stopped before its last motion without a failure, which the draws cannot give")
    rng = np.random.default_rng(seed)
    tables = [PathTable(t["predicted_success"]) for t in trials]
    runs = [table.observed(len(t["run"]["segments"]), first_failure(t)) for table, t in zip(tables, trials)]
    observed = sum(runs)
    totals = np.zeros((simulations, BINS, 3))
    for table in tables:
        totals += table.table[table.draw(rng, simulations)]
    ece, worst = figures(observed)
    null_ece, null_worst = figures(totals)
    # the worst observed bin (None: no bin of 50), and how many paths its sub-paths come from
    full = observed[:, 0] >= MIN_COUNT
    worst_bin = int(np.argmax(np.where(full, np.abs(observed[:, 1] - observed[:, 2]) / np.maximum(observed[:, 0], 1), -1)))
    worst_bin = worst_bin if full.any() else None
    paths_in_bin = 0 if worst_bin is None else sum(run[worst_bin, 0] > 0 for run in runs)
    return {"paths": len(trials), "sub_paths": int(observed[:, 0].sum()), "ece": float(ece), "worst_gap": float(worst),
            "worst_bin": worst_bin, "worst_bin_sub_paths": 0 if worst_bin is None else int(observed[worst_bin, 0]),
            "worst_bin_paths": int(paths_in_bin), "null_ece": null_ece, "null_worst_gap": null_worst}


def study(directory, partial=False, spawnable=False, simulations=10000, seed=1, out=print):
    report, models, pairs = load(directory, partial)
    if spawnable:
        if report.get("on_spawnable_ground") is None:
            raise BadInput(f"{directory}: the report has no pairs on spawnable ground (run without MuJoCo?)")
        keep = set(report["on_spawnable_ground"]["pairs"])
        pairs = [p for p in pairs if p["id"] in keep]
    out(f"{directory}: {len(pairs)} pairs{' on spawnable ground' if spawnable else ''}; {simulations:,} simulations "
        f"in which every planned motion succeeds with its predicted probability")
    results = {}
    for model in models:
        trials = [p["trials"][model] for p in pairs if p["trials"][model]["solved"]]
        if not trials:
            out(f"{model}: no solved pairs")
            continue
        r = results[model] = null_study(trials, simulations, seed)
        out(f"{model}: {r['paths']} solved paths, {r['sub_paths']:,} sub-paths")
        if r["worst_bin"] is None:
            where = f"no bin holds {MIN_COUNT}"
        else:
            lower = r["worst_bin"] / BINS
            where = f"bin {lower:.2f}-{lower + 1 / BINS:.2f}: {r['worst_bin_sub_paths']} sub-paths of {r['worst_bin_paths']} paths"
        out(f"  observed: ECE {r['ece']:.3f}, worst gap {r['worst_gap']:.2f} in bins of >= {MIN_COUNT} ({where})")
        for name, null, seen in (("worst gap", r["null_worst_gap"], r["worst_gap"]), ("ECE", r["null_ece"], r["ece"])):
            q = np.quantile(null, [0.05, 0.5, 0.95])
            out(f"  calibrated model's {name}: median {q[1]:.3f}, 90% within {q[0]:.3f}-{q[2]:.3f}; "
                f"at least the observed {seen:.3f} in {np.mean(null >= seen - 1e-12):.1%} of simulations")
        out(f"  a calibrated model meets worst gap <= {TARGET_GAP} in {np.mean(r['null_worst_gap'] <= TARGET_GAP):.1%} "
            f"of simulations")
    return results


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directory", help="an experiment's directory (--out of lmp experiment paths)")
    parser.add_argument("--partial", action="store_true", help="read DIR/partial/experiment.json (lmp experiment merge --partial)")
    parser.add_argument("--spawnable", action="store_true", help="only the pairs on spawnable ground, as the report's second view")
    parser.add_argument("--simulations", type=int, default=10000, help="outcomes drawn per model (default 10000)")
    parser.add_argument("--seed", type=int, default=1, help="seed of the draws (default 1)")
    args = parser.parse_args(argv)
    if not 1 <= args.simulations <= 1_000_000:
        parser.error(f"--simulations must be in [1, 1000000], got {args.simulations}")
    return exit_status("calibration_null", lambda: study(args.directory, args.partial, args.spawnable, args.simulations, args.seed))


if __name__ == "__main__":
    sys.exit(main())
