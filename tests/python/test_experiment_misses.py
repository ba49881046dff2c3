# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/experiment_misses.py on a hand-made experiment of four pairs, every figure counted by
hand, and its errors on what is not an experiment."""
import json
import os
import sys

import pytest

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import experiment_misses  # noqa: E402


def run(successes, failure="stuck"):
    """A solved trial whose motions succeed as listed (the run stops at the first failure)."""
    segments = []
    for ok in successes:
        segments.append({"success": ok, **({} if ok else {"failure": failure})})
        if not ok:
            break
    return {"solved": True, "predicted_success": [0.55, 0.9, 0.8][:len(successes)],
            "run": {"success": all(successes), "segments": segments}}


UNSOLVED = {"solved": False}
# Pair: (cnn, geometric, start tilt, goal tilt).
PAIRS = [(run([False, True]), run([True, True]), 20.0, 5.0),
         (run([True, True, True]), run([True, False, True]), 3.0, 4.0),
         (UNSOLVED, run([True]), 10.0, 30.0),
         (run([True, True]), run([True, True]), 1.0, 1.0)]


@pytest.fixture
def experiment(tmp_path):
    os.mkdir(tmp_path / "pairs")
    ends = []
    for i, (cnn, geometric, start, goal) in enumerate(PAIRS):
        (tmp_path / "pairs" / f"pair-{i:06d}.json").write_text(json.dumps({"trials": {"cnn": cnn, "geometric": geometric}}))
        ends.append({"start_tilt_degrees": start, "goal_tilt_degrees": goal})
    bins = [{"lower": 0.5, "count": 50, "mean_predicted": 0.55, "observed": 0.4},
            {"lower": 0.9, "count": 49, "mean_predicted": 0.95, "observed": 1.0}]
    report = {"start_goal_pairs": ends, "on_spawnable_ground": {"pairs": [0, 1, 3]},
              "cnn": {"sub_path_calibration": bins}, "geometric": {}}
    (tmp_path / "experiment.json").write_text(json.dumps(report))
    return tmp_path


def test_every_figure_as_counted_by_hand(experiment):
    lines = []
    experiment_misses.misses(str(experiment), out=lines.append)
    assert lines == [
        "4 pairs, 3 on spawnable ground",
        "cnn: 3 of 4 pairs solved, 1 failed paths, 1 at their first motion",
        "  their starts leaning >= 13 degrees: 1 of 1 (20.0-20.0); of the 2 starts whose first motion succeeded: 0",
        "  pairs both solve where only the geometric run succeeded: 1",
        "    pair 0: motion 1 of 2 failed (stuck), predicted 0.550",
        # after the first motion: pair 1 predicts 0.9 x 0.8, pair 3 0.9
        "  after a first motion that succeeded (2 paths): predicted 0.810, observed 1.000",
        "  sub-path bin from 0.50: 50 sub-paths, predicted 0.550, observed 0.400",
        "geometric: 4 of 4 pairs solved, 1 failed paths, 0 at their first motion",
        "  pairs both solve where only the cnn run succeeded: 1",
        "    pair 1: motion 2 of 3 failed (stuck), predicted 0.900",
        # pair 1: 0.9 x 0.8 (failed), pair 0: 0.9, pair 2: nothing after its first (1), pair 3: 0.9
        "  after a first motion that succeeded (4 paths): predicted 0.880, observed 0.750",
        "both ends within 10 degrees: 2 pairs, executed cnn 100.0%, geometric 50.0%",
        "both ends within 15 degrees: 2 pairs, executed cnn 100.0%, geometric 50.0%",
        "both ends within 20 degrees: 3 pairs, executed cnn 66.7%, geometric 66.7%",
        "both ends within 25 degrees: 3 pairs, executed cnn 66.7%, geometric 66.7%",
        "both ends within 30 degrees: 4 pairs, executed cnn 66.7%, geometric 75.0%",
        "cnn on spawnable ground: 1 failed paths, 1 at their first motion",
        "geometric on spawnable ground: 1 failed paths, 0 at their first motion",
        "cnn first-motion failures left out by the spawnable rule: 0, 0 of them predicted 0.50-0.60 (just above tau); kept: 1, 1",
    ]


def test_what_is_not_an_experiment_gets_a_message(tmp_path, capsys):
    assert experiment_misses.main([str(tmp_path)]) == 2
    assert "experiment.json: no such file" in capsys.readouterr().err
    (tmp_path / "experiment.json").write_text("{not json")
    assert experiment_misses.main([str(tmp_path)]) == 2
    assert "not JSON" in capsys.readouterr().err
    (tmp_path / "experiment.json").write_text('{"pairs": 3}')
    assert experiment_misses.main([str(tmp_path)]) == 2
    assert "no start_goal_pairs" in capsys.readouterr().err
    (tmp_path / "experiment.json").write_text('{"start_goal_pairs": [{}]}')
    assert experiment_misses.main([str(tmp_path)]) == 2
    assert "pair-000000.json: no such file" in capsys.readouterr().err
    os.mkdir(tmp_path / "pairs")
    (tmp_path / "pairs" / "pair-000000.json").write_text('{"trials": {"cnn": {"solved": true}}}')
    assert experiment_misses.main([str(tmp_path)]) == 2
    assert "unexpected contents" in capsys.readouterr().err
