"""The folder `reachdb dataset` writes (docs/pytorch.md): dataset.json and
NumPy arrays, read without reachdb."""
import json
import os

import numpy as np
import torch

FORMAT, VERSION = "reachdb-chain-dataset", 1


class DatasetError(Exception):
    """A folder that is not a dataset this reader understands."""


class ChainData:
    """header: dataset.json; keyframes #motions x 11 x 91 and conditions
    #motions x 9 (float32 torch); training_rows, validation_rows (int64 torch);
    input_mean/input_scale (10 x 100) and target_mean/target_scale (10 x 91)
    numpy float32, NaN rows where the data alone does not fix them."""

    def __init__(self, folder):
        path = os.path.join(folder, "dataset.json")
        try:
            with open(path) as f:
                self.header = json.load(f)
        except (OSError, ValueError) as e:
            raise DatasetError(f"{path}: cannot be read as a reachdb dataset header: {e}")
        if self.header.get("format") != FORMAT or self.header.get("version") != VERSION:
            raise DatasetError(f"{path}: is {self.header.get('format')} version "
                               f"{self.header.get('version')}: valid is {FORMAT} version {VERSION}")
        arrays = {}
        for key, entry in self.header["arrays"].items():
            a = np.load(os.path.join(folder, entry["file"]))
            if list(a.shape) != entry["shape"] or a.dtype != np.dtype(entry["dtype"]):
                raise DatasetError(f"{entry['file']}: is {a.dtype} {list(a.shape)}: the header "
                                   f"says {entry['dtype']} {entry['shape']}")
            arrays[key] = a
        self.keyframes = torch.from_numpy(arrays["keyframes"])
        self.conditions = torch.from_numpy(arrays["conditions"])
        self.training_rows = torch.from_numpy(arrays["training_rows"])
        self.validation_rows = torch.from_numpy(arrays["validation_rows"])
        for key in ("input_mean", "input_scale", "target_mean", "target_scale"):
            setattr(self, key, arrays[key])
        self.recipe = self.header["recipe"]

    def identity(self):
        """The DatasetIdentity a model trained on this data stores."""
        h = self.header
        return {"hash": int(h["dataset_hash"], 16), "motions": h["motions"],
                "training_motions": h["training_motions"],
                "validation_motions": h["validation_motions"], "label": h["label"],
                "validation_rows": [int(r) for r in self.validation_rows]}
