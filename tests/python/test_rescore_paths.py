# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/rescore_paths.py on a hand-made experiment over a sloped map: its estimates against the
module's predictions at poses and targets worked out by hand, for both rover setups, and its
errors."""
import json
import math
import os
import sys

import numpy as np
import pytest

import lmp

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import rescore_paths  # noqa: E402

WEIGHTS = os.path.join(ROOT, "models", "rover-se2.safetensors")
START, GOAL = [1.0, 1.0], [1.0, 2.0]  # the heading towards the goal: pi / 2
PATH = [[1.0, 1.0], [1.3, 1.0], [1.3, 1.4]]  # right, then up: the run fails on the second motion
# By hand. rover-se2: the first motion from (1, 1) facing up, its target 0.3 m to the right; the
# second from (1.3, 1) facing right (the heading of travel), its target 0.4 m to the left.
# rover: both motions facing up, the second's target 0.4 m ahead.
POSES = {"rover-se2": [[1.0, 1.0, math.pi / 2], [1.3, 1.0, 0.0]], "rover": [[1.0, 1.0, math.pi / 2], [1.3, 1.0, math.pi / 2]]}
MOTIONS = {"rover-se2": [[0.0, -0.3], [0.0, 0.4]], "rover": [[0.0, -0.3], [0.4, 0.0]]}


def experiment(tmp_path, setup, planned=(0.9, 0.8)):
    os.makedirs(tmp_path / "pairs")
    ys, xs = np.mgrid[0:200, 0:200] * 0.02
    np.save(tmp_path / "slope.npy", (0.15 * xs + 0.05 * ys * ys).astype(np.float32))  # heights differ by direction
    trial = {"solved": True, "predicted_success": [float(x) for x in planned], "path": PATH,
             "run": {"success": False, "segments": [{"success": True}, {"success": False, "failure": "stuck"}]}}
    (tmp_path / "pairs" / "pair-000000.json").write_text(json.dumps({"trials": {"cnn": trial}}))
    (tmp_path / "pairs" / "pair-000001.json").write_text(json.dumps({"trials": {"cnn": {"solved": False}}}))
    report = {"setup": setup, "map": str(tmp_path / "slope.npy"), "resolution": 0.02, "height_scale": 1.0, "weights": "w",
              "start_goal_pairs": [{"start": START, "goal": GOAL}, {"start": GOAL, "goal": START}]}
    (tmp_path / "experiment.json").write_text(json.dumps(report))
    return str(tmp_path)


@pytest.mark.parametrize("setup", ["rover-se2", "rover"])
def test_the_motions_are_estimated_from_the_poses_the_planner_used(tmp_path, setup):
    directory = experiment(tmp_path, setup)
    heightmap = lmp.read_heightmap(str(tmp_path / "slope.npy"), 0.02, 1.0)
    patches = lmp.patches(heightmap, np.array(POSES[setup]), setup)
    p = lmp.Network(setup, WEIGHTS).predict(patches, np.array(MOTIONS[setup], np.float32))[:, 0].astype(float)
    lines = []
    rescore_paths.rescore(directory, [WEIGHTS], out=lines.append)
    assert lines[0] == f"{directory}: 1 solved paths of 2 pairs, {setup}, planned with w"
    assert lines[1] == ("as planned: predicted path success 72.0% on average, executed 0.0%; first motions: 1 ran, "
                        "predicted 0.9000, observed 1.0000; last motions: 1 ran, predicted 0.8000, observed 0.0000")
    assert lines[2] == (f"{WEIGHTS}: predicted path success {100 * p[0] * p[1]:.1f}% on average, executed 0.0%; first "
                        f"motions: 1 ran, predicted {p[0]:.4f}, observed 1.0000; last motions: 1 ran, predicted {p[1]:.4f}, "
                        "observed 0.0000")
    assert lines[3] == f"  largest difference from the planner's estimates: {max(abs(p[0] - 0.9), abs(p[1] - 0.8)):.2g}"
    # Planned with these estimates, the planner's and the file's agree.
    lines.clear()
    rescore_paths.rescore(experiment(tmp_path / "again", setup, planned=p), [WEIGHTS], out=lines.append)
    assert lines[3] == "  largest difference from the planner's estimates: 0"


def test_the_two_setups_estimate_the_second_motion_differently(tmp_path):
    estimated = {}
    for setup in ("rover-se2", "rover"):
        lines = []
        rescore_paths.rescore(experiment(tmp_path / setup, setup), [WEIGHTS], out=lines.append)
        estimated[setup] = lines[2]
    assert estimated["rover-se2"] != estimated["rover"]


def test_errors_name_the_problem(tmp_path, capsys):
    directory = experiment(tmp_path, "diffdrive")
    with pytest.raises(rescore_paths.BadInput, match="setup is 'diffdrive'; this re-estimates rover and rover-se2 plans"):
        rescore_paths.rescore(directory, [WEIGHTS])
    directory = experiment(tmp_path / "se2", "rover-se2")
    assert rescore_paths.main([directory, str(tmp_path / "none.safetensors")]) == 2
    assert "none.safetensors" in capsys.readouterr().err
    report = json.loads((tmp_path / "se2" / "experiment.json").read_text())
    del report["height_scale"]
    (tmp_path / "se2" / "experiment.json").write_text(json.dumps(report))
    with pytest.raises(rescore_paths.BadInput, match="needs \"map\", \"resolution\" and \"height_scale\""):
        rescore_paths.rescore(directory, [WEIGHTS])
