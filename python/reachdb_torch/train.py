"""Trains reachdb's chain of ten networks in PyTorch with DistributedDataParallel
and writes a .rdbn model that `reachdb synth`, `sweep` and `eval` load
(docs/pytorch.md).

    /usr/bin/torchrun --nproc_per_node 2 python/train_chain.py DATASET -o chain.rdbn   # gloo on CPU
    torchrun --nproc_per_node 4 python/train_chain.py DATASET -o chain.rdbn --backend nccl --device cuda

The recipe is reachdb's trainer's (core/nn/trainer.cpp, chain_trainer.cpp):
network i after network i - 1, each on the keyframe the best weights of the
networks before it predict (chained inputs) or on the true one; normalised
MSE loss (Keras 'mse'), inverted dropout on the hidden layers, Glorot-uniform
weights and zero biases, SGD / momentum / Adam as reachdb writes them,
reachdb's learning-rate schedules, early stopping on the library's validation
split with the best weights kept. A global batch of --batch rows is split
across the processes; each one's loss is scaled so that DDP's averaged
gradient is the whole batch's mean-loss gradient, the update every process
applies alike. Dropout masks and the weight draw are torch's, not reachdb's:
a model trained here is the same recipe, not the same bits.
"""
import argparse
import hashlib
import json
import math
import os
import sys
import time

import numpy as np
import torch
import torch.distributed as dist

from . import chain, model_file
from .dataset import ChainData, DatasetError


def parse_args(argv):
    p = argparse.ArgumentParser(prog="train_chain.py", description=__doc__.split("\n\n")[0])
    p.add_argument("dataset", help="folder written by `reachdb dataset`")
    p.add_argument("-o", "--output", required=True, help="model file to write (.rdbn)")
    p.add_argument("--epochs", type=int, default=100)
    p.add_argument("--batch", type=int, default=128, help="global batch over all processes")
    p.add_argument("--optimizer", default="sgd", choices=model_file.OPTIMIZER_NAMES)
    p.add_argument("--learning-rate", type=float, help="default: sgd/momentum 0.01, adam 0.001")
    p.add_argument("--schedule", default="constant", choices=model_file.SCHEDULE_NAMES)
    p.add_argument("--hidden", default="800,600")
    p.add_argument("--dropout", type=float, default=0.5)
    p.add_argument("--patience", type=int, default=10, help="0: off")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--weights", default="float32", choices=model_file.PRECISION_NAMES)
    p.add_argument("--backend", default="gloo", help="torch.distributed backend: gloo, nccl")
    p.add_argument("--device", default="cpu", help="cpu, or cuda (each process its LOCAL_RANK)")
    p.add_argument("--threads", type=int, default=1, help="torch threads per process")
    p.add_argument("--report", help="JSON file: the validation MSE, losses, each rank's weights")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    try:
        a.hidden_dims = [int(v) for v in a.hidden.split(",")]
    except ValueError:
        a.hidden_dims = []
    if not a.hidden_dims or min(a.hidden_dims) < 1:
        p.error(f"--hidden '{a.hidden}' is invalid: valid is comma-separated widths, e.g. 800,600")
    for name, value, low in (("epochs", a.epochs, 1), ("batch", a.batch, 1),
                             ("patience", a.patience, 0), ("threads", a.threads, 1),
                             ("seed", a.seed, 0)):
        if value < low:
            p.error(f"--{name} {value} is invalid: valid is at least {low}")
    if not 0 <= a.dropout < 1:
        p.error(f"--dropout {a.dropout} is invalid: valid is 0 to below 1")
    if a.learning_rate is None:
        a.learning_rate = 0.001 if a.optimizer == "adam" else 0.01
    if not (a.learning_rate > 0 and math.isfinite(a.learning_rate)):
        p.error(f"--learning-rate {a.learning_rate} is invalid: valid is a positive number")
    return a


