"""teachbench.Simulation against `teachbench sim`, `render` and `inspect`."""

import json
import math
import os
import signal
import threading

import numpy as np
import pytest

import teachbench as tb
from conftest import SOURCE_DIR, asset, run_cli, run_python, without


@pytest.fixture
def falling_scene(tmp_path):
    """bed_bathing with a bar of soap dropped on the bed: the bundled scenes start at rest (a
    constant state hash), this one moves at every step (and ODE steps it: a free body)."""
    scene = json.load(open(asset("scenes", "bed_bathing.json")))
    scene["name"] = "falling_soap"
    scene["objects"].append({"name": "soap", "shape": "box", "size": [0.09, 0.06, 0.03], "position": [0.4, 0.25, 0.9],
                             "rpy": [0.3, 0.2, 0.1], "dynamic": True, "mass": 0.12, "group": "soap"})
    for r in scene["robots"]:
        r["urdf"] = asset(r["urdf"])
    path = tmp_path / "falling_soap.json"
    path.write_text(json.dumps(scene))
    return str(path)


def test_state_hash_equals_sim_json_after_the_same_steps(falling_scene):
    sim = tb.Simulation(falling_scene)
    start = sim.state_hash()
    assert sim.step(2000) == 2000
    assert sim.state_hash() != start  # the soap fell: the hash says something
    cli = run_cli("sim", falling_scene, "--seconds", 2, "--json").json()
    assert sim.state_hash() == cli["state_hash"]
    assert sim.time == cli["sim_time_s"]
    # the whole report (contacts per group pair too), but the wall clock
    assert without(sim.report(), "wall_time_s", "real_time_factor") == without(cli, "wall_time_s", "real_time_factor")
    assert any(c["groups"] == ["soap", "bed"] or c["groups"] == ["bed", "soap"] for c in cli["contacts"])
    # and one step more or less is another state
    other = tb.Simulation(falling_scene)
    other.step(1999)
    assert other.state_hash() != cli["state_hash"]


def test_timestep_and_stepper(falling_scene):
    sim = tb.Simulation(falling_scene, timestep=0.002)
    sim.step(500)
    assert sim.state_hash() == run_cli("sim", falling_scene, "--seconds", 1, "--dt", 0.002, "--json").json()["state_hash"]
    assert sim.timestep == 0.002
    # the arm moved in joint coordinates and in ODE's maximal coordinates: two integrations, two states
    hashes = {}
    for stepper in ("joint_space", "ode", "auto", None):
        s = tb.Simulation("bed_bathing", stepper=stepper)
        s.set_joint_targets("sawyer", s.joint_positions("sawyer") + 0.2)
        s.step(300)
        hashes[stepper] = s.state_hash()
    assert hashes["joint_space"] != hashes["ode"]
    assert hashes[None] == hashes["joint_space"] == hashes["auto"]  # the default: the scene's rule
    assert tb.Simulation("bed_bathing", stepper="ode").stepper == "ode"
    with pytest.raises(tb.Error, match=r"stepper: unknown stepper 'rk4' \(expected auto, joint_space or ode\)"):
        tb.Simulation("bed_bathing", stepper="rk4")
    with pytest.raises(tb.Error) as e:
        tb.Simulation("bed_bathing", timestep=0.5)
    assert str(e.value) == run_cli("sim", "bed_bathing", "--dt", 0.5, check=False).error_line()


def test_a_missing_scene_is_the_clis_message():
    with pytest.raises(tb.Error) as e:
        tb.Simulation("no_such_scene")
    assert str(e.value) == run_cli("sim", "no_such_scene", check=False).error_line()


def test_robots_joints_and_targets():
    sim = tb.Simulation("bed_bathing")
    assert sim.robots == ["sawyer"]
    names = sim.joint_names("sawyer")
    assert names == ["right_j%d" % i for i in range(7)]
    scene = json.load(open(asset("scenes", "bed_bathing.json")))
    q0 = np.array([scene["robots"][0]["joints"][n] for n in names])
    q = sim.joint_positions("sawyer")
    assert q.dtype == np.float64 and q.shape == (7,)
    np.testing.assert_allclose(q, q0, atol=1e-12)  # the scene's start pose
    assert sim.joint_velocities("sawyer").shape == (7,)
    q[0] = 99  # a copy: the simulation does not see it
    assert sim.joint_positions("sawyer")[0] != 99
    target = q0 + 0.1
    sim.set_joint_targets("sawyer", target)
    np.testing.assert_array_equal(sim.joint_targets("sawyer"), target)
    sim.step(1500)
    # the PD servo moved the arm most of the way to the targets
    assert np.max(np.abs(sim.joint_positions("sawyer") - target)) < 0.05
    sim.set_joint_targets("sawyer", list(target))  # a list is as good
    sim.set_joint_targets("sawyer", target.astype(np.float32))


