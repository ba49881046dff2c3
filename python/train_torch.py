#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""Trains an lmp network in PyTorch from an lmp dataset, as lmp train does (Adam, cross-entropy
plus the setup's weight times the masked mean squared error, early stopping on the validation
loss, mirrored motions for mirror-symmetric setups), on CUDA when present, and writes
safetensors that lmp loads (with the motion scale it trained with).

    PYTHONPATH=build/test/python python3 python/train_torch.py --data data/diffdrive --out diffdrive-torch.safetensors

Patches come from the lmp module (lmp.Dataset.samples: cut in C++, as lmp train cuts them)."""
import argparse
import ctypes
import os
import sys
import time

import numpy as np
import torch

import lmp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lmp_nets  # noqa: E402


def roc_auc(scores, labels):
    """The probability that a random success scores above a random failure (ties count half)."""
    order = np.argsort(scores, kind="mergesort")
    s, y = np.asarray(scores)[order], np.asarray(labels, dtype=bool)[order]
    ranks = np.empty(len(s))
    i = 0
    while i < len(s):  # average ranks of ties
        j = i
        while j + 1 < len(s) and s[j + 1] == s[i]:
            j += 1
        ranks[i:j + 1] = (i + j) / 2 + 1
        i = j + 1
    positives = y.sum()
    negatives = len(y) - positives
    if positives == 0 or negatives == 0:
        raise ValueError("roc_auc: needs both outcomes")
    return (ranks[y].sum() - positives * (positives + 1) / 2) / (positives * negatives)


def keep_freed_memory():
    """Keeps freed memory in the process (glibc): PyTorch allocates fresh tensors every step, and
    returning them to the system costs a page fault per 4 KiB when they are touched again (2.3x
    the training time on the machines lmp is developed on)."""
    try:
        libc = ctypes.CDLL("libc.so.6")
    except OSError:
        return  # not glibc
    M_TRIM_THRESHOLD, M_TOP_PAD, M_MMAP_THRESHOLD = -1, -2, -3
    libc.mallopt(M_MMAP_THRESHOLD, 32 << 20)  # glibc's largest: bigger blocks are still mapped
    libc.mallopt(M_TRIM_THRESHOLD, 2**31 - 1)
    libc.mallopt(M_TOP_PAD, 256 << 20)


def batches(dataset, ids, size, device):
    for start in range(0, len(ids), size):
        part = ids[start:start + size]
        patches, motions = dataset.samples(part.tolist())
        yield part, torch.from_numpy(patches).to(device), torch.from_numpy(motions).to(device)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--data", required=True, help="lmp dataset directory (lmp collect)")
    parser.add_argument("--out", required=True, help="weights to write (.safetensors)")
    parser.add_argument("--epochs", type=int, default=30)
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--lr", type=float, default=1e-3)
    parser.add_argument("--patience", type=int, default=4)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1, help="CPU threads of PyTorch")
    parser.add_argument("--device", default="cuda" if torch.cuda.is_available() else "cpu")
    a = parser.parse_args()
    torch.manual_seed(a.seed)
    torch.set_num_threads(max(1, a.threads))
    keep_freed_memory()
    rng = np.random.default_rng(a.seed)

    dataset = lmp.Dataset(a.data)
    info = lmp.setup_info(dataset.setup)
    columns = dataset.columns()
    success = columns["success"]
    regression = torch.from_numpy(columns["regression"].astype(np.float32))
    labelled = torch.from_numpy(success | info["regression_on_failure"])
    split = columns["split"]
    train = np.flatnonzero(split == 0)
    validation, evaluation = np.flatnonzero(split == 1), np.flatnonzero(split == 2)
    if info["mirror_symmetric"]:
        train = np.concatenate([train, train + len(dataset)])  # the mirrored copies
    n = len(dataset)

    if info["architecture"] not in lmp_nets.ARCHITECTURES:
        sys.exit(f"train_torch: no PyTorch network for architecture '{info['architecture']}'")
    net = lmp_nets.ARCHITECTURES[info["architecture"]]()
    with torch.no_grad():  # lmp's start: He-uniform weights (+-sqrt(6 / fan_in)), zero biases,
        for name, p in net.named_parameters():  # the regression output at the labels' mean
            if name.endswith("weight"):
                p.uniform_(-(6 / p[0].numel()) ** 0.5, (6 / p[0].numel()) ** 0.5)
            else:
                p.zero_()
        mean = columns["regression"][(success | info["regression_on_failure"]) & (split == 0)].mean()
        net.head.regression.bias.fill_(float(mean))
    net.motion_scale = torch.tensor(info["training_motion_scale"], dtype=torch.float32)
    net.to(a.device)
    net.motion_scale = net.motion_scale.to(a.device)
    optimiser = torch.optim.Adam(net.parameters(), lr=a.lr)
    weight = info["regression_weight"]

    def loss_of(ids, patches, motions):
        logits, out = net(patches, motions)
        records = ids % n
        target = torch.from_numpy(success[records].astype(np.int64)).to(a.device)
        ce = torch.nn.functional.cross_entropy(logits, 1 - target)  # class 0 = success
        mask = labelled[records].to(a.device)
        mse = ((out[:, 0] - regression[records].to(a.device))[mask] ** 2).mean() if mask.any() else out.sum() * 0
        return ce + weight * mse

    def evaluate(ids):
        net.eval()
        total, scores = 0.0, []
        with torch.no_grad():
            # 256 keeps the blocks below glibc's mmap threshold
            for part, patches, motions in batches(dataset, ids, 256, a.device):
                total += float(loss_of(part, patches, motions)) * len(part)
                scores.append(torch.softmax(net(patches, motions)[0], dim=1)[:, 0].cpu().numpy())
        return total / len(ids), np.concatenate(scores)

    # After every epoch the run is saved beside --out, so that an interrupted run resumes at the
    # epoch it was in (with the same options) and ends as an uninterrupted one would.
    checkpoint = a.out + ".checkpoint"
    options = {k: v for k, v in vars(a).items() if k not in ("threads", "device")}
    best, best_loss, since, first = None, float("inf"), 0, 1
    if os.path.exists(checkpoint):
        keys = {"options", "epoch", "net", "optimiser", "best", "best_loss", "since", "rng", "torch_rng"}
        try:
            state = torch.load(checkpoint, map_location="cpu")  # random states must stay on the CPU
            if not isinstance(state, dict) or not keys <= state.keys():
                raise ValueError("not a train_torch.py checkpoint")
        except Exception as e:  # noqa: BLE001 (whatever the file holds)
            sys.exit(f"train_torch.py: {checkpoint} does not read ({e}); remove it to start again")
        if state["options"] != options:
            sys.exit(f"train_torch.py: {checkpoint} is of a run with other options ({state['options']}); "
                     "remove it to start again")
        net.load_state_dict(state["net"])
        optimiser.load_state_dict(state["optimiser"])
        best, best_loss, since, first = state["best"], state["best_loss"], state["since"], state["epoch"] + 1
        rng.bit_generator.state = state["rng"]
        torch.set_rng_state(state["torch_rng"])
        if state.get("cuda_rng") is not None and torch.cuda.is_available():
            torch.cuda.set_rng_state_all(state["cuda_rng"])
        print(f"resuming after epoch {state['epoch']} from {checkpoint}")
    print(f"training {info['architecture']} in PyTorch on {a.device}: {len(train)} motions, validating on {len(validation)}")
    for epoch in range(first, a.epochs + 1):
        if since >= a.patience:
            break
        t0, net_loss = time.time(), 0.0
        net.train()
        order = rng.permutation(train)
        for part, patches, motions in batches(dataset, order, a.batch, a.device):
            optimiser.zero_grad()
            loss = loss_of(part, patches, motions)
            loss.backward()
            optimiser.step()
            net_loss += float(loss) * len(part)
        validation_loss, scores = evaluate(validation)
        auc = roc_auc(scores, success[validation])
        print(f"epoch {epoch}: train loss {net_loss / len(train):.4f}, validation loss {validation_loss:.4f}, "
              f"validation AUC {auc:.4f} ({time.time() - t0:.1f} s)", flush=True)
        if validation_loss < best_loss:
            best_loss, since = validation_loss, 0
            best = {k: v.detach().clone() for k, v in net.state_dict().items()}
        else:
            since += 1
        state = {"options": options, "epoch": epoch, "net": net.state_dict(), "optimiser": optimiser.state_dict(),
                 "best": best, "best_loss": best_loss, "since": since, "rng": rng.bit_generator.state,
                 "torch_rng": torch.get_rng_state(),
                 "cuda_rng": torch.cuda.get_rng_state_all() if torch.cuda.is_available() else None}
        torch.save(state, checkpoint + ".tmp")
        os.replace(checkpoint + ".tmp", checkpoint)  # whole or not at all
    net.load_state_dict(best)
    if len(evaluation):
        _, scores = evaluate(evaluation)
        print(f"evaluation AUC {roc_auc(scores, success[evaluation]):.4f}")
    net.to("cpu")
    net.motion_scale = net.motion_scale.cpu()
    lmp_nets.save_safetensors(net, a.out)
    os.remove(checkpoint)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
