"""teachbench.Dmp against `teachbench dmp learn` and `dmp rollout`."""

import numpy as np
import pytest

import teachbench as tb
from conftest import asset, run_cli


def load_csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return header, data


def csv_text(header, table):
    """What WriteCsvAtomic(path, header, table, 12) writes (%.12g)."""
    return ",".join(header) + "\n" + "".join(",".join("%.12g" % v for v in row) + "\n" for row in table)


@pytest.fixture
def demo3(tmp_path):
    """A 3-D demonstration CSV: a smooth reach with a bump."""
    t = np.linspace(0, 1.5, 76)
    s = 10 * (t / 1.5) ** 3 - 15 * (t / 1.5) ** 4 + 6 * (t / 1.5) ** 5
    y = np.stack([0.3 + 0.2 * s, -0.1 + 0.05 * np.sin(np.pi * s), 0.5 - 0.1 * s ** 2], axis=1)
    path = tmp_path / "demo.csv"
    path.write_text("t,x,y,z\n" + "".join("%.17g,%.17g,%.17g,%.17g\n" % (a, *b) for a, b in zip(t, y)))
    return path


def test_learn_writes_the_file_dmp_learn_writes(demo3, tmp_path):
    header, data = load_csv(demo3)
    d = tb.Dmp.learn(data[:, 0], data[:, 1:], bases=50, columns=header[1:])
    d.save(tmp_path / "py.json")
    run_cli("dmp", "learn", demo3, "--bases", 50, "--out", tmp_path / "cli.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    assert d.columns == ["x", "y", "z"] and d.dims == 3 and not d.is_pose
    assert d.tau == pytest.approx(1.5)
    np.testing.assert_array_equal(d.start, data[0, 1:])
    np.testing.assert_array_equal(d.goal, data[-1, 1:])


def test_every_learning_option_reaches_the_engine(demo3, tmp_path):
    header, data = load_csv(demo3)
    opts = dict(bases=12, K=250.0, D=20.0, width=1.5, forcing="gaussian", integrator="semi_implicit")
    tb.Dmp.learn(data[:, 0], data[:, 1:], columns=header[1:], **opts).save(tmp_path / "py.json")
    run_cli("dmp", "learn", demo3, "--out", tmp_path / "cli.json", "--bases", 12, "--K", 250, "--D", 20,
            "--width", 1.5, "--integrator", "semi_implicit")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    tb.Dmp.learn(data[:, 0], data[:, 1:], columns=header[1:], forcing="ros").save(tmp_path / "ros.json")
    run_cli("dmp", "learn", demo3, "--out", tmp_path / "cli_ros.json", "--forcing", "ros")
    assert (tmp_path / "ros.json").read_bytes() == (tmp_path / "cli_ros.json").read_bytes()


def test_rollout_rows_are_dmp_rollouts_csv(demo3, tmp_path):
    header, data = load_csv(demo3)
    d = tb.Dmp.learn(data[:, 0], data[:, 1:], bases=50, columns=header[1:])
    d.save(tmp_path / "d.json")
    goal = [0.55, 0.0, 0.3]
    traj = d.rollout(dt=0.001, tau=3.0, goal=goal)
    assert traj.shape == (3001, 4) and traj.dtype == np.float64
    assert traj[0, 0] == 0 and traj[-1, 0] == pytest.approx(3.0)
    run_cli("dmp", "rollout", tmp_path / "d.json", "--dt", 0.001, "--tau", 3, "--goal", "0.55,0,0.3",
            "--out", tmp_path / "r.csv")
    assert csv_text(["t"] + header[1:], traj) == (tmp_path / "r.csv").read_text()
    # and the defaults: the demo's sample period and duration
    run_cli("dmp", "rollout", tmp_path / "d.json", "--out", tmp_path / "r0.csv")
    assert csv_text(["t"] + header[1:], d.rollout()) == (tmp_path / "r0.csv").read_text()
    # the DMP settles at its goal (the transformation system's fixed point, once the forcing has decayed)
    np.testing.assert_allclose(d.rollout(dt=0.001, tau=3.0, goal=goal, duration=12.0)[-1, 1:], goal, atol=1e-6)


def test_a_pose_dmp_from_the_bundled_wipe(tmp_path):
    path = asset("demos", "bed_bathing_wipe.csv")
    header, data = load_csv(path)
    d = tb.Dmp.learn(data[:, 0], data[:, 1:], columns=header[1:], bases=20)
    assert d.is_pose and d.dims == 7
    d.save(tmp_path / "py.json")
    run_cli("dmp", "learn", path, "--bases", 20, "--out", tmp_path / "cli.json")
    assert (tmp_path / "py.json").read_bytes() == (tmp_path / "cli.json").read_bytes()
    loaded = tb.Dmp.load(tmp_path / "cli.json")
    start = ",".join("%.17g" % v for v in data[0, 1:])
    run_cli("dmp", "rollout", tmp_path / "cli.json", "--tau", 2, "--start", start, "--out", tmp_path / "r.csv")
    assert csv_text(header, loaded.rollout(tau=2, start=data[0, 1:])) == (tmp_path / "r.csv").read_text()


def test_bad_options_raise_the_clis_message(demo3, tmp_path):
    header, data = load_csv(demo3)
    t, y = data[:, 0], data[:, 1:]
    for kwargs, flags in [
        (dict(bases=0), ["--bases", 0]),
        (dict(K=-1.0), ["--K", -1]),
        (dict(K=1e7), ["--K", 1e7]),
        (dict(forcing="spline"), ["--forcing", "spline"]),
        (dict(integrator="rk4"), ["--integrator", "rk4"]),
        (dict(width=500.0), ["--width", 500]),
    ]:
        with pytest.raises(tb.Error) as e:
            tb.Dmp.learn(t, y, columns=header[1:], **kwargs)
        assert str(e.value) == run_cli("dmp", "learn", demo3, "--out", tmp_path / "x.json", *flags,
                                       check=False).error_line()
    d = tb.Dmp.learn(t, y, columns=header[1:])
    d.save(tmp_path / "d.json")
    for kwargs, flags in [
        (dict(tau=-2.0), ["--tau", -2]),
        (dict(tau=1e9), ["--tau", 1e9]),
        (dict(dt=1e-9), ["--dt", 1e-9]),
        (dict(goal=[1, 2]), ["--goal", "1,2"]),
    ]:
        with pytest.raises(tb.Error) as e:
            d.rollout(**kwargs)
        cli = run_cli("dmp", "rollout", tmp_path / "d.json", "--out", tmp_path / "r.csv", *flags, check=False)
        if "goal" in kwargs:  # the array's message says shape, the text's counts commas
            assert str(e.value).startswith("--goal: expected 3 numbers (x,y,z), got") and \
                cli.error_line().startswith("--goal: expected 3 comma-separated numbers (x,y,z), got 2")
        else:
            assert str(e.value) == cli.error_line()
    with pytest.raises(tb.Error, match="exists; choose another --out or add --overwrite"):
        d.save(tmp_path / "d.json")
    d.save(tmp_path / "d.json", overwrite=True)


def test_bad_data_raises_not_crashes(tmp_path):
    t = np.linspace(0, 1, 20)
    y = np.sin(t)[:, None]
    with pytest.raises(tb.Error, match=r"Dmp.learn: y: row 3, column 0 is not a finite number"):
        y2 = y.copy()
        y2[3] = np.nan
        tb.Dmp.learn(t, y2)
    with pytest.raises(tb.Error, match=r"Dmp.learn: row 5, column 1 \('t'\): times must increase strictly"):
        t2 = t.copy()
        t2[5] = t2[4]
        tb.Dmp.learn(t2, y)
    with pytest.raises(tb.Error, match="y: has 19 rows but t has 20 samples"):
        tb.Dmp.learn(t, y[1:])
    with pytest.raises(tb.Error, match="need at least 2 data rows, got 1"):
        tb.Dmp.learn(t[:1], y[:1])
    with pytest.raises(tb.Error, match="expected numbers, got dtype"):
        tb.Dmp.learn(t, np.array([["a"]] * 20))
    with pytest.raises(tb.Error, match="expected a 2-D array"):
        tb.Dmp.learn(t, np.zeros((20, 2, 2)))
    with pytest.raises(tb.Error, match="the learned DMP is not finite"):
        tb.Dmp.learn(t, (np.arange(20)[:, None] % 2) * 1e306)  # a zig-zag of 1e306: accelerations overflow
    (tmp_path / "broken.json").write_text('{"format": "teachbench-dmp", "version": 99}')
    with pytest.raises(tb.Error) as e:
        tb.Dmp.load(tmp_path / "broken.json")
    assert str(e.value) == run_cli("dmp", "rollout", tmp_path / "broken.json", "--out", tmp_path / "r.csv",
                                   check=False).error_line()
