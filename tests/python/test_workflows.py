"""teachbench.bed_bathing, replay, teachme and skeleton against `teachbench
dmp run`, `replay`, `teachme score` and `skeleton info|calibrate`."""

import json
import os

import numpy as np
import pytest

import teachbench as tb
from conftest import ASSETS, asset, run_cli, run_python, without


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
    # a force limit the wipes reach (10 N peaks without it), so that it shows in the metrics
    res = tb.bed_bathing.run(tau=2, physics="full", force_limit=8, bases=6, out=tmp_path / "py")
    cli = run_cli("dmp", "run", "--tau", 2, "--force-limit", 8, "--bases", 6, "--out", tmp_path / "cli",
                  "--json").json()
    assert without(res, "wall_time_s") == without(cli, "wall_time_s")
    assert res != tb.bed_bathing.run(tau=2, physics="full", bases=6)  # the limit mattered
    zoned = tb.bed_bathing.run(tau=2, physics="preview", zones=asset("zones", "elbow_10cm.json"), arm="straight")
    assert without(zoned, "wall_time_s") == without(run_cli(
        "dmp", "run", "--tau", 2, "--physics", "preview", "--zones", asset("zones", "elbow_10cm.json"), "--arm",
        "straight", "--json").json(), "wall_time_s")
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


