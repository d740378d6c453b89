#!/usr/bin/python3
"""System tests of issue 9: DDS-Security (keys, least privilege, intruders, tampering), faults
(a killed agent, a killed beacon) and bad commands from the bus. ctest runs each.

Processes are started and stopped by pid; tests with kill -9 use the UDP-only DDS profile, so a
killed participant leaves no shared-memory segment behind.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from system_tests import (PAPER, Failure, argv_of, check, comparable, our_processes, run_main,  # noqa: E402
                          stat_field)
from trajectory_csv import read_trajectory  # noqa: E402

# A small trial with robots 3 and 5 (the least-privilege tests) that finds targets early.
SMALL = ["--seed", "1", "--robots", "6", "--targets", "4", "--max-time", "30"]
UDP = ["--dds-participant-profile", "levyswarm_udp"]


def keys(r, *args, check_rc=True):
    return r.run([r.exe("levyswarm"), "keys", *args], check_rc=check_rc)


def keystore(r, d, names):
    ks = os.path.join(d, "keys")
    keys(r, "init", ks)
    keys(r, "add", ks, *names)
    return ks


def all_names(robots):
    return ["world", "beacon", "discovery_server"] + [f"agent_{i}" for i in range(robots)]


def json_of(out):
    lines = [l for l in out.splitlines() if l.startswith('{"')]
    check(len(lines) == 1, f"expected one JSON line, got {out!r}")
    return json.loads(lines[0])


class Background:
    """A process whose stderr is collected by a thread (so it never blocks on a full pipe)."""

    def __init__(self, r, args, env=None):
        self.args = args
        self.p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                  env=env)
        r.started.append(self.p)
        self.err = []
        self.out = []
        self.t_err = threading.Thread(target=self._pump, args=(self.p.stderr, self.err), daemon=True)
        self.t_out = threading.Thread(target=self._pump, args=(self.p.stdout, self.out), daemon=True)
        self.t_err.start()
        self.t_out.start()

    @staticmethod
    def _pump(stream, lines):
        for line in stream:
            lines.append(line)

    def wait(self, timeout):
        try:
            self.p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
            raise Failure(f"timed out after {timeout} s: {' '.join(self.args)}\n{''.join(self.err[-20:])}")
        self.t_err.join(5)
        self.t_out.join(5)
        return self.p.returncode

    def stderr(self):
        return "".join(self.err)

    def stdout(self):
        return "".join(self.out)


def wait_for(pred, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if pred():
            return
        time.sleep(0.05)
    raise Failure(f"timed out after {timeout} s waiting for {what}")


def ds_port(domain):
    return 7400 + 250 * domain + 2


# --- security -----------------------------------------------------------------------------------

def test_keys_and_least_privilege(r):
    """keys init/add make an SROS2-like keystore whose grants are least privilege."""
    n = 0
    with tempfile.TemporaryDirectory() as d:
        ks = keystore(r, d, ["world", "beacon", "agent_3", "agent_0-4", "bridge_2", "discovery_server"])
        for f in ("public/ca.cert.pem", "private/ca.key.pem", "enclaves/governance.p7s"):
            check(os.path.isfile(os.path.join(ks, f)), f"missing {f}")
        for name in ("world", "beacon", "agent_3", "agent_0-4", "bridge_2", "discovery_server"):
            e = os.path.join(ks, "enclaves", name)
            for f in ("cert.pem", "key.pem", "governance.p7s", "permissions.p7s",
                      "identity_ca.cert.pem", "permissions_ca.cert.pem"):
                check(os.path.isfile(os.path.join(e, f)), f"{name}: missing {f}")
            # The CA's signature verifies, with openssl's own S/MIME check.
            for f in ("permissions.p7s", "governance.p7s"):
                _, out, _ = r.run(["openssl", "smime", "-verify", "-in", os.path.join(e, f),
                                   "-CAfile", os.path.join(ks, "public", "ca.cert.pem")])
            _, subj, _ = r.run(["openssl", "x509", "-in", os.path.join(e, "cert.pem"), "-noout",
                                "-subject"])
            check(subj.strip().replace(" ", "") == f"subject=CN={name}", f"{name}: subject {subj}")
            n += 1

        def grants(name):
            with open(os.path.join(ks, "enclaves", name, "permissions.xml")) as f:
                text = f.read()
            pub = re.search(r"<publish>(.*?)</publish>", text, re.S)
            sub = re.search(r"<subscribe>(.*?)</subscribe>", text, re.S)
            topics = lambda m: set(re.findall(r"<topic>(.*?)</topic>", m.group(1))) if m else set()
            check("<default>DENY</default>" in text, f"{name}: default is not DENY")
            return topics(pub), topics(sub)

        pub, sub = grants("agent_3")
        check(pub == {"rt/robot_3/cmd_motion", "rt/robot_3/state", "rt/swarm/claims"},
              f"agent_3 publishes {pub}")
        check(sub == {"rt/robot_3/sensors", "rt/swarm/claim_acks", "rt/swarm/status"},
              f"agent_3 subscribes {sub}")
        pub, _ = grants("agent_0-4")
        check({f"rt/robot_{i}/cmd_motion" for i in range(5)} <= pub and "rt/robot_5/cmd_motion" not in pub,
              f"agent_0-4 publishes {pub}")
        pub, sub = grants("world")
        check("rt/robot_*/sensors" in pub and "rt/swarm/beacons" not in pub, f"world publishes {pub}")
        check("rt/swarm/beacons" in sub, f"world subscribes {sub}")
        pub, _ = grants("beacon")
        check(pub == {"rt/swarm/beacons", "rt/swarm/claim_acks"}, f"beacon publishes {pub}")
        pub, sub = grants("bridge_2")
        check(pub == {"rt/robot_2/sensors"} and "rt/robot_2/cmd_motion" in sub, f"bridge_2: {pub} {sub}")
        pub, sub = grants("discovery_server")
        check(pub == set() and sub == set(), "the discovery server may read or write a topic")
        # Only the world publishes sensors; only the beacon publishes beacon state.
        for name in ("agent_3", "agent_0-4", "beacon", "discovery_server"):
            check(not any("sensors" in t for t in grants(name)[0]), f"{name} may publish sensors")
        for name in ("agent_3", "world", "bridge_2"):
            check("rt/swarm/beacons" not in grants(name)[0], f"{name} may publish beacon state")
        # Bad use: one clear line each.
        rc, _, err = keys(r, "add", ks, "robot_9", check_rc=False)
        # A name that is not a participant's is bad input: exit 2, like every main (process::run_main).
        check(rc == 2 and "unknown participant 'robot_9'" in err and err.strip().count("\n") == 0, err)
        rc, _, err = keys(r, "init", ks, check_rc=False)
        check(rc == 1 and "already holds a CA" in err and err.strip().count("\n") == 0, err)
        rc, _, err = keys(r, "add", os.path.join(d, "nowhere"), "world", check_rc=False)
        check(rc == 1 and "keys init" in err and err.strip().count("\n") == 0, err)
        n += 3
    return n


def test_tampered_permissions_refused(r):
    """A tampered permissions or governance file, or a foreign certificate, is refused at start
    with one clear line (flag and environment variable)."""
    n = 0
    with tempfile.TemporaryDirectory() as d:
        ks = keystore(r, d, ["agent_3", "world"])
        perm = os.path.join(ks, "enclaves", "agent_3", "permissions.p7s")
        with open(perm) as f:
            text = f.read()
        check("rt/robot_3/cmd_motion" in text, "the signed text is not in the file")
        with open(perm, "w") as f:
            f.write(text.replace("rt/robot_3/cmd_motion", "rt/robot_5/cmd_motion"))
        agent = [r.exe("levyswarm-agent"), PAPER, "--id", "3", "--domain", str(r.domain), *UDP]
        for how, args, env in (("--security", agent + ["--security", ks], None),
                               ("LEVYSWARM_SECURITY", agent, dict(os.environ, LEVYSWARM_SECURITY=ks))):
            p = subprocess.run(args, capture_output=True, text=True, timeout=60, env=env)
            err = p.stderr.strip()
            check(p.returncode == 1, f"{how}: a tampered permissions file was accepted (exit {p.returncode})")
            check(err.count("\n") == 0 and "permissions.p7s" in err and "signature" in err,
                  f"{how}: not one clear line: {err!r}")
            n += 1
        # A tampered governance.
        gov = os.path.join(ks, "enclaves", "world", "governance.p7s")
        with open(gov) as f:
            text = f.read()
        with open(gov, "w") as f:
            f.write(text.replace("<allow_unauthenticated_participants>false",
                                 "<allow_unauthenticated_participants>true"))
        p = subprocess.run([r.exe("levyswarm-world"), PAPER, "--domain", str(r.domain), "-q",
                            "--security", ks, *UDP], capture_output=True, text=True, timeout=60)
        check(p.returncode == 1 and "governance.p7s" in p.stderr and p.stderr.strip().count("\n") == 0,
              f"tampered governance: exit {p.returncode}: {p.stderr!r}")
        n += 1
        # An identity signed by another CA.
        other = keystore(r, os.path.join(d, "other"), ["agent_3"])
        shutil.copy(os.path.join(other, "enclaves", "agent_3", "cert.pem"),
                    os.path.join(ks, "enclaves", "world", "cert.pem"))
        p = subprocess.run([r.exe("levyswarm-world"), PAPER, "--domain", str(r.domain), "-q",
                            "--security", ks, *UDP], capture_output=True, text=True, timeout=60)
        check(p.returncode == 1 and "cert.pem" in p.stderr and p.stderr.strip().count("\n") == 0,
              f"foreign certificate: exit {p.returncode}: {p.stderr!r}")
        # A missing enclave names the command that makes it.
        p = subprocess.run([r.exe("levyswarm-agent"), PAPER, "--id", "4", "--domain", str(r.domain),
                            "--security", ks, *UDP], capture_output=True, text=True, timeout=60)
        check(p.returncode == 1 and "keys add" in p.stderr and "agent_4" in p.stderr,
              f"missing enclave: {p.stderr!r}")
        # Security through a Discovery Server, which Fast DDS 2.9 cannot do: refused at start
        # (not a silent 60 s barrier), by flag and by ROS_DISCOVERY_SERVER.
        fresh = keystore(r, os.path.join(d, "fresh"), ["agent_3"])
        agent = [r.exe("levyswarm-agent"), PAPER, "--id", "3", "--domain", str(r.domain), "-q",
                 "--security", fresh, *UDP]
        for how, args, env in (("--discovery-server", agent + ["--discovery-server", "127.0.0.1:11811"], None),
                               ("ROS_DISCOVERY_SERVER", agent,
                                dict(os.environ, ROS_DISCOVERY_SERVER="127.0.0.1:11811"))):
            p = subprocess.run(args, capture_output=True, text=True, timeout=60, env=env)
            check(p.returncode == 1 and "cannot secure discovery through a Discovery Server" in p.stderr
                  and p.stderr.strip().count("\n") == 0, f"{how} with security: exit {p.returncode}: {p.stderr!r}")
        n += 4
    return n


def secure_run(r, ks, extra=(), timeout=300):
    return Background(r, [r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--domain", str(r.domain),
                          "--security", ks, *extra])


def probe(r, robot, seconds, extra=()):
    return Background(r, [r.exe("levyswarm-bus-probe"), "--domain", str(r.domain), "--robot", str(robot),
                          "--seconds", str(seconds), *extra])


# Secure discovery in Fast DDS 2.9 leaves a robot's or the beacon's endpoints unmatched in about
# one run in ten, silently (docs/security.md, known problems); `levyswarm run --security` then
# starts again by itself (up to 3 attempts). The tests print the launcher's lines when it did.
def report_restarts(p):
    for line in p.stderr().splitlines():
        if "starting again" in line:
            print(line)


def start_times(r, p):
    """Polls while p runs; returns (start in s since boot, executable) of each world, beacon and
    agent process on r.domain, earliest first (the kernel's start time, 10 ms ticks)."""
    tick = os.sysconf("SC_CLK_TCK")
    seen = {}
    while p.p.poll() is None:
        for pid in our_processes(f"--domain {r.domain}"):
            exe = os.path.basename((argv_of(pid) or [""])[0])
            if pid in seen or exe not in ("levyswarm-world", "levyswarm-beacon", "levyswarm-agent"):
                continue
            start = stat_field(f"/proc/{pid}/stat", 22)  # starttime, in clock ticks since boot
            if start is not None:
                seen[pid] = (start / tick, exe)
        time.sleep(0.02)
    return sorted(seen.values())


def run_json_of(r, args, env=None, starts=None):
    """A run's JSON (the launcher's own restarts allowed, and printed); starts, if a list, gets
    start_times of its processes."""
    p = Background(r, args + ["--discovery-timeout", "30"], env=env)
    if starts is not None:
        starts.extend(start_times(r, p))
    rc = p.wait(400)
    report_restarts(p)
    check(rc == 0, f"the run failed (exit {rc}): {p.stderr()[-2000:]}")
    return json_of(p.stdout())


def run_with_probe(r, run_args, probe_args, robot, expect_rc=0):
    """Starts a run and the probe with it; returns (run JSON, probe JSON)."""
    run = Background(r, run_args + ["--discovery-timeout", "30"])
    # The probe starts with the run and tries for longer than the run lasts, restarts included.
    pr = probe(r, robot, 150, probe_args)
    rc = run.wait(400)
    pr.p.send_signal(signal.SIGINT)
    check(pr.wait(30) == 0, f"the probe failed: {pr.stderr()[-2000:]}")
    report_restarts(run)
    check(rc == expect_rc, f"the run exited {rc}, not {expect_rc}: {run.stderr()[-2000:]}")
    return json_of(run.stdout()), json_of(pr.stdout())


def test_intruder_without_identity(r):
    """With security, a participant without an identity discovers nothing and its forged
    commands never move a robot; without security the same intruder does (the control)."""
    with tempfile.TemporaryDirectory() as d:
        ks = keystore(r, d, all_names(6))
        ref = r.run_json([r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--embedded"])
        ds = []  # multicast discovery: the intruder needs no address
        run_args = [r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--domain", str(r.domain),
                    "--multicast"]
        # Control: no security, the intruder reads robot 2's sensors and commands it. The run
        # is not silently wrong: its commands answer steps the agent answered differently, so
        # the run says it is incomplete (exit 4).
        res, pj = run_with_probe(r, run_args, ds, 2, expect_rc=4)
        check(pj["matched"] > 0 and pj["frames"] > 0 and pj["forged"] > 0,
              f"control: the intruder reached nothing without security: {pj}")
        check(comparable(res) != comparable(ref), "control: forged commands changed nothing")
        check(res.get("complete") is False and "answers differing" in res.get("incomplete_reason", ""),
              f"control: a run with forged commands looks complete: {res}")
        # Security on: nothing.
        res, pj = run_with_probe(r, run_args + ["--security", ks], ds, 2)
        check(pj["participant"] == "created", f"the intruder could not even start: {pj}")
        check(pj["matched"] == 0 and pj["frames"] == 0, f"the intruder reached the swarm: {pj}")
        check(pj["discovered_participants"] == 0, f"the intruder discovered participants: {pj}")
        check(comparable(res) == comparable(ref), f"the secure run differs:\n{res}\n{ref}")
    return 4


def test_agent_cannot_command_another_robot(r):
    """agent_3's identity cannot read or command robot 5, not even with permissions it signed
    itself; the run is untouched."""
    with tempfile.TemporaryDirectory() as d:
        ks = keystore(r, d, all_names(6))
        ref = r.run_json([r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--embedded"])
        ds = []  # multicast discovery: the intruder needs no address
        run_args = [r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--domain", str(r.domain),
                    "--multicast", "--security", ks]
        # 1. agent_3's own keys: Fast DDS refuses the endpoints locally.
        res, pj = run_with_probe(r, run_args, ds + ["--security", ks, "--enclave", "agent_3"], 5)
        check(pj["participant"] == "created", f"agent_3's identity was refused: {pj}")
        check(pj["writer"].startswith("refused") and pj["reader"].startswith("refused"),
              f"agent_3 may use robot 5's topics: {pj}")
        check(pj["matched"] == 0 and pj["frames"] == 0, f"agent_3 reached robot 5: {pj}")
        check(comparable(res) == comparable(ref), f"the run differs:\n{res}\n{ref}")
        # 2. agent_3's identity with permissions for robot 5 signed by the intruder's own CA:
        #    it passes its own checks, the world refuses it.
        evil = os.path.join(d, "evil")
        keys(r, "init", evil)
        keys(r, "add", evil, "agent_5")
        forged = os.path.join(d, "forged")
        e = os.path.join(forged, "enclaves", "agent_3")
        shutil.copytree(os.path.join(ks, "enclaves", "agent_3"), e)
        with open(os.path.join(evil, "enclaves", "agent_5", "permissions.xml")) as f:
            xml = f.read().replace("CN=agent_5", "CN=agent_3").replace('name="agent_5"', 'name="agent_3"')
        with open(os.path.join(e, "permissions.xml"), "w") as f:
            f.write(xml)
        r.run(["openssl", "smime", "-sign", "-text", "-in", os.path.join(e, "permissions.xml"),
               "-out", os.path.join(e, "permissions.p7s"), "-signer",
               os.path.join(evil, "public", "ca.cert.pem"), "-inkey",
               os.path.join(evil, "private", "ca.key.pem")])
        shutil.copy(os.path.join(evil, "public", "ca.cert.pem"), os.path.join(e, "permissions_ca.cert.pem"))
        shutil.copy(os.path.join(evil, "enclaves", "governance.p7s"), os.path.join(e, "governance.p7s"))
        res, pj = run_with_probe(r, run_args, ds + ["--security", forged, "--enclave", "agent_3"], 5)
        check(pj["participant"] == "created" and pj["writer"] == "created",
              f"the forged permissions did not even pass locally (the test proves nothing): {pj}")
        check(pj["matched"] == 0 and pj["frames"] == 0, f"forged permissions reached robot 5: {pj}")
        check(comparable(res) == comparable(ref), f"the run differs:\n{res}\n{ref}")
    return 2


def test_secure_equals_insecure(r):
    """A run with security gives the same JSON (hash included) as without, by flag and by
    LEVYSWARM_SECURITY."""
    with tempfile.TemporaryDirectory() as d:
        ks = keystore(r, d, all_names(6))
        # The reference through the launcher's Discovery Server; the secure runs discover by
        # multicast, which the launcher chooses by itself (Fast DDS 2.9 cannot secure a server).
        ref = r.run_json([r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--domain", str(r.domain)])
        starts = []
        sec = run_json_of(r, [r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--domain", str(r.domain),
                               "--security", ks], starts=starts)
        check(comparable(sec) == comparable(ref), f"secure differs from insecure:\n{sec}\n{ref}")
        # A secure start spaces its processes 0.2 s apart (all at once, Fast DDS 2.9 missed an
        # endpoint in most starts): the first start's beacon and agents, each after the last.
        worlds = [t for t, exe in starts if exe == "levyswarm-world"]
        first = [(t, exe) for t, exe in starts if len(worlds) < 2 or t < worlds[1]]
        check([exe for _, exe in first][:2] == ["levyswarm-world", "levyswarm-beacon"] and len(first) == 8,
              f"the first start's processes: {first}")
        gaps = [round(b[0] - a[0], 2) for a, b in zip(first, first[1:])]
        check(min(gaps) >= 0.15, f"a secure start's processes started {gaps} s apart, expected 0.2")
        env_res = run_json_of(r, [r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--domain",
                                   str(r.domain)], env=dict(os.environ, LEVYSWARM_SECURITY=ks))
        check(comparable(env_res) == comparable(ref), f"LEVYSWARM_SECURITY run differs:\n{env_res}\n{ref}")
        # And the variable really turned security on: a keystore without the world refuses.
        shutil.rmtree(os.path.join(ks, "enclaves", "world"))
        p = Background(r, [r.exe("levyswarm"), "run", PAPER, *SMALL, "-q", "--domain", str(r.domain)],
                       env=dict(os.environ, LEVYSWARM_SECURITY=ks))
        check(p.wait(120) != 0 and "enclave 'world'" in p.stderr(), f"no world enclave: {p.stderr()}")
    return 3


# --- faults -------------------------------------------------------------------------------------

def trajectory(path):
    try:
        return read_trajectory(path)
    except ValueError as e:
        raise Failure(str(e))


def discovery_server(r):
    """A Discovery Server of our own, as the launcher runs one (multicast discovery on one host
    leaves robots unmatched now and then); returns the flags that make a process its client."""
    addr = f"127.0.0.1:{ds_port(r.domain)}"
    Background(r, [r.exe("levyswarm"), "discovery-server", "--listen", addr, "--domain", str(r.domain),
                   *UDP])
    time.sleep(0.5)
    return ["--discovery-server", addr]


def by_hand(r, common, world_extra=(), beacon_extra=(), robots=6):
    world = Background(r, [r.exe("levyswarm-world"), *common, *world_extra])
    beacon = Background(r, [r.exe("levyswarm-beacon"), *common, *beacon_extra])
    agents = {i: Background(r, [r.exe("levyswarm-agent"), *common, "--id", str(i), "-q"])
              for i in range(robots)}
    return world, beacon, agents


def test_killed_agent_stops_and_rejoins(r):
    """kill -9 of an agent mid-run: the world goes on, that body stands still from the first step
    without a command, the JSON names it, and a restarted agent drives it again."""
    with tempfile.TemporaryDirectory() as d:
        csv = os.path.join(d, "run.csv")
        common = [PAPER, "--seed", "1", "--robots", "6", "--targets", "8", "--max-time", "40",
                  "--domain", str(r.domain), *UDP, *discovery_server(r)]
        # Paced at 4x real time: unpaced, 40 simulated seconds take under a second, over before
        # the kill (pacing only waits; the result is the same).
        world, beacon, agents = by_hand(r, common, ["--step-deadline", "1", "--trajectory", csv,
                                                    "--pace", "4"])
        wait_for(lambda: "t = " in world.stderr() or world.p.poll() is not None, 120,
                 "the world to step")
        check(world.p.poll() is None, f"the world ended: {world.stderr()[-1000:]}")
        time.sleep(1.0)
        agents[3].p.send_signal(signal.SIGKILL)
        agents[3].wait(10)
        time.sleep(4.0)
        agents[3] = Background(r, [r.exe("levyswarm-agent"), *common, "--id", "3", "-q"])
        rc = world.wait(300)
        # Held commands: the result is not the trial's, and says so (exit 4, complete false).
        check(rc == 4, f"the world exited {rc}, expected 4 (incomplete): {world.stderr()[-2000:]}")
        for i, a in agents.items():
            check(a.wait(30) == 0, f"agent {i}: {a.stderr()[-500:]}")
        check(beacon.wait(30) == 0, beacon.stderr()[-500:])
        res = json_of(world.stdout())
        check(res["complete"] is False and "robot 3" in res["incomplete_reason"],
              f"complete {res['complete']}, reason {res.get('incomplete_reason')!r}")
        check(res["sim_time_s"] >= 39.9 or res["all_found"], "the run did not go on")
        held = {h["id"]: h for h in res["held_robots"]}
        check(3 in held, f"robot 3 not reported: {res['held_robots']}")
        h = held[3]
        dt = 0.032
        check(h["held_steps"] >= 2, f"robot 3 held only {h['held_steps']} steps")
        rows = trajectory(csv)[3]
        # Standing still: every step from the first held one to the last, within 1 mm (others
        # may push it, but not in this seed's few seconds).
        first_held = [p for p in rows if abs(p[1] - h["first_held_s"]) < dt / 2]
        check(first_held, "no pose at first_held_s")
        k0 = first_held[0][0]
        still = [p for p in rows if h["first_held_s"] <= p[1] <= h["last_held_s"] + dt / 2]
        x0, y0 = still[0][2], still[0][3]
        drift = max(abs(p[2] - x0) + abs(p[3] - y0) for p in still)
        check(drift < 1e-3, f"robot 3 moved {drift} m while it had no brain")
        # It was driving just before (the agent was alive) and drives again after the restart.
        before = [p for p in rows if p[0] < k0][-20:]
        check(max(abs(p[2] - before[-1][2]) + abs(p[3] - before[-1][3]) for p in before) > 1e-3,
              "robot 3 stood still before the kill: the test proves nothing")
        after = [p for p in rows if p[1] > h["last_held_s"] + dt / 2]
        check(after and max(abs(p[2] - x0) + abs(p[3] - y0) for p in after) > 1e-2,
              "robot 3 never moved again after its agent restarted")
        # Within 0.5 s of simulated time of the last command, the body stands still: it is held
        # from the very next control step.
        prev = [p for p in rows if p[0] == k0 - 1]
        check(prev and h["first_held_s"] - prev[0][1] <= 0.5, "the stop came later than 0.5 s")
        others = [i for i in held if i != 3]
        return 1 + (0 if others else 0)


def test_killed_beacon_restores_targets(r):
    """kill -9 of the beacon mid-run: restarted with its state file it restores every target's
    state, and no found target is forgotten."""
    with tempfile.TemporaryDirectory() as d:
        state = os.path.join(d, "beacon.state")
        common = [PAPER, "--seed", "1", "--robots", "10", "--targets", "8", "--max-time", "120",
                  "--domain", str(r.domain), *UDP, *discovery_server(r)]
        ref = r.run_json([r.exe("levyswarm"), "run", PAPER, "--seed", "1", "--robots", "10",
                          "--targets", "8", "--max-time", "120", "-q", "--embedded"])
        world, beacon, agents = by_hand(r, common, ["-q"], ["--state", state], robots=10)

        def found_in_state():
            try:
                with open(state) as f:
                    lines = f.read().splitlines()
                return int(lines[1].split()[5]) if len(lines) >= 2 else 0
            except (OSError, IndexError, ValueError):
                return 0

        wait_for(lambda: found_in_state() >= 2, 240, "two finds in the beacon's state file")
        beacon.p.send_signal(signal.SIGKILL)
        beacon.wait(10)
        with open(state) as f:
            lines = f.read().splitlines()
        known = {}
        for line in lines[2:]:
            tid, by, at_s, _, now, finds = line.split()
            check(now == "1" and finds == "1", f"state file: a found target's line {line!r}")
            known[int(tid)] = (int(by), float(at_s))
        check(len(known) >= 2, f"state file: {lines}")
        time.sleep(1.0)
        beacon = Background(r, [r.exe("levyswarm-beacon"), *common, "--state", state])
        rc = world.wait(300)
        check(rc == 0, f"the world failed after the beacon restart: {world.stderr()[-2000:]}")
        check(beacon.wait(30) == 0, f"restarted beacon: {beacon.stderr()[-1000:]}")
        for i, a in agents.items():
            check(a.wait(30) == 0, f"agent {i}: {a.stderr()[-500:]}")
        check(f"restored {len(known)} found target(s)" in beacon.stderr(), beacon.stderr())
        res = json_of(world.stdout())
        finds = {f["id"]: f for f in res["finds"]}
        for tid, (by, at_s) in known.items():
            f = finds[tid]
            check(f["found"] and f["found_by"] == by and abs(f["found_at_s"] - at_s) < 1e-9,
                  f"target {tid} forgotten or changed: {f}, was found by {by} at {at_s}")
            ref_f = [x for x in ref["finds"] if x["id"] == tid][0]
            check(ref_f["found_by"] == by and abs(ref_f["found_at_s"] - at_s) < 1e-9,
                  f"target {tid}: the distributed find differs from the embedded one")
        check(not os.path.exists(state), "the state file outlived the run")
        return len(known)


def test_bad_commands_rejected(r):
    """A brain that sends only NaN, Inf, huge, mis-stamped and stale commands, and claims for a
    robot that does not exist: all rejected and counted, its body never moves, the run goes on."""
    with tempfile.TemporaryDirectory() as d:
        csv = os.path.join(d, "run.csv")
        # Mis-stamped and stale commands answer no step: each such step waits the deadline.
        common = [PAPER, "--seed", "1", "--robots", "6", "--targets", "8", "--max-time", "8",
                  "--domain", str(r.domain), *UDP, *discovery_server(r)]
        world = Background(r, [r.exe("levyswarm-world"), *common, "--step-deadline", "0.2",
                               "--trajectory", csv])
        beacon = Background(r, [r.exe("levyswarm-beacon"), *common])
        agents = [Background(r, [r.exe("levyswarm-agent"), *common, "--id", str(i), "-q"])
                  for i in (0, 1, 3, 4, 5)]
        bad = probe(r, 2, 600, ["--bad", *UDP, *common[-2:]])
        rc = world.wait(400)
        # Refused commands: the run says it is incomplete (exit 4) and why.
        check(rc == 4, f"the world exited {rc}, expected 4 (incomplete): {world.stderr()[-2000:]}")
        bad.p.send_signal(signal.SIGINT)
        check(bad.wait(30) == 0, bad.stderr())
        for a in agents + [beacon]:
            check(a.wait(30) == 0, a.stderr()[-500:])
        res = json_of(world.stdout())
        pj = json_of(bad.stdout())
        check(pj["frames"] > 10 and pj["forged"] > 10, f"the bad brain sent little: {pj}")
        m = re.search(r"commands refused: (\d+) bad stamp, (\d+) non-finite, (\d+) out of range, "
                      r"(\d+) stale", world.stderr())
        check(m, f"no count of refused commands: {world.stderr()[-1000:]}")
        bad_stamp, non_finite, out_of_range, stale = map(int, m.groups())
        check(bad_stamp > 0 and non_finite > 0 and out_of_range > 0 and stale > 0,
              f"not every kind was counted: {m.group(0)}")
        check(res["rejected_commands"] == bad_stamp + non_finite + out_of_range,
              f"rejected_commands {res['rejected_commands']} vs {m.group(0)}")
        check(res["claims_rejected"] > 0, "claims of a robot that does not exist were not rejected")
        rows = trajectory(csv)[2]
        x0, y0 = rows[0][2], rows[0][3]
        drift = max(abs(p[2] - x0) + abs(p[3] - y0) for p in rows)
        # It can only be pushed by another robot; a single accepted command would move it more.
        check(drift < 1e-3, f"robot 2 moved {drift} m on bad commands")
        moved = trajectory(csv)[0]
        check(max(abs(p[2] - moved[0][2]) + abs(p[3] - moved[0][3]) for p in moved) > 0.1,
              "robot 0 did not move either: the test proves nothing")
        held = {h["id"] for h in res["held_robots"]}
        check(2 in held, f"robot 2 not reported held: {res['held_robots']}")
        check(res["complete"] is False and "commands refused" in res["incomplete_reason"],
              f"complete {res['complete']}, reason {res.get('incomplete_reason')!r}")
    return 5


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}


if __name__ == "__main__":
    run_main(TESTS, __doc__, default_domain=206, span=1)
