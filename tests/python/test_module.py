"""The levyswarm Python module (issue 27), with Debian's pytest: ctest python.module runs it with
PYTHONPATH=build/python and LEVYSWARM_BIN=build/bin. Every comparison is against the command
line's own output, never against numbers written here."""
import json
import math
import os
import subprocess

import numpy
import pytest

import levyswarm

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("LEVYSWARM_BIN", os.path.join(ROOT, "build", "bin"))
PAPER = os.path.join(ROOT, "config", "paper.yaml")
UNDERWATER = os.path.join(ROOT, "config", "underwater.yaml")
BRAINS = os.path.join(ROOT, "tests", "python", "brains")
BALLISTIC = "python:" + os.path.join(ROOT, "examples", "python", "ballistic.py") + ":Ballistic"


def cli(*args, rc=0):
    p = subprocess.run([os.path.join(BIN, "levyswarm"), *args], capture_output=True, text=True, timeout=600)
    assert p.returncode == rc, f"exit {p.returncode}: {p.stderr[-2000:]}"
    return p


def cli_json(*args, rc=0):
    lines = [l for l in cli(*args, rc=rc).stdout.splitlines() if l.startswith("{")]
    assert len(lines) == 1
    return json.loads(lines[0])


def same(a, b):
    drop = ("wall_time_s",)
    return {k: v for k, v in a.items() if k not in drop} == {k: v for k, v in b.items() if k not in drop}


def brain(name, cls):
    return f"python:{os.path.join(BRAINS, name)}:{cls}"


def test_run_equals_the_command_line():
    r = levyswarm.run(PAPER, seed=4, max_time_s=40, set={"controller.potential_field.k_rep": 2})
    c = cli_json("run", PAPER, "--embedded", "-q", "--seed", "4", "--max-time", "40",
                 "--set", "controller.potential_field.k_rep=2")
    assert same(r, c), (r, c)
    assert r["hash"] == c["hash"] and "controller" in r


def test_python_brain_run_equals_the_command_line():
    r = levyswarm.run(PAPER, seed=2, max_time_s=60, brain=BALLISTIC)
    c = cli_json("run", PAPER, "--embedded", "-q", "--seed", "2", "--max-time", "60", "--brain", BALLISTIC)
    assert same(r, c), (r, c)
    assert r["brain"] == BALLISTIC and "controller" not in r
    # The paper's controller on the same seed walks otherwise.
    assert levyswarm.run(PAPER, seed=2, max_time_s=60)["hash"] != r["hash"]


