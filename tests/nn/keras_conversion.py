# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 the lmp authors
"""The published Keras model converted by python/keras_to_lmp.py predicts with lmp predict what
a forward pass written from the HDF5 weights alone predicts (Keras' channels-last layout, no
code shared with the converter), within 1e-5; malformed or other models are rejected with a
message. usage: keras_conversion.py path/to/lmp path/to/thymio.h5 (exit 77 if the file is missing)"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

TOLERANCE = 1e-5
lmp, h5_path = sys.argv[1], sys.argv[2]
converter = os.path.join(os.path.dirname(__file__), "..", "..", "python", "keras_to_lmp.py")
if not os.path.exists(h5_path):
    print(f"skip: {h5_path} is missing (the authors' published model, see README)")
    sys.exit(77)


def keras_forward(f, patches, controls):
    """The published network as its Keras configuration describes it, layer by layer."""
    config = json.loads(f.attrs["model_config"])
    layers = {l["config"]["name"]: l for l in config["config"]["layers"]}

    def weight(name, kind):
        group = f["model_weights"][name]
        (path,) = [w.decode() if isinstance(w, bytes) else w for w in group.attrs["weight_names"]
                   if (w.decode() if isinstance(w, bytes) else w).endswith(kind + ":0")]
        return np.asarray(group[path], dtype=np.float64)

    values = {"patch_input": patches[..., None].astype(np.float64), "controller_input": controls.astype(np.float64)}
    for name, layer in layers.items():  # the configuration lists layers in a valid order
        if layer["class_name"] == "InputLayer":
            continue
        inputs = [values[node[0]] for node in layer["inbound_nodes"][0]]
        x, cls, cfg = inputs[0], layer["class_name"], layer["config"]
        if cls == "Conv2D":  # valid, stride 1: out[n, i, j, o] = sum_{a, b, c} x[n, i + a, j + b, c] k[a, b, c, o]
            k = weight(name, "kernel")
            kh, kw = k.shape[:2]
            h, w = x.shape[1] - kh + 1, x.shape[2] - kw + 1
            y = sum(np.einsum("nijc,co->nijo", x[:, a:a + h, b:b + w, :], k[a, b]) for a in range(kh) for b in range(kw))
            y = y + weight(name, "bias")
        elif cls == "MaxPooling2D":
            h, w = x.shape[1] // 2, x.shape[2] // 2
            y = x[:, :2 * h, :2 * w, :].reshape(x.shape[0], h, 2, w, 2, x.shape[3]).max(axis=(2, 4))
        elif cls == "Activation" or cls == "Dropout":
            y = np.maximum(x, 0) if cls == "Activation" else x
        elif cls == "Flatten":
            y = x.reshape(x.shape[0], -1)  # channels last: height, width, channel
        elif cls == "Concatenate":
            y = np.concatenate(inputs, axis=1)
        elif cls == "Dense":
            y = x @ weight(name, "kernel") + weight(name, "bias")
        else:
            raise AssertionError(f"unexpected layer {cls}")
        activation = cfg.get("activation", "linear") if cls in ("Conv2D", "Dense") else "linear"
        if activation == "relu":
            y = np.maximum(y, 0)
        elif activation == "softmax":
            e = np.exp(y - y.max(axis=1, keepdims=True))
            y = e / e.sum(axis=1, keepdims=True)
        values[name] = y
    return values["main_output"][:, 0], values["distance_output"][:, 0]


failures = 0
with tempfile.TemporaryDirectory() as tmp:
    weights = os.path.join(tmp, "thymio.safetensors")
    subprocess.run([sys.executable, converter, h5_path, weights], check=True, stdout=subprocess.DEVNULL)
    rng = np.random.default_rng(1)
    n = 64
    # Heights as the door map's (0-0.2 m) and the authors' controls (v +-0.08 m/s, |omega| <= 0.5).
    patches = (rng.random((n, 80, 80)) * 0.2).astype(np.float32)
    patches[: n // 2, 30:50, :] = 0.2  # half of them with a wall across, so that p spreads
    controls = np.stack([rng.choice([-0.08, 0.08], n), rng.uniform(-0.5, 0.5, n)], axis=1).astype(np.float32)
    p, u, y = (os.path.join(tmp, name) for name in ("p.npy", "u.npy", "y.npy"))
    np.save(p, patches)
    np.save(u, controls)
    subprocess.run([lmp, "predict", "--weights", weights, "--patches", p, "--inputs", u, "--out", y],
                   check=True, stdout=subprocess.DEVNULL)
    out = np.load(y)
    with h5py.File(h5_path, "r") as f:
        success, distance = keras_forward(f, patches, controls)
    worst = max(np.abs(out[:, 0] - success).max(), np.abs(out[:, 1] - distance).max())
    print(f"published Thymio model: lmp predict vs the HDF5 forward pass, {n} patches: max error {worst:.2e} "
          f"(success {success.min():.3f} .. {success.max():.3f})")
    if not worst <= TOLERANCE:
        print(f"FAIL: error {worst} > {TOLERANCE}")
        failures += 1
    if not success.max() - success.min() > 0.1:
        print("FAIL: the test inputs do not spread the success probability")
        failures += 1

    # Files the converter must refuse, each with a message that names the problem.
    def rejects(path, fragment):
        global failures
        r = subprocess.run([sys.executable, converter, path, os.path.join(tmp, "out.safetensors")],
                           capture_output=True, text=True)
        if r.returncode == 0 or fragment not in r.stderr or "Traceback" in r.stderr:
            print(f"FAIL: {path}: expected an error containing {fragment!r}, got {r.returncode}: {r.stderr.strip()}")
            failures += 1

    not_h5 = os.path.join(tmp, "not.h5")
    with open(not_h5, "w") as f:
        f.write("this is no HDF5 file")
    rejects(not_h5, "cannot read HDF5")
    rejects(os.path.join(tmp, "missing.h5"), "cannot read HDF5")

    def modified(name, change):
        path = os.path.join(tmp, name)
        shutil.copy(h5_path, path)
        with h5py.File(path, "r+") as f:
            config = json.loads(f.attrs["model_config"])
            change(config["config"]["layers"])
            f.attrs["model_config"] = json.dumps(config)
        return path

    def more_filters(layers):
        next(l for l in layers if l["class_name"] == "Conv2D")["config"]["filters"] = 12

    def sigmoid_output(layers):
        [l for l in layers if l["class_name"] == "Dense"][3]["config"]["activation"] = "sigmoid"

    def batch_norm(layers):
        layers[2]["class_name"] = "BatchNormalization"

    rejects(modified("filters.h5", more_filters), "12 filters, expected 10")
    rejects(modified("sigmoid.h5", sigmoid_output), "expected Dense activations")
    rejects(modified("batchnorm.h5", batch_norm), "BatchNormalization is not part of the published architecture")
    no_weights = os.path.join(tmp, "config-only.h5")
    with h5py.File(no_weights, "w") as f:
        f.attrs["model_config"] = "{}"
    rejects(no_weights, "not a Keras model file")

    # With its controls fed as it takes them (v in m/s), the published model plans the door
    # through the opening: every state within the wall's band (y 2.19-2.81 m) lies in the
    # opening (x 2.28-2.72 m). Fed v / 0.08, as lmp once did, it planned through the wall.
    maps = os.path.join(os.path.dirname(__file__), "..", "..", "maps")
    plan = os.path.join(tmp, "plan.json")
    r = subprocess.run([lmp, "plan", "--setup", "diffdrive", "--map", os.path.join(maps, "door.png"), "--resolution",
                        "0.00625", "--height-scale", "0.2", "--weights", weights, "--start", "1.5,4,-1.5708", "--goal",
                        "4,2", "--iterations", "10000", "--seed", "1", "--out", plan], capture_output=True, text=True)
    states = json.load(open(plan))["states"] if r.returncode == 0 else []
    in_wall = [(x, y) for x, y, _ in states if 2.19 <= y <= 2.81]
    through = bool(states) and all(2.28 <= x <= 2.72 for x, _ in in_wall) and states[-1][1] < 2.19
    print(f"published model, door plan: {len(states)} states, {len(in_wall)} in the wall's band, "
          f"{'all in the opening' if through else 'NOT through the opening'}")
    if not through:
        print(f"FAIL: the door plan does not pass the opening: {r.stdout} {r.stderr}")
        failures += 1

print("keras conversion: " + (f"{failures} checks failed" if failures else "every check held"))
sys.exit(1 if failures else 0)
