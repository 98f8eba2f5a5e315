#!/usr/bin/env bash
# Builds the engine tests with AddressSanitizer + UndefinedBehaviorSanitizer
# into ./build-asan (no UI, no benchmarks: the tests that need the teachbench
# executable are left out) and runs them through CTest. Any ASan or UBSan
# report fails its test. Extra CMake arguments: TB_CMAKE_ARGS, then "$@".
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${TB_JOBS:-$(nproc)}"
read -r -a EXTRA <<<"${TB_CMAKE_ARGS:-}"
# -O1 -g1 (line tables for the reports' stack traces): a third of the compile
# time of RelWithDebInfo's -O2 -g under the sanitizers
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DTB_SANITIZE=ON -DTB_BUILD_UI=OFF -DTB_BUILD_BENCH=OFF \
  "${EXTRA[@]}" "$@" >/dev/null
cmake --build build-asan -j"$JOBS"
# UBSan only prints by default: halt so a finding fails the test
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
# intercept_tls_get_addr=0: GCC 12's sanitizer runtime takes a dynamic TLS
# block whose start is 16 bytes past a page boundary for a pre-2.25 glibc
# header and reads the two words before it as its bounds; LeakSanitizer's
# tracer then dies at exit ("Tracer caught signal 11", no leak reported). It
# depends on where malloc puts the block, so it strikes some tests' processes
# (the TeachMe session tests' processes) and not others; leaks are still reported.
export ASAN_OPTIONS="detect_leaks=1:strict_string_checks=1:check_initialization_order=1:intercept_tls_get_addr=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
# a leak inside libtorch is not ours (scripts/lsan.supp)
export LSAN_OPTIONS="suppressions=$PWD/scripts/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
ctest --test-dir build-asan --output-on-failure -j"$JOBS"
