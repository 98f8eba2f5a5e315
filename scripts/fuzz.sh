#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang with ASan+UBSan) into build-fuzz,
# seeds one corpus per target from assets/ (and generated DMP, session and
# meta.json files), and runs each for SECONDS (default 60).
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]    # e.g. bash scripts/fuzz.sh 30 csv dmp
#
# Findings (crash-*, timeout-*, oom-* inputs) go to build-fuzz/fuzz-findings/;
# the corpora grow in build-fuzz/fuzz-corpus/<target>. Exit 1 when a target
# found something. TB_FUZZ_BUILD names another build folder, TB_JOBS the
# build's parallelism; TB_FUZZ_RUNS=N runs N inputs per target instead of
# SECONDS; TB_FUZZ_MAX_LEN caps the input size (default 4096 bytes, 16 KB
# for urdf and joint_recording).
set -euo pipefail
cd "$(dirname "$0")/.."
SECS="${1:-60}"
shift || true
BUILD="${TB_FUZZ_BUILD:-build-fuzz}"
JOBS="${TB_JOBS:-$(nproc)}"
ALL=(urdf scene script session dmp zones csv meta ntu_skeleton joint_recording fourier fuzzy_rules)
TARGETS=("$@")
[ ${#TARGETS[@]} -eq 0 ] && TARGETS=("${ALL[@]}")

if ! command -v clang++ >/dev/null; then
  echo "fuzz: clang++ not found; install clang and libclang-rt-14-dev (scripts/setup.sh)" >&2
  exit 2
fi
CC=clang CXX=clang++ cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTB_BUILD_FUZZ=ON \
  -DTB_BUILD_UI=OFF -DTB_BUILD_TESTS=OFF -DTB_BUILD_BENCH=OFF -DTB_WITH_TORCH=OFF >/dev/null
cmake --build "$BUILD" -j"$JOBS" --target tb_fuzz_seeds $(printf 'fuzz_%s ' "${TARGETS[@]}")

# the seed corpora: bundled files of each kind, plus generated ones
SEEDS="$BUILD/fuzz-seeds"
rm -rf "$SEEDS"
mkdir -p "$SEEDS"
"$BUILD/fuzz/tb_fuzz_seeds" "$SEEDS" >/dev/null
seed() {  # seed TARGET FILES...
  local t=$1
  shift
  mkdir -p "$SEEDS/$t"
  for f in "$@"; do [ -f "$f" ] && cp "$f" "$SEEDS/$t/$(echo "$f" | tr / _)"; done
  return 0
}
seed urdf assets/robots/*/*.urdf
seed scene assets/scenes/*.json tests/data/golden_scene.json
seed script assets/scripts/*.json
seed zones assets/zones/*.json
seed csv assets/trajectories/*.csv assets/demos/*.csv assets/skeletons/*.csv assets/ami/default_hammering.csv
# skeletons: the first frame of each clip (one body: 28 lines); whole clips are > 100 KB
mkdir -p "$SEEDS/ntu_skeleton"
for f in assets/skeletons/*.skeleton; do
  { echo 1; sed -n '2,29p' "$f"; } >"$SEEDS/ntu_skeleton/$(basename "$f")"
done
seed joint_recording assets/ami/*.csv
seed fourier assets/ami/default_hammering.json
seed fuzzy_rules assets/ami/fuzzy_rules.json
seed session
seed dmp
seed meta

mkdir -p "$BUILD/fuzz-findings" "$BUILD/fuzz-logs"
status=0
passed=0
failed=0
printf '%-16s %12s %10s  %s\n' target executions exec/s result
for t in "${TARGETS[@]}"; do
  corpus="$BUILD/fuzz-corpus/$t"
  mkdir -p "$corpus"
  log="$BUILD/fuzz-logs/$t.log"
  rc=0
  # -timeout: an input that runs longer than 5 s is a hang; -rss_limit_mb: a loader that
  # takes more than 2 GB is a finding
  maxlen=4096
  case "$t" in urdf | joint_recording) maxlen=16384 ;; esac  # their seeds are 5-13 KB
  maxlen="${TB_FUZZ_MAX_LEN:-$maxlen}"
  budget=(-max_total_time="$SECS")
  [ -n "${TB_FUZZ_RUNS:-}" ] && budget=(-runs="$TB_FUZZ_RUNS")
  "$BUILD/fuzz/fuzz_$t" "$corpus" "$SEEDS/$t" "${budget[@]}" -timeout=5 -rss_limit_mb=2048 \
    -max_len="$maxlen" -print_final_stats=1 -artifact_prefix="$BUILD/fuzz-findings/$t-" >"$log" 2>&1 || rc=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  rate=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  if [ "$rc" -eq 0 ]; then
    result="ok"
    passed=$((passed + 1))
  else
    result="FINDING (exit $rc): $(grep -m1 -E 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error|Test unit written' "$log" || true) — see $log"
    status=1
    failed=$((failed + 1))
  fi
  printf '%-16s %12s %10s  %s\n' "$t" "${execs:-?}" "${rate:-?}" "$result"
done
echo "fuzz: $passed passed, $failed failed"
exit $status
