# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/calibration_null.py: its observed figures against the reports lmp wrote, its tables
against the sub-paths enumerated one by one, its simulations against what probability says of a
calibrated model, and its errors."""
import json
import os
import sys

import numpy as np
import pytest

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import calibration_null  # noqa: E402

EXPERIMENTS = [os.path.join(ROOT, "experiments", name) for name in ("rover-se2-holes", "rover-se2-yard")]


def trial(predicted, outcomes):
    """A solved trial whose run stops at its first failed motion."""
    segments = []
    for ok in outcomes:
        segments.append({"success": bool(ok)})
        if not ok:
            break
    return {"solved": True, "predicted_success": list(predicted),
            "run": {"success": all(outcomes) and len(segments) == len(predicted), "segments": segments}}


def sub_paths(predicted, ran_ok):
    """lmp's eval/subpaths.hpp, loop for loop: (predicted success, success) of every sub-path
    that starts at the start or after a motion that succeeded."""
    out = []
    for first in range(len(ran_ok)):
        product, success = 1.0, True
        for last in range(first, len(predicted)):
            product *= predicted[last]
            success = success and last < len(ran_ok) and ran_ok[last]
            out.append((product, success))
    return out


def brute_force_table(predicted, ran_ok):
    table = np.zeros((calibration_null.BINS, 3))
    for p, ok in sub_paths(predicted, ran_ok):
        b = min(calibration_null.BINS - 1, int(p * calibration_null.BINS))
        table[b] += (1, ok, p)
    return table


@pytest.mark.parametrize("directory", EXPERIMENTS)
@pytest.mark.parametrize("spawnable", [False, True])
def test_observed_figures_are_the_reports(directory, spawnable):
    report = json.load(open(os.path.join(directory, "experiment.json")))
    results = calibration_null.study(directory, spawnable=spawnable, simulations=10, out=lambda *_: None)
    summaries = report["on_spawnable_ground"] if spawnable else report
    for model in ("cnn", "geometric"):
        assert results[model]["paths"] == summaries[model]["solved"]
        assert results[model]["ece"] == pytest.approx(summaries[model]["sub_path_ece"], abs=1e-12)
        assert results[model]["worst_gap"] == pytest.approx(summaries[model]["sub_path_worst_gap_in_bins_of_50"], abs=1e-12)


def test_tables_against_every_sub_path_enumerated():
    rng = np.random.default_rng(3)
    for n in (1, 2, 7, 30):
        predicted = rng.uniform(0.3, 1.0, n)
        predicted[rng.integers(n)] = 1.0
        table = calibration_null.PathTable(predicted)
        for f in range(n + 1):  # the first failure at f, or none
            ran_ok = [True] * f + ([False] if f < n else [])
            expected = brute_force_table(predicted, ran_ok)
            np.testing.assert_allclose(table.table[f], expected, atol=1e-12)
            np.testing.assert_allclose(table.observed(len(ran_ok), f), expected, atol=1e-12)
        # a run that stopped early with no failure: its sub-paths past the stop failed
        np.testing.assert_allclose(table.observed(1, 1), brute_force_table(predicted, [True]), atol=1e-12)


def test_outcome_probabilities_are_the_first_failures():
    p = np.array([0.9, 0.5, 0.8])
    np.testing.assert_allclose(calibration_null.PathTable(p).outcome_probabilities(),
                               [0.1, 0.9 * 0.5, 0.9 * 0.5 * 0.2, 0.9 * 0.5 * 0.8])


def test_a_calibrated_model_expects_as_many_successes_as_it_predicts():
    """A sub-path exists when the motions before it succeeded, which its own motions do not
    depend on: so in every bin the expected successes equal the expected sum of predictions."""
    rng = np.random.default_rng(4)
    trials = [trial(p, [True] * len(p)) for p in (rng.uniform(0.6, 1.0, rng.integers(3, 12)) for _ in range(40))]
    r = calibration_null.null_study(trials, 1, seed=5)  # the figures only
    assert r["paths"] == 40
    tables = [calibration_null.PathTable(t["predicted_success"]) for t in trials]
    expected = sum(np.tensordot(t.outcome_probabilities(), t.table, axes=1) for t in tables)
    np.testing.assert_allclose(expected[:, 1], expected[:, 2], atol=1e-9)
    # and the simulations draw outcomes at those rates
    draws = np.zeros_like(expected)
    rng = np.random.default_rng(6)
    for t in tables:
        draws += t.table[t.draw(rng, 20000)].mean(axis=0)
    np.testing.assert_allclose(draws, expected, rtol=0.03, atol=0.05)


def test_the_p_values_tell_a_calibrated_model_from_an_overconfident_one():
    rng = np.random.default_rng(7)
    predicted = [rng.uniform(0.7, 1.0, rng.integers(5, 25)) for _ in range(300)]
    calibrated = [trial(p, rng.random(len(p)) < p) for p in predicted]
    overconfident = [trial(p, rng.random(len(p)) < p ** 3) for p in predicted]
    fair = calibration_null.null_study(calibrated, 2000, seed=8)
    assert np.mean(fair["null_ece"] >= fair["ece"]) > 0.05
    assert np.mean(fair["null_worst_gap"] >= fair["worst_gap"]) > 0.05
    bold = calibration_null.null_study(overconfident, 2000, seed=8)
    assert np.mean(bold["null_ece"] >= bold["ece"]) < 0.01
    assert bold["ece"] > 2 * np.quantile(bold["null_ece"], 0.95)


def test_a_run_that_stopped_early_without_a_failure_is_refused():
    stopped = {"solved": True, "predicted_success": [0.9, 0.9, 0.9],
               "run": {"success": False, "segments": [{"success": True}]}}
    with pytest.raises(calibration_null.BadInput, match="stopped before its last motion without a failure"):
        calibration_null.null_study([stopped], 10, seed=1)


def test_errors(tmp_path, capsys):
    assert calibration_null.main([str(tmp_path / "none")]) == 2
    assert "experiment.json: no such file" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        calibration_null.main([EXPERIMENTS[0], "--simulations", "0"])
    assert "--simulations must be in [1, 1000000], got 0" in capsys.readouterr().err
    report = json.load(open(os.path.join(EXPERIMENTS[0], "experiment.json")))
    report["on_spawnable_ground"] = None
    os.symlink(os.path.join(EXPERIMENTS[0], "pairs"), tmp_path / "pairs")
    (tmp_path / "experiment.json").write_text(json.dumps(report))
    assert calibration_null.main([str(tmp_path), "--spawnable"]) == 2
    assert "has no pairs on spawnable ground" in capsys.readouterr().err
