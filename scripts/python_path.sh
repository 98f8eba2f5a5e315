#!/usr/bin/env bash
# Makes `import teachbench` work without PYTHONPATH: writes teachbench.pth, a
# line naming the package's folder (build/python, or $1), into the user
# site-packages of the python3 the package is built for (Debian's
# /usr/bin/python3; TB_PYTHON3 says another). Python adds the folders such a
# file names to sys.path at start-up (a folder that does not exist yet, before
# the first build, is skipped). Idempotent; scripts/setup.sh runs it.
# PYTHONUSERBASE moves the user site (the tests write into a temporary one).
set -euo pipefail
cd "$(dirname "$0")/.."
PY="${TB_PYTHON3:-/usr/bin/python3}"
if ! [ -x "$PY" ]; then
  echo "python_path: $PY not found; skipping the teachbench.pth"
  exit 0
fi
DIR="$(realpath -m "${1:-build/python}")"
SITE="$("$PY" -c 'import site; print(site.getusersitepackages())')"
mkdir -p "$SITE"
printf '%s\n' "$DIR" >"$SITE/teachbench.pth.tmp-$$"
mv "$SITE/teachbench.pth.tmp-$$" "$SITE/teachbench.pth"
echo "python_path: $SITE/teachbench.pth -> $DIR"
