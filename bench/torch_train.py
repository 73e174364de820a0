"""The PyTorch side of bench/torch_bench.cpp: trains the same network on the
same normalised data and reports samples/s and validation MSE per epoch.

Run with Debian's own python3 (/usr/bin/python3): python3-torch and
python3-numpy load only there. The C++ bench writes the data and calls this.

    /usr/bin/python3 bench/torch_train.py DIR EPOCHS BATCH LR DROPOUT THREADS SEED [--same-start]

DIR holds train_x.f32, train_y.f32, val_x.f32, val_y.f32 (float32,
row-major) and shape.txt ("train_rows val_rows inputs outputs hidden...").
With --same-start it also holds reachdb's initial weights, start_weights.f32
(per layer the weights, #inputs by #outputs row-major, then the bias;
float32), and order.i64 (EPOCHS x train_rows int64, every epoch's sample
order): the network starts from them and trains in that order instead of
its own Glorot draw and randperm. The dropout masks stay PyTorch's own.
Output: one line per epoch, "epoch E SECONDS SAMPLES_PER_S TRAIN_LOSS VAL_LOSS".
"""
import os
import sys
import time

import numpy as np
import torch


def load(path, rows, cols, dtype=np.float32):
    data = np.fromfile(path, dtype=dtype)
    if data.size != rows * cols:
        sys.exit(f"torch_train: {path} holds {data.size} floats, expected {rows} x {cols}")
    return torch.from_numpy(data.reshape(rows, cols))


def load_start(folder, model):
    """Copies reachdb's initial weights into the Linear layers of model."""
    data = np.fromfile(os.path.join(folder, "start_weights.f32"), dtype=np.float32)
    offset = 0
    with torch.no_grad():
        for m in model:
            if not isinstance(m, torch.nn.Linear):
                continue
            outs, ins = m.weight.shape  # torch stores out x in; reachdb in x out
            w = data[offset:offset + ins * outs]
            b = data[offset + ins * outs:offset + ins * outs + outs]
            if b.size != outs:
                sys.exit(f"torch_train: start_weights.f32 holds {data.size} floats, too few for the network")
            m.weight.copy_(torch.from_numpy(w.reshape(ins, outs).T.copy()))
            m.bias.copy_(torch.from_numpy(b.copy()))
            offset += ins * outs + outs
    if offset != data.size:
        sys.exit(f"torch_train: start_weights.f32 holds {data.size} floats, the network {offset}")


def main():
    if len(sys.argv) not in (8, 9) or (len(sys.argv) == 9 and sys.argv[8] != "--same-start"):
        sys.exit("usage: torch_train.py DIR EPOCHS BATCH LR DROPOUT THREADS SEED [--same-start]")
    same_start = len(sys.argv) == 9
    folder, epochs, batch, lr, dropout, threads, seed = sys.argv[1:8]
    epochs, batch, threads, seed = int(epochs), int(batch), int(threads), int(seed)
    lr, dropout = float(lr), float(dropout)
    torch.set_num_threads(threads)
    torch.manual_seed(seed)
    with open(os.path.join(folder, "shape.txt")) as f:
        shape = [int(v) for v in f.read().split()]
    train_rows, val_rows, inputs, outputs, hidden = shape[0], shape[1], shape[2], shape[3], shape[4:]
    tx = load(os.path.join(folder, "train_x.f32"), train_rows, inputs)
    ty = load(os.path.join(folder, "train_y.f32"), train_rows, outputs)
    vx = load(os.path.join(folder, "val_x.f32"), val_rows, inputs)
    vy = load(os.path.join(folder, "val_y.f32"), val_rows, outputs)

    # As the paper's Keras model and reachdb's Mlp: Dense + ELU + Dropout per
    # hidden layer, a linear output, Glorot-uniform weights, zero biases.
    layers, width = [], inputs
    for h in hidden:
        layers += [torch.nn.Linear(width, h), torch.nn.ELU(), torch.nn.Dropout(dropout)]
        width = h
    layers.append(torch.nn.Linear(width, outputs))
    model = torch.nn.Sequential(*layers)
    for m in model:
        if isinstance(m, torch.nn.Linear):
            torch.nn.init.xavier_uniform_(m.weight)
            torch.nn.init.zeros_(m.bias)
    orders = None
    if same_start:
        load_start(folder, model)
        orders = load(os.path.join(folder, "order.i64"), epochs, train_rows, np.int64)
    optimizer = torch.optim.SGD(model.parameters(), lr=lr)
    loss_fn = torch.nn.MSELoss()

    for epoch in range(1, epochs + 1):
        model.train()
        order = orders[epoch - 1] if same_start else torch.randperm(train_rows)
        total, batches = 0.0, 0
        start = time.perf_counter()
        for first in range(0, train_rows, batch):
            rows = order[first:first + batch]
            optimizer.zero_grad()
            loss = loss_fn(model(tx[rows]), ty[rows])
            loss.backward()
            optimizer.step()
            total += loss.item()
            batches += 1
        seconds = time.perf_counter() - start
        model.eval()
        with torch.no_grad():
            val = loss_fn(model(vx), vy).item()
        print(f"epoch {epoch} {seconds:.4f} {train_rows / seconds:.1f} {total / batches:.9g} {val:.9g}",
              flush=True)


if __name__ == "__main__":
    main()
