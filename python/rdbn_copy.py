"""Reads a .rdbn model into PyTorch modules and writes it back from them
(python/reachdb_torch): a chain trained by `reachdb train` comes out the same
bytes, which tests the reader, the writer and the weights' way through
torch.nn.Linear (#outputs x #inputs) and back.

    /usr/bin/python3 python/rdbn_copy.py IN.rdbn OUT.rdbn [--weights float16|float32]

With --weights the copy stores the weights in that precision: a float32
model copied as float16 is the file `reachdb train --weights float16` writes
(every weight rounded to the nearest half, ties to even, as Eigen::half).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from reachdb_torch import chain, model_file  # noqa: E402


def main():
    args = sys.argv[1:]
    weights = None
    if len(args) == 4 and args[2] == "--weights":
        weights = args[3]
        if weights not in model_file.PRECISION_NAMES:
            sys.exit(f"rdbn_copy: --weights '{weights}' is invalid: valid is float32 or float16")
        args = args[:2]
    if len(args) != 2:
        sys.exit("usage: rdbn_copy.py IN.rdbn OUT.rdbn [--weights float16|float32]")
    try:
        model = model_file.load(args[0])
    except (OSError, model_file.ModelFileError) as e:
        sys.exit(f"rdbn_copy: {e}")
    for entry, net in zip(model["networks"], chain.networks_of(model)):
        entry["layers"] = chain.layers_of(net)
        for kind in ("input", "output"):
            entry[kind + "_mean"] = getattr(net, kind + "_mean").numpy()
            entry[kind + "_scale"] = getattr(net, kind + "_scale").numpy()
    if weights:
        model["weights"] = model_file.PRECISION_NAMES.index(weights)
    model_file.save(args[1], model)


if __name__ == "__main__":
    main()
