"""TeachMe's networks (the TeachMe paper, "Three-phase learning framework for robotic
motion imitation", §III-B/C) as teachbench builds them.

The skeleton VAE (75 -> 200/100/50 ReLU -> 5-D latent), the NAO VAE whose decoder
(5 -> 50/100/200 tanh -> 10 joint angles) is psi_r, and the mapping policy
z_s -> z_r (actor and critic 2x64 tanh, learned log-std). The layer names are
teachbench_models' (see there), so a teachbench model folder loads with load():

    import teachme_models as tm
    policy = tm.load("MODELS/policy")       # MODELS/policy.json + MODELS/policy.pt
    nao = tm.load("MODELS/nao_vae")
    joints = nao.decode(policy(z_s))         # psi_r(pi(z_s)): 10 NAO joint angles, rad

A whole model folder (teachme.json + the three networks) in one go:

    models = tm.load_folder("MODELS")        # checks the manifest's version
    joints = models.predict(x_s)              # x_s: N x 75 calibrated skeletons (m)

Scripting the actor for teachbench to fine-tune (phase 3):

    torch.jit.script(tm.mapping_policy().actor).save("actor_script.pt")
    # teachbench teachme finetune --models MODELS --taught T.csv --out M2 --policy-script actor_script.pt
    tuned = torch.jit.load("M2/policy_script.pt")   # the fine-tuned actor
"""

import json
import os
from typing import Dict, List

import torch
from torch import nn

from teachbench_models import GaussianPolicy, Mlp, Vae, build, load, save  # noqa: F401

MANIFEST_VERSION = 1
JOINT_NAMES = ["LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
               "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"]

LATENT_DIM = 5
SKELETON_DIM = 75   # 25 joints x (x, y, z), calibrated, metres
NAO_JOINTS = 10     # per arm: ShoulderPitch, ShoulderRoll, ElbowYaw, ElbowRoll, WristYaw


def skeleton_vae() -> Vae:
    """rho_s: 75 -> 200/100/50 ReLU -> 5 (the decoder mirrors it: 50/100/200 tanh)."""
    return Vae(SKELETON_DIM, LATENT_DIM, (200, 100, 50), "relu", (50, 100, 200), "tanh")


def nao_vae() -> Vae:
    """The NAO pose VAE; its decoder psi_r is 5 -> 50/100/200 tanh -> 10."""
    return Vae(NAO_JOINTS, LATENT_DIM, (200, 100, 50), "relu", (50, 100, 200), "tanh")


def mapping_policy() -> GaussianPolicy:
    """pi: z_s -> z_r, actor and critic 2x64 tanh, learned log-std (starts at 0)."""
    return GaussianPolicy(LATENT_DIM, LATENT_DIM, (64, 64), "tanh", 0.0)


class TeachMeModels(nn.Module):
    """The three networks of a teachbench TeachMe model folder and its manifest."""

    def __init__(self, skeleton_vae: Vae, nao_vae: Vae, policy: GaussianPolicy, manifest: Dict):
        super().__init__()
        self.skeleton_vae = skeleton_vae
        self.nao_vae = nao_vae
        self.policy = policy
        self.manifest = manifest

    def encode(self, x_s: torch.Tensor) -> torch.Tensor:
        """z_s = rho_s(x_s), the latent means: N x 75 -> N x 5."""
        return self.skeleton_vae.encode(x_s)

    def predict_from_latent(self, z_s: torch.Tensor) -> torch.Tensor:
        """psi_r(pi(z_s)) with the policy mean: N x 5 -> N x 10 joint angles (rad, JOINT_NAMES order)."""
        return self.nao_vae.decode(self.policy(z_s))

    def forward(self, x_s: torch.Tensor) -> torch.Tensor:
        return self.predict_from_latent(self.encode(x_s))

    predict = forward


def load_folder(folder: str) -> TeachMeModels:
    """Reads MODELS/teachme.json and the three networks it names."""
    with open(os.path.join(folder, "teachme.json")) as f:
        manifest = json.load(f)
    version = manifest.get("version", 0)
    if version > MANIFEST_VERSION:
        raise ValueError(f"{folder}/teachme.json: version {version} is newer than this file reads "
                         f"({MANIFEST_VERSION})")
    if manifest.get("kind") != "teachme_models":
        raise ValueError(f"{folder}/teachme.json: not a TeachMe model folder")
    nets: List[nn.Module] = [load(os.path.join(folder, name))
                             for name in ("skeleton_vae", "nao_vae", "policy")]
    return TeachMeModels(nets[0], nets[1], nets[2], manifest)
