"""teachbench.bed_bathing against `teachbench dmp run`."""

import os

import pytest

import teachbench as tb
from conftest import asset, run_cli, run_python, without


def files_under(root):
    out = {}
    for base, _, files in os.walk(root):
        for f in files:
            p = os.path.join(base, f)
            out[os.path.relpath(p, root)] = p
    return out


# ---- bed bathing -------------------------------------------------------------

def test_run_is_dmp_run_json():
    res = tb.bed_bathing.run(tau=1.5, arm="straight", physics="preview")
    cli = run_cli("dmp", "run", "--tau", 1.5, "--arm", "straight", "--physics", "preview", "--json").json()
    assert without(res, "wall_time_s") == without(cli, "wall_time_s")
    assert res["physics"] == "preview" and len(res["motions"]) == 4


def test_full_physics_and_options_are_dmp_runs(tmp_path):
    res = tb.bed_bathing.run(tau=2, physics="full", zones=asset("zones", "elbow_10cm.json"), force_limit=8,
                             bases=6, out=tmp_path / "py")
    cli = run_cli("dmp", "run", "--tau", 2, "--zones", asset("zones", "elbow_10cm.json"), "--force-limit", 8,
                  "--bases", 6, "--out", tmp_path / "cli", "--json").json()
    assert without(res, "wall_time_s") == without(cli, "wall_time_s")
    # the recordings' streams hold the same bytes
    py, cl = files_under(tmp_path / "py"), files_under(tmp_path / "cli")
    streams = [f for f in py if f.endswith(".bin")]
    assert streams and sorted(py) == sorted(cl)
    for f in streams:
        assert open(py[f], "rb").read() == open(cl[f], "rb").read(), f


def test_bad_options_are_the_clis_messages(tmp_path):
    for kwargs, flags in [
        (dict(tau=-1), ["--tau", -1]),
        (dict(arm="bent"), ["--arm", "bent"]),
        (dict(physics="fast"), ["--physics", "fast"]),
        (dict(zones=tmp_path / "none.json"), ["--zones", tmp_path / "none.json"]),
        (dict(forcing="spline"), ["--forcing", "spline"]),
        (dict(session=tmp_path / "s.json", tau=3), ["--session", tmp_path / "s.json", "--tau", 3]),
    ]:
        with pytest.raises(tb.Error) as e:
            tb.bed_bathing.run(**kwargs)
        assert str(e.value) == run_cli("dmp", "run", *flags, check=False).error_line(), kwargs
    for bad in (float("nan"), float("inf"), 1e308):
        with pytest.raises(tb.Error):
            tb.bed_bathing.run(tau=bad)
    os.makedirs(tmp_path / "taken")
    (tmp_path / "taken" / "meta.json").write_text("{}")
    with pytest.raises(tb.Error) as e:
        tb.bed_bathing.run(out=tmp_path / "taken")
    assert str(e.value) == run_cli("dmp", "run", "--out", tmp_path / "taken", check=False).error_line()


def test_ctrl_c_stops_a_run_and_leaves_no_recording(tmp_path):
    out = tmp_path / "run"
    p = run_python(
        "import os, signal, teachbench as tb\n"
        "seen = []\n"
        "def progress(f):\n"
        "    seen.append(f)\n"
        "    if len(seen) == 3: os.kill(os.getpid(), signal.SIGINT)\n"
        "try:\n"
        f"    tb.bed_bathing.run(tau=3, out={str(out)!r}, progress=progress)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted at', seen[-1])\n")
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("interrupted at"), p.stdout
    assert float(p.stdout.split()[2]) < 0.5
    # nothing that looks like a run: no folder, no temporary one
    assert not os.path.exists(out)
    assert [f for f in os.listdir(tmp_path)] == []
