# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""python/int8_study.py's pieces against independent oracles: its bf16 network against lmp
predict --precision bf16, its roundings against brute force and their own grids; the study on
the shipped model."""
import os
import subprocess
import sys
import tempfile

import numpy as np
import pytest
import torch

import lmp

ROOT = os.environ.get("LMP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import lmp_nets  # noqa: E402
from int8_study import bf16, int8_weights, probabilities, uint8_inputs  # noqa: E402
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
        write_safetensors(tensors, path, {})
        open(path, "r+b").truncate(os.path.getsize(path) - 4)
        with pytest.raises(ValueError, match="tensor b's bytes 48-68 do not hold shape"):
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


def test_bf16_is_the_nearest_with_ties_to_even_subnormals_to_zero():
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
    # As lmp's to_bf16 (and the hardware): subnormals become zeros of their sign, NaN stays NaN.
    nan = np.array([0x7F812345], dtype=np.uint32).view(np.float32)  # a signalling NaN, low bits set
    special = bf16(torch.from_numpy(np.concatenate([np.float32([1e-39, -1e-39]), nan]))).numpy()
    assert special[0] == 0 and not np.signbit(special[0]) and special[1] == 0 and np.signbit(special[1])
    assert special[2:].view(np.uint32)[0] == 0x7FC10000  # quiet, its upper half kept
    with pytest.raises(TypeError, match="float32"):
        bf16(torch.ones(2, dtype=torch.float64))


def test_int8_weights_lie_on_127_steps_a_side_per_channel():
    torch.manual_seed(3)
    w = torch.randn(6, 3, 3, 3)
    q = int8_weights(w)
    step = (w.abs().flatten(1).max(1).values / 127).view(-1, 1, 1, 1)
    codes = q / step
    assert torch.allclose(codes, torch.round(codes), atol=1e-4) and codes.abs().max() <= 127 + 1e-4
    assert torch.all((q - w).abs() <= step / 2 + 1e-7) and not torch.equal(q, w)
    assert torch.allclose(codes.abs().flatten(1).max(1).values, torch.full((6,), 127.0))


def test_uint8_inputs_keep_zero_and_saturate():
    # -0.7 / step is no whole number: a grid from low itself would miss zero by 0.0012.
    x = torch.cat([torch.linspace(-1.5, 2.5, 400), torch.zeros(1)])
    low, high = torch.tensor(-0.7), torch.tensor(2.0)
    u = uint8_inputs(x, low, high)
    step = 2.7 / 255
    codes = u / step + round(0.7 / step)
    assert torch.allclose(codes, torch.round(codes), atol=1e-3)
    assert codes.min() >= -1e-3 and codes.max() <= 255 + 1e-3
    inside = (x >= low + step) & (x <= high - step)
    assert torch.all((u - x)[inside].abs() <= step / 2 + 1e-6) and not torch.equal(u, x)
    assert u[-1] == 0  # zero exactly
    below, above = x < -0.8, x > 2.1
    assert torch.all(u[below] == u.min()) and torch.all(u[above] == u.max())  # saturated
    assert u.min() >= -0.7 - step and u.max() <= 2 + step


def test_bf16_network_is_lmps():
    cli = os.environ["LMP_CLI"]
    weights = os.path.join(ROOT, "models", "rover-se2.safetensors")
    dataset = lmp.Dataset(os.path.join(ROOT, "data", "rover-se2"))
    patches, motions = dataset.samples(list(range(0, 4000, 100)))
    with tempfile.TemporaryDirectory() as tmp:
        paths = [os.path.join(tmp, n) for n in ("p.npy", "u.npy", "y.npy")]
        np.save(paths[0], patches)
        np.save(paths[1], motions)
        subprocess.run([cli, "predict", "--weights", weights, "--patches", paths[0], "--inputs", paths[1], "--out", paths[2],
                        "--precision", "bf16"], check=True, capture_output=True)
        theirs = np.load(paths[2])[:, 0]
    net = lmp_nets.load_safetensors(weights)
    P, M = torch.from_numpy(patches), torch.from_numpy(motions)
    ours = probabilities(net, P, M, ["bf16"] * 4, ["bf16"] * 4)
    exact = probabilities(net, P, M, ["float"] * 4, ["float"] * 4)
    # The same roundings, sums in another order, which can flip a later rounding: measured at most
    # 6.5e-6 on 100 such patches, against 0.0022 when the weights go unrounded.
    assert np.abs(ours - theirs).max() < 5e-5
    assert np.abs(exact - theirs).max() > 1e-4  # and not the float network


def test_study_on_the_shipped_rover_model():
    study = [sys.executable, os.path.join(ROOT, "python", "int8_study.py"), "--weights",
             os.path.join(ROOT, "models", "rover-se2.safetensors"), "--data", os.path.join(ROOT, "data", "rover-se2")]
    out = subprocess.run(study + ["--motions", "12"], capture_output=True, text=True, check=True).stdout
    assert "12 evaluation motions" in out and "PyTorch against lmp" in out
    rows = {line[:34].strip(): float(line[34:].split()[0]) for line in out.splitlines()[2:]}
    assert len(rows) == 9 and rows["bf16 (Bf16Net)"] <= 0.01 < rows["int8, static ranges"]
    for motions, message in (("0", "--motions must be at least 1"), ("1", "an AUC needs both")):
        bad = subprocess.run(study + ["--motions", motions], capture_output=True, text=True)
        assert bad.returncode != 0 and message in bad.stderr
