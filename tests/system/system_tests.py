#!/usr/bin/python3
"""System tests of levyswarm's executables, one per subcommand; ctest runs each.

Every test starts processes, stops them by pid whatever happens, and checks that it leaves no
process and no shared-memory segment behind. DDS tests take a domain of their own.
"""
import argparse
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

from trajectory_csv import read_trajectory

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PAPER = os.path.join(ROOT, "config", "paper.yaml")
UNDERWATER = os.path.join(ROOT, "config", "underwater.yaml")
# Fields that legitimately differ between an embedded and a distributed run of one trial.
RUN_LOCAL_FIELDS = ("mode", "wall_time_s")


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def shm_segments():
    try:
        return set(f for f in os.listdir("/dev/shm") if "fastrtps" in f or "fast_datasharing" in f)
    except FileNotFoundError:
        return set()


def mapped_shm():
    """Segment names some live process still maps: those belong to a run still going (another
    test tree's, say), not to leftovers of ours."""
    names = set()
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/maps") as f:
                for line in f:
                    i = line.find("/dev/shm/")
                    if i >= 0:
                        names.add(line[i + 9:].split()[0])
        except OSError:
            pass
    return names


def ours_by_port(name, domain, span=2):
    """False for a port segment or semaphore of another domain's RTPS ports (7400 + 250 d + ...):
    another test tree's run on this host. Ours: domains domain .. domain + span - 1 (a run of
    ours may spill into the next domain's ports)."""
    m = re.search(r"fastrtps_port(\d+)", name)
    if not m:
        return True
    return domain <= (int(m.group(1)) - 7400) // 250 < domain + span


def argv_of(pid):
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as f:
            return [a.decode(errors="replace") for a in f.read().split(b"\0") if a]
    except OSError:
        return []


def our_processes(marker):
    """pids of levyswarm processes whose command line holds marker."""
    pids = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                cmd = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        if "levyswarm" in cmd and marker in cmd and "system_tests.py" not in cmd:
            pids.append(int(pid))
    return pids


class Runner:
    def __init__(self, bin_dir, domain):
        self.bin = bin_dir
        self.domain = domain
        self.started = []

    def exe(self, name):
        return os.path.join(self.bin, name)

    def start(self, args, **kw):
        """A process in the background, with its output piped; stopped by cleanup()."""
        p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
        self.started.append(p)
        return p

    def run(self, args, timeout=300, check_rc=True):
        p = self.start(args)
        try:
            out, err = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            out, err = p.communicate()
            raise Failure(f"timed out after {timeout} s: {' '.join(args)}\n{err[-2000:]}")
        if check_rc and p.returncode != 0:
            raise Failure(f"exit {p.returncode}: {' '.join(args)}\n{err[-3000:]}")
        return p.returncode, out, err

    def run_json(self, args, timeout=300):
        _, out, err = self.run(args, timeout)
        lines = [l for l in out.splitlines() if l.startswith("{")]
        check(len(lines) == 1, f"expected one JSON line, got {out!r}\n{err[-2000:]}")
        return json.loads(lines[0])

    def cleanup(self):
        for p in self.started:
            if p.poll() is None:
                p.kill()
                p.wait()
        # Anything our launcher started for this domain and left running is a failure.
        leftovers = our_processes(f"--domain {self.domain}")
        for pid in leftovers:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        return leftovers


def comparable(result):
    return {k: v for k, v in result.items() if k not in RUN_LOCAL_FIELDS}


def test_embedded_determinism(r):
    """The same seed gives the same hash across processes; other seeds differ."""
    base = [r.exe("levyswarm"), "run", PAPER, "--embedded", "-q", "--max-time", "120"]
    a = r.run_json(base + ["--seed", "5"])
    b = r.run_json(base + ["--seed", "5"])
    c = r.run_json(base + ["--seed", "6"])
    check(comparable(a) == comparable(b), f"same seed, different results:\n{a}\n{b}")
    check(a["hash"] != c["hash"], "seeds 5 and 6 gave the same hash")
    check(a["mode"] == "embedded", "mode")
    return 3


