#!/usr/bin/python3
"""System tests of Python brains on the bus (issue 27): levyswarm-agent embeds the interpreter,
one per agent process for all its robots; the run gives the embedded JSON, hash included; a
brain that misbehaves is one line, its robot held and counted, the run incomplete (exit 4)."""
import json
import math
import os
import re

from system_tests import PAPER, ROOT, UNDERWATER, Failure, check, comparable, run_main

BRAINS = os.path.join(ROOT, "tests", "python", "brains")
BALLISTIC = "python:" + os.path.join(ROOT, "examples", "python", "ballistic.py") + ":Ballistic"


def brain(name, cls):
    return f"python:{os.path.join(BRAINS, name)}:{cls}"


def test_python_brain_distributed_equals_embedded(r):
    """The example brain on two seeds (one robot per process, and five per process), and a 3D
    brain underwater: distributed equals embedded, hash included."""
    n = 0
    cases = [(PAPER, BALLISTIC, 1, 60, []), (PAPER, BALLISTIC, 2, 60, ["--robots-per-process", "5"]),
             (UNDERWATER, brain("three_d.py", "Swimmer"), 1, 30, ["--robots", "4"])]
    first = None
    for scenario, b, seed, max_time, extra in cases:
        args = [scenario, "-q", "--seed", str(seed), "--max-time", str(max_time), "--brain", b, *extra]
        e = r.run_json([r.exe("levyswarm"), "run", *args, "--embedded"])
        d = r.run_json([r.exe("levyswarm"), "run", *args, "--domain", str(r.domain)])
        check(d["mode"] == "distributed" and e["mode"] == "embedded", "modes")
        check(comparable(e) == comparable(d), f"{b} seed {seed}: distributed differs:\n{e}\n{d}")
        check(d["complete"] and d["brain"] == b and "controller" not in d, f"{d}")
        first = first or e
        n += 1
    # And the paper's controller on seed 1 walks otherwise: the brain was really Python's.
    c = r.run_json([r.exe("levyswarm"), "run", PAPER, "-q", "--seed", "1", "--max-time", "60", "--embedded"])
    check(c["hash"] != first["hash"], "the Python brain gave the paper controller's hash")
    return n + 1


def test_python_brain_faults_distributed(r):
    """An exception, a wrong type, NaN and a step past its deadline in robot processes: one line
    on stderr naming robot, file and line; the robot held; brain_faults in the JSON; exit 4; a
    file that does not parse stops the run before it starts (exit 2)."""
    n = 0
    for file, cls, robot, where, extra in [
            ("raises.py", "Raises", 3, "raises.py:13: ZeroDivisionError: division by zero", []),
            ("wrong_type.py", "WrongType", 2, "wrong_type.py:10: step returned tuple, expected levyswarm.Command", []),
            ("nan.py", "Nan", 1, "nan.py:10: step returned a Command with angular_radps = nan", []),
            ("slow.py", "Slow", 0, "slow.py:13: step ran past its deadline of 1 s", ["--step-deadline", "1"])]:
        rc, out, err = r.run([r.exe("levyswarm"), "run", PAPER, "-q", "--seed", "1", "--max-time", "20",
                              "--brain", brain(file, cls), "--domain", str(r.domain), *extra], check_rc=False)
        check(rc == 4, f"{file}: exit {rc}, expected 4 (incomplete)\n{err[-2000:]}")
        lines = [l for l in err.splitlines() if where in l]
        check(len(lines) == 1 and f"robot {robot}: " in lines[0], f"{file}: no one line with {where!r}:\n{err}")
        d = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
        check(d["complete"] is False and [f["id"] for f in d["brain_faults"]] == [robot],
              f"{file}: {d.get('brain_faults')} {d['complete']}")
        check(where in d["brain_faults"][0]["error"], f"{file}: {d['brain_faults']}")
        check([h["id"] for h in d["held_robots"]] == [robot] and d["rejected_commands"] > 0,
              f"{file}: the robot was not held at once: {d['held_robots']} {d['rejected_commands']}")
        check(d["steps"] == math.ceil(20 / 0.032), f"{file}: the run did not go on: {d['steps']} steps")
        if file != "slow.py":  # a deadline is wall-clock time: its step is not the same twice
            _, eout, _ = r.run([r.exe("levyswarm"), "run", PAPER, "-q", "--seed", "1", "--max-time", "20",
                                "--brain", brain(file, cls), "--embedded"], check_rc=False)
            e = json.loads([l for l in eout.splitlines() if l.startswith("{")][0])
            same = ("hash", "held_commands", "held_robots", "brain_faults", "finds", "steps", "complete")
            check({k: e[k] for k in same} == {k: d[k] for k in same},
                  f"{file}: embedded and distributed differ:\n{e}\n{d}")
        n += 1
    rc, out, err = r.run([r.exe("levyswarm"), "run", PAPER, "-q", "--brain", brain("syntax_error.py", "Broken"),
                          "--domain", str(r.domain)], check_rc=False)
    check(rc == 2 and "syntax_error.py:3: SyntaxError" in err and not out.strip(),
          f"a brain that does not parse: exit {rc}\n{err}")
    return n + 1


def test_python_brain_drives_a_bridged_robot(r):
    """A bridged robot's agent with --brain: levyswarm-bridge drives the MAVLink vehicle
    emulator with the Python brain's commands (backwards, which the paper's controller never
    commands), and the vehicle moves."""
    import shutil
    import tempfile
    import time
    from hw_bridge_tests import ROV_BRIDGE, ROV_SCENARIO, finish, free_port
    import socket
    tmp = tempfile.mkdtemp(prefix="levyswarm_pybrain_mav_")
    try:
        gcs, vehicle = free_port(socket.SOCK_DGRAM), free_port(socket.SOCK_DGRAM)
        emu = r.start([r.exe("levyswarm-mav-emulator"), "--listen", f"127.0.0.1:{vehicle}",
                        "--gcs", f"127.0.0.1:{gcs}", "--tank", "6"])
        bridge = r.start([r.exe("levyswarm-bridge"), ROV_BRIDGE, "--id", "0", "--address",
                           f"127.0.0.1:{gcs}", "--domain", str(r.domain)])
        agent = r.start([r.exe("levyswarm-agent"), ROV_SCENARIO, "--id", "0", "--domain", str(r.domain),
                          "--brain", brain("reverse.py", "Reverse")])
        time.sleep(10.0)
        for p in (emu, bridge, agent):
            if p.poll() is not None:
                raise Failure(f"{p.args[0]} exited early: {p.communicate()[1][-1500:]}")
        rc, _, aerr = finish(agent)
        check(rc == 0, f"agent exit {rc}: {aerr[-1500:]}")
        m = re.search(r"(\d+) frames answered", aerr)
        check(m is not None and int(m.group(1)) > 50, f"the Python brain answered too few frames: {aerr[-800:]}")
        time.sleep(1.0)
        rc, _, berr = finish(bridge)
        check(rc == 0, f"bridge exit {rc}: {berr[-1500:]}")
        rc, out, eerr = finish(emu)
        check(rc == 0, f"emulator exit {rc}: {eerr[-1500:]}")
        got = json.loads(out.strip().splitlines()[-1])
        print("emulator:", got)
        check(got["manual_control"] > 50 and got["forward_manual_control"] == 0,
              f"the vehicle was not driven backwards only: {got}")
        check(got["travelled_m"] > 0.5, f"the vehicle moved only {got['travelled_m']} m")
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


TESTS = {name[len("test_"):]: f for name, f in globals().items() if name.startswith("test_")}

if __name__ == "__main__":
    run_main(TESTS, __doc__)
