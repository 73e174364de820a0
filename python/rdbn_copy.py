"""Reads a .rdbn model into PyTorch modules and writes it back from them
(python/reachdb_torch): a chain trained by `reachdb train` comes out the same
bytes, which tests the reader, the writer and the weights' way through
torch.nn.Linear (#outputs x #inputs) and back.

    /usr/bin/python3 python/rdbn_copy.py IN.rdbn OUT.rdbn
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reachdb_torch import chain, model_file  # noqa: E402


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: rdbn_copy.py IN.rdbn OUT.rdbn")
    try:
        model = model_file.load(sys.argv[1])
    except (OSError, model_file.ModelFileError) as e:
        sys.exit(f"rdbn_copy: {e}")
    for entry, net in zip(model["networks"], chain.networks_of(model)):
        entry["layers"] = chain.layers_of(net)
        for kind in ("input", "output"):
            entry[kind + "_mean"] = getattr(net, kind + "_mean").numpy()
            entry[kind + "_scale"] = getattr(net, kind + "_scale").numpy()
    model_file.save(sys.argv[2], model)


if __name__ == "__main__":
    main()
