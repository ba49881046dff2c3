# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/repeatability.py: its AUC against counting every pair, its choice of chain starts on a
hand-made dataset, resuming a cut-off file, and a short run on data/rover-se2 in MuJoCo."""
import json
import os
import sys

import numpy as np
import pytest

import lmp

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import repeatability  # noqa: E402

OPTIONS = {"dataset": "rover-se2", "split": "evaluation", "repeats": 2, "position_noise": 0.005,
           "heading_noise": 0.01, "seed": 0}


def test_auc_counts_every_pair_ties_half():
    rng = np.random.default_rng(3)
    scores = rng.integers(0, 5, 200) / 4  # many ties
    labels = rng.random(200) < 0.3
    pos, neg = scores[labels], scores[~labels]
    pairs = (pos[:, None] > neg[None, :]).sum() + 0.5 * (pos[:, None] == neg[None, :]).sum()
    assert repeatability.auc(scores, labels) == pytest.approx(pairs / (len(pos) * len(neg)), abs=1e-12)
    assert np.isnan(repeatability.auc([0.1, 0.2], [True, True]))


def test_figures_of_three_motions_counted_by_hand():
    f = repeatability.figures([[True, True], [True, False], [False, False]], [True, False, False],
                              predicted=[0.95, 0.95, 0.2], durations=[np.array([1.0, 3.0]), np.array([2.0]), np.array([])],
                              start_offsets=np.array([[0.01, 0.03], [0.02, 0.02], [0.0, 0.04]]))
    assert f["recorded_success"] == pytest.approx(1 / 3) and f["repeat_success"] == 0.5
    assert f["outcome_changes_by_repeats"] == {"1": pytest.approx(1 / 3), "2": pytest.approx(1 / 3)}
    assert f["repeat_agrees_with_recorded"] == pytest.approx(5 / 6) and f["repeat_pairs_agree"] == pytest.approx(2 / 3)
    assert f["repeat_pairs_agree_by_repeats"] == {"2": pytest.approx(2 / 3)}
    # Ceiling from 2 repeats: rates 1, 0.5, 0 rank the one success first; from 1: 1, 1, 0 tie it with a failure.
    assert f["ceiling_auc"] == 1.0 and f["ceiling_auc_by_repeats"]["1"] == 0.75
    assert f["model_auc"] == 0.75 and f["model_brier_on_repeat_rate"] == pytest.approx(0.245 / 3)
    assert f["confident_failures"] == {"motions": 1, "repeat_success": 0.5}
    assert f["refused_successes"] == {"motions": 0, "repeat_success": None}
    assert f["duration_spread_median_s"] == f["duration_spread_mean_s"] == pytest.approx(np.sqrt(2)) and f["start_offset_m"]["median"] == pytest.approx(0.02)
    low, high = f["ceiling_auc_ci95"]
    assert 0 <= low <= high <= 1
    assert repeatability.json_safe({"a": [float("nan"), 1.0], "b": {"c": float("nan")}}) == {"a": [None, 1.0], "b": {"c": None}}


def test_chain_starts_on_the_split():
    # Records 0-2 chain (each starts where the one before ended), 3 starts afresh, 4 lies on another split.
    pose = np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [5, 5, 0], [9, 9, 0]], float)
    end = np.array([[1, 0, 0], [2, 0, 0], [3, 0, 1], [6, 5, 0], [9, 8, 0]], float)
    columns = {"pose": pose, "end_pose": end, "split": np.array([2, 2, 2, 2, 0]),
               "split_names": ["train", "validation", "evaluation"]}
    assert list(repeatability.first_motions(columns, "evaluation")) == [0, 3]
    assert list(repeatability.first_motions(columns, "train")) == [4]
    assert repeatability.target_of((1.0, 2.0, np.pi / 2), (0.5, 0.1)) == pytest.approx((0.9, 2.5))


def line(record):
    return json.dumps({"record": record, "success": [True, False], "duration": [1.5, 0.0], "failure": ["none", "stuck"]})


def test_a_cut_off_file_resumes_from_its_last_whole_line(tmp_path):
    path = tmp_path / "runs.jsonl"
    assert repeatability.read_runs(str(path), OPTIONS) == {}
    header = path.read_text()
    with open(path, "a") as f:
        f.write(line(7) + "\n" + '{"record": 9, "succ')  # killed while writing record 9
    assert list(repeatability.read_runs(str(path), OPTIONS)) == [7]
    assert path.read_text() == header + line(7) + "\n"
    path.write_text(header + line(7))  # killed between a line and its newline: the line is kept
    assert list(repeatability.read_runs(str(path), OPTIONS)) == [7]
    assert path.read_text() == header + line(7) + "\n"
    # A broken line with whole lines after it is not an interruption: nothing is dropped.
    path.write_text(header + '{"record": 8}\n' + line(7) + "\n")
    with pytest.raises(SystemExit, match="line 2 is not a finished motion, and lines follow it"):
        repeatability.read_runs(str(path), OPTIONS)
    assert path.read_text() == header + '{"record": 8}\n' + line(7) + "\n"
    with pytest.raises(SystemExit, match=r"other options \(repeats\)"):
        repeatability.read_runs(str(path), {**OPTIONS, "repeats": 3})
    (tmp_path / "other.json").write_text('{"format": "lmp-motions"}\n')
    with pytest.raises(SystemExit, match="not a repeatability file"):
        repeatability.read_runs(str(tmp_path / "other.json"), OPTIONS)


def test_mangled_files_give_a_message_or_a_shorter_resume(tmp_path):
    # Random cuts, flips and splices of a good file: read_runs returns motions of the right shape
    # or exits with a message; it never raises anything else.
    path = tmp_path / "runs.jsonl"
    repeatability.read_runs(str(path), OPTIONS)
    good = path.read_bytes() + "".join(line(r) + "\n" for r in range(5)).encode()
    rng = np.random.default_rng(1)
    pieces = [b"[" * 100000, b"\xff\xfe", b"1e999", b'"record": -1', b"NaN", b"\n", b"true"]
    for _ in range(300):
        data = bytearray(good)
        for _ in range(rng.integers(1, 4)):
            at = int(rng.integers(0, len(data)))
            kind = rng.integers(0, 3)
            if kind == 0:
                del data[at:]
            elif kind == 1:
                data[at] = int(rng.integers(0, 256))
            else:
                data[at:at] = pieces[rng.integers(0, len(pieces))]
        path.write_bytes(bytes(data))
        try:
            runs = repeatability.read_runs(str(path), OPTIONS)
        except SystemExit as e:
            assert str(e).startswith("repeatability: ")
            continue
        assert all(type(r) is int and r >= 0 and len(run["success"]) == 2 for r, run in runs.items())


@pytest.mark.skipif(not hasattr(lmp, "simulate_rover"), reason="the module was built without MuJoCo")
def test_a_short_run_resumes_and_counts_what_it_drove(tmp_path, capsys):
    data, out, summary = os.path.join(ROOT, "data", "rover-se2"), str(tmp_path / "runs.jsonl"), str(tmp_path / "s.json")
    common = [data, "--out", out, "--repeats", "2", "--threads", "2", "--summary", summary]
    repeatability.main(common + ["--motions", "3"])
    first = open(out).read().splitlines()
    repeatability.main(common + ["--motions", "5", "--model", os.path.join(ROOT, "models", "rover-se2.safetensors")])
    lines = open(out).read().splitlines()
    assert len(first) == 4 and len(lines) == 6 and lines[:4] == first  # two more driven, the first three kept
    runs = [json.loads(line) for line in lines[1:]]
    d = lmp.Dataset(data)
    c = d.columns()
    ids = [r["record"] for r in runs]
    assert all(c["split"][i] == 2 for i in ids)
    result = json.load(open(summary))["all"]
    assert result["motions"] == 5 and result["recorded_success"] == pytest.approx(c["success"][ids].mean())
    assert result["repeat_success"] == pytest.approx(np.mean([r["success"] for r in runs]))
    assert 0 <= result["model_brier_on_repeat_rate"] <= 1
    assert list(result["ceiling_auc_by_repeats"]) == ["1", "2"]
    assert result["start_offset_m"]["median"] < 0.05  # the repeats' starts are recorded: near the recorded one
    net = lmp.Network("rover-se2", os.path.join(ROOT, "models", "rover-se2.safetensors"))
    p = net.predict(*d.samples(ids))[:, 0]
    recorded = c["success"][ids]
    assert result["confident_failures"]["motions"] == int(np.sum((p >= 0.9) & ~recorded))
    assert result["refused_successes"]["motions"] == int(np.sum((p < 0.5) & recorded))
    assert "5 motions x 2 repeats" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="diffdrive dataset"):
        repeatability.main([os.path.join(ROOT, "data", "diffdrive"), "--out", str(tmp_path / "d.jsonl")])
    with pytest.raises(SystemExit, match="no end poses"):
        repeatability.main([os.path.join(ROOT, "data", "rover"), "--out", str(tmp_path / "r.jsonl")])
    with pytest.raises(SystemExit):  # argparse: exit code 2 with its message
        repeatability.main(common + ["--repeats", "0"])
    assert "--motions, --repeats and --threads need at least 1" in capsys.readouterr().err
    with pytest.raises(SystemExit, match="--model /nowhere.safetensors: "):
        repeatability.main(common + ["--motions", "5", "--model", "/nowhere.safetensors"])
