"""Read a recording into NumPy and pandas (docs/python.md, step 3).

    /usr/bin/python3 python/examples/read_recording.py --out out/examples   # writes recording.png
"""

import json
import os

import matplotlib.pyplot as plt

import teachbench as tb
from _common import ASSETS, out_dir

out = out_dir(__doc__)

# a short scripted replay records every stream (docs/replay.md)
script = os.path.join(out, "wave.json")
with open(script, "w") as f:
    json.dump({"version": 1, "scene": "bed_bathing", "seed": 0, "duration_s": 3.0, "timestep": 0.001,
               "driver": {"type": "joint_trajectory", "robot": "sawyer",
                          "csv": os.path.abspath(os.path.join(ASSETS, "trajectories", "sawyer_wave.csv")),
                          "sample_period_ms": 22},
               "record_every_steps": 10}, f)
summary = tb.replay(script, out=os.path.join(out, "replay"), overwrite=True)  # = OUT/summary.json
run = summary["runs"][0]
print(f"{run['run']}: {run['steps']} steps, status {run['status']}, state hash {run['state_hash']}")

rec = tb.Recording(run["dir"])
print("streams:", ", ".join(rec.streams))
t, q = rec.stream("joint_positions.sawyer")  # (N,), (N, 7): views of the loaded data
df = rec.dataframe("joint_targets.sawyer")   # pandas, indexed by t
print(df.describe().loc[["min", "max"]].round(3))

fig, ax = plt.subplots(figsize=(8, 4))
for k, name in enumerate(rec.columns("joint_positions.sawyer")):
    ax.plot(t, q[:, k], label=name)
ax.set_xlabel("simulated time [s]")
ax.set_ylabel("joint position [rad]")
ax.legend(ncol=4, fontsize=8)
fig.tight_layout()
fig.savefig(os.path.join(out, "recording.png"), dpi=100)
print("wrote", os.path.join(out, "recording.png"))
