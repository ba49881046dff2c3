# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""How far int8 trunk convolutions would move a model's success probabilities, emulated in float
with PyTorch: whether an int8 kernel (vpdpbusd: unsigned 8-bit inputs times signed 8-bit
weights, summed exactly in int32) could meet the reduced-precision rule of lmp's Bf16Net
(probabilities within 0.01 of float). lmp has no int8 kernel; this measures the case for one.

The variants, each on the same evaluation motions (the dataset's split 2):
- bf16: inputs and weights rounded to bfloat16 as Bf16Net does (CTest checks this row against
  lmp predict --precision bf16);
- int8: weights on 127 steps a side per output channel; each convolution's input on 255 steps
  with an integer zero point, over one range per tensor: either the widest of 1,000 training
  patches drawn at random (static) or each patch's own (computed at every call);
- each of the two roundings alone; int8 in one convolution only (the others in bf16).
The float path is checked against the lmp module's own predictions first.

    python3 python/int8_study.py --weights models/rover-se2.safetensors --data data/rover-se2
"""
import argparse
import os
import sys

import numpy as np
import torch

import lmp
from lmp_nets import load_safetensors
from train_torch import roc_auc


def bf16(x):
    """A float32 tensor rounded as lmp's to_bf16: the nearest bfloat16 (ties to even), subnormals
    to zeros of their sign, a NaN to a quiet NaN of its upper half."""
    if x.dtype != torch.float32:
        raise TypeError(f"bf16: a float32 tensor, got {x.dtype}")
    bits = x.contiguous().view(torch.int32)
    rounded = ((bits + 0x7FFF + ((bits >> 16) & 1)) >> 16) << 16
    rounded = torch.where((bits & 0x7F800000) == 0, bits & torch.tensor(-0x80000000, dtype=torch.int32), rounded)
    rounded = torch.where(torch.isnan(x), ((bits >> 16) | 0x40) << 16, rounded)
    return rounded.view(torch.float32)


def int8_weights(w):
    """Symmetric int8 per output channel: 127 steps of max |w| on each side."""
    step = w.abs().flatten(1).max(1).values.clamp(min=1e-30) / 127
    step = step.view(-1, *([1] * (w.dim() - 1)))
    return torch.round(w / step) * step


def uint8_inputs(x, low, high):
    """Tensor x on 255 steps over [low, high] (tensors, low <= 0 <= high) with an integer zero
    point, so that zero stays exact, as a u8 x s8 kernel's offset needs; values outside saturate."""
    step = (high - low).clamp(min=1e-30) / 255
    zero = torch.round(-low / step)
    return (torch.clamp(torch.round(x / step) + zero, 0, 255) - zero) * step


def convolutions(net):
    return [getattr(net.trunk, f"conv{i + 1}") for i in range(4)]


INPUTS, WEIGHTS = ("float", "bf16", "uint8"), ("float", "bf16", "int8")


def probabilities(net, patches, motions, inputs, weights, ranges=None, batch=500):
    """Success probabilities with each convolution's inputs and weights rounded as asked: per
    convolution one of INPUTS and WEIGHTS ('uint8' over the given ranges, else each patch's own).
    The network's own forward runs (in eval mode), its convolutions' inputs rounded by hooks, in
    batches that keep conv1's output small."""
    convs = convolutions(net)
    if len(inputs) != len(convs) or len(weights) != len(convs) or not set(inputs) <= set(INPUTS) \
            or not set(weights) <= set(WEIGHTS):
        raise ValueError(f"probabilities: {len(convs)} inputs of {INPUTS} and weights of {WEIGHTS}, "
                         f"got {inputs} and {weights}")

    def rounded_input(i):
        def hook(_, args):
            x = args[0]
            if inputs[i] == "bf16":
                return (bf16(x),)
            if inputs[i] == "uint8":
                if ranges is not None:
                    low, high = (torch.tensor(v) for v in ranges[i])
                else:  # each patch's own range, zero within it
                    low = x.flatten(1).min(1).values.clamp(max=0).view(-1, 1, 1, 1)
                    high = x.flatten(1).max(1).values.clamp(min=0).view(-1, 1, 1, 1)
                return (uint8_inputs(x, low, high),)
            return None
        return hook

    kept, training = [conv.weight.data for conv in convs], net.training
    hooks = [conv.register_forward_pre_hook(rounded_input(i)) for i, conv in enumerate(convs)]
    try:
        for conv, w, how in zip(convs, kept, weights):
            conv.weight.data = {"float": w, "bf16": bf16(w), "int8": int8_weights(w)}[how]
        net.eval()
        with torch.no_grad():
            return np.concatenate([torch.softmax(net(patches[k:k + batch], motions[k:k + batch])[0], 1)[:, 0].numpy()
                                   for k in range(0, len(patches), batch)])
    finally:
        for hook in hooks:
            hook.remove()
        for conv, w in zip(convs, kept):
            conv.weight.data = w
        net.train(training)


def input_ranges(net, patches):
    """(low, high) of each convolution's input over all the patches, zero within it."""
    ranges, training = [], net.training
    hooks = [conv.register_forward_pre_hook(
        lambda _, args: ranges.append((min(float(args[0].min()), 0.0), max(float(args[0].max()), 0.0))))
        for conv in convolutions(net)]
    try:
        net.eval()
        with torch.no_grad():
            net.trunk(patches)
    finally:
        for hook in hooks:
            hook.remove()
        net.train(training)
    return ranges


def variants():
    """(name, inputs, weights, static ranges?) per row of the study."""
    rows = [("bf16 (Bf16Net)", ["bf16"] * 4, ["bf16"] * 4, False),
            ("int8, static ranges", ["uint8"] * 4, ["int8"] * 4, True),
            ("int8, ranges per patch", ["uint8"] * 4, ["int8"] * 4, False),
            ("int8 weights only", ["float"] * 4, ["int8"] * 4, False),
            ("uint8 inputs per patch only", ["uint8"] * 4, ["float"] * 4, False)]
    for i in range(4):
        inputs, weights = ["bf16"] * 4, ["bf16"] * 4
        inputs[i], weights[i] = "uint8", "int8"
        rows.append((f"int8 (per patch) in conv{i + 1} only", inputs, weights, False))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--weights", required=True, help="lmp weight file (.safetensors)")
    parser.add_argument("--data", required=True, help="its dataset (lmp collect), with training and evaluation motions")
    parser.add_argument("--motions", type=int, default=5000, help="evaluation motions drawn (default 5000)")
    parser.add_argument("--seed", type=int, default=1)
    a = parser.parse_args()
    if a.motions < 1:
        sys.exit("int8_study: --motions must be at least 1")
    torch.set_num_threads(1)
    net = load_safetensors(a.weights)
    dataset = lmp.Dataset(a.data)
    columns = dataset.columns()
    training, evaluation = np.flatnonzero(columns["split"] == 0), np.flatnonzero(columns["split"] == 2)
    if len(evaluation) == 0 or len(training) == 0:
        sys.exit(f"int8_study: {a.data} needs training and evaluation motions (splits 0 and 2)")
    rng = np.random.default_rng(a.seed)
    ids = np.sort(rng.choice(evaluation, size=min(a.motions, len(evaluation)), replace=False))
    success = columns["success"][ids].astype(bool)
    if success.all() or not success.any():
        sys.exit(f"int8_study: the {len(ids)} motions drawn all {'succeed' if success.all() else 'fail'}: "
                 "an AUC needs both (draw more with --motions)")
    patches, motions = dataset.samples(ids.tolist())
    reference = lmp.Network(dataset.setup, a.weights).predict(patches, motions)[:, 0]
    P, M = torch.from_numpy(patches), torch.from_numpy(motions)
    exact = probabilities(net, P, M, ["float"] * 4, ["float"] * 4)
    gap = float(np.abs(exact - reference).max())
    if gap > 1e-4:
        sys.exit(f"int8_study: PyTorch's float network differs from lmp's by {gap:.2g}: wrong weights or data")
    # Its own generator: the static ranges do not depend on --motions.
    calibration = np.sort(np.random.default_rng(a.seed + 1).choice(training, size=min(1000, len(training)), replace=False))
    static = input_ranges(net, torch.from_numpy(dataset.samples(calibration.tolist())[0]))
    print(f"{os.path.basename(a.weights)}: {len(ids)} evaluation motions; float AUC {roc_auc(exact, success):.4f}, "
          f"PyTorch against lmp {gap:.1g}")
    print(f"{'variant':34} {'max |dp|':>9} {'above 0.01':>11} {'AUC':>7}")
    for name, inputs, weights, uses_static in variants():
        p = probabilities(net, P, M, inputs, weights, static if uses_static else None)
        d = np.abs(p - exact)
        print(f"{name:34} {d.max():9.4f} {int((d > 0.01).sum()):11d} {roc_auc(p, success):7.4f}", flush=True)


if __name__ == "__main__":
    main()
