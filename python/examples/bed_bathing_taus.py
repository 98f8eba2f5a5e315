"""Run the bed-bathing wipe at three taus and plot the contact force (docs/python.md, step 2).

    /usr/bin/python3 python/examples/bed_bathing_taus.py --out out/examples   # writes bed_bathing_forces.png
"""

import os

import matplotlib.pyplot as plt

import teachbench as tb
from _common import out_dir

out = out_dir(__doc__)

fig, ax = plt.subplots(figsize=(8, 4))
for tau in (1.5, 2.0, 3.0):
    run_dir = os.path.join(out, f"wipe_tau{tau}")
    res = tb.bed_bathing.run(tau=tau, physics="full", out=run_dir, overwrite=True)  # = `dmp run --json`
    peak = max(m["max_force_N"] for m in res["motions"])
    print(f"tau {tau}: {res['markers_wiped']}/{res['markers_total']} markers wiped, peak {peak:.1f} N, "
          f"{res['sim_time_s']:.1f} s simulated in {res['wall_time_s']:.1f} s")
    rec = tb.Recording(run_dir)
    t, force = rec.stream("bed_bathing")  # per recorded step: force, speed, compliance state
    column = rec.columns("bed_bathing").index("force_on_person")  # N
    ax.plot(t, force[:, column], label=f"tau {tau}")
ax.set_xlabel("simulated time [s]")
ax.set_ylabel("tool force on the person [N]")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "bed_bathing_forces.png"), dpi=100)
print("wrote", os.path.join(out, "bed_bathing_forces.png"))