def test_distributed_equals_embedded(r):
    """For several seeds and all three strategies, the multi-process run equals the embedded one;
    in the 2D paper scenario and in the 3D underwater one."""
    n = 0
    trials = [(PAPER, strategy, seed, 40) for strategy in ("levy+apf", "levy", "fixed")
              for seed in (1, 2, 3)]
    # 60 s: the L+P trial of seed 1 finds its first target (a 3D claim) at 54.8 s.
    trials += [(UNDERWATER, strategy, 1, 60) for strategy in ("levy+apf", "levy", "fixed")]
    for scenario, strategy, seed, max_time in trials:
        common = [scenario, "--seed", str(seed), "--strategy", strategy, "--max-time",
                  str(max_time), "-q"]
        emb = r.run_json([r.exe("levyswarm"), "run", *common, "--embedded"])
        dist = r.run_json([r.exe("levyswarm"), "run", *common, "--domain", str(r.domain)],
                          timeout=240)
        check(dist["mode"] == "distributed", "mode")
        check(comparable(emb) == comparable(dist),
              f"{scenario} {strategy} seed {seed}: distributed differs from embedded:\n{emb}\n{dist}")
        check(dist["held_commands"] == 0 and dist["complete"] is True,
              f"{strategy} seed {seed}: held commands or incomplete: {dist}")
        n += 1
    return n


# The README's example, config/paper.yaml seed 1 run to the end. A change that moves it on purpose
# (the controller, the sensors, the scenario's defaults) updates this hash in the same commit.
GOLDEN_PAPER_SEED1 = "4035747d12e5cdff"


def test_golden_hash(r):
    """config/paper.yaml seed 1 ends with the pinned hash, embedded and distributed, and both
    carry the same controller counters."""
    emb = r.run_json([r.exe("levyswarm"), "run", PAPER, "--embedded", "-q"])
    dist = r.run_json([r.exe("levyswarm"), "run", PAPER, "-q", "--domain", str(r.domain)],
                      timeout=300)
    for name, result in (("embedded", emb), ("distributed", dist)):
        check(result["hash"] == GOLDEN_PAPER_SEED1,
              f"{name}: hash {result['hash']}, pinned {GOLDEN_PAPER_SEED1}: a deliberate change "
              f"updates GOLDEN_PAPER_SEED1 (and README.md) in the same commit")
        check(result["all_found"], f"{name}: the README's example no longer finds every target")
        modes = result["controller"]["time_in_mode_s"]
        check(abs(sum(modes.values()) - result["robots"] * result["sim_time_s"]) < 1e-6,
              f"{name}: time in modes {sum(modes.values())} != robots x sim time")
    check(comparable(emb) == comparable(dist), f"embedded and distributed differ:\n{emb}\n{dist}")
    return 2


def test_distributed_levers(r):
    """Several robots per agent process and a longer control period keep the equality."""
    common = [PAPER, "--seed", "4", "--robots", "12", "--max-time", "40", "-q", "--control-period", "2"]
    emb = r.run_json([r.exe("levyswarm"), "run", *common, "--embedded"])
    dist = r.run_json([r.exe("levyswarm"), "run", *common, "--domain", str(r.domain),
                       "--robots-per-process", "5"], timeout=240)
    check(comparable(emb) == comparable(dist), f"levers: distributed differs:\n{emb}\n{dist}")
    one = r.run_json([r.exe("levyswarm"), "run", PAPER, "--seed", "4", "--robots", "12",
                      "--max-time", "40", "-q", "--embedded"])
    check(one["hash"] != emb["hash"], "the control period changed nothing")
    return 2


def test_actuation_delay_keeps_the_equality(r):
    """lockstep.actuation_delay_steps = d: the distributed run equals the embedded one for d = 0,
    1 and 3 (the world keeps d + 1 steps in flight), with claims judged where they act; each d
    is its own trial; with several robots per process and a control period of 2; in 3D too."""
    n = 0
    hashes = {}
    trials = [(PAPER, seed, d, 60, []) for d in (0, 1, 3) for seed in (1, 2)]
    trials += [(PAPER, 4, 2, 40, ["--robots", "12", "--control-period", "2"]),
               (UNDERWATER, 1, 3, 60, [])]
    # Revisitable targets: the beacon re-arms them at the steps the embedded lockstep does.
    regrow = ["--set", "sensors.targets.regrow_s=30"]
    trials += [(PAPER, 1, 0, 240, regrow), (PAPER, 2, 3, 240, regrow)]
    for scenario, seed, d, max_time, extra in trials:
        common = [scenario, "--seed", str(seed), "--max-time", str(max_time), "-q",
                  "--set", f"lockstep.actuation_delay_steps={d}", *extra]
        emb = r.run_json([r.exe("levyswarm"), "run", *common, "--embedded"])
        per_process = ["--robots-per-process", "5"] if extra else []
        dist = r.run_json([r.exe("levyswarm"), "run", *common, "--domain", str(r.domain), *per_process],
                          timeout=240)
        where = f"{os.path.basename(scenario)} seed {seed} d={d} {' '.join(extra)}"
        check(comparable(emb) == comparable(dist), f"{where}: distributed differs from embedded:\n{emb}\n{dist}")
        check(dist["complete"] is True and dist["held_commands"] == 0, f"{where}: held or incomplete: {dist}")
        check(dist.get("actuation_delay_steps", 0) == d, f"{where}: the result does not say d: {dist}")
        if extra == regrow:
            check(dist["revisit"]["finds"] > dist["targets"],
                  f"{where}: no target was found twice, the regrowth untested: {dist['revisit']}")
        if scenario == PAPER and not extra:
            check(dist["claims_accepted"] > 0, f"{where}: no claim was judged, the beacon's rule untested")
            hashes.setdefault(seed, set()).add(dist["hash"])
        n += 1
    for seed, seen in hashes.items():
        check(len(seen) == 3, f"seed {seed}: d = 0, 1, 3 gave {len(seen)} distinct hashes, not 3")
    return n


