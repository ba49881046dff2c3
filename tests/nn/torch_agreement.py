# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""lmp predict against PyTorch on random weights and inputs, for every network and several
batch sizes. usage: torch_agreement.py path/to/lmp"""
import os
import subprocess
import sys
import tempfile

import numpy as np
import torch

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "..", "python"))
import lmp_nets  # noqa: E402

TOLERANCE = 1e-5  # max abs error on probabilities and regression outputs
BATCHES = (1, 7, 64)

lmp = sys.argv[1]
torch.manual_seed(0)
rng = np.random.default_rng(0)
worst, failures = 0.0, 0
with tempfile.TemporaryDirectory() as tmp:
    networks = (lmp_nets.DiffDriveNet, lmp_nets.RoverNet, lmp_nets.RoverNetWide, lmp_nets.RoverNetBigHead)
    for make in networks:
        net = make()
        # Larger random weights than PyTorch's default initialisation spread the outputs,
        # so that probabilities are neither all 0.5 nor saturated.
        with torch.no_grad():
            for p in net.parameters():
                p.mul_(2.0)
        if net.architecture == "DiffDriveNet":  # lmp's training convention: v / 0.08, from the metadata
            net.motion_scale = torch.tensor([12.5, 1.0])
        weights = os.path.join(tmp, net.architecture + ".safetensors")
        lmp_nets.save_safetensors(net, weights)
        for n in BATCHES:
            s = net.patch_size
            patches = rng.random((n, s, s), dtype=np.float32)
            motions = rng.uniform(-0.5, 0.5, (n, 2)).astype(np.float32)
            p, u, y = (os.path.join(tmp, f) for f in ("p.npy", "u.npy", "y.npy"))
            np.save(p, patches)
            np.save(u, motions)
            subprocess.run([lmp, "predict", "--weights", weights, "--patches", p, "--inputs", u, "--out", y],
                           check=True, stdout=subprocess.DEVNULL)
            ours, theirs = np.load(y), lmp_nets.predict(net, patches, motions)
            error = float(np.max(np.abs(ours - theirs)))
            spread = float(np.std(theirs[:, 0])) if n > 1 else 0.0
            worst = max(worst, error)
            # The comparison must be able to fail: a transposed patch (the classic axis mix-up)
            # must change PyTorch's answer by far more than the tolerance.
            mixed_up = lmp_nets.predict(net, np.ascontiguousarray(patches.transpose(0, 2, 1)), motions)
            sensitivity = float(np.max(np.abs(mixed_up - theirs)))
            ok = ours.shape == theirs.shape and error <= TOLERANCE and sensitivity > 100 * TOLERANCE
            failures += not ok
            print(f"{net.architecture} batch {n:2d}: max abs error {error:.2e} (p spread {spread:.3f}, transposed patch moves it {sensitivity:.1e})"
                  f" {'ok' if ok else 'FAILED'}")
    # Bad input to lmp predict: one line naming the problem, a non-zero exit, no output file.
    net = lmp_nets.DiffDriveNet()
    weights = os.path.join(tmp, "d.safetensors")
    lmp_nets.save_safetensors(net, weights)
    good_p, good_u = os.path.join(tmp, "gp.npy"), os.path.join(tmp, "gu.npy")
    np.save(good_p, np.zeros((3, 80, 80), np.float32))
    np.save(good_u, np.zeros((3, 2), np.float32))

    def bad(name, array):
        path = os.path.join(tmp, name)
        np.save(path, array)
        return path

    truncated = os.path.join(tmp, "truncated.safetensors")
    with open(weights, "rb") as f, open(truncated, "wb") as g:
        g.write(f.read()[:-100])
    nan_inputs = np.zeros((3, 2), np.float32)
    nan_inputs[1, 1] = np.nan
    cases = [
        ("wrong patch size", weights, bad("p100.npy", np.zeros((3, 100, 100), np.float32)), good_u,
         "expected [N, 80, 80] for DiffDriveNet"),
        ("rows differ", weights, good_p, bad("u4.npy", np.zeros((4, 2), np.float32)), "expected [3, 2]"),
        ("NaN input", weights, good_p, bad("unan.npy", nan_inputs), "non-finite value at flat index 3"),
        ("int patches", weights, bad("pint.npy", np.zeros((3, 80, 80), np.int32)), good_u, "unsupported dtype"),
        ("missing weights", os.path.join(tmp, "none.safetensors"), good_p, good_u, "cannot open"),
        ("truncated weights", truncated, good_p, good_u, "truncated"),
    ]
    out = os.path.join(tmp, "never.npy")
    for what, w, p, u, fragment in cases:
        run = subprocess.run([lmp, "predict", "--weights", w, "--patches", p, "--inputs", u, "--out", out],
                             capture_output=True, text=True)
        lines = run.stderr.strip().splitlines()
        ok = run.returncode not in (0,) and run.returncode < 126 and len(lines) == 1 and fragment in lines[0] \
            and not os.path.exists(out)
        failures += not ok
        print(f"predict with {what}: {'ok' if ok else 'FAILED'} ({run.returncode}: {run.stderr.strip()})")
    checks = len(BATCHES) * len(networks) + len(cases)
print(f"worst error {worst:.2e}, tolerance {TOLERANCE:.0e}")
print(f"{checks - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
