#!/usr/bin/python3
"""Exit codes and one-line errors of every levyswarm executable (docs/exit-codes.md), the
launcher's domain locks, its keystore check, and Ctrl-C's "interrupted" result line.

Every test stops what it started by pid and leaves nothing behind (system_tests.run_main).
"""
import json
import os
import shutil
import signal
import subprocess
import tempfile
import time

from system_tests import PAPER, Failure, check, comparable, our_processes, run_main

# docs/exit-codes.md, bus/include/levyswarm/bus/exit_codes.h
EXIT_USAGE, EXIT_REFUSED, EXIT_INTERRUPTED = 2, 5, 130
BRIDGE_FILE = os.path.join(os.path.dirname(PAPER), "bridges", "thymio.yaml")


def one_line(err):
    return err.strip() != "" and err.strip().count("\n") == 0


def expect_usage(r, args, what, must_name=None):
    rc, out, err = r.run(args, timeout=60, check_rc=False)
    check(rc == EXIT_USAGE, f"{what}: exit {rc}, expected {EXIT_USAGE}: {err!r}")
    check(one_line(err), f"{what}: not one line on stderr: {err!r}")
    check(out == "", f"{what}: output on stdout: {out!r}")
    if must_name:
        check(must_name in err, f"{what}: the error does not name {must_name!r}: {err!r}")


def test_usage_errors_exit_2(r):
    """A bad flag, a missing scenario (or bridge) file, a bad scenario: exit 2, one line, in
    every executable."""
    missing = "/nonexistent/levyswarm-missing.yaml"
    d = str(r.domain)
    cases = {
        "levyswarm run": ([r.exe("levyswarm"), "run"], [PAPER, "--embedded"]),
        "levyswarm-world": ([r.exe("levyswarm-world")], [PAPER, "--domain", d]),
        "levyswarm-agent": ([r.exe("levyswarm-agent")], [PAPER, "--id", "0", "--domain", d]),
        "levyswarm-beacon": ([r.exe("levyswarm-beacon")], [PAPER, "--domain", d]),
        "levyswarm-bridge": ([r.exe("levyswarm-bridge")], [BRIDGE_FILE, "--id", "0", "--domain", d]),
        "levyswarm-recorder": ([r.exe("levyswarm-recorder")], ["x.mcap", "--domain", d]),
    }
    n = 0
    for name, (head, good) in cases.items():
        expect_usage(r, head + good + ["--no-such-flag"], f"{name} --no-such-flag", "--no-such-flag")
        n += 1
        if name != "levyswarm-recorder":  # the recorder's file is one it writes
            expect_usage(r, head + [missing] + good[1:], f"{name} with a missing file", missing)
            n += 1
    expect_usage(r, [r.exe("levyswarm-recorder"), "x.txt", "--domain", d], "recorder x.txt", "x.txt")
    expect_usage(r, [r.exe("levyswarm-agent"), PAPER, "--id", "99", "--domain", d], "agent --id 99",
                 "robot 99")
    expect_usage(r, [r.exe("levyswarm"), "frobnicate"], "unknown subcommand", "frobnicate")
    # A niceness out of 0-19, in the launcher and in the agent.
    expect_usage(r, [r.exe("levyswarm"), "run", PAPER, "--domain", d, "--agent-nice", "20"], "run --agent-nice 20",
                 "--agent-nice")
    expect_usage(r, [r.exe("levyswarm-agent"), PAPER, "--id", "0", "--domain", d, "--nice", "-1"], "agent --nice -1",
                 "--nice")
    expect_usage(r, [r.exe("levyswarm"), "run", PAPER, "--domain", d, "--start-gap", "-1"], "run --start-gap -1",
                 "--start-gap")
    n += 3
    # Robots that share their topics (lockstep.robots_per_topic) share an agent process, are all
    # simulated by one world, and need a keystore that grants their topics.
    groups = ["--set", "lockstep.robots_per_topic=4"]
    expect_usage(r, [r.exe("levyswarm"), "run", PAPER, "--domain", d, "--robots-per-process", "3", *groups],
                 "run --robots-per-process 3 with groups of 4", "multiple of lockstep.robots_per_topic")
    expect_usage(r, [r.exe("levyswarm-agent"), PAPER, "--ids", "0-2", "--domain", d, *groups],
                 "agent --ids 0-2 with groups of 4", "robots 0-3 share their topics")
    expect_usage(r, [r.exe("levyswarm-world"), PAPER, "--domain", d, "--simulate", "0-7", *groups],
                 "world --simulate 0-7 with groups of 4", "simulates every robot")
    expect_usage(r, [r.exe("levyswarm"), "run", PAPER, "--embedded", "--set", "lockstep.robots_per_topic=0"],
                 "lockstep.robots_per_topic=0", "robots_per_topic")
    n += 4
    # Output files named with the wrong kind: refused as the flags are read, before anything runs.
    for args, what in ((["run", PAPER, "--embedded", "--picture", "x.jpg"], "x.jpg"),
                       (["run", PAPER, "--domain", d, "--record", "x.txt"], "x.txt"),
                       (["view", "--open", PAPER], PAPER)):
        expect_usage(r, [r.exe("levyswarm")] + args, " ".join(args[:1] + args[-2:]), what)
        n += 1
    expect_usage(r, [r.exe("levyswarm-world"), PAPER, "--domain", d, "--scene", "x.png"],
                 "levyswarm-world --scene x.png", "x.png")
    n += 1
    # A survey of a planar scenario, bad seeds, an altitude the controller refuses.
    underwater = os.path.join(os.path.dirname(PAPER), "underwater.yaml")
    for args, what in (([PAPER, "--altitude", "1"], "underwater scenario"),
                       ([underwater, "--altitude", "1", "--seeds", "x"], "--seeds 'x'"),
                       ([underwater, "--set", "controller.survey_altitude_m=0.5"], "depth_margin_m")):
        expect_usage(r, [r.exe("levyswarm"), "survey"] + args, "survey " + " ".join(args[1:]), what)
        n += 1
    # A bad scenario file: a key that does not exist, named with its file and line.
    with tempfile.TemporaryDirectory() as tmp:
        bad = os.path.join(tmp, "bad.yaml")
        with open(bad, "w") as f:
            f.write("robots: 10\nrobtos: 3\n")
        for head, tail in (([r.exe("levyswarm"), "run"], ["--embedded"]),
                           ([r.exe("levyswarm"), "run"], ["--domain", d]),
                           ([r.exe("levyswarm-world")], ["--domain", d]),
                           ([r.exe("levyswarm-beacon")], ["--domain", d])):
            expect_usage(r, head + [bad] + tail, f"{os.path.basename(head[-1])} bad.yaml", "bad.yaml:2")
            n += 1
    # --help still exits 0 and prints the help on stdout.
    rc, out, _ = r.run([r.exe("levyswarm-world"), "--help"], timeout=30, check_rc=False)
    check(rc == 0 and "levyswarm-world" in out, f"--help: exit {rc}")
    return n + 4


