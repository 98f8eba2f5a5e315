"""What the Python tests share: the teachbench executable (the CLI twin every
result is compared with), the source tree's assets, and small helpers."""

import json
import os
import subprocess
import sys

import pytest

SOURCE_DIR = os.environ.get("TB_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
ASSETS = os.path.join(SOURCE_DIR, "assets")
EXE = os.environ.get("TB_TEACHBENCH_EXE", os.path.join(SOURCE_DIR, "build", "app", "teachbench"))


class CliResult:
    def __init__(self, proc):
        self.returncode = proc.returncode
        self.out = proc.stdout
        self.err = proc.stderr

    def json(self):
        return json.loads(self.out)

    def error_line(self):
        """The one-line message after 'teachbench: error: '."""
        lines = [l for l in self.err.splitlines() if l.startswith("teachbench: error: ")]
        assert lines, "no error line in: " + self.err
        return lines[-1][len("teachbench: error: "):]


def run_cli(*args, check=True, cwd=None):
    proc = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if check and proc.returncode != 0:
        raise AssertionError(f"teachbench {' '.join(map(str, args))} exited {proc.returncode}: {proc.stderr}")
    return CliResult(proc)


def run_python(code, *, env=None, timeout=300):
    """Runs `code` in a fresh /usr/bin/python3 (the package's interpreter)."""
    e = dict(os.environ)
    if env:
        e.update(env)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=e, timeout=timeout)


@pytest.fixture
def cli():
    return run_cli


def asset(*parts):
    return os.path.join(ASSETS, *parts)


def without(d, *keys):
    """d without `keys` (the wall-clock figures two runs never share)."""
    return {k: v for k, v in d.items() if k not in keys}
