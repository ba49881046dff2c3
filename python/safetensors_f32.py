# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""Writes and reads float32 safetensors files as lmp does, with numpy alone (no torch, no
safetensors package): a little-endian u64 header length, the JSON header padded to 8 bytes, the
tensors."""
import json
import struct

import numpy as np


def write_safetensors(tensors, path, metadata):
    """tensors: name -> array (converted to little-endian float32, in order); metadata: str -> str."""
    header, offset = {"__metadata__": metadata}, 0
    arrays = {k: np.ascontiguousarray(v, dtype="<f4") for k, v in tensors.items()}
    for name, array in arrays.items():
        header[name] = {"dtype": "F32", "shape": list(array.shape), "data_offsets": [offset, offset + array.nbytes]}
        offset += array.nbytes
    text = json.dumps(header).encode()
    text += b" " * (-len(text) % 8)
    with open(path, "wb") as out:
        out.write(struct.pack("<Q", len(text)) + text)
        for array in arrays.values():
            out.write(array.tobytes())


def read_safetensors(path):
    """(name -> float32 array, metadata) of a file that holds F32 tensors only."""
    with open(path, "rb") as f:
        raw = f.read()
    if len(raw) < 8 or 8 + struct.unpack("<Q", raw[:8])[0] > len(raw):
        raise ValueError(f"{path}: shorter than its header says: not a safetensors file")
    length = struct.unpack("<Q", raw[:8])[0]
    header = json.loads(raw[8:8 + length])
    data = raw[8 + length:]
    tensors = {}
    for name, entry in header.items():
        if name == "__metadata__":
            continue
        if entry["dtype"] != "F32":
            raise ValueError(f"{path}: tensor {name} is {entry['dtype']}, not F32")
        begin, end = entry["data_offsets"]
        if not 0 <= begin <= end <= len(data) or end - begin != 4 * int(np.prod(entry["shape"])):
            raise ValueError(f"{path}: tensor {name}'s bytes {begin}-{end} do not hold shape {entry['shape']} "
                             f"within the file's {len(data)}")
        tensors[name] = np.frombuffer(data[begin:end], dtype="<f4").reshape(entry["shape"]).copy()
    return tensors, header.get("__metadata__", {})