@pytest.mark.parametrize("with_progress", [False, True])
def test_ctrl_c_stops_a_run_and_leaves_no_recording(tmp_path, with_progress):
    # Ctrl-C from another thread while the run steps (tau 30: 260 s simulated, seconds of wall time),
    # with no Python code running (no progress=) or from inside the progress callable
    out = tmp_path / "run"
    p = run_python(
        "import os, signal, threading, teachbench as tb\n"
        "seen = []\n"
        "def progress(f):\n"
        "    seen.append(f)\n"
        "    if len(seen) == 3: os.kill(os.getpid(), signal.SIGINT)\n"
        f"if not {with_progress}: threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        f"    tb.bed_bathing.run(tau=30, out={str(out)!r}, progress=progress if {with_progress} else None)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n", timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "interrupted", p.stdout
    # nothing that looks like a run: no folder, no temporary one, no lock
    assert not os.path.exists(out)
    assert [f for f in os.listdir(tmp_path)] == []


# ---- replay ------------------------------------------------------------------

def short_script(tmp_path, name, sweep=None, duration=1.0):
    s = {
        "version": 1, "scene": "bed_bathing", "seed": 0, "duration_s": duration, "timestep": 0.001,
        "driver": {"type": "joint_trajectory", "robot": "sawyer",
                   "csv": os.path.join(ASSETS, "trajectories", "sawyer_wave.csv"),
                   "sample_period_ms": 22, "interpolate": False, "time_scale": 1.0},
        "record": ["time", "joint_positions", "joint_targets", "tracking_error", "contact_forces", "markers"],
        "record_every_steps": 10,
    }
    if sweep:
        s["sweep"] = {"driver.time_scale": sweep}
    path = tmp_path / (name + ".json")
    path.write_text(json.dumps(s))
    return path


RUN_WALL = ("wall_time_s", "real_time_factor", "dir")


def same_runs(a, b):
    assert len(a["runs"]) == len(b["runs"])
    for x, y in zip(a["runs"], b["runs"]):
        assert without(x, *RUN_WALL) == without(y, *RUN_WALL)


def test_replay_returns_its_summary_json_and_equals_the_clis(tmp_path):
    script = short_script(tmp_path, "one")
    res = tb.replay(script, out=tmp_path / "py")
    assert res == json.load(open(tmp_path / "py" / "summary.json"))
    run_cli("replay", script, "--out", tmp_path / "cli", "-q")
    cli = json.load(open(tmp_path / "cli" / "summary.json"))
    same_runs(res, cli)
    assert res["ok"] == 1 and res["runs"][0]["status"] == "ok"


def test_a_sweep_in_two_worker_processes(tmp_path):
    script = short_script(tmp_path, "sweep", sweep=[1.5, 2, 3])
    fractions = []
    res = tb.replay([script], out=tmp_path / "py", jobs=2, progress=fractions.append)
    assert res == json.load(open(tmp_path / "py" / "summary.json"))
    assert res["count"] == 3 and res["ok"] == 3
    assert fractions[-1] == 1.0
    run_cli("replay", script, "--out", tmp_path / "cli", "--jobs", 2, "-q")
    same_runs(res, json.load(open(tmp_path / "cli" / "summary.json")))
    with pytest.raises(tb.Error) as e:
        tb.replay(script, out=tmp_path / "py")
    assert str(e.value) == run_cli("replay", script, "--out", tmp_path / "py", check=False).error_line()
    with pytest.raises(tb.Error, match="--jobs: must be >= 1"):
        tb.replay(script, out=tmp_path / "x", jobs=0)


def test_ctrl_c_stops_a_sweep_and_leaves_only_complete_runs(tmp_path):
    script = short_script(tmp_path, "long", sweep=[1, 2, 3, 4], duration=600.0)  # minutes of wall time
    out = tmp_path / "out"
    p = run_python(
        "import os, signal, threading, teachbench as tb\n"
        "threading.Timer(1.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        f"    tb.replay({str(script)!r}, out={str(out)!r}, jobs=2)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n", timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "interrupted"
    assert not os.path.exists(out / "summary.json")
    for f in os.listdir(out):  # what is left is complete runs only
        assert ".tmp-" not in f, f
        assert os.path.exists(out / f / "summary.json"), f


def test_a_bad_script_is_the_clis_message(tmp_path):
    (tmp_path / "bad.json").write_text('{"version": 1, "scene": "bed_bathing", "driver": {"type": "warp"}}')
    with pytest.raises(tb.Error) as e:
        tb.replay(tmp_path / "bad.json", out=tmp_path / "o")
    assert str(e.value) == run_cli("replay", tmp_path / "bad.json", "--out", tmp_path / "o", check=False).error_line()


# ---- teachme and skeletons -----------------------------------------------------

CLIP = asset("skeletons", "waving_s01.skeleton")


def test_score_is_teachme_score_json():
    q = {"LShoulderPitch": 0.3, "RElbowRoll": 0.8}
    res = tb.teachme.score(CLIP, 30, q)
    cli = run_cli("teachme", "score", "--skeleton", CLIP, "--frame", 30, "--q", json.dumps(q), "--json").json()
    assert res == cli
    # the same from a clip read once, and from the 10 joints as an array
    clip = tb.skeleton.read(CLIP)
    assert tb.teachme.score(clip, 30, q) == cli
    from_array = np.zeros(10)
    from_array[0], from_array[8] = 0.3, 0.8  # LShoulderPitch, RElbowRoll in kNaoArmJointNames order
    assert tb.teachme.score(CLIP, 30, from_array) == cli


def test_score_errors_are_the_clis():
    for frame, q in [(9999, {}), (-1, {}), (30, {"LKnee": 1.0})]:
        with pytest.raises(tb.Error) as e:
            tb.teachme.score(CLIP, frame, q)
        assert str(e.value) == run_cli("teachme", "score", "--skeleton", CLIP, "--frame", frame, "--q",
                                       json.dumps(q), check=False).error_line()
    with pytest.raises(tb.Error, match="LShoulderPitch: element 0 is not a finite number"):
        tb.teachme.score(CLIP, 30, {"LShoulderPitch": float("nan")})
    with pytest.raises(tb.Error, match=r"expected 10 numbers"):
        tb.teachme.score(CLIP, 30, np.zeros(3))


def test_skeleton_read_info_and_calibrated(tmp_path):
    clip = tb.skeleton.read(CLIP)
    info = clip.info()
    assert info == run_cli("skeleton", "info", CLIP, "--json").json()
    f = clip.frames
    assert f.shape == (info["valid_frames"], 25, 3) and len(clip) == info["valid_frames"]
    cal = clip.calibrated()
    assert cal.shape[1:] == (25, 3) and cal.shape[0] == info["valid_frames"] - info["degenerate_calibration_frames"]
    run_cli("skeleton", "calibrate", CLIP, "--out", tmp_path / "cal.csv")
    rows = np.column_stack([clip.calibrated_frame_indices(), cal.reshape(len(cal), 75)])
    lines = (tmp_path / "cal.csv").read_text().splitlines()
    assert lines[1:] == [",".join("%.10g" % v for v in r) for r in rows]
    # the torso is the origin of the NAO frame (TeachMe's calibration): joint 2 at 0
    np.testing.assert_allclose(cal[:, 1, :], 0, atol=1e-12)


def test_a_broken_skeleton_is_the_clis_message(tmp_path):
    (tmp_path / "b.skeleton").write_text("3\n1\n")
    with pytest.raises(tb.Error) as e:
        tb.skeleton.read(tmp_path / "b.skeleton")
    assert str(e.value) == run_cli("skeleton", "info", tmp_path / "b.skeleton", check=False).error_line()


def test_pretrain_is_teachme_pretrain_json(tmp_path):
    # a small pretraining (4000 frames; the paper's is 500000): the same numbers as the command's
    seen = []
    res = tb.teachme.pretrain(tmp_path / "py", frames=4000, eval_frames=0, seed=3, progress=seen.append)
    cli = run_cli("teachme", "pretrain", "--out", tmp_path / "cli", "--frames", 4000, "--eval-frames", 0,
                  "--seed", 3, "--json").json()
    assert without(res, "seconds", "models") == without(cli, "seconds", "models")
    assert seen and max(seen) == 1.0
    assert sorted(os.listdir(tmp_path / "py")) == sorted(os.listdir(tmp_path / "cli"))
    with pytest.raises(tb.Error) as e:
        tb.teachme.pretrain(tmp_path / "py", frames=4000)
    assert str(e.value) == run_cli("teachme", "pretrain", "--out", tmp_path / "py", "--frames", 4000,
                                   check=False).error_line()


def test_ctrl_c_stops_pretraining_and_writes_nothing(tmp_path):
    out = tmp_path / "models"
    p = run_python(
        "import os, signal, threading, teachbench as tb\n"
        "threading.Timer(3.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        f"    tb.teachme.pretrain({str(out)!r}, frames=500000)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n", timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "interrupted", p.stdout
    assert os.listdir(tmp_path) == []
