"""reachdb's network model file (.rdbn, versions 6 and 7) read and written in Python.

The layout is exporters/model_file.cpp's (docs/network.md, "Model file"), all
little-endian: magic b"RDBNNMDL", u32 version, u32 reserved (0), u64 payload
size, the payload, u64 FNV-1a 64 of everything before it. The payload: u32
inputs (100), u32 outputs (91), u32 networks (10); the training configuration
(PARAM_FIELDS in order; version 6 lacks hand_loss_networks); the dataset
identity; u32 weight precision (0 float32, 1 float16); per network its
metrics (METRIC_FIELDS), the input and output normalisers (u32 size, means,
deviations: float32) and the MLP (u32 layer count, u32 widths, then per layer
the weights #inputs x #outputs row-major in the file's precision and the
biases as float32).

Every field read is kept, the version too, so a model read and written again
is the same bytes.
"""
import os
import struct
import tempfile

import numpy as np

MAGIC = b"RDBNNMDL"
VERSION = 7  # what reachdb writes; VERSIONS are read
VERSIONS = (6, 7)
INPUTS, OUTPUTS, NETWORKS = 100, 91, 10

# TrainParams as put_params writes it (after the hidden widths), name and struct code.
PARAM_FIELDS = [
    ("epochs", "i"), ("batch_size", "i"), ("dropout_rate", "f"), ("input_dropout_rate", "f"),
    ("inputs", "I"), ("outputs", "I"), ("goal_input", "I"),
    ("hand_position_weight", "d"), ("hand_rotation_weight", "d"), ("hand_loss_from", "I"),
    ("hand_loss_networks", "I"), ("optimizer", "I"), ("learning_rate", "d"), ("momentum", "d"),
    ("beta1", "d"), ("beta2", "d"), ("epsilon", "d"), ("schedule", "I"), ("step_epochs", "i"),
    ("step_factor", "d"), ("min_fraction", "d"), ("init", "I"), ("patience", "i"),
    ("validation_fraction", "d"), ("seed", "Q"), ("threads", "i"),
]
METRIC_FIELDS = [("train_loss", "d"), ("validation_loss", "d"), ("best_epoch", "i"),
                 ("epochs_run", "i"), ("early_stopped", "B")]

# The enumerations' values (core/nn/trainer.hpp, optimizer.hpp).
INPUTS_NAMES = ["ground-truth", "chained"]
OUTPUTS_NAMES = ["pose", "change"]
GOAL_NAMES = ["world", "palm"]
OPTIMIZER_NAMES = ["sgd", "momentum", "adam"]
SCHEDULE_NAMES = ["constant", "step", "cosine"]
PRECISION_NAMES = ["float32", "float16"]


class ModelFileError(Exception):
    """A file that is not a version 6 or 7 reachdb network model."""


def default_params():
    """reachdb's TrainParams defaults (core/nn/trainer.hpp), as a dict."""
    return {"hidden_dims": [800, 600], "epochs": 100, "batch_size": 128, "dropout_rate": 0.5,
            "input_dropout_rate": 0.0, "inputs": 1, "outputs": 0, "goal_input": 0,
            "hand_position_weight": 0.0, "hand_rotation_weight": 0.0, "hand_loss_from": 0,
            "hand_loss_networks": NETWORKS, "optimizer": 0, "learning_rate": 0.01,
            "momentum": 0.9, "beta1": 0.9, "beta2": 0.999, "epsilon": 1e-7, "schedule": 0,
            "step_epochs": 30, "step_factor": 0.1, "min_fraction": 0.01, "init": 0,
            "patience": 10, "validation_fraction": 0.1, "seed": 1, "threads": 0}


def fnv1a64(data):
    h = 0xcbf29ce484222325
    for b in data:
        h = ((h ^ b) * 0x100000001b3) & 0xFFFFFFFFFFFFFFFF
    return h


class _Reader:
    def __init__(self, data, name):
        self.data, self.name, self.pos = data, name, 0

    def take(self, n, what):
        if len(self.data) - self.pos < n:
            raise ModelFileError(f"{self.name}: is truncated: {what} needs {n} bytes at offset "
                                 f"{self.pos}, {len(self.data) - self.pos} left")
        b = self.data[self.pos:self.pos + n]
        self.pos += n
        return b

    def get(self, code, what):
        return struct.unpack("<" + code, self.take(struct.calcsize(code), what))[0]

    def array(self, dtype, count, what):
        size = np.dtype(dtype).itemsize * count
        return np.frombuffer(self.take(size, what), dtype=dtype).astype(np.float32)


def _read_normaliser(r):
    dims = r.get("I", "normaliser size")
    return r.array("<f4", dims, "normaliser means"), r.array("<f4", dims, "normaliser deviations")


def _read_mlp(r, precision):
    count = r.get("I", "layer count")
    dims = [r.get("I", "layer width") for _ in range(count)]
    layers = []
    for a, b in zip(dims, dims[1:]):
        w = r.array("<f2" if precision == 1 else "<f4", a * b, "weights").reshape(a, b)
        layers.append((w, r.array("<f4", b, "biases")))
    return layers


