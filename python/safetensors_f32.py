# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""Writes float32 safetensors files as lmp reads them, with numpy alone (no torch, no safetensors
package): a little-endian u64 header length, the JSON header padded to 8 bytes, the tensors."""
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
