"""PyTorch side of reachdb's network chain (docs/pytorch.md).

model_file: .rdbn model files read and written (exporters/model_file.cpp's format);
dataset: the folder `reachdb dataset` writes; chain: the ten networks in torch,
chained evaluation as reachdb's; train: the DDP trainer (torchrun).
Run with Debian's /usr/bin/python3 (or /usr/bin/torchrun): python3-torch loads only there.
"""
