#!/usr/bin/python3
"""Real time through a slow link: a mixed swarm at --pace 1 whose real robot sits behind a delayed
link, and what stops that robot when something fails.

Two network namespace hosts on a bridge: A runs the world (robots 0-1 simulated, --simulate 0-1
--pace 1), the beacon and all three agents, among them robot 2's brain; C runs robot 2's body:
levyswarm-bridge and a Thymio (asebaplayground, behind an asebaswitch so that an Aseba client
of our own reads its motors). levyswarm-link-emulator holds every UDP packet of C's link, both
ways, for the one-way delay, so each frame from the body to its brain and each command back
crosses it once. The link is measured from outside the emulator (a UDP echo C -> A).

Per delay:
  pace      a 12 s mixed run: the world's wall time against simulated time, held commands, and
            the bridge's sense to act (a frame's reading to its command's arrival);
  far       the same run with the simulated robots' agents on C too (every lockstep step then
            crosses the link), at actuation delay d = 0 and at the smallest d whose (d + 1) x 32
            ms covers the measured round trip (docs/multi-host.md);
  agent     robot 2's agent killed (kill -9), N times: time until the motors read (0, 0);
  world     the world killed while everything else runs, N times (each a fresh run);
  link      every packet of C's link dropped (iptables), N times (the bridge's command deadline;
            the robot's own failsafe is on C's side of the cut and does not fire).
Prints one line per measurement and a Markdown table at the end (also to --out).

Usage: bench/pace_delay.py [--bin DIR] [--delays 0,20,50] [--jitter MS] [--repeats N] [--out FILE]
Needs root, ip netns, iptables-legacy and the Debian package aseba. Quiet machine.
"""
import argparse
import ctypes
import json
import os
import re
import signal
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests", "system"))
import hw_bridge_tests as hw  # noqa: E402  (the playground, the switch and the Aseba observer)

ADDR = {"a": "10.233.0.1", "c": "10.233.0.3"}
UDP_ECHO = os.path.join(ROOT, "tests", "system", "udp_echo.py")
CLONE_NEWNET = 0x40000000


def sh(*args, check=True):
    return subprocess.run(list(args), check=check, capture_output=True, text=True)