def test_link_pose_is_the_urdfs_kinematics_at_the_scenes_base():
    sim = tb.Simulation("bed_bathing")
    q = {"right_j%d" % i: 0.1 * (i + 1) for i in range(7)}
    sim.set_joint_positions("sawyer", [q[n] for n in sim.joint_names("sawyer")])
    scene = json.load(open(asset("scenes", "bed_bathing.json")))
    robot = scene["robots"][0]
    links = run_cli("inspect", asset(robot["urdf"]), "--q", json.dumps(q)).json()["links"]
    base = np.array(robot["position"])
    yaw = robot["rpy"][2]  # roll and pitch are 0 in this scene
    assert robot["rpy"][:2] == [0, 0]
    rz = np.array([[math.cos(yaw), -math.sin(yaw), 0], [math.sin(yaw), math.cos(yaw), 0], [0, 0, 1]])
    for name in ("right_l3", "right_hand", "tool_cloth"):
        link = links[name]
        pos, quat = sim.link_pose("sawyer", name)
        assert pos.shape == (3,) and quat.shape == (4,)
        np.testing.assert_allclose(pos, base + rz @ np.array(link["position"]), atol=1e-9)
        assert abs(np.linalg.norm(quat) - 1) < 1e-12
        # w x y z: the yaw about z composed with the root-frame rotation
        w, x, y, z = link["quaternion"]
        cz, sz = math.cos(yaw / 2), math.sin(yaw / 2)
        expect = np.array([cz * w - sz * z, cz * x - sz * y, cz * y + sz * x, cz * z + sz * w])
        assert min(np.max(np.abs(quat - expect)), np.max(np.abs(quat + expect))) < 1e-9


def test_unknown_robot_and_link():
    sim = tb.Simulation("bed_bathing")
    with pytest.raises(tb.Error, match=r"robot 'kuka': not in the scene \(robots: sawyer\)"):
        sim.joint_positions("kuka")
    with pytest.raises(tb.Error, match=r"link 'gripper': no such link \(links: .*tool_cloth"):
        sim.link_pose("sawyer", "gripper")


def test_contacts_are_dicts_whose_normal_force_is_the_force_along_the_normal():
    sim = tb.Simulation("bed_bathing")
    # press the tool down into the person until there are contacts
    target = sim.joint_positions("sawyer")
    target[1] += 0.4
    sim.set_joint_targets("sawyer", target)
    found = []
    for _ in range(60):
        sim.step(50)
        found = sim.contacts()
        if any(c["normal_force_N"] > 1 for c in found):
            break
    assert found, "no contact in 3 s"
    for c in found:
        assert set(c) == {"bodies", "groups", "position", "normal", "depth_m", "force_N", "normal_force_N"}
        assert abs(np.linalg.norm(c["normal"]) - 1) < 1e-9
        assert c["normal_force_N"] == pytest.approx(float(np.dot(c["force_N"], c["normal"])), abs=1e-9)


def png_rgb(path):
    import matplotlib.image
    a = matplotlib.image.imread(path)  # float 0..1 for PNG
    return np.rint(a[..., :3] * 255).astype(np.uint8)


def test_render_is_the_render_commands_image(tmp_path):
    img = tb.Simulation("bed_bathing").render(width=320, height=240, camera="iso")
    assert img.dtype == np.uint8 and img.shape == (240, 320, 3)
    run_cli("render", "bed_bathing", "--out", tmp_path / "cli.png", "--width", 320, "--height", 240, "--camera", "iso")
    np.testing.assert_array_equal(img, png_rgb(tmp_path / "cli.png"))
    with pytest.raises(tb.Error) as e:
        tb.Simulation("bed_bathing").render(camera="sideways")
    assert str(e.value) == run_cli("render", "bed_bathing", "--out", tmp_path / "x.png", "--camera", "sideways",
                                   check=False).error_line()
    with pytest.raises(tb.Error, match="--width: 8 is out of range"):
        tb.Simulation("bed_bathing").render(width=8)


