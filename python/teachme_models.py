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

Scripting the actor for teachbench to fine-tune (phase 3):

    torch.jit.script(tm.mapping_policy().actor).save("actor_script.pt")
"""

from teachbench_models import GaussianPolicy, Mlp, Vae, build, load, save  # noqa: F401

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