def test_robots_share_topics(r):
    """lockstep.robots_per_topic = K: a group of K robots' frames and commands travel in one
    sample per step (thousands of robots), and the run still equals the embedded one, hash
    included: groups that fill agent processes or not (10 robots in groups of 4: 0-3, 4-7 and
    8-9), with steps in flight and a control period, in 2D and 3D; an agent process hosts one
    group unless --robots-per-process says more."""
    n = 0
    trials = [(PAPER, 2, 0, 60, 4, 4, []), (PAPER, 1, 2, 40, 4, 8, ["--control-period", "2"]),
              (UNDERWATER, 3, 0, 40, 3, 6, [])]  # seed 3 finds a target at 35.2 s
    for scenario, seed, d, max_time, k, per_process, extra in trials:
        common = [scenario, "--seed", str(seed), "--max-time", str(max_time), "-q",
                  "--set", f"lockstep.actuation_delay_steps={d}", "--set", f"lockstep.robots_per_topic={k}", *extra]
        emb = r.run_json([r.exe("levyswarm"), "run", *common, "--embedded"])
        # Without --robots-per-process an agent process hosts one group.
        per_process_flag = [] if per_process == k else ["--robots-per-process", str(per_process)]
        dist = r.run_json([r.exe("levyswarm"), "run", *common, "--domain", str(r.domain), *per_process_flag],
                          timeout=240)
        where = f"{os.path.basename(scenario)} seed {seed} d={d} groups of {k} {' '.join(extra)}"
        check(comparable(emb) == comparable(dist), f"{where}: distributed differs from embedded:\n{emb}\n{dist}")
        check(dist["complete"] is True and dist["held_commands"] == 0, f"{where}: held or incomplete: {dist}")
        check(dist["claims_accepted"] > 0, f"{where}: no claim was judged, the claims' path untested")
        n += 1
    return n


def world_then_probe(world, probe, timeout=240):
    """Waits for a world started by hand to end, then stops a levyswarm-bus-probe beside it:
    the world's stdout and stderr, the probe's JSON line and its stderr."""
    try:
        out, err = world.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Failure(f"the world did not end within {timeout} s")
    probe.send_signal(signal.SIGINT)
    probe_out, probe_err = probe.communicate(timeout=30)
    return out, err, json.loads(probe_out.strip().splitlines()[-1]), probe_err