def test_poses_without_a_csv():
    r, times, poses = levyswarm.run_with_poses(PAPER, seed=3, max_time_s=10, robots=4, every=5)
    assert poses.shape == (r["steps"] // 5, 4, 4) and poses.dtype == numpy.float64
    assert times.shape == (poses.shape[0],)
    dt = 0.032
    assert numpy.allclose(numpy.diff(times), 5 * dt)
    # A body moves at most its top speed between kept steps.
    step = numpy.linalg.norm(numpy.diff(poses[:, :, :2], axis=0), axis=2)
    assert step.max() <= 0.6 * 5 * dt + 1e-9 and step.max() > 0
    assert numpy.all(poses[:, :, 2] == 0)  # the plane
    assert same(r, levyswarm.run(PAPER, seed=3, max_time_s=10, robots=4))
    # And the trajectory the command line writes, row for row at the kept steps.
    import csv
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        f = os.path.join(d, "t.csv")
        cli("run", PAPER, "--embedded", "-q", "--seed", "3", "--max-time", "10", "--robots", "4", "--trajectory", f)
        rows = list(csv.DictReader(open(f)))
    keys = {k for k in rows[0]}
    xk = next(k for k in keys if k.startswith("x"))
    yk = next(k for k in keys if k.startswith("y") and k != "yaw_rad")
    by = {(int(row["step"]), int(row["robot"])): (float(row[xk]), float(row[yk])) for row in rows}
    matched = 0
    for i in (0, poses.shape[0] // 2, poses.shape[0] - 1):
        k = (i + 1) * 5  # poses[i] is the state after step k
        for robot in range(4):
            # The CSV writes 5 decimals.
            assert by[(k, robot)] == pytest.approx(tuple(poses[i, robot, :2]), abs=5.1e-6)
            matched += 1
    assert matched == 12


def test_config_errors_are_the_command_lines():
    with pytest.raises(levyswarm.ConfigError) as e:
        levyswarm.run(PAPER, set={"controller.no_such_key": 1})
    err = cli("run", PAPER, "--embedded", "-q", "--set", "controller.no_such_key=1", rc=2).stderr.strip()
    assert err.endswith(str(e.value)), (err, str(e.value))
    assert "\n" not in str(e.value)
    assert isinstance(e.value, ValueError)
    with pytest.raises(levyswarm.ConfigError) as e:
        levyswarm.run(PAPER, set={"controller.speed_mps": "fast"})
    err = cli("run", PAPER, "--embedded", "-q", "--set", 'controller.speed_mps="fast"', rc=2).stderr.strip()
    assert err.endswith(str(e.value)), (err, str(e.value))
    with pytest.raises(TypeError):
        levyswarm.run(PAPER, set=5)
    with pytest.raises(TypeError):
        levyswarm.run(PAPER, seed="one")
    with pytest.raises(levyswarm.ConfigError, match="no_such.yaml"):
        levyswarm.run("no_such.yaml")


def test_a_brain_that_cannot_load_is_one_line():
    with pytest.raises(levyswarm.ConfigError) as e:
        levyswarm.run(PAPER, brain=brain("syntax_error.py", "Broken"))
    assert "syntax_error.py:3: SyntaxError" in str(e.value), str(e.value)
    with pytest.raises(levyswarm.ConfigError, match="has no class Nope"):
        levyswarm.run(PAPER, brain=brain("raises.py", "Nope"))
    with pytest.raises(levyswarm.ConfigError, match="expected python:FILE.py:CLASS"):
        levyswarm.run(PAPER, brain="lua:x.lua:Y")
    with pytest.raises(levyswarm.ConfigError, match="is not a .py file"):
        levyswarm.run(PAPER, brain=f"python:{BRAINS}:Raises")
    with pytest.raises(levyswarm.ConfigError, match="cannot read"):
        levyswarm.run(PAPER, brain=f"python:{BRAINS}/no_such.py:Raises")
    err = cli("run", PAPER, "--embedded", "-q", "--brain", brain("syntax_error.py", "Broken"), rc=2).stderr
    assert len(err.strip().splitlines()) == 1 and "syntax_error.py:3: SyntaxError" in err


@pytest.mark.parametrize("file,cls,robot,where", [
    ("raises.py", "Raises", 3, "raises.py:13: ZeroDivisionError: division by zero"),
    ("wrong_type.py", "WrongType", 2, "wrong_type.py:10: step returned tuple, expected levyswarm.Command"),
    ("nan.py", "Nan", 1, "nan.py:10: step returned a Command with angular_radps = nan"),
])
def test_a_brain_that_misbehaves_is_held_and_counted(file, cls, robot, where):
    r = levyswarm.run(PAPER, seed=1, max_time_s=20, brain=brain(file, cls))
    assert r["complete"] is False
    assert [f["id"] for f in r["brain_faults"]] == [robot]
    assert where in r["brain_faults"][0]["error"], r["brain_faults"]
    assert r["brain_faults"][0]["error"].startswith(f"robot {robot}: ")
    assert [h["id"] for h in r["held_robots"]] == [robot]
    assert r["held_commands"] == r["held_robots"][0]["held_steps"] > 0
    assert r["steps"] == math.ceil(20 / 0.032)  # the others went on to the time limit
    c = cli("run", PAPER, "--embedded", "-q", "--seed", "1", "--max-time", "20", "--brain", brain(file, cls), rc=4)
    assert where in c.stderr and len(c.stderr.strip().splitlines()) == 1, c.stderr


def threads():
    return len(os.listdir("/proc/self/task"))  # C++ threads too (the watchdog)


def test_a_step_past_its_deadline_is_ended():
    before = threads()
    r = levyswarm.run(PAPER, seed=1, max_time_s=5, brain=brain("slow.py", "Slow"), step_deadline_s=0.5)
    assert [f["id"] for f in r["brain_faults"]] == [0]
    assert "slow.py:13: step ran past its deadline of 0.5 s" in r["brain_faults"][0]["error"]
    assert r["complete"] is False and r["steps"] == math.ceil(5 / 0.032)
    assert threads() == before  # the watchdog is gone


def test_ctrl_c_in_a_step_stops_the_run():
    with pytest.raises(KeyboardInterrupt):
        levyswarm.run(PAPER, seed=1, max_time_s=60, brain=brain("interrupts.py", "Interrupts"))


def test_a_brain_sees_only_its_frame():
    r = levyswarm.run(PAPER, seed=1, max_time_s=5, brain=brain("peeks.py", "Peeks"))
    assert r["complete"] is True and "brain_faults" not in r, r.get("brain_faults")
    # Each robot gets its own params: a change in one reset() reaches no other robot.
    r = levyswarm.run(PAPER, seed=1, max_time_s=2, brain=brain("shared_params.py", "SharedParams"))
    assert r["complete"] is True and "brain_faults" not in r, r.get("brain_faults")


def test_the_brain_folder_joins_sys_path_once():
    import sys
    for _ in range(3):
        levyswarm.run(PAPER, seed=1, max_time_s=1, brain=brain("peeks.py", "Peeks"))
    assert sys.path.count(BRAINS) == 1


def test_a_subclass_of_command_and_an_uninitialised_one():
    r = levyswarm.run(PAPER, seed=1, max_time_s=2, brain=brain("odd_commands.py", "Subclass"))
    assert r["complete"] is True, r.get("brain_faults")
    r = levyswarm.run(PAPER, seed=1, max_time_s=2, brain=brain("odd_commands.py", "Uninitialised"))
    assert [f["id"] for f in r["brain_faults"]] == [0]
    assert "never initialised" in r["brain_faults"][0]["error"]


def test_an_exception_that_cannot_say_what_it_is():
    r = levyswarm.run(PAPER, seed=1, max_time_s=2, brain=brain("odd_commands.py", "BadMessage"))
    assert [f["id"] for f in r["brain_faults"]] == [0]
    assert "cannot be read" in r["brain_faults"][0]["error"], r["brain_faults"]


def test_a_kept_frame_never_changes():
    r = levyswarm.run(PAPER, seed=1, max_time_s=5, brain=brain("keeps.py", "Keeps"))
    assert r["complete"] is True and "brain_faults" not in r, r.get("brain_faults")


def test_a_3d_brain():
    b = brain("three_d.py", "Swimmer")
    r = levyswarm.run(UNDERWATER, seed=1, max_time_s=30, robots=4, brain=b)
    c = cli_json("run", UNDERWATER, "--embedded", "-q", "--seed", "1", "--max-time", "30", "--robots", "4",
                 "--brain", b)
    assert same(r, c) and r["complete"] is True
    _, _, poses = levyswarm.run_with_poses(UNDERWATER, seed=1, max_time_s=30, robots=4, brain=b, every=10)
    assert numpy.ptp(poses[:, :, 2]) > 0.1  # the heave reached the bodies


def test_rng_is_the_robots_stream():
    a, b = levyswarm.Rng.for_robot(7, 3), levyswarm.Rng.for_robot(7, 3)
    xs = [a.uniform01() for _ in range(5)]
    assert xs == [b.uniform01() for _ in range(5)]
    assert xs != [levyswarm.Rng.for_robot(7, 4).uniform01() for _ in range(5)]
    assert all(0 <= x < 1 for x in xs)
    assert 0 <= levyswarm.Rng(1).below(10) < 10
    n = [levyswarm.Rng(5).normal(2.0, 0.5)]
    assert math.isfinite(n[0])


def test_command_and_frame_types():
    c = levyswarm.Command(linear_mps=0.2, claim=4)
    assert (c.linear_mps, c.angular_radps, c.vertical_mps, c.claim) == (0.2, 0.0, 0.0, 4)
    with pytest.raises(TypeError):
        levyswarm.Command(0.2)  # keywords only: no silent mix-up of speed and turn rate
    with pytest.raises(TypeError):
        levyswarm.Frame()  # frames come from the body only


def test_load_experiment(tmp_path):
    spec = tmp_path / "tiny.yaml"
    spec.write_text(f"""name: tiny
kind: swarm
scenario: {PAPER}
strategies: [levy+apf, fixed]
robots: [4]
targets: [2]
x: targets
trials: 3
first_seed: 1
max_time_s: 200
""")
    out = tmp_path / "out"
    cli("experiment", str(spec), "--embedded", "--out", str(out), "-q")
    cli("report", str(out))
    e = levyswarm.load_experiment(out)
    assert e.name == "tiny"
    files = sorted(os.listdir(out / "trials"))
    assert len(e.trials) == len(files) == 6
    assert e.summary is not None
    assert e.groups("strategy") == [("fixed",), ("levy+apf",)]
    t = e.times(strategy="fixed")
    assert len(t) == 3
    first = json.load(open(out / "trials" / files[0]))
    assert e.trials[0] == first
    with pytest.raises(FileNotFoundError, match="no experiment.json"):
        levyswarm.load_experiment(tmp_path)