class Optimizer:
    """reachdb's optimizer_step (core/nn/optimizer.cpp) on a list of tensors."""

    def __init__(self, params, p):
        self.params, self.p, self.steps = params, p, 0
        self.first = [torch.zeros_like(t) for t in params]
        self.second = [torch.zeros_like(t) for t in params]

    def rate_at(self, epoch):
        p = self.p
        if p["schedule"] == 1:
            return p["learning_rate"] * p["step_factor"] ** (epoch // p["step_epochs"])
        if p["schedule"] == 2:
            progress = epoch / (p["epochs"] - 1) if p["epochs"] > 1 else 0.0
            c = 0.5 * (1 + math.cos(math.pi * progress))
            return p["learning_rate"] * (p["min_fraction"] + (1 - p["min_fraction"]) * c)
        return p["learning_rate"]

    @torch.no_grad()
    def step(self, lr):
        self.steps += 1
        p, kind = self.p, self.p["optimizer"]
        if kind == 2:  # Adam, bias correction folded into the step size (Kingma & Ba 2015)
            t = self.steps
            size = lr * math.sqrt(1 - p["beta2"] ** t) / (1 - p["beta1"] ** t)
        for w, m, v in zip(self.params, self.first, self.second):
            g = w.grad
            if kind == 0:
                w.sub_(lr * g)
            elif kind == 1:  # Keras SGD(momentum): v = mu v - lr g; w += v
                m.mul_(p["momentum"]).sub_(lr * g)
                w.add_(m)
            else:
                m.mul_(p["beta1"]).add_((1 - p["beta1"]) * g)
                v.mul_(p["beta2"]).add_((1 - p["beta2"]) * g * g)
                w.sub_(size * m / (v.sqrt() + p["epsilon"]))
            w.grad = None


class Ranks:
    """This process's place among the DDP processes (one process: no torch.distributed)."""

    def __init__(self, backend, device):
        self.distributed = "RANK" in os.environ
        if self.distributed:
            dist.init_process_group(backend)
            self.rank, self.size = dist.get_rank(), dist.get_world_size()
        else:
            self.rank, self.size = 0, 1
        local = int(os.environ.get("LOCAL_RANK", 0))
        self.device = torch.device(f"cuda:{local}" if device == "cuda" else device)
        if self.device.type == "cuda":
            torch.cuda.set_device(self.device)  # nccl's collectives run on the current device

    def sum(self, values):
        """Sum over the processes of a list of floats (float64)."""
        t = torch.tensor(values, dtype=torch.float64, device=self.device)
        if self.distributed:
            dist.all_reduce(t)
        return t.tolist()

    def broadcast(self, tensor):
        """Rank 0's tensor on every process (through the device: nccl takes no CPU tensors)."""
        if not self.distributed:
            return tensor
        t = tensor.to(self.device)
        dist.broadcast(t, 0)
        return t.to(tensor.device)


def network_seed(seed, network, what):
    """A seed of its own for each network and use (weights, shuffle, dropout)."""
    digest = hashlib.sha256(f"{seed}/{network}/{what}".encode()).digest()
    return int.from_bytes(digest[:8], "little") & 0x7FFFFFFFFFFFFFFF


def glorot_mlp(dims, dropout, seed):
    mlp = chain.make_mlp(dims, dropout)
    g = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for layer in chain.linears(mlp):
            fan_out, fan_in = layer.weight.shape
            limit = math.sqrt(6 / (fan_in + fan_out))  # Glorot & Bengio 2010, Keras' default
            layer.weight.copy_((torch.rand(layer.weight.shape, generator=g) * 2 - 1) * limit)
            layer.bias.zero_()
    return mlp


def normaliser(known_mean, known_scale, data):
    """The dataset's normaliser when the data fixed it, else fitted on `data`."""
    if not np.isnan(known_mean).any():
        return known_mean, known_scale
    return chain.fit_normaliser(data.numpy())


def train_network(i, data, inputs, targets, ranks, a, params, log):
    """Network i on raw inputs/targets (all motions' rows); returns the best
    Network and its metrics."""
    tr, va = data.training_rows, data.validation_rows
    in_mean, in_scale = normaliser(data.input_mean[i], data.input_scale[i], inputs[tr])
    out_mean, out_scale = normaliser(data.target_mean[i], data.target_scale[i], targets[tr])
    dims = [inputs.shape[1]] + a.hidden_dims + [targets.shape[1]]
    net = chain.Network(glorot_mlp(dims, a.dropout, network_seed(a.seed, i, "weights")),
                        in_mean, in_scale, out_mean, out_scale)
    dev = ranks.device
    x = net.normalise_inputs(inputs).to(dev)
    y = net.normalise_outputs(targets).to(dev)
    mlp = net.mlp.to(dev)
    model = torch.nn.parallel.DistributedDataParallel(mlp) if ranks.distributed else mlp
    opt = Optimizer(list(mlp.parameters()), params)
    shuffle = torch.Generator().manual_seed(network_seed(a.seed, i, "shuffle"))
    torch.manual_seed(network_seed(a.seed, i, f"dropout/{ranks.rank}"))
    my_val = va[ranks.rank::ranks.size].to(dev)
    best, best_loss, best_epoch, since_best = None, math.inf, -1, 0
    train_loss, epochs_run, early = math.nan, 0, False
    outputs = targets.shape[1]
    for epoch in range(a.epochs):
        start = time.perf_counter()
        lr = opt.rate_at(epoch)
        model.train()
        order = tr[torch.randperm(len(tr), generator=shuffle)].to(dev)
        loss_sum, batches = 0.0, 0
        for first in range(0, len(order), a.batch):
            rows = order[first:first + a.batch]
            mine = rows[ranks.rank::ranks.size]
            out = model(x[mine])
            # This process's share of the batch's mean squared error, times the
            # process count: DDP's mean of the gradients is the whole batch's.
            sq = ((out - y[mine]) ** 2).sum()
            (sq * (ranks.size / (len(rows) * outputs))).backward()
            opt.step(lr)
            loss_sum += float(sq) / (len(rows) * outputs)
            batches += 1
        seconds = time.perf_counter() - start
        model.eval()
        with torch.no_grad():
            val_sq = float(((mlp(x[my_val]) - y[my_val]) ** 2).sum(dim=1).double().sum())
        loss_sum, val_sq = ranks.sum([loss_sum, val_sq])
        train_loss, val = loss_sum / batches, val_sq / (len(va) * outputs)
        epochs_run = epoch + 1
        improved = math.isnan(val) or val < best_loss  # as reachdb: NaN counts as the best
        if improved:
            best_loss, best_epoch, since_best = val, epoch, 0
            best = [t.detach().clone() for t in mlp.state_dict().values()]
        else:
            since_best += 1
        log(f"network {i + 1}/10 epoch {epoch + 1}/{a.epochs}: loss {train_loss:.4g}, "
            f"validation {val:.4g}{' (best)' if improved else ''}, "
            f"{len(tr) / seconds:.0f} samples/s")
        if a.patience > 0 and since_best >= a.patience:
            early = True
            break
    with torch.no_grad():
        for t, b in zip(mlp.state_dict().values(), best):
            t.copy_(b)
    net.mlp = mlp.cpu()
    metrics = {"train_loss": train_loss, "validation_loss": best_loss, "best_epoch": best_epoch,
               "epochs_run": epochs_run, "early_stopped": int(early)}
    return net, metrics


def network_sets(data, i, poses, change):
    """Raw inputs and targets of network i for every motion, its input pose `poses`."""
    inputs = torch.cat([poses, data.conditions], dim=1)
    targets = data.keyframes[:, i + 1]
    return inputs, (targets - poses if change else targets)


def weights_sha256(networks):
    h = hashlib.sha256()
    for net in networks:
        for t in net.mlp.state_dict().values():
            h.update(t.detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    torch.set_num_threads(a.threads)
    try:
        data = ChainData(a.dataset)
    except (DatasetError, OSError) as e:
        sys.exit(f"train_chain: {e}")
    recipe = data.recipe
    if recipe["goal_input"] != "world":
        sys.exit("train_chain: goal input 'palm' needs the palm by forward kinematics of each "
                 "predicted pose, which this trainer does not have: valid is world; train "
                 "that recipe with `reachdb train`")
    ranks = Ranks(a.backend, a.device)
    log = (lambda line: print(line, file=sys.stderr, flush=True)) \
        if ranks.rank == 0 and not a.quiet else (lambda line: None)
    params = model_file.default_params()
    params.update({
        "hidden_dims": a.hidden_dims, "epochs": a.epochs, "batch_size": a.batch,
        "dropout_rate": float(np.float32(a.dropout)),
        "inputs": model_file.INPUTS_NAMES.index(recipe["inputs"]),
        "outputs": model_file.OUTPUTS_NAMES.index(recipe["outputs"]),
        "goal_input": 0, "optimizer": model_file.OPTIMIZER_NAMES.index(a.optimizer),
        "learning_rate": a.learning_rate,
        "schedule": model_file.SCHEDULE_NAMES.index(a.schedule), "patience": a.patience,
        "seed": a.seed})
    change = recipe["outputs"] == "change"
    chained = recipe["inputs"] == "chained"
    networks, metrics = [], []
    poses = data.keyframes[:, 0].contiguous()
    start = time.perf_counter()
    for i in range(10):
        if i > 0:
            # Chained: the keyframe the best weights so far predict, as
            # synthesis computes it; every process takes rank 0's.
            poses = ranks.broadcast(chain.step(networks[-1], poses, data.conditions, change)) \
                if chained else data.keyframes[:, i].contiguous()
        inputs, targets = network_sets(data, i, poses, change)
        net, m = train_network(i, data, inputs, targets, ranks, a, params, log)
        networks.append(net)
        metrics.append(m)
    seconds = time.perf_counter() - start
    digest = weights_sha256(networks)
    digests = [None] * ranks.size
    if ranks.distributed:
        dist.all_gather_object(digests, digest)
    else:
        digests = [digest]
    if ranks.rank == 0:
        precision = model_file.PRECISION_NAMES.index(a.weights)
        model = {"params": params, "dataset": data.identity(), "weights": precision,
                 "networks": [dict(m, **{"input_mean": n.input_mean.numpy(),
                                         "input_scale": n.input_scale.numpy(),
                                         "output_mean": n.output_mean.numpy(),
                                         "output_scale": n.output_scale.numpy(),
                                         "layers": chain.layers_of(n)})
                              for n, m in zip(networks, metrics)]}
        model_file.save(a.output, model)
        # The chain as the file holds it (float16 weights rounded), on the
        # held-out motions, by reachdb eval's definitions.
        saved = chain.networks_of(model_file.load(a.output))
        va = data.validation_rows
        mse = chain.accuracy(saved, data.keyframes[va], data.conditions[va], change)
        samples = sum(m["epochs_run"] for m in metrics) * len(data.training_rows)
        print(f"validation MSE on {len(va)} held-out motions (as reachdb eval): chained raw "
              f"{mse['chained_raw']:.9e}, normalised {mse['chained_normalized']:.9e}; "
              f"teacher-forced raw {mse['teacher_forced_raw']:.9e}, normalised "
              f"{mse['teacher_forced_normalized']:.9e}")
        print(f"trained {samples} samples in {seconds:.1f} s on {ranks.size} processes "
              f"({samples / seconds:.0f} samples/s); model written to {a.output}")
        if a.report:
            with open(a.report, "w") as f:
                json.dump({"mse": mse, "networks": metrics, "processes": ranks.size,
                           "seconds": seconds, "samples_per_s": samples / seconds,
                           "rank_weights_sha256": digests}, f, indent=2)
    if ranks.distributed:
        dist.destroy_process_group()
