# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""lmp eval --leave-out off_map against the module: the report leaves out exactly the split's
motions that failed off the map, and its AUC is that of the module's predictions on the rest."""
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


def test_leaving_out_off_map_failures():
    data, weights = os.path.join(ROOT, "data", "rover-se2"), os.path.join(ROOT, "models", "rover-se2.safetensors")
    with tempfile.TemporaryDirectory() as tmp:
        report = os.path.join(tmp, "report.json")
        subprocess.run([os.environ["LMP_CLI"], "eval", "--weights", weights, "--data", data, "--split", "validation",
                        "--leave-out", "off_map", "--out", report], check=True, capture_output=True)
        r = json.load(open(report))
    d = lmp.Dataset(data)
    columns = d.columns()
    on_split = columns["split"] == list(columns["split_names"]).index("validation")
    off_map = columns["failure"] == list(columns["failure_reasons"]).index("off_map")
    everything = np.flatnonzero(on_split)
    kept = ~off_map[everything]
    assert r["left_out"] == {"off_map": int((~kept).sum())} and r["left_out"]["off_map"] > 0
    assert r["motions"] == int(kept.sum())
    patches, motions = d.samples([int(i) for i in everything])
    p = lmp.Network("rover-se2", weights).predict(patches, motions)[:, 0].astype(float)
    labels = columns["success"][everything].astype(bool)
    assert abs(r["auc"] - roc_auc(p[kept], labels[kept])) < 1e-6
    assert abs(r["auc"] - roc_auc(p, labels)) > 1e-3  # it left out something that counts