def test_explicit_domain_is_locked(r):
    """A run given --domain D holds D's host lock: a second run on D is refused with one line and
    exit 5 before it starts anything, and the first run's result is untouched."""
    d = str(r.domain)
    first = r.start([r.exe("levyswarm"), "run", PAPER, "--domain", d, "-q", "--seed", "3",
                     "--max-time", "30"])
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(our_processes(f"--domain {d}")) < 12:
        time.sleep(0.1)
    check(len(our_processes(f"--domain {d}")) >= 12, "the first run did not start its processes")
    before = set(our_processes(f"--domain {d}"))
    t0 = time.monotonic()
    rc, out, err = r.run([r.exe("levyswarm"), "run", PAPER, "--domain", d, "--seed", "4",
                          "--max-time", "30"], timeout=60, check_rc=False)
    check(rc == EXIT_REFUSED, f"second run on domain {d}: exit {rc}, expected {EXIT_REFUSED}: {err!r}")
    check(one_line(err) and f"domain {d}" in err and out == "", f"second run: {err!r} {out!r}")
    check(time.monotonic() - t0 < 10, "the refusal took longer than 10 s")
    # Nothing of the second run was started: the only processes on D are the first run's.
    check(set(our_processes(f"--domain {d}")) <= before, "the refused run started processes")
    out, err = first.communicate(timeout=300)
    check(first.returncode == 0, f"first run: exit {first.returncode}: {err[-2000:]}")
    got = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
    embedded = r.run_json([r.exe("levyswarm"), "run", PAPER, "--embedded", "-q", "--seed", "3",
                           "--max-time", "30"])
    check(got["hash"] == embedded["hash"], f"first run's hash {got['hash']} != embedded {embedded['hash']}")
    check(comparable(got) == comparable(embedded) or got["hash"] == embedded["hash"], "results differ")
    # The lock ends with the run: the same domain is free again.
    rc, _, err = r.run([r.exe("levyswarm"), "run", PAPER, "--domain", d, "-q", "--max-time", "2"],
                       timeout=120, check_rc=False)
    check(rc == 0, f"a run on {d} after the first ended: exit {rc}: {err[-1000:]}")
    return 4


