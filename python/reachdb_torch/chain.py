"""The chain's networks in PyTorch, computed as reachdb computes them
(core/nn/mlp.*, normalizer.*, network_chain.*, chain_evaluation.*).

A network: Linear -> ELU -> Dropout per hidden layer, a linear output
(paper, section 2.2), on inputs normalised as (x - mean) * (1 / scale) and
outputs de-normalised as y * scale + mean (float32 throughout). torch's
Linear holds #outputs x #inputs weights; the model file #inputs x #outputs.
"""
import numpy as np
import torch

POSE = 91
CONDITIONS = 9
JOINTS = 22
MIN_SCALE = np.float32(0.01)  # kMinStandardDeviation (core/nn/normalizer.hpp)
MIN_QUATERNION_NORM = 1e-6  # kMinQuaternionNorm (core/nn/network_chain.cpp)


def make_mlp(dims, dropout):
    layers = []
    for a, b in zip(dims[:-2], dims[1:-1]):
        layers += [torch.nn.Linear(a, b), torch.nn.ELU(), torch.nn.Dropout(dropout)]
    layers.append(torch.nn.Linear(dims[-2], dims[-1]))
    return torch.nn.Sequential(*layers)


def linears(mlp):
    return [m for m in mlp if isinstance(m, torch.nn.Linear)]


class Network:
    """One network: its MLP and the normalisers of its inputs and outputs."""

    def __init__(self, mlp, input_mean, input_scale, output_mean, output_scale):
        self.mlp = mlp
        as_tensor = lambda v: torch.as_tensor(np.asarray(v, dtype=np.float32))
        self.input_mean, self.input_scale = as_tensor(input_mean), as_tensor(input_scale)
        self.output_mean, self.output_scale = as_tensor(output_mean), as_tensor(output_scale)

    def normalise_inputs(self, x):
        return (x - self.input_mean) * (1 / self.input_scale)

    def normalise_outputs(self, y):
        return (y - self.output_mean) * (1 / self.output_scale)

    @torch.no_grad()
    def predict(self, x):
        """Raw outputs of raw inputs, inference mode (reachdb's predict)."""
        self.mlp.eval()
        return self.mlp(self.normalise_inputs(x)) * self.output_scale + self.output_mean


def fit_normaliser(data):
    """Mean and scale of the rows of data as fit_normalizer: float64 sums, the
    population deviation about the mean, float32, floored at MIN_SCALE."""
    x = np.asarray(data, dtype=np.float64)
    mean = x.mean(axis=0)
    sd = np.sqrt(((x - mean) ** 2).sum(axis=0) / len(x)).astype(np.float32)
    return mean.astype(np.float32), np.maximum(MIN_SCALE, sd)


def renormalise_quaternions(poses):
    """Every joint's quaternion of #rows x 91 poses to unit length with w >= 0;
    one too short to carry a direction becomes the identity."""
    q = poses[:, 3:].reshape(len(poses), JOINTS, 4)
    norm = q.norm(dim=2, keepdim=True)
    signed = torch.where(q[:, :, :1] < 0, -norm, norm)
    unit = q / signed
    identity = torch.tensor([1.0, 0.0, 0.0, 0.0]).expand_as(unit)
    unit = torch.where(norm >= MIN_QUATERNION_NORM, unit, identity)
    return torch.cat([poses[:, :3], unit.reshape(len(poses), JOINTS * 4)], dim=1)


@torch.no_grad()
def step(network, poses, conditions, change):
    """The next keyframe of every row as run_networks computes it."""
    out = network.predict(torch.cat([poses, conditions], dim=1))
    if change:
        out = out + poses
    return renormalise_quaternions(out)


@torch.no_grad()
def run_chain(networks, starts, conditions, change):
    """#rows x (len(networks) + 1) x 91: the start, then each network's keyframe."""
    keyframes = [starts]
    for net in networks:
        keyframes.append(step(net, keyframes[-1], conditions, change))
    return torch.stack(keyframes, dim=1)


@torch.no_grad()
def accuracy(networks, keyframes, conditions, change):
    """chain_evaluation's MSE of the output vector on the given motions
    (keyframes #rows x 11 x 91, conditions #rows x 9): teacher-forced and
    chained, raw and normalised by each network's output scale; the means over
    all networks and per network."""
    rows = len(keyframes)
    chained = run_chain(networks, keyframes[:, 0], conditions, change)
    sums = {k: [] for k in ("teacher_forced_raw", "teacher_forced_normalized", "chained_raw",
                            "chained_normalized")}
    for i, net in enumerate(networks):
        target = keyframes[:, i + 1]
        forced = net.predict(torch.cat([keyframes[:, i], conditions], dim=1))
        if change:
            forced = forced + keyframes[:, i]
        inverse = 1 / net.output_scale
        for name, pred in (("teacher_forced", forced), ("chained", chained[:, i + 1])):
            d = pred - target
            sums[name + "_raw"].append(float((d * d).sum(dim=1).double().sum()))
            dn = d * inverse
            sums[name + "_normalized"].append(float((dn * dn).sum(dim=1).double().sum()))
    result = {}
    for name, values in sums.items():
        result[name] = sum(values) / (rows * POSE * len(networks))
        result["per_network_" + name] = [v / (rows * POSE) for v in values]
    return result


def networks_of(model):
    """Network objects (float32 torch) of a dict from model_file.decode."""
    nets = []
    for n in model["networks"]:
        dims = [n["layers"][0][0].shape[0]] + [w.shape[1] for w, _ in n["layers"]]
        mlp = make_mlp(dims, model["params"]["dropout_rate"])
        with torch.no_grad():
            for layer, (w, b) in zip(linears(mlp), n["layers"]):
                layer.weight.copy_(torch.from_numpy(np.ascontiguousarray(w.T)))
                layer.bias.copy_(torch.from_numpy(b.copy()))
        nets.append(Network(mlp, n["input_mean"], n["input_scale"], n["output_mean"],
                            n["output_scale"]))
    return nets


def layers_of(network):
    """The model file's (#in x #out weights, biases) float32 arrays of a Network."""
    return [(l.weight.detach().cpu().numpy().T.copy(), l.bias.detach().cpu().numpy().copy())
            for l in linears(network.mlp)]