def test_bad_group_samples_are_refused(r):
    """A sender on a group's command topic whose samples do not pair ids with commands, or name a
    robot of another group: every such sample is refused whole and counted, the group's robots
    never move on them and are held, the other group runs on, and the run says it is incomplete."""
    with tempfile.TemporaryDirectory() as d:
        csv = os.path.join(d, "run.csv")
        # A Discovery Server of its own, as the launcher runs one: multicast discovery on one host
        # leaves a robot unmatched now and then.
        server = f"127.0.0.1:{7400 + 250 * r.domain + 2}"
        r.start([r.exe("levyswarm"), "discovery-server", "--listen", server, "--domain", str(r.domain)])
        common = [PAPER, "--seed", "1", "--robots", "8", "--max-time", "4", "--domain", str(r.domain),
                  "--discovery-server", server, "--set", "lockstep.robots_per_topic=4"]
        world = r.start([r.exe("levyswarm-world"), *common, "--step-deadline", "0.5", "--trajectory", csv])
        r.start([r.exe("levyswarm-beacon"), *common, "-q"])
        r.start([r.exe("levyswarm-agent"), *common, "--ids", "0-3", "-q"])
        probe = r.start([r.exe("levyswarm-bus-probe"), "--domain", str(r.domain), "--discovery-server", server,
                         "--group", "4-7", "--bad", "--seconds", "200"])
        out, err, pj, perr = world_then_probe(world, probe)
        check(pj["frames"] > 3 and pj["forged"] > 3, f"the bad sender sent little: {pj} {perr[-500:]}")
        check(world.returncode == 4, f"the world exited {world.returncode}, expected 4 (incomplete): {err[-1500:]}")
        m = re.search(r"(\d+) malformed group samples", err)
        check(m and int(m.group(1)) >= pj["forged"] - 2,
              f"malformed group samples not counted ({pj['forged']} sent): {err[-1000:]}")
        res = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
        check(res["rejected_commands"] >= int(m.group(1)), f"rejected_commands {res['rejected_commands']}")
        check("malformed group sample" in res["incomplete_reason"], res["incomplete_reason"])
        held = {h["id"] for h in res["held_robots"]}
        check(held == {4, 5, 6, 7}, f"held robots {sorted(held)}, expected 4-7")
        rows = read_trajectory(csv)
        for robot in (4, 5, 6, 7):
            x0, y0 = rows[robot][0][2], rows[robot][0][3]
            drift = max(abs(p[2] - x0) + abs(p[3] - y0) for p in rows[robot])
            check(drift < 1e-3, f"robot {robot} moved {drift} m on refused samples")
        moved = rows[0]
        check(max(abs(p[2] - moved[0][2]) + abs(p[3] - moved[0][3]) for p in moved) > 0.1,
              "robot 0 did not move either: the test proves nothing")
    return 1


def test_discovery_barrier_names_the_missing(r):
    """A world alone waits for its robots, then names them and exits non-zero."""
    t0 = time.monotonic()
    rc, out, err = r.run([r.exe("levyswarm-world"), PAPER, "--robots", "3", "--domain", str(r.domain),
                          "--discovery-timeout", "2", "-q"], timeout=60, check_rc=False)
    check(rc == 3, f"the world exited with {rc} without robots (3: discovery failed)")
    lines = [l for l in err.splitlines() if l.startswith("levyswarm-world:")]
    check(any("robots 0, 1, 2" in l and "beacon" in l for l in lines), f"missing not named: {err}")
    check(time.monotonic() - t0 < 30, "the barrier did not time out")
    check(out.strip() == "", "a failed world printed a result")
    return 1


def test_discovery_barrier_waits_while_robots_join(r):
    """The barrier's timeout counts from the last match: robots joining one by one, each well
    within the timeout of the one before, start the run even though all of them together take
    longer than the timeout."""
    common = [PAPER, "--robots", "3", "--targets", "2", "--max-time", "2", "--seed", "5",
              "--domain", str(r.domain)]
    timeout_s, gap_s = 8, 5  # the last robot joins 2 x 5 = 10 s after the world: > 8 s
    t0 = time.monotonic()
    world = r.start([r.exe("levyswarm-world"), *common, "--discovery-timeout", str(timeout_s), "-q"])
    r.start([r.exe("levyswarm-beacon"), *common, "-q"])
    for i in range(3):
        if i:
            time.sleep(gap_s)
        r.start([r.exe("levyswarm-agent"), *common, "--id", str(i), "-q"])
    try:
        out, err = world.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        raise Failure("the world neither ran nor gave up within 120 s")
    waited = time.monotonic() - t0
    check(world.returncode == 0, f"the world exited with {world.returncode}: {err[-1500:]}")
    check(waited > timeout_s, f"the run ended after {waited:.1f} s: the last robot never waited")
    res = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
    check(res["robots"] == 3 and res["held_commands"] == 0, f"unexpected result {res}")
    for p in r.started:  # the others end on the world's "finished"
        try:
            p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            raise Failure(f"{' '.join(p.args[:1] + p.args[-3:])} did not end with the run")
    return 1


def stat_field(path, n):
    """Field n (1-based, as proc(5) numbers them) of a /proc stat file, as an int; None if the
    process is gone. The command name (field 2) may hold spaces, so fields count from its ')'."""
    try:
        with open(path) as f:
            return int(f.read().rsplit(")", 1)[1].split()[n - 3])
    except (OSError, IndexError, ValueError):
        return None


def niceness_of_threads(pid):
    """The niceness of every thread of pid (field 19 of /proc/PID/task/TID/stat)."""
    out = {stat_field(f"/proc/{pid}/task/{tid}/stat", 19) for tid in os.listdir(f"/proc/{pid}/task")}
    return out - {None}


