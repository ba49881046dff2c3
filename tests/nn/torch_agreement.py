# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""lmp predict against PyTorch on random weights and inputs, for both networks and several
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

lmp = sys.argv[1]
torch.manual_seed(0)
rng = np.random.default_rng(0)
worst, failures = 0.0, 0
with tempfile.TemporaryDirectory() as tmp:
    for make, gain in ((lmp_nets.DiffDriveNet, 2.0), (lmp_nets.RoverNet, 2.0)):
        net = make()
        # Larger random weights than PyTorch's default initialisation spread the outputs,
        # so that probabilities are neither all 0.5 nor saturated.
        with torch.no_grad():
            for p in net.parameters():
                p.mul_(gain)
        weights = os.path.join(tmp, net.architecture + ".safetensors")
        lmp_nets.save_safetensors(net, weights)
        for n in (1, 7, 64):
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
print(f"worst error {worst:.2e}, tolerance {TOLERANCE:.0e}")
print(f"{6 - failures} passed, {failures} failed")
sys.exit(1 if failures else 0)
