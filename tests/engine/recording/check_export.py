#!/usr/bin/python3
"""Independent check of teachbench recording exports (CSV, HDF5, JSON).

Run by export_test.cc. Recomputes the analytic recording described there
(demo k has n_k samples at 100 Hz, t_i = i * 0.01, q_j = sin(t + 0.5 j + k),
qd_j = cos(...), q_target_j = sin(t + 0.1 + 0.5 j + k), reward = exp(-t),
contact at 50 Hz with row m = (0.02 m, m, 2m, -m), slow at 25 Hz with row m = m)
with numpy and compares it with what h5py, pandas and json read back.
Exit code 0 when everything matches, 1 with a message otherwise.
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np
import pandas as pd

RTOL = 1e-14
ATOL = 1e-15
MARKERS = [(0.5, 'start, "quoted"'), (1.0, "line\nbreak \u00fc")]


def fail(msg):
    print("check_export.py: " + msg, file=sys.stderr)
    sys.exit(1)


def expect(cond, msg):
    if not cond:
        fail(msg)


def expect_close(actual, expected, what):
    actual = np.asarray(actual)
    expected = np.asarray(expected)
    expect(actual.shape == expected.shape, f"{what}: shape {actual.shape}, expected {expected.shape}")
    expect(np.allclose(actual, expected, rtol=RTOL, atol=ATOL),
           f"{what}: values differ, max error {np.max(np.abs(actual - expected))}")


def analytic(k, n):
    t = np.arange(n) * 0.01
    j = np.arange(3) * 0.5
    s = {
        "time": t[:, None],
        "q": np.sin(t[:, None] + j[None, :] + k),
        "qd": np.cos(t[:, None] + j[None, :] + k),
    }
    if k == 0:
        s["q_target"] = np.sin(t[:, None] + 0.1 + j[None, :] + k)
        s["reward"] = np.exp(-t)[:, None]
    m = np.arange((n + 1) // 2, dtype=float)
    s["contact"] = np.stack([m * 0.02, m, 2 * m, -m], axis=1)
    s["slow"] = np.arange((n + 3) // 4, dtype=float)[:, None]
    return s


HEADERS = {
    "time": ["t [s]"],
    "q": ["q0 [rad]", "q1 [rad]", "q2 [rad]"],
    "qd": ["q0 [rad/s]", "q1 [rad/s]", "q2 [rad/s]"],
    "q_target": ["q0 [rad]", "q1 [rad]", "q2 [rad]"],
    "reward": ["reward"],
    "contact": ["t [s]", "fx [N]", "fy [N]", "fz [N]"],
    "slow": ["count"],
}


# CSV files of streams that do not start with their own time get a leading
# "t [s]" column: row m of a stream at rate r [Hz] is at m / r s (all streams
# start at t = 0).
CSV_RATE_HZ = {"q": 100.0, "qd": 100.0, "q_target": 100.0, "reward": 100.0, "slow": 25.0}


def csv_expected(name, values):
    if name not in CSV_RATE_HZ:
        return HEADERS[name], values
    t = np.arange(values.shape[0]) / CSV_RATE_HZ[name]
    return ["t [s]"] + HEADERS[name], np.hstack([t[:, None], values])


def check_csv_plots(folder):
    """Every CSV file starts with the time, so pandas.read_csv(f).plot(x=0), which
    takes column 0 as x, plots against it (matplotlib itself is not needed here)."""
    for name in sorted(os.listdir(folder)):
        if not name.endswith(".csv"):
            continue
        df = pd.read_csv(os.path.join(folder, name))
        expect(df.columns[0] == "t [s]", f"{folder}/{name}: first column {df.columns[0]!r}, not 't [s]'")
        t = df.iloc[:, 0].to_numpy()
        expect(np.all(np.isfinite(t)) and np.all(np.diff(t) > 0), f"{folder}/{name}: times do not rise")


def check_csv_folder(folder, k, n):
    want = analytic(k, n)
    files = sorted(os.listdir(folder))
    expected_files = sorted([name + ".csv" for name in want] + ["markers.csv", "meta.json"])
    expect(files == expected_files, f"{folder}: files {files}, expected {expected_files}")
    for name, values in want.items():
        df = pd.read_csv(os.path.join(folder, name + ".csv"), float_precision="round_trip")
        header, values = csv_expected(name, values)
        expect(list(df.columns) == header, f"{name}.csv header {list(df.columns)}")
        expect_close(df.to_numpy(), values, f"{folder}/{name}.csv")
    check_csv_plots(folder)
    t = pd.read_csv(os.path.join(folder, "time.csv"), float_precision="round_trip").to_numpy()[:, 0]
    expect(np.array_equal(t, np.arange(n) * 0.01), "time.csv is not bitwise i * 0.01")
    tq = pd.read_csv(os.path.join(folder, "q.csv"), float_precision="round_trip").to_numpy()[:, 0]
    expect(np.array_equal(tq, t), "q.csv's t [s] is not bitwise time.csv's t")
    mk = pd.read_csv(os.path.join(folder, "markers.csv"), float_precision="round_trip")
    expect(list(mk.columns) == ["t [s]", "text"], f"markers.csv header {list(mk.columns)}")
    expect(list(zip(mk["t [s]"], mk["text"])) == MARKERS, f"markers.csv rows {mk.values.tolist()}")
    with open(os.path.join(folder, "meta.json")) as f:
        meta = json.load(f)
    expect(meta["format"] == "teachbench-recording" and meta["version"] == 1, "meta.json format")
    expect(meta["seed"] == 7 + k and meta["complete"] is True, "meta.json seed/complete")


def check_hdf5(path, sizes):
    with h5py.File(path, "r") as f:
        expect(f.attrs["format"] == "teachbench-hdf5" and f.attrs["version"] == 1, "root attrs")
        data = f["data"]
        expect(int(data.attrs["total"]) == sum(sizes), f"data total {data.attrs['total']}")
        env = json.loads(data.attrs["env_args"])
        expect(env["env_name"] == "analytic_scene" and env["type"] == "teachbench", f"env_args {env}")
        kw = env["env_kwargs"]
        expect(kw["rates_hz"] == {"physics": 1000.0, "record": 100.0}, f"env_kwargs rates {kw}")
        expect(kw["stream_rates_hz"]["contact"] == 50.0, "env_kwargs stream_rates_hz")
        expect(sorted(data.keys()) == [f"demo_{k}" for k in range(len(sizes))], f"demos {list(data)}")
        for k, n in enumerate(sizes):
            d = data[f"demo_{k}"]
            want = analytic(k, n)
            name = f"demo_{k}"
            expect(int(d.attrs["num_samples"]) == n, f"{name} num_samples {d.attrs['num_samples']}")
            expect(list(d.attrs["states_columns"]) ==
                   [f"q/q{j}" for j in range(3)] + [f"qd/q{j}" for j in range(3)],
                   f"{name} states_columns {d.attrs['states_columns']}")
            expect(d["states"].dtype == np.float64, "states dtype")
            expect_close(d["states"][()], np.hstack([want["q"], want["qd"]]), f"{name}/states")
            if k == 0:
                expect_close(d["actions"][()], want["q_target"], f"{name}/actions")
                expect_close(d["rewards"][()], want["reward"][:, 0], f"{name}/rewards")
            else:
                expect_close(d["actions"][()], np.zeros((n, 3)), f"{name}/actions (zeros)")
                expect_close(d["rewards"][()], np.zeros(n), f"{name}/rewards (zeros)")
            dones = d["dones"][()]
            expect(dones.dtype == np.int64 and dones.shape == (n,), f"{name}/dones {dones.dtype}")
            expect(dones[-1] == 1 and dones[:-1].sum() == 0, f"{name}/dones values")
            obs = d["obs"]
            expect(sorted(obs.keys()) == sorted(want.keys()), f"{name}/obs keys {list(obs)}")
            idx = np.arange(n)
            aligned = dict(want)
            aligned["contact"] = want["contact"][idx // 2]  # nearest previous time
            aligned["slow"] = want["slow"][idx // 4]  # 25 Hz onto 100 Hz
            for key, values in aligned.items():
                expect_close(obs[key][()], values, f"{name}/obs/{key}")
                cols = [h.split(" [")[0] for h in HEADERS[key]]
                expect(list(obs[key].attrs["columns"]) == cols, f"{name}/obs/{key} columns")
                expect(len(obs[key].attrs["units"]) == len(cols), f"{name}/obs/{key} units")
            expect(list(obs["q"].attrs["units"]) == ["rad"] * 3, "obs/q units")
            expect(obs["contact"].attrs["kind"] == "contact_forces", "obs/contact kind")
            mt = d["markers/t"][()]
            mtext = [x.decode() if isinstance(x, bytes) else x for x in d["markers/text"][()]]
            expect(list(zip(mt.tolist(), mtext)) == MARKERS, f"{name}/markers {mt} {mtext}")


def check_json(path, hdf5_path, sizes):
    with open(path) as f:
        j = json.load(f)
    expect(j["format"] == "teachbench-export-json" and j["version"] == 1, "json format/version")
    expect(len(j["recordings"]) == len(sizes), "json recordings count")
    with h5py.File(hdf5_path, "r") as h:
        for k, (rec, n) in enumerate(zip(j["recordings"], sizes)):
            want = analytic(k, n)
            expect(rec["complete"] is True and rec["truncated"] is False, "json complete flags")
            expect(rec["meta"]["scene"] == "analytic_scene", "json meta scene")
            names = [s["name"] for s in rec["streams"]]
            expect(sorted(names) == sorted(want.keys()), f"json streams {names}")
            for s in rec["streams"]:
                arr = np.array(s["data"], dtype=float)
                expect_close(arr, want[s["name"]], f"json recordings[{k}].{s['name']}")
                expect(len(s["columns"]) == arr.shape[1] == len(s["units"]), "json columns/units")
                if s["rate_hz"] == 100.0:
                    # same-rate streams are not resampled: JSON and HDF5 hold identical bits
                    expect(np.array_equal(arr, h[f"data/demo_{k}/obs/{s['name']}"][()]),
                           f"json vs hdf5 {s['name']}")
            expect([(m["t"], m["text"]) for m in rec["markers"]] == MARKERS, "json markers")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--csv", required=True)
    p.add_argument("--csv-multi", required=True)
    p.add_argument("--hdf5", required=True)
    p.add_argument("--json", required=True)
    p.add_argument("--n0", type=int, required=True)
    p.add_argument("--n1", type=int, required=True)
    a = p.parse_args()
    sizes = [a.n0, a.n1]
    check_csv_folder(a.csv, 0, a.n0)
    expect(sorted(os.listdir(a.csv_multi)) == ["rec_a", "rec_b"], f"csv-multi {os.listdir(a.csv_multi)}")
    check_csv_folder(os.path.join(a.csv_multi, "rec_a"), 0, a.n0)
    check_csv_folder(os.path.join(a.csv_multi, "rec_b"), 1, a.n1)
    check_hdf5(a.hdf5, sizes)
    check_json(a.json, a.hdf5, sizes)
    print("check_export.py: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
