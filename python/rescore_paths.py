#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""The CNN plans that an `lmp experiment paths` run executed, estimated again by other weights:
would another model have predicted these runs better? The paths and their runs stay the ones
the experiment's own model planned (a model that planned them itself would pick others).

    PYTHONPATH=build/release/python python3 python/rescore_paths.py experiments/rover-se2-outdoor \\
        models/rover-se2.safetensors experiments/rover-se2-without-off-map/model.safetensors [--partial]

Each motion is estimated as the planner did: from its start pose on the experiment's map
(rover-se2: at the start the heading towards the goal, then the heading of travel; rover: every
motion at the heading towards the goal), the target in that pose's frame. For the planner's own
estimates and for each WEIGHTS file it prints the mean predicted path success over the solved
paths against their executed success, and predicted against observed success of the first,
middle and last motions that ran; for each file also its largest difference from the planner's
estimates (within 2e-7 for the weights the experiment planned with). Needs the lmp module."""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from experiment_misses import BadInput, load  # noqa: E402


def poses(setup, start, goal, path):
    """The pose each motion of `path` (positions) starts from, as the setup's planner estimates it."""
    xy = np.asarray([q[:2] for q in path], float)
    heading = np.full(len(xy) - 1, math.atan2(goal[1] - start[1], goal[0] - start[0]))
    if setup == "rover-se2":
        for i in range(1, len(heading)):  # a motion of no length keeps the heading (TravelHeadingSpace)
            d = xy[i] - xy[i - 1]
            heading[i] = math.atan2(d[1], d[0]) if d.any() else heading[i - 1]
    return np.column_stack([xy[:-1], heading]), xy[1:]


def estimates(lmp, network, heightmap, setup, start, goal, path):
    """Network's success probability of each motion of `path`."""
    q, targets = poses(setup, start, goal, path)
    d = targets - q[:, :2]
    c, s = np.cos(q[:, 2]), np.sin(q[:, 2])
    motions = np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]]).astype(np.float32)
    return network.predict(lmp.patches(heightmap, q, setup), motions)[:, 0].astype(float)


def summary(name, estimated, trials, out):
    """Mean predicted path success against the executed, and the motions that ran by place."""
    executed = np.mean([t["run"]["success"] for t in trials])
    places = {"first": [], "middle": [], "last": []}
    for p, t in zip(estimated, trials):
        for i, segment in enumerate(t["run"]["segments"]):
            place = "first" if i == 0 else "last" if i == len(p) - 1 else "middle"
            places[place].append((p[i], segment["success"]))
    line = (f"{name}: predicted path success {100 * np.mean([np.prod(p) for p in estimated]):.1f}% on average, "
            f"executed {100 * executed:.1f}%")
    for place, ran in places.items():
        if ran:
            line += (f"; {place} motions: {len(ran)} ran, predicted {np.mean([p for p, _ in ran]):.4f}, "
                     f"observed {np.mean([ok for _, ok in ran]):.4f}")
    out(line)


def rescore(directory, weights, partial=False, out=print):
    import lmp
    report, _, pairs = load(directory, partial)
    setup = report.get("setup")
    if setup not in ("rover", "rover-se2"):
        raise BadInput(f"{directory}: the experiment's setup is {setup!r}; this re-estimates rover and rover-se2 plans")
    where = os.path.join(directory, "partial" if partial else "", "experiment.json")
    if not isinstance(report.get("map"), str) or not all(isinstance(report.get(k), (int, float)) for k in ("resolution", "height_scale")):
        raise BadInput(f"{where}: needs \"map\", \"resolution\" and \"height_scale\"")
    heightmap = lmp.read_heightmap(report["map"], report["resolution"], report["height_scale"])
    solved = [(end, p["trials"]["cnn"]) for end, p in zip(report["start_goal_pairs"], pairs) if p["trials"]["cnn"]["solved"]]
    if not solved:
        raise BadInput(f"{where}: the CNN solved none of its pairs")
    for end, _ in solved:
        if not all(isinstance(end.get(k), list) and len(end[k]) == 2 for k in ("start", "goal")):
            raise BadInput(f"{where}: each start_goal_pairs entry needs \"start\" and \"goal\" (x, y)")
    trials = [t for _, t in solved]
    out(f"{directory}: {len(trials)} solved paths of {len(pairs)} pairs, {setup}, planned with {report.get('weights')}")
    summary("as planned", [np.asarray(t["predicted_success"]) for t in trials], trials, out)
    for file in weights:
        network = lmp.Network(setup, file)
        estimated = [estimates(lmp, network, heightmap, setup, end["start"], end["goal"], t["path"]) for end, t in solved]
        largest = max(np.abs(p - np.asarray(t["predicted_success"])).max() for p, t in zip(estimated, trials))
        summary(file, estimated, trials, out)
        out(f"  largest difference from the planner's estimates: {largest:.2g}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directory", help="an experiment's directory (--out of lmp experiment paths), read from the directory"
                                          " the experiment ran in (its map's path is relative to it)")
    parser.add_argument("weights", nargs="+", help="weight files of the experiment's setup to estimate its plans with")
    parser.add_argument("--partial", action="store_true", help="read DIR/partial/experiment.json (lmp experiment merge --partial)")
    args = parser.parse_args(argv)
    try:
        rescore(args.directory, args.weights, args.partial)
    except ModuleNotFoundError as e:
        print(f"rescore_paths: {e}: put the lmp module on PYTHONPATH (e.g. build/release/python)", file=sys.stderr)
        return 2
    except (BadInput, RuntimeError, ValueError) as e:  # the module's errors name the file and the problem
        print(f"rescore_paths: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
