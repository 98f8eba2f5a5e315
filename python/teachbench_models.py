"""PyTorch twins of teachbench's networks (engine/learning).

Every module here has the layer names and shapes teachbench uses, so the weights it
writes load with ``load_state_dict`` and a module scripted here imports into it:

    import teachbench_models as tb
    policy = tb.load("models/policy")          # reads policy.json + policy.pt
    actions = policy(states)                   # the deterministic action (the mean)

    actor = torch.jit.script(tb.Mlp([5, 64, 64, 5], ["tanh", "tanh", "identity"]))
    actor.save("actor_script.pt")              # teachbench imports it, fine-tunes it
                                               # and saves TorchScript back

Naming scheme (general, so TeachMe's and AMI's networks fit the same way):
  Mlp            layers.i.weight / layers.i.bias   (nn.Linear: weight is out x in)
  GaussianPolicy actor.<Mlp>, critic.<Mlp>, log_std
  Vae            encoder.<Mlp>, mean_head, log_var_head (nn.Linear), decoder.<Mlp>
  Ddpg           actor.<Mlp>, critic.<Mlp>, actor_target.<Mlp>, critic_target.<Mlp>
  GruRegressor   gru (nn.GRU, batch_first), dense.<Mlp>
Architectures travel as JSON ({"version": 1, "kind": ..., ...}) beside the weights:
``build(spec)`` makes the module, ``load(stem)`` the module with its weights, and
``save(stem, module)`` writes both for teachbench to read.
"""

import json
import math
from typing import Dict, List, Sequence

import torch
from torch import nn

SPEC_VERSION = 1
ACTIVATIONS = ("identity", "relu", "tanh")


class Mlp(nn.Module):
    """Linear layers ``layers.i``, each followed by its activation name."""

    def __init__(self, sizes: Sequence[int], activations: Sequence[str]):
        super().__init__()
        if len(sizes) < 2 or len(activations) != len(sizes) - 1:
            raise ValueError("need sizes {in, hidden..., out} and one activation per layer")
        for a in activations:
            if a not in ACTIVATIONS:
                raise ValueError(f"unknown activation {a!r}; use identity, relu or tanh")
        self.layers = nn.ModuleList(nn.Linear(a, b) for a, b in zip(sizes[:-1], sizes[1:]))
        self.activations: List[str] = list(activations)
        self.spec = {"kind": "mlp", "sizes": list(sizes), "activations": list(activations)}

    @staticmethod
    def make(inputs: int, hidden: Sequence[int], outputs: int, hidden_activation: str,
             output_activation: str = "identity") -> "Mlp":
        return Mlp([inputs, *hidden, outputs],
                   [hidden_activation] * len(hidden) + [output_activation])

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        for i, layer in enumerate(self.layers):
            x = layer(x)
            a = self.activations[i]
            if a == "tanh":
                x = torch.tanh(x)
            elif a == "relu":
                x = torch.relu(x)
        return x


