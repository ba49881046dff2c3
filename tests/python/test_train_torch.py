# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/train_torch.py trains on an lmp dataset through the module, and lmp loads what it
writes: lmp predict agrees with PyTorch on the trained network, motion scale included."""
import json
import os
import re
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np
import torch

import lmp

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import lmp_nets  # noqa: E402
from train_torch import roc_auc  # noqa: E402


def test_roc_auc_against_brute_force():
    rng = np.random.default_rng(3)
    scores, labels = rng.integers(0, 5, 60).astype(float), rng.random(60) < 0.5
    pairs = [(1.0 if s > t else 0.5 if s == t else 0.0) for s, l in zip(scores, labels) if l
             for t, m in zip(scores, labels) if not m]
    assert abs(roc_auc(scores, labels) - np.mean(pairs)) < 1e-12


def test_trains_on_an_lmp_dataset_and_lmp_loads_the_result():
    cli = os.environ["LMP_CLI"]
    with tempfile.TemporaryDirectory() as tmp:
        data, weights = os.path.join(tmp, "data"), os.path.join(tmp, "torch.safetensors")
        subprocess.run([cli, "collect", "--setup", "diffdrive", "--terrains", "3", "--motions", "6000", "--seed", "4",
                        "--threads", "2", "--out", data], check=True, capture_output=True)
        train = [sys.executable, os.path.join(ROOT, "python", "train_torch.py"), "--data", data, "--epochs", "2", "--seed", "1",
                 "--threads", "1"]  # one thread: the same bytes every run
        r = subprocess.run(train + ["--out", weights], check=True, capture_output=True, text=True)
        auc = float(re.search(r"evaluation AUC ([0-9.]+)", r.stdout).group(1))
        assert auc > 0.8, r.stdout  # an untrained network scores about 0.5
        network = lmp.Network("diffdrive", weights)  # lmp reads it
        d = lmp.Dataset(data)
        patches, motions = d.samples(list(range(0, 6000, 300)))
        ours = network.predict(patches, motions)
        net = lmp_nets.DiffDriveNet()
        state = {}
        blob = open(weights, "rb").read()
        n = struct.unpack("<Q", blob[:8])[0]
        meta = json.loads(blob[8:8 + n])
        for name, spec in meta.items():
            if name == "__metadata__":
                continue
            a, b = spec["data_offsets"]
            state[name] = torch.from_numpy(np.frombuffer(blob[8 + n + a:8 + n + b], dtype="<f4").reshape(spec["shape"]).copy())
        net.load_state_dict(state)
        assert meta["__metadata__"]["motion_scale"] == "12.5,1.0"
        net.motion_scale = torch.tensor([12.5, 1.0])
        theirs = lmp_nets.predict(net, patches, motions)
        assert np.abs(ours - theirs).max() < 1e-5

        # Killed (SIGKILL) once its first epoch is saved, run again: it resumes at epoch 2 and
        # writes the bytes of the uninterrupted run.
        resumed = os.path.join(tmp, "resumed.safetensors")
        victim = subprocess.Popen(train + ["--out", resumed], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        while victim.poll() is None and not os.path.exists(resumed + ".checkpoint"):
            time.sleep(0.05)
        victim.kill()
        victim.wait()
        assert os.path.exists(resumed + ".checkpoint") and not os.path.exists(resumed)
        r = subprocess.run(train + ["--out", resumed], check=True, capture_output=True, text=True)
        assert "resuming after epoch 1" in r.stdout and "epoch 1:" not in r.stdout, r.stdout
        assert open(resumed, "rb").read() == open(weights, "rb").read()
        assert not os.path.exists(resumed + ".checkpoint")
        open(resumed + ".checkpoint", "wb").write(open(os.path.join(tmp, "data", "dataset.json"), "rb").read())
        bad = subprocess.run(train + ["--out", resumed], capture_output=True, text=True)
        assert bad.returncode != 0 and "does not read" in bad.stderr and "Traceback" not in bad.stderr, bad.stderr
