# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/int8_study.py's pieces against independent oracles, and the study on the shipped
model: its float path equals lmp's, and its bf16 rounding is Bf16Net's rule."""
import os
import subprocess
import sys
import tempfile

import numpy as np
import pytest
import torch

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import lmp_nets  # noqa: E402
from int8_study import bf16, int8_weights, uint8_inputs  # noqa: E402
from safetensors_f32 import read_safetensors, write_safetensors  # noqa: E402


def test_safetensors_round_trip_and_f32_only():
    rng = np.random.default_rng(2)
    tensors = {"a": rng.standard_normal((3, 2, 2)).astype(np.float32), "b": np.arange(5, dtype=np.float32)}
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "t.safetensors")
        write_safetensors(tensors, path, {"architecture": "RoverNet"})
        back, metadata = read_safetensors(path)
        assert metadata == {"architecture": "RoverNet"}
        assert list(back) == ["a", "b"] and all(np.array_equal(back[k], tensors[k]) for k in tensors)
        raw = open(path, "rb").read().replace(b'"F32"', b'"F16"', 1)
        open(path, "wb").write(raw)
        with pytest.raises(ValueError, match="F16, not F32"):
            read_safetensors(path)


def test_load_safetensors_gives_the_saved_network():
    torch.manual_seed(1)
    net = lmp_nets.DiffDriveNet().eval()
    net.motion_scale = torch.tensor([12.5, 1.0])
    patches, motions = torch.randn(4, 80, 80), torch.randn(4, 2)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "d.safetensors")
        lmp_nets.save_safetensors(net, path)
        back = lmp_nets.load_safetensors(path)
    assert torch.equal(back.motion_scale, net.motion_scale)
    with torch.no_grad():
        assert torch.equal(back(patches, motions)[0], net(patches, motions)[0])


def test_bf16_is_the_nearest_with_ties_to_even():
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.standard_normal(2000) * 10.0 ** rng.integers(-6, 6, 2000),
                        [1 + 2.0**-8, 1 + 3 * 2.0**-8, -(1 + 2.0**-8)]]).astype(np.float32)  # exact ties
    got = bf16(torch.from_numpy(x)).numpy()
    bits = x.view(np.uint32) & np.uint32(0xFFFF0000)
    below, above = bits.view(np.float32), (bits + np.uint32(0x10000)).view(np.float32)
    d_below, d_above = np.abs(x.astype(np.float64) - below), np.abs(above.astype(np.float64) - x)
    even = ((bits >> 16) & 1) == 0
    want = np.where(d_below < d_above, below, np.where(d_above < d_below, above, np.where(even, below, above)))
    assert np.array_equal(got, want)


def test_int8_weights_and_uint8_inputs_stay_within_half_a_step():
    torch.manual_seed(3)
    w = torch.randn(6, 3, 3, 3)
    q = int8_weights(w)
    step = w.abs().flatten(1).max(1).values / 127
    assert torch.all((q - w).abs().flatten(1).max(1).values <= step / 2 + 1e-7)
    assert torch.allclose(q.abs().flatten(1).max(1).values, w.abs().flatten(1).max(1).values)
    assert len(torch.unique(torch.round(q / step.view(-1, 1, 1, 1)))) <= 255
    x = torch.rand(100) * 3 - 1
    low, high = torch.tensor(-1.0), torch.tensor(2.0)
    u = uint8_inputs(x, low, high)
    assert torch.all((u - x).abs() <= 3 / 255 / 2 + 1e-6) and len(torch.unique(u)) <= 256


def test_study_on_the_shipped_rover_model():
    out = subprocess.run([sys.executable, os.path.join(ROOT, "python", "int8_study.py"), "--weights",
                          os.path.join(ROOT, "models", "rover-se2.safetensors"), "--data", os.path.join(ROOT, "data", "rover-se2"),
                          "--patches", "12"], capture_output=True, text=True, check=True).stdout
    assert "12 evaluation motions" in out and "PyTorch against lmp" in out
    rows = {line[:34].strip(): float(line[34:].split()[0]) for line in out.splitlines()[2:]}
    assert len(rows) == 9 and rows["bf16 (Bf16Net)"] <= 0.01  # Bf16Net's own bound (CTest, lmp eval)
    bad = subprocess.run([sys.executable, os.path.join(ROOT, "python", "int8_study.py"), "--weights",
                          os.path.join(ROOT, "models", "rover-se2.safetensors"), "--data", os.path.join(ROOT, "data", "rover-se2"),
                          "--patches", "0"], capture_output=True, text=True)
    assert bad.returncode != 0 and "--patches must be at least 1" in bad.stderr
