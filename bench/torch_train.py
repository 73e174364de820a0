"""The PyTorch side of bench/torch_bench.cpp: trains the same network on the
same normalised data and reports samples/s and validation MSE per epoch.

Run with Debian's own python3 (/usr/bin/python3): python3-torch and
python3-numpy load only there. The C++ bench writes the data and calls this.

    /usr/bin/python3 bench/torch_train.py DIR EPOCHS BATCH LR DROPOUT THREADS SEED

DIR holds train_x.f32, train_y.f32, val_x.f32, val_y.f32 (float32,
row-major) and shape.txt ("train_rows val_rows inputs outputs hidden...").
Output: one line per epoch, "epoch E SECONDS SAMPLES_PER_S TRAIN_LOSS VAL_LOSS".
"""
import os
import sys
import time

import numpy as np
import torch


def load(path, rows, cols):
    data = np.fromfile(path, dtype=np.float32)
    if data.size != rows * cols:
        sys.exit(f"torch_train: {path} holds {data.size} floats, expected {rows} x {cols}")
    return torch.from_numpy(data.reshape(rows, cols))


def main():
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
    optimizer = torch.optim.SGD(model.parameters(), lr=lr)
    loss_fn = torch.nn.MSELoss()

    for epoch in range(1, epochs + 1):
        model.train()
        order = torch.randperm(train_rows)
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
        print(f"epoch {epoch} {seconds:.4f} {train_rows / seconds:.1f} {total / batches:.6f} {val:.6f}",
              flush=True)


if __name__ == "__main__":
    main()
