"""teachbench.Recording against the recording's CSV export (`teachbench export
--format csv`, whose numbers read back bit for bit) and meta.json."""

import csv
import json
import os

import numpy as np
import pytest

import teachbench as tb
from conftest import ASSETS, run_cli


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    root = tmp_path_factory.mktemp("rec")
    script = {
        "version": 1, "scene": "bed_bathing", "seed": 0, "duration_s": 2.0, "timestep": 0.001,
        "driver": {"type": "joint_trajectory", "robot": "sawyer",
                   "csv": os.path.join(ASSETS, "trajectories", "sawyer_wave.csv"),
                   "sample_period_ms": 22, "interpolate": False},
        "record": ["time", "joint_positions", "joint_velocities", "joint_targets", "tracking_error",
                   "link_poses", "contact_forces", "markers"],
        "links": ["sawyer/right_hand", "sawyer/tool_cloth"],
        "record_every_steps": 5,
    }
    (root / "s.json").write_text(json.dumps(script))
    run_cli("replay", root / "s.json", "--out", root / "out", "-q")
    run_dir = root / "out" / "s-0"
    run_cli("export", run_dir, "--format", "csv", "--out", root / "csv")
    return run_dir, root / "csv"


def read_export(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]]).reshape(len(rows) - 1, len(rows[0]))


def test_streams_equal_the_csv_export_bit_for_bit(recording):
    run_dir, exported = recording
    rec = tb.Recording(run_dir)
    assert rec.complete and not rec.truncated
    assert "joint_positions.sawyer" in rec.streams and "time" in rec.streams
    for name in rec.streams:
        header, table = read_export(exported / (name + ".csv"))
        t, values = rec.stream(name)
        assert t.dtype == np.float64 and values.dtype == np.float64
        assert values.shape == (len(table), len(header) - 1)
        np.testing.assert_array_equal(t, table[:, 0])
        np.testing.assert_array_equal(values, table[:, 1:])
        assert [c.split(" [")[0] for c in header[1:]] == rec.columns(name)
    t, q = rec.stream("joint_positions.sawyer")
    assert q.shape[1] == 7 and rec.units("joint_positions.sawyer") == ["rad"] * 7
    assert np.all(np.diff(t) > 0)


def test_meta_and_markers(recording):
    run_dir, exported = recording
    rec = tb.Recording(run_dir)
    assert rec.meta == json.load(open(run_dir / "meta.json"))
    with open(exported / "markers.csv") as f:
        rows = list(csv.reader(f))[1:]
    assert [(m["t"], m["text"]) for m in rec.markers] == [(float(r[0]), r[1]) for r in rows]
    info = rec.info("time")
    assert info["kind"] == "time" and info["rows"] == len(rec.stream("time")[0])


def test_streams_view_the_loaded_data(recording):
    rec = tb.Recording(recording[0])
    _, a = rec.stream("joint_positions.sawyer")
    _, b = rec.stream("joint_positions.sawyer")
    assert np.shares_memory(a, b)  # no copy per call
    assert not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0


def test_a_closed_recording_raises_and_its_arrays_live_on(recording):
    rec = tb.Recording(recording[0])
    t, q = rec.stream("joint_positions.sawyer")
    first = q.copy()
    rec.close()
    assert rec.closed
    with pytest.raises(tb.Error, match="the recording is closed"):
        rec.stream("joint_positions.sawyer")
    with pytest.raises(tb.Error, match="the recording is closed"):
        rec.streams
    np.testing.assert_array_equal(q, first)  # the views keep their data
    with tb.Recording(recording[0]) as r:
        assert r.streams
    assert r.closed


def test_pandas(recording):
    rec = tb.Recording(recording[0])
    df = rec.dataframe("joint_positions.sawyer")
    t, q = rec.stream("joint_positions.sawyer")
    assert list(df.columns) == rec.columns("joint_positions.sawyer")
    np.testing.assert_array_equal(df.index.values, t)
    np.testing.assert_array_equal(df.values, q)


def test_unknown_stream_broken_and_cut_recordings(recording, tmp_path):
    rec = tb.Recording(recording[0])
    with pytest.raises(tb.Error, match=r"no stream 'force' \(streams: time"):
        rec.stream("force")
    with pytest.raises(tb.Error):
        tb.Recording(tmp_path / "nowhere")
    # a killed writer's last row cut short: dropped and reported
    import shutil
    cut = tmp_path / "cut"
    shutil.copytree(recording[0], cut)
    binf = cut / "joint_positions.sawyer.bin"
    size = os.path.getsize(binf)
    with open(binf, "r+b") as f:
        f.truncate(size - 13)
    r = tb.Recording(cut)
    assert r.truncated and "joint_positions.sawyer.bin" in r.truncation_message
    assert len(r.stream("joint_positions.sawyer")[1]) == len(rec.stream("joint_positions.sawyer")[1]) - 1
    (cut / "meta.json").write_text('{"format": "teachbench-recording", "version": 99}')
    with pytest.raises(tb.Error) as e:
        tb.Recording(cut)
    assert str(e.value) == run_cli("export", cut, "--format", "json", "--out", tmp_path / "x.json",
                                   check=False).error_line()
