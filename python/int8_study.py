# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""How far int8 trunk convolutions would move a model's success probabilities, emulated in float
with PyTorch: whether an int8 kernel (vpdpbusd: unsigned 8-bit inputs times signed 8-bit
weights, summed exactly in int32) could meet the reduced-precision rule of lmp's Bf16Net
(probabilities within 0.01 of float). lmp has no int8 kernel; this measures the case for one.

The variants, each on the same evaluation patches (the dataset's split 2):
- bf16: inputs and weights rounded to bfloat16 as Bf16Net does (a check of the emulation);
- int8 with scales per output channel for the weights and, for each convolution's input, one
  range per tensor: either from the largest values of 1,000 training patches (static) or from
  each patch's own values (dynamic, computed at every call);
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
    """x rounded to the nearest bfloat16 (ties to even), as float32."""
    bits = x.contiguous().view(torch.int32)
    return (((bits + 0x7FFF + ((bits >> 16) & 1)) >> 16) << 16).view(torch.float32)


def int8_weights(w):
    """Symmetric int8 per output channel: 127 steps of max |w| on each side."""
    step = w.abs().flatten(1).max(1).values.clamp(min=1e-30) / 127
    step = step.view(-1, *([1] * (w.dim() - 1)))
    return torch.round(w / step) * step


def uint8_inputs(x, low, high):
    """255 steps over [low, high] (low <= 0: zero is a step, as the offset trick of u8 x s8 needs)."""
    step = (high - low).clamp(min=1e-30) / 255
    return torch.clamp(torch.round((x - low) / step), 0, 255) * step + low


class Emulated:
    """The network's trunk with each convolution's inputs and weights rounded as asked."""

    def __init__(self, net):
        self.net = net
        self.convs = [getattr(net.trunk, f"conv{i + 1}") for i in range(4)]

    def input_ranges(self, patches):
        """(low, high) of each convolution's input over the patches, low clamped to <= 0."""
        ranges, x = [], patches.unsqueeze(1)
        for conv in self.convs:
            ranges.append((float(x.min().clamp(max=0)), float(x.max())))
            x = torch.max_pool2d(torch.relu(conv(x)), 2, 2)
        return ranges

    def probabilities(self, patches, motions, inputs, weights, static=None):
        """inputs / weights: per convolution, 'float', 'bf16' or 'int8' (inputs: 'int8' with the
        static ranges if given, else each patch's own)."""
        x = patches.unsqueeze(1)
        for i, conv in enumerate(self.convs):
            if inputs[i] == "bf16":
                x = bf16(x)
            elif inputs[i] == "int8":
                if static is not None:
                    low, high = (torch.tensor(v) for v in static[i])
                else:
                    low = x.flatten(1).min(1).values.clamp(max=0).view(-1, 1, 1, 1)
                    high = x.flatten(1).max(1).values.view(-1, 1, 1, 1)
                x = uint8_inputs(x, low, high)
            w = {"float": conv.weight, "bf16": bf16(conv.weight), "int8": int8_weights(conv.weight)}[weights[i]]
            x = torch.max_pool2d(torch.relu(torch.nn.functional.conv2d(x, w, conv.bias)), 2, 2)
        features = torch.relu(self.net.trunk.fc(torch.flatten(x, 1)))
        logits, _ = self.net.head(features, motions * self.net.motion_scale)
        return torch.softmax(logits, 1)[:, 0].numpy()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--weights", required=True, help="lmp weight file (.safetensors)")
    parser.add_argument("--data", required=True, help="its dataset (lmp collect), with an evaluation split")
    parser.add_argument("--patches", type=int, default=5000, help="evaluation motions drawn (default 5000)")
    parser.add_argument("--seed", type=int, default=1)
    a = parser.parse_args()
    if a.patches < 1:
        sys.exit("int8_study: --patches must be at least 1")
    torch.set_num_threads(1)
    net = load_safetensors(a.weights)
    dataset = lmp.Dataset(a.data)
    columns = dataset.columns()
    evaluation, training = np.flatnonzero(columns["split"] == 2), np.flatnonzero(columns["split"] == 0)
    if len(evaluation) == 0 or len(training) == 0:
        sys.exit(f"int8_study: {a.data} needs training and evaluation motions (splits 0 and 2)")
    rng = np.random.default_rng(a.seed)
    ids = np.sort(rng.choice(evaluation, size=min(a.patches, len(evaluation)), replace=False))
    success = columns["success"][ids].astype(bool)
    patches, motions = dataset.samples(ids.tolist())
    reference = lmp.Network(dataset.setup, a.weights).predict(patches, motions)[:, 0]
    emulated = Emulated(net)
    P, M = torch.from_numpy(patches), torch.from_numpy(motions)
    with torch.no_grad():
        exact = emulated.probabilities(P, M, ["float"] * 4, ["float"] * 4)
        gap = float(np.abs(exact - reference).max())
        if gap > 1e-4:
            sys.exit(f"int8_study: PyTorch's float network differs from lmp's by {gap:.2g}: wrong weights or data")
        static = emulated.input_ranges(torch.from_numpy(dataset.samples(training[:1000].tolist())[0]))
        variants = [("bf16 (Bf16Net)", ["bf16"] * 4, ["bf16"] * 4, None),
                    ("int8, static ranges", ["int8"] * 4, ["int8"] * 4, static),
                    ("int8, ranges per patch", ["int8"] * 4, ["int8"] * 4, None),
                    ("int8 weights only", ["float"] * 4, ["int8"] * 4, None),
                    ("uint8 inputs per patch only", ["int8"] * 4, ["float"] * 4, None)]
        for i in range(4):
            inputs, weights = ["bf16"] * 4, ["bf16"] * 4
            inputs[i] = weights[i] = "int8"
            variants.append((f"int8 (per patch) in conv{i + 1} only", inputs, weights, None))
        print(f"{os.path.basename(a.weights)}: {len(ids)} evaluation motions; float AUC {roc_auc(exact, success):.4f}, "
              f"PyTorch against lmp {gap:.1g}")
        print(f"{'variant':34} {'max |dp|':>9} {'above 0.01':>11} {'AUC':>7}")
        for name, inputs, weights, ranges in variants:
            p = emulated.probabilities(P, M, inputs, weights, ranges)
            d = np.abs(p - exact)
            print(f"{name:34} {d.max():9.4f} {int((d > 0.01).sum()):11d} {roc_auc(p, success):7.4f}", flush=True)


if __name__ == "__main__":
    main()
