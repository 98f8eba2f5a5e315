"""teachbench.ami against `teachbench ami fit|dtw|adapt --json`."""

import os

import numpy as np
import pytest

import teachbench as tb
from conftest import asset, run_cli, run_python

DEFAULT = asset("ami", "default_hammering.csv")
PERSON = asset("ami", "fast_01.csv")


def load(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    return header, data


def test_fit_a_file_and_an_array_are_ami_fit():
    cli = run_cli("ami", "fit", DEFAULT, "--json").json()
    assert tb.ami.fit(DEFAULT) == cli
    header, data = load(DEFAULT)
    assert tb.ami.fit(data[:, 1:], joints=header[1:], t=data[:, 0]) == cli
    assert tb.ami.fit(data[:, 1:], joints=header[1:]) == cli  # 22 ms samples by default
    elbow = run_cli("ami", "fit", DEFAULT, "--joint", "elbow_theta", "--harmonics", 3, "--json").json()
    assert tb.ami.fit(DEFAULT, joint="elbow_theta", harmonics=3) == elbow
    one = tb.ami.fit(data[:, 3])  # one column: the joint is "q"
    assert one["joint"] == "q" and one["samples"] == len(data)


def test_fit_recovers_a_known_series():
    # F(i) = 0.4 + 0.3 cos(w i) - 0.1 sin(2 w i): the fit finds w and the coefficients
    w = 2 * np.pi / 60
    i = np.arange(600)
    res = tb.ami.fit(0.4 + 0.3 * np.cos(w * i) - 0.1 * np.sin(2 * w * i), harmonics=2)
    assert res["w"] == pytest.approx(w, rel=1e-6)
    assert res["a0"] == pytest.approx(0.4, abs=1e-6)
    np.testing.assert_allclose(res["a"], [0.3, 0.0], atol=1e-6)
    np.testing.assert_allclose(res["b"], [0.0, -0.1], atol=1e-6)


def test_dtw_files_and_arrays(tmp_path):
    ha, a = load(DEFAULT)
    hb, b = load(PERSON)
    cli = run_cli("ami", "dtw", DEFAULT, PERSON, "--column", "elbow_gamma", "--json").json()
    assert tb.ami.dtw(DEFAULT, PERSON, column="elbow_gamma") == cli
    col = ha.index("elbow_gamma")
    assert tb.ami.dtw(a[:, col], b[:, col]) == cli
    sq = run_cli("ami", "dtw", DEFAULT, PERSON, "--column", "elbow_gamma", "--cost", "squared", "--window", 20,
                 "--json").json()
    assert tb.ami.dtw(a[:, col], b[:, col], cost="squared", window=20) == sq
    # by hand: two sequences one sample apart in time cost the one step in between
    assert tb.ami.dtw([0, 0, 1, 1], [0, 1, 1, 1])["cost"] == 0
    assert tb.ami.dtw([0.0, 2.0], [0.0, 2.5])["cost"] == pytest.approx(0.5)
    with pytest.raises(tb.Error) as e:
        tb.ami.dtw(DEFAULT, PERSON, cost="cubic")
    assert str(e.value) == run_cli("ami", "dtw", DEFAULT, PERSON, "--cost", "cubic", check=False).error_line()
    with pytest.raises(tb.Error, match="not a finite number"):
        tb.ami.dtw([0, np.nan], [0, 1])


def test_adapt_fast_files_and_arrays_are_ami_adapt(tmp_path):
    cli = run_cli("ami", "adapt", "--default", DEFAULT, "--person", PERSON, "--method", "fast", "--json").json()
    assert tb.ami.adapt(DEFAULT, PERSON, method="fast") == cli
    hd, d = load(DEFAULT)
    hp, p = load(PERSON)
    j = cli["joint"]
    arr = tb.ami.adapt(d[:, hd.index(j)], p[:, hp.index(j)], method="fast")
    assert {k: arr[k] for k in ("alpha", "w", "episodic_reward", "dtw_default", "dtw_adapted")} == \
        {k: cli[k] for k in ("alpha", "w", "episodic_reward", "dtw_default", "dtw_adapted")}
    res = tb.ami.adapt(DEFAULT, PERSON, out=tmp_path / "a")
    assert sorted(os.listdir(tmp_path / "a")) == ["adapted.csv", "adapted.json", "result.json"]
    assert res["out"] == str(tmp_path / "a")


def test_adapt_ddpg_is_ami_adapt_ddpg():
    cli = run_cli("ami", "adapt", "--default", DEFAULT, "--person", PERSON, "--method", "ddpg", "--episodes", 6,
                  "--seed", 3, "--json").json()
    seen = []
    res = tb.ami.adapt(DEFAULT, PERSON, method="ddpg", episodes=6, seed=3, progress=seen.append)
    assert res == cli
    assert seen[-1] == 1.0


@pytest.mark.parametrize("with_progress", [False, True])
def test_ctrl_c_stops_ddpg_and_writes_nothing(tmp_path, with_progress):
    # 10^5 episodes (hours): only Ctrl-C ends the call; from another thread while
    # no Python code runs, or from inside the progress callable
    p = run_python(
        "import os, signal, threading, teachbench as tb\n"
        "seen = []\n"
        "def progress(f):\n"
        "    seen.append(f)\n"
        "    if len(seen) == 2: os.kill(os.getpid(), signal.SIGINT)\n"
        f"if not {with_progress}: threading.Timer(2.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        f"    tb.ami.adapt({DEFAULT!r}, {PERSON!r}, method='ddpg', episodes=100000, out={str(tmp_path / 'a')!r},\n"
        f"                 progress=progress if {with_progress} else None)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted')\n", timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "interrupted", p.stdout
    assert not os.path.exists(tmp_path / "a")


def test_bad_input_is_the_clis_message(tmp_path):
    with pytest.raises(tb.Error) as e:
        tb.ami.adapt(DEFAULT, PERSON, method="ppo")
    assert str(e.value) == run_cli("ami", "adapt", "--default", DEFAULT, "--person", PERSON, "--method", "ppo",
                                   check=False).error_line()
    with pytest.raises(tb.Error) as e:
        tb.ami.fit(DEFAULT, joint="knee")
    assert str(e.value) == run_cli("ami", "fit", DEFAULT, "--joint", "knee", check=False).error_line()
    (tmp_path / "deg.csv").write_text("t,q\n0,20\n0.022,100\n0.044,20\n")
    with pytest.raises(tb.Error) as e:
        tb.ami.fit(tmp_path / "deg.csv")
    assert str(e.value) == run_cli("ami", "fit", tmp_path / "deg.csv", check=False).error_line()
    # the same numbers from an array: the same words, a row instead of a line
    with pytest.raises(tb.Error, match=r"ami.fit: row 0, column 2 \('q'\): 20 is not a joint angle in radians"):
        tb.ami.fit(np.array([20.0, 100.0, 20.0]))
    with pytest.raises(tb.Error, match="expected numbers"):
        tb.ami.fit(np.array(["x", "y"]))
    with pytest.raises(tb.Error, match="a recording needs at least 2"):
        tb.ami.fit(np.array([0.1]))
    with pytest.raises(tb.Error, match=r"--w-range: expected 2 numbers"):
        tb.ami.adapt(DEFAULT, PERSON, w_range=(0.1,))
