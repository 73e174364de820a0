"""Entry point of the PyTorch DDP trainer: python/reachdb_torch/train.py.

    /usr/bin/torchrun --nproc_per_node 2 python/train_chain.py DATASET -o chain.rdbn
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reachdb_torch.train import main  # noqa: E402

main()
