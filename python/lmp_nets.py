# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""lmp's local-motion networks as torch.nn modules, with the state_dict names lmp reads.

Train in PyTorch, then bring the weights to lmp:

    net = DiffDriveNet()            # or RoverNet(), RoverNetWide(), RoverNetBigHead()
    ... train ...
    save_safetensors(net, "diffdrive.safetensors")
    # lmp predict --weights diffdrive.safetensors --patches P.npy --inputs U.npy --out Y.npy

forward(patch [N, S, S], motion [N, 2]) returns (success logits [N, 2], regression [N, 1]);
softmax(logits)[:, 0] is the success probability. The head sees motion * net.motion_scale (ones:
the published convention, v in m/s, omega in rad/s), which save_safetensors writes into the
file's metadata as lmp reads it. Patches follow lmp's convention: row 0 ahead
of the robot, the last column on its right.
"""
import numpy as np
import torch
from torch import nn

from safetensors_f32 import read_safetensors, write_safetensors


class Head(nn.Module):
    def __init__(self, features, motion=2, hidden1=64, hidden2=32, dropout=0.2):
        super().__init__()
        self.fc1 = nn.Linear(features + motion, hidden1)
        self.dropout = nn.Dropout(dropout)
        self.fc2 = nn.Linear(hidden1, hidden2)
        self.success = nn.Linear(hidden2, 2)
        self.regression = nn.Linear(hidden2, 1)

    def forward(self, features, motion):
        x = torch.relu(self.fc1(torch.cat([features, motion], dim=1)))
        x = torch.relu(self.fc2(self.dropout(x)))
        return self.success(x), self.regression(x)


class Trunk(nn.Module):
    def __init__(self, filters, kernel, flat, dropout=None, features=64):
        super().__init__()
        channels = [1] + filters
        for i in range(4):
            setattr(self, f"conv{i + 1}", nn.Conv2d(channels[i], channels[i + 1], kernel))
        self.dropout = nn.Dropout(dropout) if dropout else nn.Identity()
        self.fc = nn.Linear(flat, features)

    def forward(self, patch):
        x = patch.unsqueeze(1)
        for i in range(4):
            x = torch.max_pool2d(torch.relu(getattr(self, f"conv{i + 1}")(x)), 2, 2)
        return torch.relu(self.fc(self.dropout(torch.flatten(x, 1))))


class LocalMotionNet(nn.Module):
    def __init__(self, architecture, patch_size, trunk, hidden=(64, 32)):
        super().__init__()
        self.architecture = architecture
        self.patch_size = patch_size
        self.trunk = trunk
        self.head = Head(trunk.fc.out_features, 2, *hidden)
        self.motion_scale = torch.ones(2)  # not a parameter: metadata of the weight file

    def forward(self, patch, motion):
        return self.head(self.trunk(patch), motion * self.motion_scale)


def DiffDriveNet():
    """The published Mighty Thymio network: 80 x 80 patches, (v, omega); 13,661 parameters."""
    return LocalMotionNet("DiffDriveNet", 80, Trunk([10, 10, 8, 6], 2, 96))


def RoverNet():
    """The rover network: 100 x 100 patches at 2 cm, target (x forward, y left) in metres."""
    return LocalMotionNet("RoverNet", 100, Trunk([16, 16, 32, 32], 3, 512, dropout=0.2))


def RoverNetWide():
    """RoverNet with 16, 32, 64, 64 filters and 128 features (lmp train --architecture RoverNetWide)."""
    return LocalMotionNet("RoverNetWide", 100, Trunk([16, 32, 64, 64], 3, 1024, dropout=0.2, features=128))


def RoverNetBigHead():
    """RoverNet with a head of 256 and 128 (lmp train --architecture RoverNetBigHead)."""
    return LocalMotionNet("RoverNetBigHead", 100, Trunk([16, 16, 32, 32], 3, 512, dropout=0.2), hidden=(256, 128))


ARCHITECTURES = {"DiffDriveNet": DiffDriveNet, "RoverNet": RoverNet, "RoverNetWide": RoverNetWide,
                 "RoverNetBigHead": RoverNetBigHead}  # by the names lmp's weight files give


def save_safetensors(net, path):
    """Writes the state_dict as F32 safetensors with lmp's metadata."""
    tensors = {k: v.detach().to(torch.float32).contiguous().numpy() for k, v in net.state_dict().items()}
    scale = ",".join(repr(float(v)) for v in net.motion_scale)
    write_safetensors(tensors, path, {"architecture": net.architecture, "motion_scale": scale})


def load_safetensors(path):
    """The network of an lmp weight file (save_safetensors' or lmp train's), in eval mode."""
    tensors, metadata = read_safetensors(path)
    name = metadata.get("architecture", "")
    if name not in ARCHITECTURES:
        raise ValueError(f"{path}: architecture '{name}' is none of {', '.join(ARCHITECTURES)}")
    net = ARCHITECTURES[name]()
    net.load_state_dict({k: torch.from_numpy(v) for k, v in tensors.items()}, strict=True)
    if "motion_scale" in metadata:
        net.motion_scale = torch.tensor([float(v) for v in metadata["motion_scale"].split(",")], dtype=torch.float32)
    return net.eval()


def predict(net, patches, motions):
    """(success probability, regression) per row, as lmp predict writes them."""
    net.eval()
    with torch.no_grad():
        logits, regression = net(torch.from_numpy(patches), torch.from_numpy(motions))
        return np.stack([torch.softmax(logits, dim=1)[:, 0].numpy(), regression[:, 0].numpy()], axis=1)