def test_interrupt_stops_everything(r):
    """Ctrl-C of a distributed run stops every child and leaves nothing behind. The run's
    --agent-nice reaches every thread of every agent, and no other process."""
    p = subprocess.Popen([r.exe("levyswarm"), "run", PAPER, "--domain", str(r.domain), "-q", "--agent-nice", "7"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    r.started.append(p)
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and len(our_processes(f"--domain {r.domain}")) < 12:
        time.sleep(0.1)
    check(len(our_processes(f"--domain {r.domain}")) >= 12, "the run did not start its processes")
    time.sleep(1.0)
    agents = [q for q in our_processes(f"--domain {r.domain}") if "levyswarm-agent" in " ".join(argv_of(q)[:1])]
    check(len(agents) == 10, f"{len(agents)} agents, expected 10")
    for q in agents:
        check(niceness_of_threads(q) == {7}, f"agent {q}: thread niceness {niceness_of_threads(q)}, expected 7")
    world = [q for q in our_processes(f"--domain {r.domain}") if "levyswarm-world" in " ".join(argv_of(q)[:1])]
    check(world and niceness_of_threads(world[0]) == {0}, "the world's priority was lowered too")
    p.send_signal(signal.SIGINT)
    try:
        p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        raise Failure("the launcher did not stop within 30 s of SIGINT")
    check(p.returncode == 130, f"exit code {p.returncode}, expected 130")
    time.sleep(0.2)
    check(our_processes(f"--domain {r.domain}") == [], "children still running after SIGINT")
    return 1


def test_missed_deadline_holds_the_robot(r):
    """A brain that stops answering is held still for those steps, counted, and the run goes on."""
    p = subprocess.Popen([r.exe("levyswarm"), "run", PAPER, "--domain", str(r.domain),
                          "--max-time", "60", "--step-deadline", "0.3"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    r.started.append(p)
    # The world's first progress line says the lockstep is stepping.
    stepping = threading.Event()
    err_lines = []

    def read_err():
        for line in p.stderr:
            err_lines.append(line)
            if "levyswarm-world: t =" in line:
                stepping.set()

    reader = threading.Thread(target=read_err, daemon=True)
    reader.start()
    check(stepping.wait(120), "the run never started stepping: " + "".join(err_lines[-5:]))
    agent = [pid for pid in our_processes(f"--domain {r.domain}")
             if argv_of(pid)[:1] and argv_of(pid)[0].endswith("levyswarm-agent")
             and "--id" in argv_of(pid) and argv_of(pid)[argv_of(pid).index("--id") + 1] == "3"]
    check(agent, "agent 3 is not running")
    os.kill(agent[0], signal.SIGSTOP)
    time.sleep(1.5)
    os.kill(agent[0], signal.SIGCONT)
    out = p.stdout.read()
    p.wait(timeout=240)
    reader.join(5)
    # A run that held a robot is not the trial's result: it says so, and exits 4.
    check(p.returncode == 4, f"exit {p.returncode}, expected 4 (incomplete): {''.join(err_lines[-5:])}")
    res = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
    check(res["held_commands"] >= 2, f"held_commands = {res['held_commands']}")
    check(res["complete"] is False and "robot 3:" in res["incomplete_reason"],
          f"complete {res['complete']}, reason {res.get('incomplete_reason')!r}")
    check(res["sim_time_s"] >= 59.9 or res["all_found"], "the run did not go on")
    return 1


def test_cli_errors_are_one_line(r):
    """Bad config and bad flags give one clear line and a non-zero exit."""
    with tempfile.TemporaryDirectory() as d:
        bad = os.path.join(d, "bad.yaml")
        with open(bad, "w") as f:
            f.write("robots: 10\nrobtos: 3\n")
        rc, out, err = r.run([r.exe("levyswarm"), "run", bad, "--embedded"], check_rc=False)
        check(rc == 2, f"exit {rc}")  # a bad scenario file: usage (docs/exit-codes.md)
        check(err.strip().count("\n") == 0 and "bad.yaml:2" in err and "robtos" in err, err)
        rc, _, err = r.run([r.exe("levyswarm"), "run", PAPER, "--embedded", "--picture", "x.gif"],
                           check_rc=False)
        check(rc == 2 and ".png or .svg" in err and err.strip().count("\n") == 0, err)
        rc, _, err = r.run([r.exe("levyswarm-agent"), PAPER, "--id", "99", "--domain", str(r.domain)],
                           check_rc=False)
        check(rc == 2 and "robot 99" in err and err.strip().count("\n") == 0, err)
        rc, _, err = r.run([r.exe("levyswarm"), "run", PAPER, "--robots", "0"], check_rc=False)
        check(rc != 0 and "--robots" in err, err)
        # An unknown subcommand is named, with or without --help after it.
        for extra in ([], ["--help"]):
            rc, out, err = r.run([r.exe("levyswarm"), "frobnicate"] + extra, check_rc=False)
            check(rc != 0 and "unknown subcommand 'frobnicate'" in err and err.strip().count("\n") == 0
                  and out == "", f"exit {rc}: {err}{out}")
    return 6


def test_picture_and_trajectory(r):
    """--picture draws a PNG and --trajectory writes every pose, in both modes."""
    with tempfile.TemporaryDirectory() as d:
        for mode in ("--embedded", None):
            png, csv = os.path.join(d, "run.png"), os.path.join(d, "run.csv")
            args = [r.exe("levyswarm"), "run", PAPER, "-q", "--max-time", "20", "--picture", png,
                    "--trajectory", csv]
            args += [mode] if mode else ["--domain", str(r.domain)]
            res = r.run_json(args)
            with open(png, "rb") as f:
                check(f.read(8) == b"\x89PNG\r\n\x1a\n", "not a PNG")
            with open(csv) as f:
                lines = f.read().splitlines()
            check(lines[0].startswith("step,time_s,robot,x_m,y_m"), "csv header")
            check(len(lines) == 1 + res["steps"] * res["robots"], f"{len(lines)} csv lines")
            check(not [f for f in os.listdir(d) if ".tmp" in f], "temporary files left")
            os.remove(png)
            os.remove(csv)
        # Underwater: the picture has a side view, the trajectory a z column.
        png, csv = os.path.join(d, "uw.png"), os.path.join(d, "uw.csv")
        res = r.run_json([r.exe("levyswarm"), "run", UNDERWATER, "-q", "--max-time", "5",
                          "--embedded", "--picture", png, "--trajectory", csv])
        with open(png, "rb") as f:
            check(f.read(8) == b"\x89PNG\r\n\x1a\n", "underwater: not a PNG")
        with open(csv) as f:
            lines = f.read().splitlines()
        check(lines[0] == "step,time_s,robot,x_m,y_m,z_m,yaw_rad,mode", "underwater csv header")
        check(len(lines) == 1 + res["steps"] * res["robots"], f"underwater: {len(lines)} csv lines")
        check(all(float(l.split(",")[5]) < 0.0 for l in lines[1:]), "underwater: a body above water")
    return 3


def test_silent_peer_is_not_waited_for(r):
    """A robot whose command writer matches but never writes (here a probe: a Cyclone writer
    with XCDR2 only does the same to Fast DDS 2.9) is named once with the likely causes, then
    no longer waited for: at the default step deadline the run takes a normal run's time plus
    the three steps it took to tell. A reader asking for reliable sensors is named with the QoS
    it asked for."""
    common = [PAPER, "--max-time", "20", "--seed", "3", "--domain", str(r.domain)]
    t0 = time.monotonic()
    normal = r.run_json([r.exe("levyswarm"), "run", *common, "-q"], timeout=240)
    normal_s = time.monotonic() - t0
    t0 = time.monotonic()
    world = r.start([r.exe("levyswarm-world"), *common, "-q"])
    r.start([r.exe("levyswarm-beacon"), *common, "-q"])
    for i in range(10):
        if i != 3:
            r.start([r.exe("levyswarm-agent"), *common, "--id", str(i), "-q"])
    probe = [r.exe("levyswarm-bus-probe"), "--domain", str(r.domain), "--seconds", "200"]
    r.start(probe + ["--robot", "3", "--silent", "--participant-id", "2"])
    reliable = r.start(probe + ["--robot", "5", "--reliable-sensors", "--participant-id", "3"])
    try:
        out, err = world.communicate(timeout=240)
    except subprocess.TimeoutExpired:
        raise Failure("the world did not end within 240 s with a silent robot")
    silent_s = time.monotonic() - t0
    print(f"wall time: normal run {normal_s:.1f} s, with a silent robot {silent_s:.1f} s")
    check(world.returncode == 4, f"the world exited with {world.returncode}, expected 4 (incomplete): {err[-1500:]}")
    named = [l for l in err.splitlines() if "robot 3: a writer of rt/robot_3/cmd_motion is matched" in l]
    check(len(named) == 1, f"robot 3 named {len(named)} times: {err[-2000:]}")
    check("XCDR2" in named[0] and "QoS" in named[0] and "dead" in named[0], named[0])
    qos = [l for l in err.splitlines()
           if "robot 5: a reader of rt/robot_5/sensors asked for RELIABLE; sensors are BEST_EFFORT" in l]
    if len(qos) != 1:
        reliable.kill()
        raise Failure(f"the reliable reader named {len(qos)} times: {err[-2000:]}\nprobe: {reliable.communicate()}")
    res = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
    held = {h["id"]: h for h in res["held_robots"]}
    check(list(held) == [3], f"held robots {list(held)}, expected [3]")
    check(held[3]["held_steps"] == res["steps"], f"robot 3 held {held[3]['held_steps']} of {res['steps']} steps")
    check(res["complete"] is False and "robot 3:" in res["incomplete_reason"],
          f"a run with a silent robot is not marked incomplete: {res}")
    # Three steps at the default 5 s deadline to tell, then full speed.
    check(silent_s < normal_s + 3 * 5 + 20, f"{silent_s:.1f} s with a silent robot, {normal_s:.1f} s without")
    check(normal["held_commands"] == 0 and normal["complete"] is True, f"the normal run: {normal}")
    return 1


def test_barrier_names_an_agent_of_another_configuration(r):
    """An agent started with another --seed is refused; the world's barrier then says that an
    agent for that robot answered with another configuration, not that none was seen."""
    common = [PAPER, "--robots", "2", "--max-time", "5", "--domain", str(r.domain)]
    world = r.start([r.exe("levyswarm-world"), *common, "--seed", "3", "--discovery-timeout", "4", "-q"])
    r.start([r.exe("levyswarm-beacon"), *common, "--seed", "3", "-q"])
    r.start([r.exe("levyswarm-agent"), *common, "--seed", "3", "--id", "0", "-q"])
    other = r.start([r.exe("levyswarm-agent"), *common, "--seed", "99", "--id", "1", "-q"])
    try:
        _, err = world.communicate(timeout=120)
        _, other_err = other.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        raise Failure("the world or the refused agent did not end")
    check(world.returncode == 3, f"the world exited {world.returncode}, expected 3: {err}")
    check(other.returncode != 0 and "different configuration" in other_err, f"agent 1: {other_err}")
    check("robot 1: an agent answered with another configuration (its run hash differs" in err,
          f"not named as another configuration: {err}")
    check("no agent process seen" not in err, err)
    return 1


def test_another_runs_commands_are_never_used(r):
    """A brain of another run (its participant announces another run hash) answering robot 2's
    frames with its own commands: they are dropped and counted, the result equals the embedded
    run's, and the run says it is incomplete and why."""
    common = [PAPER, "--max-time", "20", "--seed", "3"]
    emb = r.run_json([r.exe("levyswarm"), "run", *common, "--embedded", "-q"])
    bus = common + ["--domain", str(r.domain)]
    world = r.start([r.exe("levyswarm-world"), *bus, "-q"])
    r.start([r.exe("levyswarm-beacon"), *bus, "-q"])
    for i in range(10):
        r.start([r.exe("levyswarm-agent"), *bus, "--id", str(i), "-q"])
    intruder = r.start([r.exe("levyswarm-bus-probe"), "--domain", str(r.domain), "--robot", "2",
                        "--run-hash", "0123456789abcdef", "--seconds", "200"])
    out, err, probe_json, _ = world_then_probe(world, intruder)
    forged = probe_json["forged"]
    res = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
    # (the world alone has no "controller": levyswarm run adds it from the agents' files)
    same = {k: v for k, v in comparable(res).items() if k not in ("complete", "incomplete_reason")}
    want = {k: v for k, v in comparable(emb).items() if k not in ("complete", "controller")}
    check(same == want, f"another run's commands changed the result:\n{emb}\n{res}")
    if forged == 0:
        raise Failure(f"the intruder sent nothing: the test proves nothing ({probe_out})")
    check(world.returncode == 4, f"the world exited {world.returncode}, expected 4: {err[-1500:]}")
    check(res["complete"] is False and "another run" in res["incomplete_reason"],
          f"complete {res['complete']}, reason {res.get('incomplete_reason')!r}")
    print(f"intruder sent {forged} commands; reason: {res['incomplete_reason']}")
    return 1


def test_two_runs_on_one_domain_never_mix_silently(r):
    """Two multicast runs on one explicit --domain, the second started a second after the first
    with another seed: the first's result is the embedded one's, or it says it is incomplete and
    why; never a different hash with "complete": true."""
    common = [PAPER, "--max-time", "40", "-q", "--multicast", "--domain", str(r.domain)]
    emb = r.run_json([r.exe("levyswarm"), "run", PAPER, "--max-time", "40", "--seed", "3", "-q", "--embedded"])
    first = r.start([r.exe("levyswarm"), "run", *common, "--seed", "3", "--pace", "20"])
    time.sleep(1.0)
    second = r.start([r.exe("levyswarm"), "run", *common, "--seed", "4", "--pace", "20"])
    try:
        out, err = first.communicate(timeout=240)
        second.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        raise Failure("a run did not end within 240 s")
    lines = [l for l in out.splitlines() if l.startswith("{")]
    check(lines, f"the first run printed no result (exit {first.returncode}): {err[-1500:]}")
    res = json.loads(lines[0])
    print(f"first run: exit {first.returncode}, complete {res['complete']}, hash {res['hash']} "
          f"(embedded {emb['hash']}), reason {res.get('incomplete_reason')!r}; second: exit {second.returncode}")
    if res["complete"]:
        check(res["hash"] == emb["hash"] and first.returncode == 0,
              f"a complete run with another hash, or exit {first.returncode}: {res}")
    else:
        check(first.returncode == 4 and res["incomplete_reason"], f"incomplete without a reason: {res}")
    return 1


def test_barrier_waits_for_every_agents_claims(r):
    """The discovery barrier waits for the beacon to hear every agent process both ways (its
    claims and their acks decide the result): a participant named as an agent that never writes
    claims keeps step 0 from starting, and the barrier names the beacon's matches; the same run
    without it starts (the control)."""
    run = [r.exe("levyswarm"), "run", PAPER, "--robots", "2", "--max-time", "2", "-q", "--multicast",
           "--domain", str(r.domain), "--discovery-timeout", "5"]
    ok = r.run_json(run, timeout=120)
    check(ok["complete"] is True, f"the control run: {ok}")
    # An agent-named participant of no run (taken as this run's) with no claim writer.
    r.start([r.exe("levyswarm-bus-probe"), "--domain", str(r.domain), "--enclave", "agent_9",
             "--robot", "0", "--silent", "--seconds", "60"])
    p = subprocess.run(run, capture_output=True, text=True, timeout=120)
    check(p.returncode == 3, f"exit {p.returncode}, expected 3 (barrier): {p.stderr[-1500:]}")
    check("the beacon service matched with 2 of 3 agent processes' claim writers and 2 of 3 "
          "claim-ack readers" in p.stderr, f"the barrier did not name the beacon's matches: {p.stderr[-1500:]}")
    return 1


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}


def run_main(tests, description, default_domain=None, span=2, domains_used=1, before_shm_check=None):
    """The main of every system-test script: runs one test by name (argv), then fails it on any
    process it left running (on its domains_used domains) and any new shared-memory segment that
    no live process maps, among those of its span domains' ports. before_shm_check(shm_before,
    domain) may first remove what a test's kill -9 left on purpose."""
    import traceback
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("test", choices=sorted(tests))
    ap.add_argument("--bin", required=True, help="folder of the levyswarm executables")
    ap.add_argument("--domain", type=int, default=default_domain, required=default_domain is None,
                    help="DDS domain of this test" + (f" (and the next {domains_used - 1})" if domains_used > 1 else ""))
    a = ap.parse_args()
    r = Runner(a.bin, a.domain)
    shm_before = shm_segments()
    passed = failed = 0
    try:
        passed = tests[a.test](r)
    except Failure as e:
        print(f"FAIL {a.test}: {e}")
        failed = 1
    except Exception as e:  # a peer that stops answering, say: still a failure, never a hang
        traceback.print_exc()
        print(f"FAIL {a.test}: {type(e).__name__}: {e}")
        failed = 1
    finally:
        leftovers = r.cleanup()
        for d in range(1, domains_used):
            leftovers += our_processes(f"--domain {a.domain + d}")
        leftovers += [p.pid for p in r.started if p.poll() is None and p.pid not in leftovers]
    if leftovers:
        print(f"FAIL {a.test}: processes left behind: {leftovers}")
        failed += 1
    time.sleep(0.2)
    if before_shm_check:
        before_shm_check(shm_before, a.domain)
    # A Fast DDS segment file comes with a lock file ("..._el"); both go when no process maps
    # the segment any more, so an unmapped new one is a leftover.
    live = mapped_shm()
    new_shm = set(f for f in shm_segments() - shm_before
                  if f not in live and re.sub(r"_(el|sl)$", "", f) not in live
                  and ours_by_port(f, a.domain, span))
    if new_shm:
        print(f"FAIL {a.test}: shared-memory segments left behind: {sorted(new_shm)[:5]}")
        failed += 1
    print(f"{a.test}: {passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    run_main(TESTS, __doc__, default_domain=120)
