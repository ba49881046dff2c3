#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""Converts a Keras 2 HDF5 local-motion model of the published Mighty Thymio architecture
(Guzzi et al. 2020, supplementary code: models/thymio.h5) to lmp's DiffDriveNet safetensors.

    keras_to_lmp.py thymio.h5 thymio.safetensors
    lmp plan --setup diffdrive --weights thymio.safetensors ...

Needs numpy and h5py (Debian: python3-numpy, python3-h5py); not Keras. The file is checked
layer by layer against the architecture (80 x 80 x 1 patch; 4 x [conv 2x2 valid, ReLU, max-pool
2x2] with 10, 10, 8, 6 filters; flatten; dense 64 ReLU; concat with the 2 controls; dense 64 ReLU;
dropout; dense 32 ReLU; softmax 2 and linear 1): anything else is rejected with a message that
names the layer. Keras' channels-last tensors become lmp's (PyTorch) layouts, and the dense layer
after the flatten is permuted from height-width-channel to channel-height-width order.

The published network takes the controls as the authors' planner feeds them, v in m/s and
omega in rad/s, and its patch as lmp cuts it (row 0 ahead, the last column on the robot's right):
the file's metadata says motion_scale 1,1, the published convention.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from safetensors_f32 import write_safetensors  # noqa: E402

FILTERS = (10, 10, 8, 6)


class ConversionError(Exception):
    pass


def layers_of(config):
    """The model's layers by name, in order, with their inbound layer names."""
    if config.get("class_name") != "Model":
        raise ConversionError(f"expected a functional Keras Model, got {config.get('class_name')!r}")
    layers = []
    for layer in config["config"]["layers"]:
        inbound = [node[0] for node in layer["inbound_nodes"][0]] if layer["inbound_nodes"] else []
        layers.append((layer["class_name"], layer["config"], inbound))
    return layers


def expect(condition, what):
    if not condition:
        raise ConversionError(what)


def check_architecture(layers):
    """Checks the published architecture and returns the names of the layers with weights:
    conv1..conv4, fc, fc1, fc2, success, regression."""
    by_class = {}
    for cls, cfg, _ in layers:
        by_class.setdefault(cls, []).append(cfg)
    inputs = by_class.get("InputLayer", [])
    shapes = sorted(tuple(c["batch_input_shape"][1:]) for c in inputs)
    expect(shapes == [(2,), (80, 80, 1)], f"expected inputs of shape (80, 80, 1) and (2,), got {shapes}")
    convs = by_class.get("Conv2D", [])
    expect(len(convs) == 4, f"expected 4 Conv2D layers, got {len(convs)}")
    for k, (c, filters) in enumerate(zip(convs, FILTERS)):
        where = f"Conv2D layer {k + 1} ({c['name']})"
        expect(c["filters"] == filters, f"{where}: {c['filters']} filters, expected {filters}")
        expect(list(c["kernel_size"]) == [2, 2], f"{where}: kernel {c['kernel_size']}, expected [2, 2]")
        expect(list(c["strides"]) == [1, 1] and c["padding"] == "valid", f"{where}: expected stride 1, valid padding")
        expect(c.get("data_format", "channels_last") == "channels_last", f"{where}: expected channels_last")
        expect(c.get("dilation_rate", [1, 1]) in ([1, 1], (1, 1)), f"{where}: dilation is not supported")
        expect(c["activation"] in ("linear", "relu") and c["use_bias"], f"{where}: expected a bias and no or ReLU activation")
    pools = by_class.get("MaxPooling2D", [])
    expect(len(pools) == 4 and all(list(p["pool_size"]) == [2, 2] and list(p["strides"]) == [2, 2] and
                                   p["padding"] == "valid" for p in pools),
           "expected 4 MaxPooling2D layers of 2 x 2, stride 2, valid padding")
    for cls in ("Concatenate", "Flatten"):
        expect(len(by_class.get(cls, [])) == 1, f"expected one {cls} layer")
    dense = by_class.get("Dense", [])
    units = [d["units"] for d in dense]
    expect(units == [64, 64, 32, 2, 1], f"expected Dense layers of 64, 64, 32, 2, 1 units, got {units}")
    activations = [d["activation"] for d in dense]
    expect(activations == ["relu", "relu", "relu", "softmax", "linear"],
           f"expected Dense activations relu, relu, relu, softmax, linear, got {activations}")
    allowed = {"InputLayer", "Conv2D", "Activation", "MaxPooling2D", "Flatten", "Dense", "Concatenate", "Dropout"}
    for cls, cfg, _ in layers:
        expect(cls in allowed, f"layer {cfg.get('name')}: {cls} is not part of the published architecture")
        if cls == "Activation":
            expect(cfg["activation"] == "relu", f"layer {cfg['name']}: activation {cfg['activation']}, expected relu")
    # The order of the concatenation: features first, then the controls (as lmp's head).
    names = {cfg["name"]: (cls, cfg) for cls, cfg, _ in layers}
    concat = next(inbound for cls, _, inbound in layers if cls == "Concatenate")
    expect(len(concat) == 2 and names[concat[0]][0] == "Dense" and names[concat[1]][0] == "InputLayer",
           f"expected Concatenate([dense features, control input]), got {concat}")
    # Every conv is followed by a ReLU (as its activation or an Activation layer) before pooling:
    # ReLU and max-pool commute, so either order is lmp's.
    for c in convs:
        followers = [cls for cls, cfg, inbound in layers if c["name"] in inbound]
        expect(c["activation"] == "relu" or followers == ["Activation"], f"Conv2D {c['name']}: expected a ReLU after it")
    return [c["name"] for c in convs] + [d["name"] for d in dense]


def weights_of(f, name):
    """The kernel and bias of a layer, by the weight_names Keras stores."""
    group = f["model_weights"][name]
    wanted = {}
    for w in group.attrs["weight_names"]:
        w = w.decode() if isinstance(w, bytes) else w
        kind = w.split("/")[-1].split(":")[0]
        wanted[kind] = np.asarray(group[w], dtype=np.float32)
    expect(set(wanted) == {"kernel", "bias"}, f"layer {name}: expected a kernel and a bias, got {sorted(wanted)}")
    return wanted["kernel"], wanted["bias"]


def convert(h5_path):
    """The lmp tensors (name -> float32 array) of a Keras file."""
    import h5py  # here, so that --help works without it

    try:
        f = h5py.File(h5_path, "r")
    except OSError as e:
        raise ConversionError(f"cannot read HDF5: {e}") from None
    with f:
        expect("model_config" in f.attrs and "model_weights" in f,
               "not a Keras model file with its configuration and weights (model.save(...) in Keras 2)")
        config = f.attrs["model_config"]
        config = json.loads(config.decode() if isinstance(config, bytes) else config)
        names = check_architecture(layers_of(config))
        tensors = {}
        for k, name in enumerate(names[:4]):
            kernel, bias = weights_of(f, name)  # [kh, kw, in, out] -> [out, in, kh, kw]
            tensors[f"trunk.conv{k + 1}.weight"] = kernel.transpose(3, 2, 0, 1)
            tensors[f"trunk.conv{k + 1}.bias"] = bias
        kernel, bias = weights_of(f, names[4])  # flatten of a 4 x 4 x 6 map: HWC -> CHW
        expect(kernel.shape == (96, 64), f"layer {names[4]}: kernel {kernel.shape}, expected (96, 64)")
        tensors["trunk.fc.weight"] = kernel.reshape(4, 4, 6, 64).transpose(2, 0, 1, 3).reshape(96, 64).T
        tensors["trunk.fc.bias"] = bias
        for lmp_name, name in zip(("head.fc1", "head.fc2", "head.success", "head.regression"), names[5:]):
            kernel, bias = weights_of(f, name)  # [in, out] -> [out, in]
            tensors[f"{lmp_name}.weight"] = kernel.T
            tensors[f"{lmp_name}.bias"] = bias
    for name, array in tensors.items():
        expect(np.all(np.isfinite(array)), f"tensor {name}: non-finite values")
    return tensors


def main(argv):
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr if len(argv) != 2 else sys.stdout)
        return 0 if len(argv) == 2 else 2
    try:
        tensors = convert(argv[1])
    except ConversionError as e:
        print(f"keras_to_lmp: {argv[1]}: {e}", file=sys.stderr)
        return 1
    except (KeyError, ValueError) as e:
        print(f"keras_to_lmp: {argv[1]}: unexpected file structure ({e})", file=sys.stderr)
        return 1
    write_safetensors(tensors, argv[2], {"architecture": "DiffDriveNet", "motion_scale": "1,1",
                                         "source": f"Keras model {argv[1]}"})
    print(f"wrote {argv[2]}: DiffDriveNet, {sum(a.size for a in tensors.values())} parameters, "
          "motion inputs v (m/s), omega (rad/s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
