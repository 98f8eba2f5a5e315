"""The Multi-Joint AMI paper's GRU reference generator as teachbench saves it (`teachbench ami gru train`,
engine/workflows/ami/gru_generator.h): STEM.pt + STEM.json (the network, teachbench_models)
and STEM.generator.json (joints, input and output standardisation, kappa, training notes).

    import sys; sys.path.insert(0, "python")
    import ami_gru
    g = ami_gru.load("models/fist_bump")
    angles = g.generate(features)   # features: the 3 J + 1 raw inputs -> [180, J] radians
"""
import json
from typing import List

import torch

import teachbench_models as tb

FORMAT = "teachbench-ami-gru"
VERSION = 1


class AmiGruGenerator:
    def __init__(self, stem: str):
        with open(stem + ".generator.json") as f:
            meta = json.load(f)
        if meta.get("format") != FORMAT:
            raise ValueError(f"{stem}.generator.json is not a {FORMAT} file")
        if meta.get("version", 0) > VERSION:
            raise ValueError(f"{stem}.generator.json is version {meta['version']}, newer than this file reads")
        self.net = tb.load(stem)
        self.net.eval()
        self.joints: List[str] = meta["joints"]
        d = torch.float64
        self.input_mean = torch.tensor(meta["input_mean"], dtype=d)
        self.input_scale = torch.tensor(meta["input_scale"], dtype=d)
        self.output_mean = torch.tensor(meta["output_mean"], dtype=d)
        self.output_scale = torch.tensor(meta["output_scale"], dtype=d)
        self.kappa = meta["kappa"]

    @torch.no_grad()
    def generate(self, features, steps: int = 180) -> torch.Tensor:
        """Raw input vector -> joint angles [steps, J] (float64, radians)."""
        x = ((torch.as_tensor(features, dtype=torch.float64) - self.input_mean) / self.input_scale).float()
        y = self.net(x.unsqueeze(0), steps)[0].double()
        return y * self.output_scale + self.output_mean


def load(stem: str) -> AmiGruGenerator:
    return AmiGruGenerator(stem)
