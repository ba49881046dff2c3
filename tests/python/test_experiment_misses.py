# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/experiment_misses.py on hand-made experiments, every figure counted by hand, and its
errors on what is not an experiment."""
import json
import os
import sys

import pytest

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import experiment_misses  # noqa: E402


def run(successes, predicted=(0.55, 0.9, 0.8), failure="stuck"):
    """A solved trial of len(successes) motions along x, 1 m each; the run stops at the first
    motion that fails."""
    segments = []
    for ok in successes:
        segments.append({"success": ok, **({} if ok else {"failure": failure})})
        if not ok:
            break
    return {"solved": True, "predicted_success": list(predicted[:len(successes)]),
            "path": [[float(k), 0.0, 0.0] for k in range(len(successes) + 1)],
            "run": {"success": all(successes), "segments": segments}}


UNSOLVED = {"solved": False}
# Pair id: (cnn, geometric, start tilt, goal tilt). Pair 2 starts upside down; pair 5 leans
# exactly 13 degrees, fails its first motion predicted 0.6 (just outside [0.5, 0.6)) and lies off
# spawnable ground, as does pair 2.
PAIRS = {0: (run([False, True]), run([True, True]), 20.0, 5.0),
         1: (run([True, True, True]), run([True, False, True]), 3.0, 4.0),
         2: (UNSOLVED, run([False], failure="flipped"), 120.0, 30.0),
         3: (run([True, True]), run([True, True]), 1.0, 1.0),
         5: (run([False, True], predicted=(0.6, 0.9)), run([True]), 13.0, 25.0)}


def write(directory, ids, spawnable, partial=False):
    os.makedirs(directory / "pairs", exist_ok=True)
    for i in PAIRS:
        cnn, geometric, _, _ = PAIRS[i]
        (directory / "pairs" / f"pair-{i:06d}.json").write_text(json.dumps({"trials": {"cnn": cnn, "geometric": geometric}}))
    ends = [{"start_tilt_degrees": PAIRS[i][2], "goal_tilt_degrees": PAIRS[i][3]} for i in ids]
    bins = [{"lower": 0.5, "count": 50, "mean_predicted": 0.55, "observed": 0.4},
            {"lower": 0.9, "count": 49, "mean_predicted": 0.95, "observed": 1.0}]
    places = {"first": {"count": 4, "failures": 2, "mean_predicted_success": 0.6}}
    report = {"setup": "rover-se2", "start_goal_pairs": ends, "on_spawnable_ground": {"pairs": spawnable},
              "cnn": {"sub_path_calibration": bins, "motions_by_place": places}, "geometric": {}}
    if partial:
        report["finished_pairs"] = ids
        os.makedirs(directory / "partial")
    (directory / ("partial" if partial else "") / "experiment.json").write_text(json.dumps(report))
    return directory


def test_every_figure_as_counted_by_hand(tmp_path):
    lines = []
    experiment_misses.misses(str(write(tmp_path, [0, 1, 2, 3], [0, 1, 3])), out=lines.append)
    assert lines == [
        "4 pairs, 3 on spawnable ground",
        "cnn: 3 of 4 pairs solved",
        "  solved paths: 2.3 motions, 2.33 m on average",  # 2, 3, 2
        "  planned middle motions: 1, predicted 0.9000 on average (-log p 0.1054 a motion)",
        "  failed paths: 1, 1 at their first motion",
        "  how they fail: 1 stuck; the failed motions predicted 0.550 (median), 0 of them 0.95 or more",
        "  their starts leaning >= 13 degrees: 1 of 1 (20.0-20.0); of the 2 starts whose first motion succeeded: 0",
        "  of the 3 pairs both solve, its path has more motions in 0, more metres in 0",
        "  pairs both solve where only the geometric run succeeded: 1",
        "    pair 0: motion 1 of 2 failed (stuck), predicted 0.550",
        # after the first motion: pair 1 predicts 0.9 x 0.8, pair 3 0.9
        "  after a first motion that succeeded (2 paths): predicted 0.810, observed 1.000",
        "  first motions: 2 of 4 failed, predicted 0.6000 on average (about 1.6 failures expected)",
        "  sub-path bin from 0.50: 50 sub-paths, predicted 0.550, observed 0.400",
        "geometric: 4 of 4 pairs solved",
        "  solved paths: 2.0 motions, 2.00 m on average",  # 2, 3, 1, 2
        "  planned middle motions: 1, predicted 0.9000 on average (-log p 0.1054 a motion)",
        "  failed paths: 2, 1 at their first motion",
        "  how they fail: 1 stuck, 1 flipped; the failed motions predicted 0.725 (median), 0 of them 0.95 or more",
        "  their starts leaning >= 13 degrees: 1 of 1 (120.0-120.0); of the 3 starts whose first motion succeeded: 1",
        "  of the 3 pairs both solve, its path has more motions in 0, more metres in 0",
        "  pairs both solve where only the cnn run succeeded: 1",
        "    pair 1: motion 2 of 3 failed (stuck), predicted 0.900",
        # pair 0: 0.9, pair 1: 0.9 x 0.8 (failed), pair 3: 0.9
        "  after a first motion that succeeded (3 paths): predicted 0.840, observed 0.667",
        "starts that leave the rover upside down: 1; solved by no model: 0",
        "  pair 2, geometric: failed at motion 1 (flipped)",
        "both ends within 10 degrees: 2 pairs, executed cnn 100.0%, geometric 50.0%",
        "both ends within 15 degrees: 2 pairs, executed cnn 100.0%, geometric 50.0%",
        "both ends within 20 degrees: 3 pairs, executed cnn 66.7%, geometric 66.7%",
        "both ends within 25 degrees: 3 pairs, executed cnn 66.7%, geometric 66.7%",
        "both ends within 30 degrees: 3 pairs, executed cnn 66.7%, geometric 66.7%",  # pair 2 leans 120
        "cnn on spawnable ground: 1 failed paths, 1 at their first motion",
        "geometric on spawnable ground: 1 failed paths, 0 at their first motion",  # pair 2's failure is left out
        "cnn first-motion failures left out by the spawnable rule: 0, 0 of them predicted in [0.50, 0.60); kept: 1, 1",
    ]


def test_a_partial_report_reads_its_pairs_by_id(tmp_path):
    # Pairs 0, 3 and 5 finished; 5 leans exactly 13 degrees and is left out (goal 25).
    lines = []
    experiment_misses.misses(str(write(tmp_path, [0, 3, 5], [0, 3], partial=True)), partial=True, out=lines.append)
    assert lines[0] == "3 pairs, 2 on spawnable ground"
    assert "  failed paths: 2, 2 at their first motion" in lines
    assert "  their starts leaning >= 13 degrees: 2 of 2 (13.0-20.0); of the 1 starts whose first motion succeeded: 0" in lines
    assert "    pair 5: motion 1 of 2 failed (stuck), predicted 0.600" in lines
    assert lines[-1] == "cnn first-motion failures left out by the spawnable rule: 1, 0 of them predicted in [0.50, 0.60); kept: 1, 1"


def test_what_is_not_an_experiment_gets_a_message_naming_the_file(tmp_path, capsys):
    def fails_with(message):
        assert experiment_misses.main([str(tmp_path)]) == 2
        assert message in capsys.readouterr().err
    report = tmp_path / "experiment.json"
    fails_with(f"{report}: no such file")
    report.write_text("{not json")
    fails_with(f"{report}: not JSON")
    report.write_text('{"start_goal_pairs": [{}], "x": NaN}')
    fails_with(f"{report}: NaN is not a number")
    report.write_text('[1, 2]')
    fails_with(f"{report}: no start_goal_pairs")
    report.write_text('{"start_goal_pairs": [{}], "finished_pairs": ["0"]}')
    fails_with(f"{report}: \"finished_pairs\" must list one pair id")
    report.write_text('{"start_goal_pairs": [{}], "geometric": {}}')
    pair = tmp_path / "pairs" / "pair-000000.json"
    fails_with(f"{pair}: no such file")
    os.mkdir(tmp_path / "pairs")
    pair.write_text(json.dumps({"trials": {"cnn": run([True])}}))
    fails_with(f"{pair}: has no trial of the geometric model")
    broken = run([False, True])
    broken["run"]["segments"] = []
    pair.write_text(json.dumps({"trials": {"cnn": run([True]), "geometric": broken}}))
    fails_with(f"{pair}, trial geometric: \"run\" must hold")
    broken = run([True, True])
    broken["run"]["success"] = False
    pair.write_text(json.dumps({"trials": {"cnn": run([True]), "geometric": broken}}))
    fails_with("do not stop at its first failed motion")
    pair.write_text(json.dumps({"trials": {"cnn": run([True], predicted=(1.5,)), "geometric": run([True])}}))
    fails_with(f"{pair}, trial cnn: \"predicted_success\" must be")
    with pytest.raises(SystemExit):
        experiment_misses.main([str(tmp_path), "--lean", "nan"])
    assert "--lean must be in [0, 180]" in capsys.readouterr().err


def test_mutated_experiments_give_figures_or_a_message_never_a_traceback(tmp_path, capsys):
    # A fuzz of the reader: random edits of a valid experiment's files (keys dropped, values
    # replaced by other types and numbers) must give exit 0 or a message and exit 2.
    import random
    write(tmp_path, [0, 1, 2, 3], [0, 1, 3])
    files = [tmp_path / "experiment.json"] + sorted((tmp_path / "pairs").iterdir())
    originals = {f: json.loads(f.read_text()) for f in files}
    replacements = [None, "x", -1, 0, 1.5, 1e300, [], {}, [1], True]
    rng = random.Random(7)

    def places(node, path=()):
        yield path
        if isinstance(node, dict):
            for k, v in node.items():
                yield from places(v, path + (k,))
        elif isinstance(node, list):
            for k, v in enumerate(node):
                yield from places(v, path + (k,))

    for trial in range(400):
        f = rng.choice(files)
        data = json.loads(json.dumps(originals[f]))
        path = rng.choice([p for p in places(data) if p])
        parent = data
        for k in path[:-1]:
            parent = parent[k]
        if rng.random() < 0.3 and isinstance(parent, dict):
            del parent[path[-1]]
        else:
            parent[path[-1]] = rng.choice(replacements)
        f.write_text(json.dumps(data))
        assert experiment_misses.main([str(tmp_path)]) in (0, 2), (trial, f.name, path)
        f.write_text(json.dumps(originals[f]))
    capsys.readouterr()