def decode(data, name="model"):
    """A dict: params, dataset, weights (0/1), networks (metrics, input/output
    mean and scale, layers as (#in x #out weights, biases) float32 arrays)."""
    if len(data) < 32 or data[:8] != MAGIC:
        raise ModelFileError(f"{name}: is not a reachdb network model (bad magic number)")
    version, reserved, payload = struct.unpack("<IIQ", data[8:24])
    if version not in VERSIONS:
        raise ModelFileError(f"{name}: is network model file version {version}: this reader "
                             f"reads versions {VERSIONS[0]} to {VERSIONS[-1]} (re-save it with "
                             "this build's reachdb)")
    if reserved != 0 or len(data) != 24 + payload + 8:
        raise ModelFileError(f"{name}: is corrupt (header or size)")
    if struct.unpack("<Q", data[24 + payload:])[0] != fnv1a64(data[:24 + payload]):
        raise ModelFileError(f"{name}: is corrupt (checksum mismatch)")
    r = _Reader(data[24:24 + payload], name)
    shape = (r.get("I", "inputs"), r.get("I", "outputs"), r.get("I", "networks"))
    if shape != (INPUTS, OUTPUTS, NETWORKS):
        raise ModelFileError(f"{name}: is a chain of {shape[2]} networks of {shape[0]} -> "
                             f"{shape[1]}: valid is {NETWORKS} of {INPUTS} -> {OUTPUTS}")
    params = {"hidden_dims": [r.get("I", "hidden width") for _ in range(r.get("I", "hidden"))]}
    for field, code in _param_fields(version):
        params[field] = r.get(code, field)
    params.setdefault("hand_loss_networks", NETWORKS)  # version 6: every network
    dataset = {"hash": r.get("Q", "dataset hash"), "motions": r.get("q", "motions"),
               "training_motions": r.get("q", "training motions"),
               "validation_motions": r.get("q", "validation motions")}
    dataset["label"] = r.take(r.get("I", "label size"), "label").decode("utf-8", "surrogateescape")
    dataset["validation_rows"] = [r.get("I", "row") for _ in range(r.get("I", "rows"))]
    precision = r.get("I", "weight precision")
    networks = []
    for _ in range(NETWORKS):
        net = {field: r.get(code, field) for field, code in METRIC_FIELDS}
        net["input_mean"], net["input_scale"] = _read_normaliser(r)
        net["output_mean"], net["output_scale"] = _read_normaliser(r)
        net["layers"] = _read_mlp(r, precision)
        networks.append(net)
    if r.pos != len(r.data):
        raise ModelFileError(f"{name}: has {len(r.data) - r.pos} unread payload bytes")
    return {"version": version, "params": params, "dataset": dataset, "weights": precision,
            "networks": networks}


def _param_fields(version):
    return [f for f in PARAM_FIELDS if version >= 7 or f[0] != "hand_loss_networks"]


def _f32(values):
    return np.ascontiguousarray(values, dtype="<f4").tobytes()


def encode(model):
    """The file's bytes for a dict as decode returns it."""
    p, d = model["params"], model["dataset"]
    out = [struct.pack("<III", INPUTS, OUTPUTS, NETWORKS),
           struct.pack("<I", len(p["hidden_dims"])),
           struct.pack(f"<{len(p['hidden_dims'])}I", *p["hidden_dims"])]
    version = model.get("version", VERSION)
    out += [struct.pack("<" + code, p[field]) for field, code in _param_fields(version)]
    label = d["label"].encode("utf-8", "surrogateescape")
    out += [struct.pack("<Qqqq", d["hash"], d["motions"], d["training_motions"],
                        d["validation_motions"]),
            struct.pack("<I", len(label)), label,
            struct.pack(f"<I{len(d['validation_rows'])}I", len(d["validation_rows"]),
                        *d["validation_rows"]),
            struct.pack("<I", model["weights"])]
    for net in model["networks"]:
        out += [struct.pack("<" + code, net[field]) for field, code in METRIC_FIELDS]
        for kind in ("input", "output"):
            out += [struct.pack("<I", len(net[kind + "_mean"])), _f32(net[kind + "_mean"]),
                    _f32(net[kind + "_scale"])]
        layers = net["layers"]
        dims = [layers[0][0].shape[0]] + [w.shape[1] for w, _ in layers]
        out.append(struct.pack(f"<I{len(dims)}I", len(dims), *dims))
        for w, b in layers:
            # float16 rounds to nearest even, as Eigen::half does.
            out.append(np.ascontiguousarray(w, dtype="<f2" if model["weights"] == 1 else "<f4")
                       .tobytes())
            out.append(_f32(b))
    payload = b"".join(out)
    head = MAGIC + struct.pack("<IIQ", version, 0, len(payload)) + payload
    return head + struct.pack("<Q", fnv1a64(head))


def load(path):
    with open(path, "rb") as f:
        return decode(f.read(), str(path))


def save(path, model):
    """Atomically: a temporary beside the file, renamed over it."""
    data = encode(model)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".rdbn-", dir=folder)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