def test_render_follows_the_state():
    sim = tb.Simulation("bed_bathing")
    a = sim.render(width=160, height=120)
    q = sim.joint_positions("sawyer")
    q[0] += 0.8
    sim.set_joint_positions("sawyer", q)
    b = sim.render(width=160, height=120)
    assert np.count_nonzero(np.any(a != b, axis=2)) > 100  # the arm moved in the image


def test_two_simulations_step_on_two_threads_as_on_one(falling_scene):
    # one moving scene and one whose arm moves in joint space, each on its own thread
    def make():
        a, b = tb.Simulation(falling_scene), tb.Simulation("bed_bathing")
        b.set_joint_targets("sawyer", b.joint_positions("sawyer") - 0.3)
        return [a, b]

    alone = []
    for s in make():
        s.step(1500)
        alone.append(s.state_hash())
    sims = make()
    threads = [threading.Thread(target=s.step, args=(1500,)) for s in sims]
    tb._core._stepping_peak(reset=True)
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert [s.state_hash() for s in sims] == alone
    # both threads were inside step() at once: the GIL was released (bench/python_bench.py measures the speed-up)
    assert tb._core._stepping_peak() == 2


def test_one_simulation_shared_by_threads_does_not_crash():
    sim = tb.Simulation("bed_bathing")
    stop = threading.Event()

    def read():
        while not stop.is_set():
            sim.joint_positions("sawyer")
            sim.contacts()
            sim.state_hash()

    readers = [threading.Thread(target=read) for _ in range(2)]
    for r in readers:
        r.start()
    sim.step(1000)
    stop.set()
    for r in readers:
        r.join()
    assert sim.steps == 1000


def test_progress_is_called_with_fractions_up_to_one():
    seen = []
    tb.Simulation("bed_bathing").step(3000, progress=seen.append)
    assert seen and seen[-1] == 1.0 and seen == sorted(seen)


def test_ctrl_c_stops_a_long_step_with_keyboard_interrupt():
    # 10^12 steps (30 000 years of wall time): only Ctrl-C ends the call
    p = run_python(
        "import os, signal, threading, time, teachbench as tb\n"
        "sim = tb.Simulation('bed_bathing')\n"
        "threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        "    sim.step(10**12)\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted after', sim.steps, 'steps', sim.state_hash())\n", timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("interrupted after")
    steps = int(p.stdout.split()[2])
    assert 0 < steps < 10**12


def test_a_progress_callable_that_raises_stops_the_call():
    sim = tb.Simulation("bed_bathing")

    def stop(f):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        sim.step(100000, progress=stop)
    assert 0 < sim.steps < 100000


def test_bad_step_counts_and_arrays():
    sim = tb.Simulation("bed_bathing")
    with pytest.raises(tb.Error, match="step: n: must be >= 0"):
        sim.step(-1)
    for bad, message in [
        (np.zeros(3), r"expected 7 numbers \(right_j0, .*\), got shape \(3,\)"),
        (np.zeros((7, 1)), r"got shape \(7, 1\)"),
        (np.array(["a"] * 7), "expected numbers, got dtype <U1"),
        (np.full(7, np.nan), "element 0 is not a finite number"),
        ([0, 0, 0, 0, 0, 0, float("inf")], "element 6 is not a finite number"),
        ("abcdefg", "expected numbers"),
        (None, "expected numbers, got None"),
        (np.zeros(7, dtype=complex), "expected numbers, got dtype complex128"),
        ([object()] * 7, "expected numbers"),
    ]:
        with pytest.raises(tb.Error, match=message):
            sim.set_joint_targets("sawyer", bad)
    with pytest.raises(tb.Error, match="set_joint_positions: q: element 0 is not a finite number"):
        sim.set_joint_positions("sawyer", [float("nan")] * 7)
    sim.step(10)  # still a working simulation
    # a pose the physics cannot follow: the divergence is `sim`'s one-line message, not a crash
    sim.set_joint_positions("sawyer", np.full(7, 1e308))
    with pytest.raises(tb.Error, match=r"bed_bathing.json: .*non-finite.* \(the physics diverged; check the masses, "
                                       r"sizes and gains, or a smaller --dt\)"):
        sim.step(10)
