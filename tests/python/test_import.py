"""The package itself: the version, what `import teachbench` maps, where it is
found, and that help() says something (with units) for every public name."""

import ast
import inspect
import os
import subprocess
import sys
import tempfile

import teachbench as tb
from conftest import SOURCE_DIR, run_cli, run_python


def test_version_is_the_clis():
    assert run_cli("--version").out.strip() == "teachbench " + tb.__version__


def test_error_is_a_value_error():
    assert issubclass(tb.Error, ValueError)
    assert issubclass(tb.RunFailed, RuntimeError)


def maps_after(code):
    p = run_python(code + "\nprint(open('/proc/self/maps').read())")
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_import_does_not_map_libtorch():
    # as the CLI's start-up test (tests/app/cli_test.cc): the dynamic loader's
    # own record and the process's maps name no torch after the import and a
    # few steps of a scene
    maps = maps_after("import teachbench as tb\ns = tb.Simulation('bed_bathing')\ns.step(10)")
    assert "libode" in maps, "maps printed nothing"
    for lib in ("libtorch", "libc10", "libtb_learning_torch", "libhdf5", "libassimp"):
        assert lib not in maps, lib + " is mapped after import teachbench"
    p = run_python("import teachbench", env={"LD_DEBUG": "libs"})
    assert p.returncode == 0
    assert "libode.so" in p.stderr, "LD_DEBUG=libs printed nothing"
    assert "libtorch" not in p.stderr and "libtb_learning_torch" not in p.stderr


def test_the_first_network_loads_libtorch():
    maps = maps_after(
        "import teachbench as tb, os\n"
        "a = os.path.join(os.environ['TB_SOURCE_DIR'], 'assets', 'ami')\n"
        "tb.ami.adapt(a + '/default_hammering.csv', a + '/fast_01.csv', method='ddpg', episodes=1)")
    assert "libtb_learning_torch" in maps


def test_importable_without_pythonpath_after_the_setup():
    pkg = os.path.dirname(os.path.dirname(tb.__file__))  # build/python
    with tempfile.TemporaryDirectory() as base:
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env["PYTHONUSERBASE"] = base
        w = subprocess.run(["bash", os.path.join(SOURCE_DIR, "scripts", "python_path.sh"), pkg], env=env,
                           capture_output=True, text=True)
        assert w.returncode == 0, w.stderr
        p = subprocess.run([sys.executable, "-c", "import teachbench; print(teachbench.__file__)"], env=env,
                           capture_output=True, text=True, cwd="/")
        assert p.returncode == 0, p.stderr
        assert p.stdout.strip() == tb.__file__
        # and without the file it is not found: the .pth is what made it work
        os.remove(os.path.join(subprocess.check_output(
            [sys.executable, "-c", "import site; print(site.getusersitepackages())"], env=env, text=True).strip(),
            "teachbench.pth"))
        p = subprocess.run([sys.executable, "-c", "import teachbench"], env=env, capture_output=True, cwd="/")
        assert p.returncode != 0


def public_objects():
    """(qualified name, object) of every public class, function, method and property."""
    out = []
    for mod in [tb] + [getattr(tb, m) for m in ("ami", "bed_bathing", "skeleton", "teachme") if hasattr(tb, m)]:
        for name in dir(mod):
            if name.startswith("_") or name in ("ami", "bed_bathing", "skeleton", "teachme"):
                continue
            obj = getattr(mod, name)
            if inspect.ismodule(obj):
                continue
            out.append((mod.__name__ + "." + name, obj))
            if inspect.isclass(obj) and obj.__module__.startswith("teachbench") and not issubclass(obj, Exception):
                for m, member in vars(obj).items():
                    if not m.startswith("_"):
                        out.append((mod.__name__ + "." + name + "." + m, member))
    return out


def doc_of(obj):
    doc = obj.__doc__ if not isinstance(obj, staticmethod) else obj.__func__.__doc__
    doc = doc or ""
    # pybind11 puts the signature first: "name(args) -> type"; the text after it is ours
    lines = doc.strip().splitlines()
    if lines and "(" in lines[0] and lines[0].split("(")[0].strip().isidentifier():
        lines = lines[1:]
    return "\n".join(lines).strip()


def test_every_public_name_has_a_docstring():
    missing = [name for name, obj in public_objects() if not isinstance(obj, str) and len(doc_of(obj)) < 15]
    assert not missing, "no docstring: " + ", ".join(missing)


def test_docstrings_give_units():
    expect = [
        (tb.Simulation, "seconds"), (tb.Simulation.time, "seconds"), (tb.Simulation.step, "simulated seconds"),
        (tb.Simulation.joint_positions, "rad"), (tb.Simulation.joint_velocities, "rad/s"),
        (tb.Simulation.link_pose, "in m"), (tb.Simulation.contacts, "(N)"), (tb.Simulation.render, "pixels"),
        (tb.Dmp.learn, "in s"), (tb.Dmp.rollout, "in s"), (tb.bed_bathing.run, "in N"),
        (tb.ami.fit, "rad/sample"), (tb.ami.adapt, "rad/sample"), (tb.Recording.stream, "simulated s"),
        (tb.skeleton.Clip.frames, "in m"), (tb.teachme.score, "rad"),
    ]
    for obj, unit in expect:
        assert unit in doc_of(obj), f"{obj}: no '{unit}' in its docstring"


def stub_names():
    """Names the .pyi stubs declare: module-level defs and classes with their members."""
    names = set()
    pkg = os.path.dirname(tb.__file__)
    for f in sorted(os.listdir(pkg)):
        if not f.endswith(".pyi"):
            continue
        mod = "teachbench" if f == "__init__.pyi" else "teachbench." + f[:-4]
        tree = ast.parse(open(os.path.join(pkg, f)).read())
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
                names.add(mod + "." + node.name)
            if isinstance(node, ast.ClassDef):
                for m in node.body:
                    if isinstance(m, ast.FunctionDef):
                        names.add(mod + "." + node.name + "." + m.name)
            if isinstance(node, ast.AnnAssign):
                names.add(mod + "." + node.target.id)
    return names


def test_the_stubs_declare_every_public_name():
    declared = stub_names()
    public = {name for name, _ in public_objects()}
    assert not public - declared, "not in the .pyi stubs: " + ", ".join(sorted(public - declared))
    assert not {n for n in declared if not n.split(".")[-1].startswith("_")} - public, \
        "stubs of names that do not exist: " + ", ".join(sorted(declared - public))