class Hosts:
    """Namespaces A and C on a bridge; this process moves into C (its observer lives there)."""

    def __init__(self, tag):
        self.tag = tag
        self.ns = {h: f"{tag}{h}" for h in "ac"}
        self.br = f"{tag}br"
        sh("ip", "netns", "add", self.br)
        sh("ip", "-n", self.br, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0")
        sh("ip", "-n", self.br, "link", "set", "br0", "up")
        for h, ns in self.ns.items():
            sh("ip", "netns", "add", ns)
            sh("ip", "link", "add", ns, "netns", ns, "type", "veth", "peer", "name", f"port_{h}", "netns", self.br)
            sh("ip", "-n", ns, "link", "set", ns, "name", "eth0")
            sh("ip", "-n", ns, "addr", "add", f"{ADDR[h]}/24", "dev", "eth0")
            sh("ip", "-n", ns, "link", "set", "eth0", "up")
            sh("ip", "-n", ns, "link", "set", "lo", "up")
            sh("ip", "-n", ns, "route", "add", "224.0.0.0/4", "dev", "eth0")
            sh("ip", "-n", self.br, "link", "set", f"port_{h}", "master", "br0")
            sh("ip", "-n", self.br, "link", "set", f"port_{h}", "up")
        libc = ctypes.CDLL(None, use_errno=True)
        fd = os.open(f"/run/netns/{self.ns['c']}", os.O_RDONLY)
        if libc.setns(fd, CLONE_NEWNET) != 0:
            raise OSError(ctypes.get_errno(), "setns into host C")
        os.close(fd)

    def run_in(self, h, args, **kw):
        return subprocess.Popen(["ip", "netns", "exec", self.ns[h], *args], **kw)

    def iptables(self, *args):
        sh("ip", "netns", "exec", self.ns["c"], "iptables-legacy", *args)

    def close(self):
        for ns in [*self.ns.values(), self.br]:
            sh("ip", "netns", "del", ns, check=False)


class Emulated:
    """levyswarm-link-emulator on C's link, both ways (queue 1 out, 2 in); nothing at 0 ms."""

    def __init__(self, hosts, bin_dir, delay_ms, jitter_ms, tmp):
        self.hosts, self.procs = hosts, []
        if delay_ms == 0 and jitter_ms == 0:
            return
        spec = f"delay={delay_ms}" + (f",jitter={jitter_ms},dist=uniform" if jitter_ms else "")
        for q, chain, flag in ((1, "OUTPUT", "-o"), (2, "INPUT", "-i")):
            hosts.iptables("-A", chain, flag, "eth0", "-p", "udp", "-j", "NFQUEUE", "--queue-num", str(q),
                           "--queue-bypass")
            err = os.path.join(tmp, f"emulator{q}.err")
            p = hosts.run_in("c", [os.path.join(bin_dir, "levyswarm-link-emulator"), "--queue", str(q), "--seed",
                                   str(q), "--link", spec], stdout=subprocess.DEVNULL, stderr=open(err, "w"))
            self.procs.append(p)
            deadline = time.monotonic() + 5
            while "ready" not in open(err).read():
                if time.monotonic() > deadline or p.poll() is not None:
                    raise RuntimeError(f"link emulator {q}: {open(err).read()}")
                time.sleep(0.05)

    def close(self):
        for p in self.procs:
            p.terminate()
            p.wait(10)
        self.hosts.iptables("-F", "OUTPUT")
        self.hosts.iptables("-F", "INPUT")


def echo_rtt(hosts):
    """The UDP echo C -> A: 50 probes, median and p99 round trip in ms."""
    out = sh("ip", "netns", "exec", hosts.ns["c"], "/usr/bin/python3", UDP_ECHO, "probe", ADDR["a"], "9999", "50",
             "50").stdout
    r = json.loads(out)["rtt_ms"]
    return r["median"], r["p99"]


def stop(procs, sig=signal.SIGTERM, timeout=10):
    for p in procs:
        if p.poll() is None:
            p.send_signal(sig)
    for p in procs:
        try:
            p.wait(timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


class Bench:
    def __init__(self, a, hosts, tmp):
        self.a, self.hosts, self.tmp = a, hosts, tmp
        self.domain = 40
        self.exe = lambda name: os.path.join(a.bin, name)

    def common(self, max_time, d=0):
        return [hw.THYMIO_SCENARIO, "--targets", "3", "--robots", "3", "--max-time", str(max_time),
                "--domain", str(self.domain), "--dds-participant-profile", "levyswarm_udp",
                "--set", f"lockstep.actuation_delay_steps={d}"]

    def bridge(self, switch, log):
        return subprocess.Popen([self.exe("levyswarm-bridge"), hw.THYMIO_BRIDGE, "--id", "2", "--address",
                                 f"127.0.0.1:{switch}", "--domain", str(self.domain), "--dds-participant-profile",
                                 "levyswarm_udp"], stdout=subprocess.DEVNULL, stderr=open(log, "w"))

    def swarm(self, max_time, tag, with_world=True, far=False, d=0):
        """Beacon and agents 0-2 on A (far: agents 0-1 on C) and the world, paced: (world, others)."""
        run = self.common(max_time, d)
        others = [self.hosts.run_in("a", [self.exe("levyswarm-beacon"), *run, "-q"], stderr=subprocess.DEVNULL)]
        for i in range(3):
            log = open(os.path.join(self.tmp, f"{tag}.agent{i}.log"), "w")
            others.append(self.hosts.run_in("c" if far and i < 2 else "a",
                                            [self.exe("levyswarm-agent"), *run, "--id", str(i)], stderr=log))
        world = None
        if with_world:
            world = self.hosts.run_in("a", [self.exe("levyswarm-world"), *run, "--simulate", "0-1", "--pace", "1"],
                                      stdout=open(os.path.join(self.tmp, f"{tag}.world.json"), "w"),
                                      stderr=open(os.path.join(self.tmp, f"{tag}.world.log"), "w"))
        return world, others

    def pace(self, switch, far=False, d=0):
        """A 12 s mixed run at --pace 1: the world's result and timing, the bridge's sense to act."""
        self.domain += 1
        blog = os.path.join(self.tmp, "pace.bridge.log")
        b = self.bridge(switch, blog)
        world, others = self.swarm(12, "pace", far=far, d=d)
        rtt = echo_rtt(self.hosts)
        world.wait(120)
        stop(others)
        stop([b], signal.SIGINT)
        res = json.load(open(os.path.join(self.tmp, "pace.world.json")))
        timing = re.search(r"timing: .*", open(os.path.join(self.tmp, "pace.world.log")).read())
        berr = open(blog).read()
        m = re.search(r"(\d+) frames, (\d+) commands .* sense to act .*: median (\d+) ms, p99 (\d+) ms", berr)
        if not m:
            raise RuntimeError(f"no bridge summary: {berr[-800:]}")
        return {"rtt": rtt, "sim_s": res["sim_time_s"], "wall_s": res["wall_time_s"],
                "held": res["held_commands"], "frames": int(m.group(1)), "commands": int(m.group(2)),
                "sense_to_act_ms": (int(m.group(3)), int(m.group(4))),
                "timing": timing.group(0) if timing else ""}

    def kills(self, switch, eyes, what):
        """Time from the failure to motors (0, 0), self.a.repeats times."""
        self.domain += 1
        out = []
        b = self.bridge(switch, os.path.join(self.tmp, f"{what}.bridge.log"))
        try:
            if what in ("agent", "link"):
                _, others = self.swarm(3600, what, with_world=False)
                agent = others[3]
                for i in range(self.a.repeats):
                    if what == "agent" and i > 0:
                        agent = self.hosts.run_in("a", [self.exe("levyswarm-agent"), *self.common(3600), "--id", "2",
                                                        "-q"])
                        others.append(agent)
                    hw.wait_moving(eyes, 30, f"before {what} failure {i}")
                    time.sleep(0.5)
                    if what == "agent":
                        t = time.monotonic()
                        agent.kill()
                        out.append(hw.time_to_stop(eyes, t))
                        agent.wait()
                    else:
                        t = time.monotonic()
                        self.hosts.iptables("-I", "OUTPUT", "1", "-o", "eth0", "-j", "DROP")
                        self.hosts.iptables("-I", "INPUT", "1", "-i", "eth0", "-j", "DROP")
                        out.append(hw.time_to_stop(eyes, t))
                        time.sleep(1.0)
                        self.hosts.iptables("-D", "OUTPUT", "-o", "eth0", "-j", "DROP")
                        self.hosts.iptables("-D", "INPUT", "-i", "eth0", "-j", "DROP")
                stop(others)
            else:  # world: each kill a fresh run
                for i in range(self.a.repeats):
                    world, others = self.swarm(3600, f"world{i}")
                    hw.wait_moving(eyes, 30, f"before world kill {i}")
                    time.sleep(1.0)
                    t = time.monotonic()
                    world.kill()
                    out.append(hw.time_to_stop(eyes, t))
                    world.wait()
                    stop(others)
        finally:
            stop([b], signal.SIGINT)
        return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    ap.add_argument("--delays", default="0,20,50", help="one-way delays of C's link, ms (default 0,20,50)")
    ap.add_argument("--jitter", type=int, default=0, help="uniform jitter, +/- ms (default 0)")
    ap.add_argument("--repeats", type=int, default=5, help="failures of each kind per delay (default 5)")
    ap.add_argument("--out", help="also write the Markdown table here")
    a = ap.parse_args()
    if os.geteuid() != 0:
        sys.exit("pace_delay: needs root (network namespaces)")
    for tool in ("asebaplayground", "asebaswitch", "iptables-legacy"):
        if not hw.shutil.which(tool):
            sys.exit(f"pace_delay: needs {tool}")
    tmp = tempfile.mkdtemp(prefix="levyswarm-pace-bench-")
    hosts = Hosts(f"lpd{os.getpid() % 10000}")
    helpers, observers = [], []
    rows = []
    try:
        echo = hosts.run_in("a", ["/usr/bin/python3", UDP_ECHO, "serve", "9999"])
        helpers.append(echo)
        playground, ports, env = hw.start_playground(hw.shutil.which("asebaplayground"), tmp)
        helpers.append(playground)
        hw.AsebaObserver(ports[2]).close()
        switch, eyes = hw.start_switch(env, tmp, ports[0], helpers)
        observers.append(eyes)
        bench = Bench(a, hosts, tmp)
        for delay in [int(x) for x in a.delays.split(",")]:
            link = Emulated(hosts, a.bin, delay, a.jitter, tmp)
            try:
                p = bench.pace(switch)
                print(f"delay {delay} ms: echo {p['rtt'][0]:.1f} ({p['rtt'][1]:.1f}) ms; pace: {p['sim_s']} s "
                      f"simulated in {p['wall_s']} s, held {p['held']}; bridge {p['frames']} frames, "
                      f"{p['commands']} commands, sense to act median {p['sense_to_act_ms'][0]} ms, "
                      f"p99 {p['sense_to_act_ms'][1]} ms; {p['timing']}", flush=True)
                far = {}
                for d in sorted({0, max(0, -(-int(p["rtt"][1] + 2) // 32) - 1)}):
                    far[d] = bench.pace(switch, far=True, d=d)
                    print(f"delay {delay} ms, simulated robots' agents on C, d = {d}: {far[d]['sim_s']} s simulated "
                          f"in {far[d]['wall_s']} s, held {far[d]['held']}; {far[d]['timing']}", flush=True)
                stops = {w: bench.kills(switch, eyes, w) for w in ("agent", "world", "link")}
                for w, xs in stops.items():
                    print(f"delay {delay} ms: {w} failure -> motors stopped after (s): "
                          + " ".join(f"{x:.3f}" for x in xs), flush=True)
            finally:
                link.close()
            span = lambda xs: f"{min(xs):.2f}-{max(xs):.2f}"  # noqa: E731
            far_text = "; ".join(f"d = {d}: {f['wall_s'] / f['sim_s']:.2f}" for d, f in far.items())
            rows.append(f"| {delay} ms | {p['rtt'][0]:.1f} ({p['rtt'][1]:.1f}) | {p['wall_s'] / p['sim_s']:.3f} | "
                        f"{far_text} | {p['held']} | {p['sense_to_act_ms'][0]} ({p['sense_to_act_ms'][1]}) | "
                        f"{span(stops['agent'])} | {span(stops['world'])} | {span(stops['link'])} |")
    finally:
        for o in observers:
            o.close()
        hw.stop_helpers(helpers)
        hosts.close()
        hw.shutil.rmtree(tmp, ignore_errors=True)
    table = ("| one-way delay (C's link) | UDP echo C-A, median (p99) ms | wall / simulated time at --pace 1 | "
             "the same, simulated robots' agents across the link | "
             "held commands | sense to act at the bridge, median (p99) ms | agent killed: stop after s | "
             f"world killed: stop after s | link cut: stop after s |\n|---|---|---|---|---|---|---|---|---|\n"
             + "\n".join(rows))
    print("\n" + table)
    if a.out:
        with open(a.out, "w") as f:
            f.write(table + "\n")


if __name__ == "__main__":
    main()