def interrupt(r, args, wait_for):
    """Starts args, waits until its stderr shows wait_for, sends SIGINT; returns (rc, json)."""
    p = r.start(args)
    lines = []
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        line = p.stderr.readline()
        if not line:
            break
        lines.append(line)
        if wait_for in line:
            break
    check(any(wait_for in l for l in lines), f"never saw {wait_for!r}: {''.join(lines[-5:])}")
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        raise Failure("did not stop within 60 s of SIGINT")
    results = [json.loads(l) for l in out.splitlines() if l.startswith("{")]
    check(len(results) == 1, f"expected one JSON line after SIGINT, got {out!r} {err[-1000:]}")
    return p.returncode, results[0]


def test_interrupt_says_interrupted(r):
    """Ctrl-C of an embedded and of a distributed run: exit 130 and "interrupted": true."""
    rc, res = interrupt(r, [r.exe("levyswarm"), "run", PAPER, "--embedded", "--robots", "30",
                            "--max-time", "3600"], "t = ")
    check(rc == EXIT_INTERRUPTED, f"embedded: exit {rc}")
    check(res.get("interrupted") is True and res["sim_time_s"] < 3600, f"embedded: {res}")
    rc, res = interrupt(r, [r.exe("levyswarm"), "run", PAPER, "--domain", str(r.domain),
                            "--max-time", "3600", "--robots", "30"], "levyswarm-world: t =")
    check(rc == EXIT_INTERRUPTED, f"distributed: exit {rc}")
    check(res.get("interrupted") is True and res["sim_time_s"] < 3600, f"distributed: {res}")
    # A run that ends by itself says nothing of the kind.
    done = r.run_json([r.exe("levyswarm"), "run", PAPER, "--embedded", "-q", "--max-time", "5"])
    check("interrupted" not in done, f"a finished run says interrupted: {done}")
    return 3


def make_keys(r, dir, names):
    r.run([r.exe("levyswarm"), "keys", "init", dir], timeout=60)
    rc, _, err = r.run([r.exe("levyswarm"), "keys", "add", dir] + names, timeout=120)
    return err


def test_keystore_checked_once(r):
    """A missing or foreign keystore: one line from the launcher, exit 2, nothing started; and
    `keys add DIR/` names DIR/enclaves with one slash."""
    d = str(r.domain)
    run = [r.exe("levyswarm"), "run", PAPER, "--domain", d, "--multicast", "-q", "--max-time", "5"]
    with tempfile.TemporaryDirectory() as tmp:
        expect_usage(r, run + ["--security", os.path.join(tmp, "nokeys")], "missing keystore", "nokeys")
        keys = os.path.join(tmp, "keys") + "/"
        err = make_keys(r, keys, ["world", "beacon"] + [f"agent_{i}" for i in range(10)])
        check(f"{tmp}/keys/enclaves" in err and "//" not in err, f"keys add: {err!r}")
        # An agent's enclave is missing.
        shutil.rmtree(os.path.join(keys, "enclaves", "agent_7"))
        expect_usage(r, run + ["--security", keys], "keystore without agent_7", "agent_7")
        # agent_7's enclave from another keystore: valid alone, never authenticated by the others.
        other = os.path.join(tmp, "other")
        make_keys(r, other, ["agent_7"])
        shutil.copytree(os.path.join(other, "enclaves", "agent_7"), os.path.join(keys, "enclaves", "agent_7"))
        expect_usage(r, run + ["--security", keys], "foreign enclave agent_7", "agent_7")
        check(our_processes(f"--domain {d}") == [], "processes started")
    return 4


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}

if __name__ == "__main__":
    run_main(TESTS, __doc__)
