#!/usr/bin/env bash
# Checks that dependencies point one way, app -> ui -> engine (docs: STYLE.md),
# with the Python bindings (python/src/) beside app/:
#  - no engine/ file includes ui/ or app/ headers, GL, GLES, GLFW, EGL or ImGui;
#  - no header of ours (engine/, ui/, app/) includes ODE, FCL, assimp or
#    torch (ATen, c10): those stay in .cc files, linked PRIVATE;
#  - no engine/, ui/ or app/ file includes MuJoCo (a bench-only peer:
#    bench/peer_bench.cc alone);
#  - no ui/ file includes app/ headers;
#  - no engine/, ui/, app/ or tests/ file includes pybind11 (python/src/ only);
#  - no CMake target in engine/ links a ui/ or app/ target (or GL, GLFW, EGL),
#    and no ui/ target links an app/ target.
# Prints one "FILE:LINE: what" per violation and exits 1 if there is any.
# Run by scripts/test.sh before the build, so CI fails on a violation.
set -euo pipefail
cd "$(dirname "$0")/.."

failed=0
report() {  # grep -n output lines, message
  local lines="$1" what="$2"
  [ -z "$lines" ] && return 0
  while IFS= read -r l; do echo "check_layering: $l: $what"; done <<<"$lines"
  failed=1
}

sources() {  # dir, name patterns...: our C++ files (no build folders)
  local dir="$1"
  shift
  local args=()
  for p in "$@"; do args+=(-o -name "$p"); done
  find "$dir" -type f \( "${args[@]:1}" \) -not -path "*/build*" | sort
}

include_hits() {  # regex, files...
  local re="$1"
  shift
  [ $# -eq 0 ] && return 0
  grep -nE "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($re)" "$@" /dev/null || true
}

mapfile -t engine_files < <(sources engine '*.h' '*.hpp' '*.cc' '*.cpp')
mapfile -t our_headers < <(sources engine '*.h' '*.hpp'; sources ui '*.h' '*.hpp'; sources app '*.h' '*.hpp')
mapfile -t ui_files < <(sources ui '*.h' '*.hpp' '*.cc' '*.cpp')

report "$(include_hits 'ui/|app/' "${engine_files[@]}")" "engine/ must not include ui/ or app/"
report "$(include_hits 'GL/|GLES[0-9]*/|GLFW/|EGL/|KHR/|imgui' "${engine_files[@]}")" \
  "engine/ must not include GL, GLFW, EGL or ImGui"
report "$(include_hits 'ode/|fcl/|assimp/|torch/|ATen/|c10/' "${our_headers[@]}")" \
  "headers must not include ODE, FCL, assimp or torch (keep them in the .cc, link PRIVATE)"
report "$(include_hits 'app/' "${ui_files[@]}")" "ui/ must not include app/"
mapfile -t app_files < <(sources app '*.h' '*.hpp' '*.cc' '*.cpp')
report "$(include_hits 'mujoco/' "${engine_files[@]}" "${ui_files[@]}" "${app_files[@]}")" \
  "MuJoCo is the bench-only peer: only bench/peer_bench.cc includes it"
# pybind11 (slow to compile) stays in the Python package's few binding files
mapfile -t test_files < <(sources tests '*.h' '*.hpp' '*.cc' '*.cpp')
report "$(include_hits 'pybind11/' "${engine_files[@]}" "${ui_files[@]}" "${app_files[@]}" "${test_files[@]}")" \
  "pybind11 stays in python/src/ (the bindings): keep it out of engine/, ui/, app/ and tests/"

# CMake: the targets each layer defines, then every target_link_libraries
# statement (joined over its lines) of the lower layers.
targets_of() {  # dir
  find "$1" -name CMakeLists.txt -o -name '*.cmake' | xargs -r cat |
    sed -nE 's/^[[:space:]]*add_(library|executable)[[:space:]]*\([[:space:]]*([A-Za-z0-9_.+-]+).*/\2/p' | sort -u
}
link_statements() {  # dir: "file:line: statement" per target_link_libraries
  find "$1" \( -name CMakeLists.txt -o -name '*.cmake' \) -not -path "*/build*" | sort | while read -r f; do
    awk -v f="$f" '
      /target_link_libraries[[:space:]]*\(/ && !open { open = 1; start = NR; s = "" }
      open { s = s " " $0; if (index($0, ")")) { print f ":" start ":" s; open = 0 } }' "$f"
  done
}
check_links() {  # dir, message, forbidden target names...
  local dir="$1" what="$2"
  shift 2
  local names=("$@")
  [ ${#names[@]} -eq 0 ] && return 0
  local re
  re="$(printf '%s|' "${names[@]}")"
  re="(^|[[:space:](])(${re%|})([[:space:])]|$)"
  local hits
  hits="$(link_statements "$dir" | grep -E "$re" || true)"
  [ -z "$hits" ] && return 0
  while IFS= read -r l; do
    echo "check_layering: ${l%%:*}:$(cut -d: -f2 <<<"$l"): $what: $(grep -oE "$re" <<<"${l#*:*:}" | tr -d ' ()' | sort -u | tr '\n' ' ')"
  done <<<"$hits"
  failed=1
}

mapfile -t ui_targets < <(targets_of ui)
mapfile -t app_targets < <(targets_of app)
gl_libs=(PkgConfig::TB_GLFW PkgConfig::TB_EGL PkgConfig::TB_OPENGL glfw OpenGL::GL OpenGL::EGL OpenGL::OpenGL)
check_links engine "an engine target links a ui/, app/ or GL target" "${ui_targets[@]}" "${app_targets[@]}" "${gl_libs[@]}"
check_links ui "a ui target links an app target" "${app_targets[@]}"

if [ "$failed" -ne 0 ]; then
  echo "check_layering: FAILED (dependencies must point one way: app -> ui -> engine)" >&2
  exit 1
fi
echo "check_layering: ok (${#engine_files[@]} engine files, ${#our_headers[@]} headers, ${#ui_files[@]} ui files)"
