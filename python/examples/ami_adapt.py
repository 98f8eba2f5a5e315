"""Adapt the robot's default hammering to an AMI subject (docs/python.md, step 4).

    /usr/bin/python3 python/examples/ami_adapt.py --out out/examples   # writes ami.png
"""

import os

import matplotlib.pyplot as plt
import numpy as np

import teachbench as tb
from _common import ASSETS, out_dir

out = out_dir(__doc__)
default = os.path.join(ASSETS, "ami", "default_hammering.csv")
person = os.path.join(ASSETS, "ami", "fast_01.csv")

res = tb.ami.adapt(default, person, method="fast")  # = `teachbench ami adapt --json`
print(f"{res['joint']}: alpha {res['alpha']:.3f}, w {res['w']:.4f} rad/sample "
      f"(default {res['default']['w']:.4f}); DTW {res['dtw_default']:.3f} -> {res['dtw_adapted']:.3f} "
      f"({res['decrease_percent']:.1f} % less)")

# the adapted motion F_m(i) = a0 + alpha sum_k a_k cos(k w i) + b_k sin(k w i) (Taghavi et al., eq. 2)
fit = tb.ami.fit(default, joint=res["joint"])
i = np.arange(200)
k = np.arange(1, fit["harmonics"] + 1)[:, None]
shape = (np.array(fit["a"])[:, None] * np.cos(k * res["w"] * i) + np.array(fit["b"])[:, None] * np.sin(k * res["w"] * i)).sum(0)
adapted = fit["a0"] + res["alpha"] * shape

columns = open(person).readline().strip().split(",")
p = np.loadtxt(person, delimiter=",", skiprows=1)[:, columns.index(res["joint"])]
d = np.loadtxt(default, delimiter=",", skiprows=1)[:, columns.index(res["joint"])]
fig, ax = plt.subplots(figsize=(8, 4))
ax.plot(0.022 * np.arange(len(d)), d, label="robot's default")
ax.plot(0.022 * np.arange(len(p)), p, label="person (fast_01)")
ax.plot(0.022 * i, adapted, "--", label="adapted")
ax.set_xlabel("t [s]")
ax.set_ylabel(res["joint"] + " [rad]")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "ami.png"), dpi=100)
print("wrote", os.path.join(out, "ami.png"))
