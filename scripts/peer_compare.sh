#!/usr/bin/env bash
# teachbench against the MuJoCo peer (bench/peer_bench.cc): runs tb_peer_bench
# N times (default 7) for each side, alternating MuJoCo and teachbench
# (the order flips every round so neither side always runs first), then prints
# each benchmark's median real-time factor and steps/s and the ratio
# teachbench / MuJoCo of the median real-time factors. Quote the ratio from one
# sitting; absolute figures drift with the machine's load.
#
#   scripts/peer_compare.sh [N] [extra tb_peer_bench flags, e.g. --benchmark_repetitions=3]
#
# TB_PEER_BENCH: the program (default build/bench/tb_peer_bench; build it with
# `cmake --build build --target tb_peer_bench`, which needs libmujoco-dev).
set -euo pipefail
cd "$(dirname "$0")/.."

n="${1:-7}"
[ $# -gt 0 ] && shift
if ! [[ "$n" =~ ^[1-9][0-9]*$ ]]; then
  echo "peer_compare: N must be a positive integer, got '$n'" >&2
  exit 2
fi
bin="${TB_PEER_BENCH:-build/bench/tb_peer_bench}"
if [ ! -x "$bin" ]; then
  echo "peer_compare: $bin not found: install libmujoco-dev, reconfigure and build the tb_peer_bench target" >&2
  exit 2
fi

out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
declare -A filter=([mujoco]='^BM_MujocoBed/' [teachbench]='^BM_Teachbench')
for ((i = 1; i <= n; i++)); do
  if ((i % 2)); then order=(mujoco teachbench); else order=(teachbench mujoco); fi
  for side in "${order[@]}"; do
    f="$out/run_${i}_${side}.json"
    "$bin" --benchmark_filter="${filter[$side]}" --benchmark_format=json "$@" >"$f"
    if [ ! -s "$f" ]; then
      echo "peer_compare: $bin matched no benchmark for ${filter[$side]}" >&2
      exit 1
    fi
  done
  echo "peer_compare: round $i/$n done" >&2
done

python3 - "$out" <<'EOF'
import glob, json, statistics, sys

runs = {}
for path in sorted(glob.glob(sys.argv[1] + "/*.json")):
    for b in json.load(open(path))["benchmarks"]:
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        runs.setdefault(b["run_name"].split("/")[0], []).append(b)  # drop /iterations:N/manual_time

def med(rows, key):
    vals = [r[key] for r in rows if key in r]
    return statistics.median(vals) if vals else float("nan")

print(f"{'benchmark':<28} {'runs':>4} {'sim_s':>7} {'steps/s':>10} {'real-time x':>12} {'contact':>8}")
for name, rows in runs.items():
    contact = med(rows, "contact_steps") if "contact_steps" in rows[0] else med(rows, "contact_samples")
    print(f"{name:<28} {len(rows):>4} {med(rows, 'sim_s'):>7.2f} {med(rows, 'steps_per_s'):>10.0f} "
          f"{med(rows, 'real_time_x'):>12.2f} {contact:>8.0f}")
base = runs.get("BM_MujocoBed")
if not base:
    sys.exit("peer_compare: no BM_MujocoBed result")
for name, rows in runs.items():
    if name != "BM_MujocoBed":
        print(f"ratio {name} / BM_MujocoBed (median real-time factor): "
              f"{med(rows, 'real_time_x') / med(base, 'real_time_x'):.3f}")
print("contact: steps with pad (tool) contact; for BM_TeachbenchDmpRunFull control samples in contact")
EOF
