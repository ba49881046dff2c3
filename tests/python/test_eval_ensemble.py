# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""lmp eval --weights A,B (an ensemble) against the module: its AUC is that of the mean of the two
networks' success probabilities, as lmp.Network predicts them."""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

import lmp

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
from train_torch import roc_auc  # noqa: E402


def test_an_ensemble_is_the_mean_of_its_members():
    cli = os.environ["LMP_CLI"]
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "data")
        subprocess.run([cli, "collect", "--setup", "diffdrive", "--terrains", "3", "--motions", "600", "--chunk", "100", "--seed", "5",
                        "--out", data], check=True, capture_output=True)
        members = []
        for seed in (1, 2):  # two untrained networks: different, and far from saturated
            members.append(os.path.join(tmp, f"w{seed}.safetensors"))
            subprocess.run([cli, "weights", "--setup", "diffdrive", "--seed", str(seed), "--out", members[-1]],
                           check=True, capture_output=True)
        report = os.path.join(tmp, "ensemble.json")
        subprocess.run([cli, "eval", "--weights", ",".join(members), "--data", data, "--out", report],
                       check=True, capture_output=True)
        r = json.load(open(report))
        d = lmp.Dataset(data)
        columns = d.columns()
        ids = np.flatnonzero(columns["split"] == list(columns["split_names"]).index("evaluation"))
        patches, motions = d.samples([int(i) for i in ids])
        p = [lmp.Network("diffdrive", w).predict(patches, motions)[:, 0].astype(float) for w in members]
        labels = columns["success"][ids].astype(bool)
        assert r["ensemble"] == 2 and r["motions"] == len(ids)
        assert abs(r["auc"] - roc_auc((p[0] + p[1]) / 2, labels)) < 1e-6
        assert abs(roc_auc(p[0], labels) - roc_auc((p[0] + p[1]) / 2, labels)) > 1e-3  # the second member counts