class GaussianPolicy(nn.Module):
    """Actor (state -> action mean), critic (state -> value) and a learned log-std.

    forward() is the deterministic action; sample with mean + exp(log_std) * noise.
    """

    def __init__(self, state_dim: int, action_dim: int, hidden: Sequence[int] = (64, 64),
                 activation: str = "tanh", initial_log_std: float = 0.0):
        super().__init__()
        self.actor = Mlp.make(state_dim, hidden, action_dim, activation)
        self.critic = Mlp.make(state_dim, hidden, 1, activation)
        self.log_std = nn.Parameter(torch.full((action_dim,), float(initial_log_std)))
        self.spec = {"kind": "gaussian_policy", "state_dim": state_dim, "action_dim": action_dim,
                     "hidden": list(hidden), "activation": activation,
                     "initial_log_std": float(initial_log_std)}

    def forward(self, states: torch.Tensor) -> torch.Tensor:
        return self.actor(states)

    def value(self, states: torch.Tensor) -> torch.Tensor:
        return self.critic(states).squeeze(-1)

    def log_prob(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        z = (actions - self.actor(states)) * torch.exp(-self.log_std)
        return (-0.5 * z.pow(2) - self.log_std - 0.5 * math.log(2 * math.pi)).sum(-1)


class Vae(nn.Module):
    """Encoder + mean / log-variance heads, and a decoder; forward() reconstructs."""

    def __init__(self, input_dim: int, latent_dim: int,
                 encoder_hidden: Sequence[int] = (200, 100, 50), encoder_activation: str = "relu",
                 decoder_hidden: Sequence[int] = (50, 100, 200), decoder_activation: str = "tanh",
                 output_activation: str = "identity"):
        super().__init__()
        if not encoder_hidden:
            raise ValueError("the encoder needs at least one hidden layer")
        self.encoder = Mlp([input_dim, *encoder_hidden], [encoder_activation] * len(encoder_hidden))
        self.mean_head = nn.Linear(encoder_hidden[-1], latent_dim)
        self.log_var_head = nn.Linear(encoder_hidden[-1], latent_dim)
        self.decoder = Mlp.make(latent_dim, decoder_hidden, input_dim, decoder_activation,
                                output_activation)
        self.spec = {"kind": "vae", "input_dim": input_dim, "latent_dim": latent_dim,
                     "encoder_hidden": list(encoder_hidden), "encoder_activation": encoder_activation,
                     "decoder_hidden": list(decoder_hidden), "decoder_activation": decoder_activation,
                     "output_activation": output_activation}

    def encode(self, x: torch.Tensor) -> torch.Tensor:
        return self.mean_head(self.encoder(x))

    def encode_log_var(self, x: torch.Tensor) -> torch.Tensor:
        return self.log_var_head(self.encoder(x))

    def decode(self, z: torch.Tensor) -> torch.Tensor:
        return self.decoder(z)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.decode(self.encode(x))


class Ddpg(nn.Module):
    """DDPG's actor and critic with their targets; actions in the box [low, high].

    act() is the actor's box action centre + half * tanh(.); q() the critic on the
    state and the normalised action (a - centre) / half.
    """

    def __init__(self, state_dim: int, action_low: Sequence[float], action_high: Sequence[float],
                 actor_hidden: Sequence[int] = (64, 64), critic_hidden: Sequence[int] = (64, 64),
                 activation: str = "relu"):
        super().__init__()
        action_dim = len(action_low)
        self.actor = Mlp.make(state_dim, actor_hidden, action_dim, activation, "tanh")
        self.critic = Mlp.make(state_dim + action_dim, critic_hidden, 1, activation)
        self.actor_target = Mlp.make(state_dim, actor_hidden, action_dim, activation, "tanh")
        self.critic_target = Mlp.make(state_dim + action_dim, critic_hidden, 1, activation)
        low = torch.tensor(action_low, dtype=torch.float32)
        high = torch.tensor(action_high, dtype=torch.float32)
        # Buffers that are not saved: the box is part of the architecture JSON.
        self.register_buffer("action_centre", 0.5 * (low + high), persistent=False)
        self.register_buffer("action_half", 0.5 * (high - low), persistent=False)
        self.spec = {"kind": "ddpg", "state_dim": state_dim, "action_low": list(action_low),
                     "action_high": list(action_high), "actor_hidden": list(actor_hidden),
                     "critic_hidden": list(critic_hidden), "activation": activation}

    def act(self, states: torch.Tensor) -> torch.Tensor:
        return self.action_centre + self.action_half * self.actor(states)

    def q(self, states: torch.Tensor, actions: torch.Tensor) -> torch.Tensor:
        u = (actions - self.action_centre) / self.action_half
        return self.critic(torch.cat([states, u], dim=1)).squeeze(-1)

    def forward(self, states: torch.Tensor) -> torch.Tensor:
        return self.act(states)


class GruRegressor(nn.Module):
    """GRU layers then dense layers; the same input vector at every time step.

    forward(inputs [batch, input_dim], steps) -> [batch, steps, output_dim].
    """

    def __init__(self, input_dim: int, output_dim: int, gru_layers: int = 5, gru_hidden: int = 64,
                 dense_hidden: Sequence[int] = (64, 64, 64, 64), dense_activation: str = "tanh"):
        super().__init__()
        self.gru = nn.GRU(input_dim, gru_hidden, num_layers=gru_layers, batch_first=True)
        self.dense = Mlp.make(gru_hidden, dense_hidden, output_dim, dense_activation)
        self.spec = {"kind": "gru", "input_dim": input_dim, "output_dim": output_dim,
                     "gru_layers": gru_layers, "gru_hidden": gru_hidden,
                     "dense_hidden": list(dense_hidden), "dense_activation": dense_activation}

    def forward(self, inputs: torch.Tensor, steps: int) -> torch.Tensor:
        x = inputs.unsqueeze(1).expand(inputs.shape[0], steps, inputs.shape[1])
        top, _ = self.gru(x)
        return self.dense(top)


def build(spec: Dict) -> nn.Module:
    """The module an architecture JSON (as a dict) describes, freshly initialised."""
    version = spec.get("version", SPEC_VERSION)
    if version > SPEC_VERSION:
        raise ValueError(f"architecture version {version} is newer than this file reads ({SPEC_VERSION})")
    kind = spec.get("kind")
    fields = {k: v for k, v in spec.items() if k not in ("version", "kind")}
    if kind == "mlp":
        return Mlp(**fields)
    if kind == "gaussian_policy":
        return GaussianPolicy(**fields)
    if kind == "vae":
        return Vae(**fields)
    if kind == "ddpg":
        return Ddpg(**fields)
    if kind == "gru":
        return GruRegressor(**fields)
    raise ValueError(f"unknown architecture kind {kind!r}")


def load(stem: str) -> nn.Module:
    """STEM.json (architecture) + STEM.pt (state dict) as written by teachbench."""
    with open(stem + ".json") as f:
        module = build(json.load(f))
    module.load_state_dict(torch.load(stem + ".pt"))
    return module


def save(stem: str, module: nn.Module) -> None:
    """Writes STEM.json and STEM.pt for teachbench's Load* functions."""
    with open(stem + ".json", "w") as f:
        json.dump({"version": SPEC_VERSION, **module.spec}, f)
        f.write("\n")
    # A plain dict: libtorch's unpickler drops an OrderedDict's contents.
    torch.save(dict(module.state_dict()), stem + ".pt")
