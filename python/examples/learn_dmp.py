"""Learn a DMP from NumPy arrays and roll it out towards new goals (docs/python.md, step 1).

    /usr/bin/python3 python/examples/learn_dmp.py --out out/examples   # writes dmp.png
"""

import os

import matplotlib.pyplot as plt
import numpy as np

import teachbench as tb
from _common import out_dir

out = out_dir(__doc__)

# a demonstration: a 2-D reach over 1.5 s with a bump, sampled every 10 ms
t = np.linspace(0.0, 1.5, 151)  # s
s = 10 * (t / 1.5) ** 3 - 15 * (t / 1.5) ** 4 + 6 * (t / 1.5) ** 5  # minimum-jerk phase 0..1
y = np.column_stack([0.3 + 0.2 * s, 0.1 * np.sin(np.pi * s)])  # m

dmp = tb.Dmp.learn(t, y, bases=50, columns=["x", "y"])  # the options of `teachbench dmp learn`
print(dmp)

fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(y[:, 0], y[:, 1], "k", lw=3, label="demonstration")
for goal in ([0.5, 0.0], [0.55, 0.1], [0.45, -0.1]):
    traj = dmp.rollout(dt=0.001, tau=3.0, goal=goal)  # (M, 1 + 2): t, x, y
    ax.plot(traj[:, 1], traj[:, 2], label=f"goal {goal}, tau 3 s")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "dmp.png"), dpi=100)
dmp.save(os.path.join(out, "dmp.json"), overwrite=True)  # the file `teachbench dmp rollout` reads
print("wrote", os.path.join(out, "dmp.png"))
