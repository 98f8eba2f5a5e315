"""The Python API's costs, as ratios against the same work in C++ in the same
process (or against the CLI for the workflow run), and its Ctrl-C latency.

    cmake --build build --target tb_python_bench      # or:
    PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--quick]

Ratios, not times, are the figures to compare between machines; run on a quiet
machine (uptime) and say how loaded it was.
"""

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import threading
import time

import teachbench as tb
from teachbench import _core

EXE = os.environ.get("TB_TEACHBENCH_EXE", os.path.join(os.path.dirname(__file__), "..", "build", "app", "teachbench"))


def best(f, repeats):
    return min(f() for _ in range(repeats))


def step_one_per_call(n, repeats):
    """sim.step(1) called n times from Python against n steps in one C++ loop."""
    def py():
        sim = tb.Simulation("bed_bathing")
        step = sim.step
        t0 = time.perf_counter()
        for _ in range(n):
            step(1)
        return time.perf_counter() - t0

    def cpp():
        return _core._bench_steps_in_cpp(tb.Simulation("bed_bathing"), n)

    p, c = best(py, repeats), best(cpp, repeats)
    return p, c


def step_many(n, repeats):
    """sim.step(n) from Python against n steps in one C++ loop, alternated (a change of
    the machine's load hits both), the fastest of each."""
    ps, cs = [], []
    for _ in range(repeats):
        sim = tb.Simulation("bed_bathing")
        t0 = time.perf_counter()
        sim.step(n)
        ps.append(time.perf_counter() - t0)
        cs.append(_core._bench_steps_in_cpp(tb.Simulation("bed_bathing"), n))
    return min(ps), min(cs), statistics.median(p / c for p, c in zip(ps, cs))


def two_threads(n, repeats):
    """Two simulations stepped one after the other on one thread, then on two threads."""
    ones, twos, cpu = [], [], []
    for _ in range(repeats):
        sims = [tb.Simulation("bed_bathing") for _ in range(2)]
        t0 = time.perf_counter()
        for s in sims:
            s.step(n)
        ones.append(time.perf_counter() - t0)
        sims = [tb.Simulation("bed_bathing") for _ in range(2)]
        th = [threading.Thread(target=s.step, args=(n,)) for s in sims]
        t0, c0 = time.perf_counter(), time.process_time()
        for t in th:
            t.start()
        for t in th:
            t.join()
        twos.append(time.perf_counter() - t0)
        # the process's CPU seconds per wall second: at most 1 while one thread holds the GIL
        cpu.append((time.process_time() - c0) / twos[-1])
    return min(ones), min(twos), max(cpu)


def bed_bathing(repeats, physics):
    py, cli = [], []
    for _ in range(repeats):
        py.append(tb.bed_bathing.run(tau=2, physics=physics)["wall_time_s"])
        out = subprocess.run([EXE, "dmp", "run", "--tau", "2", "--physics", physics, "--json"], capture_output=True,
                             text=True, check=True).stdout
        cli.append(json.loads(out)["wall_time_s"])
    return statistics.median(py), statistics.median(cli)


def interrupt_latency(call, delay):
    """Seconds from SIGINT to the KeyboardInterrupt out of call()."""
    sent = []

    def fire():
        sent.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(delay, fire)
    timer.start()
    try:
        call()
    except KeyboardInterrupt:
        return time.perf_counter() - sent[0]
    finally:
        timer.cancel()
    raise RuntimeError("the call ended before the interrupt")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer repeats (a smoke run)")
    a = ap.parse_args()
    r = 1 if a.quick else 3
    print(f"teachbench {tb.__version__}, python {sys.version.split()[0]}; load average {os.getloadavg()}")

    n = 10_000 if a.quick else 100_000
    p, c = step_one_per_call(n, r)
    print(f"sim.step(1) x {n}: python {p:.3f} s, C++ {c:.3f} s: ratio {p / c:.3f} "
          f"(overhead {(p - c) / n * 1e6:.2f} us per call, a step {c / n * 1e6:.1f} us)")
    p, c, med = step_many(10_000, 10 if a.quick else 40)
    print(f"sim.step(10000): python {p:.4f} s, C++ {c:.4f} s (fastest of each): ratio {p / c:.4f}, "
          f"median of the pairs' ratios {med:.4f}")
    one, two, cpu = two_threads(50_000, r)
    print(f"two simulations x 50000 steps: one thread {one:.3f} s, two threads {two:.3f} s: "
          f"speed-up {one / two:.2f}, {cpu:.2f} CPU s per wall s on two threads "
          f"(ideal 2 with 2 idle cores; {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f})")
    for physics in ("preview", "full"):
        p, c = bed_bathing(1 if a.quick else 5, physics)
        print(f"bed_bathing.run(tau=2, physics={physics!r}): wall_time_s python {p:.3f}, CLI {c:.3f} (medians): "
              f"ratio {p / c:.4f}")

    lat = {
        "sim.step(10**12)": interrupt_latency(lambda: tb.Simulation("bed_bathing").step(10 ** 12), 0.5),
        "bed_bathing.run(tau=30)": interrupt_latency(lambda: tb.bed_bathing.run(tau=30), 1.0),
        "ami.adapt(method='ddpg')": interrupt_latency(lambda: tb.ami.adapt(
            os.path.join(tb_assets(), "ami", "default_hammering.csv"), os.path.join(tb_assets(), "ami", "fast_01.csv"),
            method="ddpg", episodes=10 ** 6), 3.0),
    }
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        script = os.path.join(d, "s.json")
        with open(script, "w") as f:
            json.dump({"version": 1, "scene": "bed_bathing", "duration_s": 3600, "driver": {
                "type": "joint_trajectory", "robot": "sawyer",
                "csv": os.path.join(tb_assets(), "trajectories", "sawyer_wave.csv"), "time_scale": 1.0},
                "sweep": {"driver.time_scale": [1, 2]}}, f)
        lat["replay(jobs=2)"] = interrupt_latency(lambda: tb.replay(script, out=os.path.join(d, "o"), jobs=2), 2.0)
        for delay in (1.0, 4.0, 8.0):  # in the data, VAE and PPO stages
            lat[f"teachme.pretrain(frames=500000) after {delay:.0f} s"] = interrupt_latency(
                lambda: tb.teachme.pretrain(os.path.join(d, "m"), frames=500000, eval_frames=0), delay)
    for k, v in lat.items():
        print(f"Ctrl-C -> KeyboardInterrupt out of {k}: {v * 1000:.0f} ms")


def tb_assets():
    return os.environ.get("TEACHBENCH_ASSETS", os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "assets"))


if __name__ == "__main__":
    main()
