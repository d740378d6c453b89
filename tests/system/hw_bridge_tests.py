#!/usr/bin/python3
"""System tests of levyswarm-bridge against peers nobody on this project wrote.

thymio_playground: Debian's asebaplayground simulates Thymio II robots in a walled arena and
serves each over Aseba TCP; bridges and unchanged agents drive them; an observer of our own
reads the robots' variables straight from the playground. mavlink_emulator: the bridge drives
levyswarm-mav-emulator, and node-mavlink (npm) decodes every datagram both ways.

Every process started here is stopped by pid; the checks for leftovers are system_tests.py's.
"""
import json
import math
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from system_tests import Failure, check, mapped_shm, ours_by_port, run_main, shm_segments  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
HERE = os.path.dirname(os.path.abspath(__file__))
ARENA = os.path.join(HERE, "data", "thymio_arena.playground")
THYMIO_SCENARIO = os.path.join(ROOT, "config", "thymio.yaml")
THYMIO_BRIDGE = os.path.join(ROOT, "config", "bridges", "thymio-playground.yaml")
ROV_SCENARIO = os.path.join(ROOT, "config", "bluerov2.yaml")
ROV_BRIDGE = os.path.join(ROOT, "config", "bridges", "bluerov2.yaml")
NPM_DIR = os.path.join(HERE, "mavlink")
TIMEOUT_S = 0.35  # the bridge's default command timeout


def free_port(kind=socket.SOCK_STREAM):
    s = socket.socket(socket.AF_INET, kind)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


class AsebaObserver:
    """A minimal Aseba client of our own: finds the variables in the node's description and
    reads or writes them (the test's eyes on the playground, independent of the bridge)."""

    def __init__(self, port, timeout=10.0, attempts=20):
        deadline = time.monotonic() + timeout
        while True:
            try:
                self.s = socket.create_connection(("127.0.0.1", port), timeout=2)
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise Failure(f"asebaplayground does not serve port {port}")
                time.sleep(0.2)
        self.s.settimeout(10)  # generous: the playground shares two cores with everything else
        self.buf = b""
        # LIST_NODES until a node answers: behind an asebaswitch that has not reached the
        # robot yet, the first one goes nowhere.
        for attempt in range(attempts):
            self._send(0xA011, [5])
            self.s.settimeout(1)
            try:
                self.node = self._wait(lambda src, t, p: t == 0x900C)[0]
                break
            except TimeoutError:
                if attempt == attempts - 1:
                    self.s.close()
                    raise Failure(f"no Aseba node answers on port {port}")
        self.s.settimeout(10)
        self._send(0xA010, [self.node, 5])  # GET_NODE_DESCRIPTION
        src, t, p = self._wait(lambda src, t, p: t == 0x9000)
        n = p[0]
        count = struct.unpack("<H", p[1 + n + 8:1 + n + 10])[0]
        self.vars, offset = {}, 0
        while len(self.vars) < count:
            src, t, p = self._wait(lambda src, t, p: t == 0x9001)
            size = struct.unpack("<H", p[:2])[0]
            name = p[3:3 + p[2]].decode()
            self.vars[name] = (offset, size)
            offset += size

    def _send(self, t, words):
        p = struct.pack(f"<{len(words)}H", *[w & 0xFFFF for w in words])
        self.s.sendall(struct.pack("<HHH", len(p), 0, t) + p)

    def _wait(self, want):
        while True:
            while len(self.buf) >= 6:
                ln, src, t = struct.unpack("<HHH", self.buf[:6])
                if len(self.buf) < 6 + ln:
                    break
                p, self.buf = self.buf[6:6 + ln], self.buf[6 + ln:]
                if want(src, t, p):
                    return src, t, p
            chunk = self.s.recv(4096)
            if not chunk:
                raise Failure("asebaplayground closed the observer's connection")
            self.buf += chunk

    def drain(self):
        """Drops queued messages (answers to other clients of the same switch, late ones)."""
        self.s.setblocking(False)
        try:
            while True:
                chunk = self.s.recv(65536)
                if not chunk:
                    break
                self.buf += chunk
        except BlockingIOError:
            pass
        finally:
            self.s.settimeout(10)
        # Whole messages go; a partial one stays for the framing.
        while len(self.buf) >= 6:
            ln = struct.unpack("<H", self.buf[:2])[0]
            if len(self.buf) < 6 + ln:
                break
            self.buf = self.buf[6 + ln:]

    def get(self, name):
        self.drain()
        off, size = self.vars[name]
        self._send(0xA00B, [self.node, off, size])
        # Behind a switch other clients' answers come too: same start and length only.
        _, _, p = self._wait(lambda src, t, p: t == 0x9005 and struct.unpack("<H", p[:2])[0] == off
                             and len(p) == 2 + 2 * size)
        return list(struct.unpack(f"<{size}h", p[2:2 + 2 * size]))

    def get_block(self, first, last):
        """Variables first..last, which the description must lay out one after another."""
        self.drain()
        off, size = self.vars[first]
        end = self.vars[last][0] + self.vars[last][1]
        self._send(0xA00B, [self.node, off, end - off])
        _, _, p = self._wait(lambda src, t, p: t == 0x9005 and struct.unpack("<H", p[:2])[0] == off
                             and len(p) == 2 + 2 * (end - off))
        return list(struct.unpack(f"<{end - off}h", p[2:2 + 2 * (end - off)]))

    def set(self, name, values):
        off, _ = self.vars[name]
        self._send(0xA00C, [self.node, off] + list(values))

    def close(self):
        self.s.close()


class Recorder(threading.Thread):
    """Samples one robot's prox.horizontal, wheel targets and speeds at about 20 Hz."""

    def __init__(self, observer):
        super().__init__(daemon=True)
        self.o = observer
        self.samples = []  # (t, prox[7], (left, right) targets, (left, right) speeds)
        self.stop = threading.Event()
        self.error = None

    def run(self):
        try:
            while not self.stop.is_set():
                t = time.monotonic()
                prox = self.o.get("prox.horizontal")
                m = self.o.get_block("motor.left.target", "motor.right.speed")
                v = self.o.vars
                at = lambda name: m[v[name][0] - v["motor.left.target"][0]]
                targets = (at("motor.left.target"), at("motor.right.target"))
                speeds = (at("motor.left.speed"), at("motor.right.speed"))
                self.samples.append((t, prox, targets, speeds))
                time.sleep(0.05)
        except Exception as e:  # reported by the test, never swallowed
            self.error = e


CONTACT = 4400  # raw front prox at which the robot touches a wall (asebaplayground 1.6.99)


def contact_stats(samples):
    """Fraction of samples touching something ahead, and the longest contact, in s."""
    touching, longest, start = 0, 0.0, None
    for t, prox, _, _ in samples:
        if max(prox[:5]) >= CONTACT:
            touching += 1
            start = t if start is None else start
            longest = max(longest, t - start)
        else:
            start = None
    return touching / max(1, len(samples)), longest


# Segments of processes the tests kill -9 (Fast DDS cannot remove them): removed at the end,
# once no process of ours maps them.
KILLED_SEGMENTS = set()


def shm_mapped_by(pid):
    names = set()
    with open(f"/proc/{pid}/maps") as f:
        for line in f:
            i = line.find("/dev/shm/")
            if i >= 0:
                names.add(line[i + 9:].split()[0])
    return names


def remove_segments(names):
    """Removes a killed process's Fast DDS segments (and their lock files) that no live
    process maps any more."""
    live = mapped_shm()
    for n in names:
        for f in (n, n + "_el", n + "_sl"):
            if ("fastrtps" in f or "fast_datasharing" in f) and f not in live:
                try:
                    os.unlink(os.path.join("/dev/shm", f))
                except FileNotFoundError:
                    pass


def start_playground(exe, tmp):
    """asebaplayground, headless, serving ARENA's three Thymios on free ports, with its files in
    tmp; returns (process, ports, the environment its helpers run in)."""
    ports = [free_port() for _ in range(3)]
    arena = open(ARENA).read()
    for old, new in zip(("33333", "33334", "33335"), ports):
        arena = arena.replace(f'port="{old}"', f'port="{new}"')
    arena_file = os.path.join(tmp, "arena.playground")
    with open(arena_file, "w") as f:
        f.write(arena)
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen", HOME=tmp, XDG_DATA_HOME=tmp,
               XDG_RUNTIME_DIR=tmp, XDG_CONFIG_HOME=tmp)
    playground = subprocess.Popen([exe, arena_file], stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL, env=env, cwd=tmp)
    return playground, ports, env


def finish(p, sig=signal.SIGINT, timeout=15):
    if p.poll() is None:
        p.send_signal(sig)
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        stacks = stacks_of(p.pid)
        p.kill()
        out, err = p.communicate()
        raise Failure(f"pid {p.pid} ({' '.join(p.args[:1] + p.args[-4:])}) did not stop within "
                      f"{timeout} s of signal {sig}; its log: {err[-600:]}\nits threads:\n{stacks}")
    return p.returncode, out, err


def stacks_of(pid):
    """Where a hung process's threads are (gdb, if installed), for the failure message."""
    if shutil.which("gdb") is None:
        return "(gdb not installed)"
    try:
        bt = subprocess.run(["gdb", "-p", str(pid), "-batch", "-ex", "thread apply all bt 8"],
                            capture_output=True, text=True, timeout=30).stdout
    except subprocess.TimeoutExpired:
        return "(gdb timed out)"
    return "\n".join(l for l in bt.splitlines() if l.startswith(("Thread", "#")))[-4000:]


def test_thymio_playground(r):
    """Thymios in asebaplayground move, avoid the walls through Aseba, and stop within the
    timeout once their agent is killed."""
    exe = shutil.which("asebaplayground")
    check(exe is not None and shutil.which("asebaswitch") is not None,
          "asebaplayground/asebaswitch not installed (Debian package aseba; deploy/scripts/setup.sh)")
    tmp = tempfile.mkdtemp(prefix="levyswarm_thymio_")
    helpers = []  # asebaplayground and the asebaswitches, stopped by pid at the end
    observers = []
    try:
        playground, ports, env = start_playground(exe, tmp)
        helpers.append(playground)
        # The playground serves one client per robot (a second connection drops the first), so
        # each driven robot gets an asebaswitch, as a real Thymio does: bridge and observer
        # both connect to the switch.
        # The blind robot's observer connects first: once it is served, the playground is up.
        # (Robots 0 and 1 are not probed: a robot the playground has served and dropped did not
        # always take a new client, which the switch is.)
        blind = AsebaObserver(ports[2])
        switched = []
        observers = []
        for i in range(2):
            # An asebaswitch sometimes never reaches its robot (seen about 1 start in 6 here);
            # a second one is tried before the test gives up.
            for attempt in range(2):
                port = free_port()
                sw = subprocess.Popen(
                    [shutil.which("asebaswitch"), "-p", str(port), f"tcp:host=127.0.0.1;port={ports[i]}"],
                    stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=tmp)
                helpers.append(sw)
                try:
                    observers.append(AsebaObserver(port, attempts=8))
                    switched.append(port)
                    break
                except Failure:
                    print(f"asebaswitch for robot {i} never reached it; trying another")
                    sw.terminate()
                    sw.wait(10)
                    if attempt == 1:
                        raise
        observers.append(blind)
        check(all("prox.horizontal" in o.vars and o.vars["prox.horizontal"][1] == 7 for o in observers),
              "the playground's Thymios have no prox.horizontal[7]")
        recorders = [Recorder(o) for o in observers]
        for rec in recorders:
            rec.start()
        # The third Thymio has no brain: driven straight on by the observer, it shows what
        # running into a wall without avoidance looks like.
        observers[2].set("motor.left.target", [200])
        observers[2].set("motor.right.target", [200])

        common = ["--domain", str(r.domain), "-q"]
        bridges = [r.start([r.exe("levyswarm-bridge"), THYMIO_BRIDGE, "--id", str(i),
                             "--address", f"127.0.0.1:{switched[i]}", "--domain", str(r.domain)])
                   for i in range(2)]
        agents = [r.start([r.exe("levyswarm-agent"), THYMIO_SCENARIO, "--id", str(i), *common])
                  for i in range(2)]
        run_s = 40.0
        time.sleep(run_s)
        for p in bridges + agents:
            if p.poll() is not None:
                raise Failure(f"{' '.join(p.args[:3])} exited early: {p.communicate()[1][-2000:]}")
        for rec in recorders:
            check(rec.error is None, f"observer failed: {rec.error}")

        if os.environ.get("LEVYSWARM_DUMP_SAMPLES"):
            with open(os.environ["LEVYSWARM_DUMP_SAMPLES"], "w") as f:
                json.dump([rec.samples for rec in recorders], f)
        for i in range(2):
            s = recorders[i].samples
            check(len(s) > run_s * 5, f"robot {i}: only {len(s)} observer samples")
            forward = sum(1 for _, _, _, sp in s if sp[0] > 20 and sp[1] > 20) / len(s)
            turning = sum(1 for _, _, _, sp in s if abs(sp[0] - sp[1]) > 20) / len(s)
            print(f"robot {i}: {len(s)} samples, forward {forward:.0%}, turning {turning:.0%}")
            # Levy steps alternate with 1 s turns, and avoidance turns too.
            check(forward > 0.1, f"robot {i}: drove forward in only {forward:.0%} of the samples")
            check(forward + turning > 0.6, f"robot {i}: wheels still in {1 - forward - turning:.0%} of the samples")
            near = [x for x in s if max(x[1][:5]) >= 3000]  # a wall or the box within ~6 cm
            check(near, f"robot {i}: never came near a wall in {run_s:.0f} s (arena too big?)")
            frac, longest = contact_stats(s)
            print(f"robot {i}: forward {forward:.0%}, near a wall in {len(near)} samples, "
                  f"touching {frac:.1%}, longest contact {longest:.1f} s")
            check(longest < 3.0, f"robot {i}: stuck against a wall for {longest:.1f} s")
            check(frac < 0.15, f"robot {i}: touching a wall in {frac:.0%} of the samples")
        blind_frac, blind_longest = contact_stats(recorders[2].samples)
        print(f"blind robot: touching {blind_frac:.0%}, longest contact {blind_longest:.1f} s")
        check(blind_longest > 10.0, "the robot without avoidance did not stay stuck: the contact "
                                    "measure cannot tell avoiding from not")

        # Kill robot 0's brain while its wheels turn; the bridge's watchdog must stop them.
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:
            last = recorders[0].samples[-1]
            if last[2] != (0, 0):
                break
            time.sleep(0.02)
        check(recorders[0].samples[-1][2] != (0, 0), "robot 0's motors never turned before the kill")
        # kill -9 leaves the agent's shared-memory segments behind: note them to remove them.
        KILLED_SEGMENTS.update(shm_mapped_by(agents[0].pid))
        t_kill = time.monotonic()
        agents[0].kill()
        agents[0].wait()
        time.sleep(3.0)
        after = [x for x in recorders[0].samples if x[0] > t_kill]
        stopped = next((x[0] for x in after if x[2] == (0, 0)), None)
        check(stopped is not None, "robot 0's motors never stopped after its agent was killed")
        check(all(x[2] == (0, 0) for x in after if x[0] >= stopped),
              "robot 0's motors turned again after stopping")
        latency = stopped - t_kill
        print(f"robot 0: motors stopped {latency:.2f} s after its agent was killed (timeout {TIMEOUT_S} s)")
        check(latency <= TIMEOUT_S + 0.5, f"motors stopped {latency:.2f} s after the kill")
        later = [x for x in recorders[1].samples if x[0] > t_kill + 1.0]
        check(any(x[2] != (0, 0) for x in later), "robot 1 stopped too, though its agent lives")

        for rec in recorders:
            rec.stop.set()
            rec.join(5)
        rc, _, err = finish(agents[1])
        check(rc == 0, f"agent 1 exit {rc}: {err[-1000:]}")
        stats = []
        for i, b in enumerate(bridges):
            rc, _, err = finish(b)
            check(rc == 0, f"bridge {i} exit {rc}: {err[-2000:]}")
            m = re.search(r"(\d+) frames, (\d+) commands \((\d+) rejected, (\d+) stale\), (\d+) watchdog stops", err)
            check(m is not None, f"bridge {i} printed no summary: {err[-1000:]}")
            stats.append([int(g) for g in m.groups()])
            check("connected to thymio-II" in err, f"bridge {i} did not report its robot: {err[-1000:]}")
        print("bridge summaries (frames, commands, rejected, stale, watchdog stops):", stats)
        for i in range(2):
            check(stats[i][0] > run_s * 8, f"bridge {i}: {stats[i][0]} frames in {run_s:.0f} s at 10 Hz")
            check(stats[i][1] > stats[i][0] * 0.8, f"bridge {i}: too few commands for its frames")
        check(stats[0][4] >= 1, "bridge 0 reported no watchdog stop")
        return 1
    finally:
        for o in observers:
            o.close()
        for h in reversed(helpers):
            if h.poll() is None:
                h.terminate()
                try:
                    h.wait(10)
                except subprocess.TimeoutExpired:
                    h.kill()
                    h.wait()
        shutil.rmtree(tmp, ignore_errors=True)


def ensure_node_mavlink():
    """Installs node-mavlink from the committed lock file once (npm ci), like a test fixture."""
    npm = shutil.which("npm")
    check(npm is not None and shutil.which("node") is not None,
          "node and npm are needed for the independent MAVLink decoder (deploy/scripts/setup.sh)")
    if not os.path.isdir(os.path.join(NPM_DIR, "node_modules", "node-mavlink")):
        p = subprocess.run([npm, "ci", "--no-audit", "--no-fund"], cwd=NPM_DIR,
                           capture_output=True, text=True, timeout=600)
        check(p.returncode == 0, f"npm ci failed in {NPM_DIR}: {p.stderr[-1500:]}")


def test_mavlink_emulator(r):
    """The bridge drives a MAVLink vehicle emulator: heartbeats at 1 Hz, MANUAL_CONTROL from the
    agent's commands, and a stop on the watchdog; node-mavlink decodes both directions."""
    ensure_node_mavlink()
    tmp = tempfile.mkdtemp(prefix="levyswarm_mav_")
    try:
        gcs, vehicle = free_port(socket.SOCK_DGRAM), free_port(socket.SOCK_DGRAM)
        dump = os.path.join(tmp, "dump.txt")
        emu = r.start([r.exe("levyswarm-mav-emulator"), "--listen", f"127.0.0.1:{vehicle}",
                        "--gcs", f"127.0.0.1:{gcs}", "--tank", "6", "--dump", dump])
        bridge = r.start([r.exe("levyswarm-bridge"), ROV_BRIDGE, "--id", "0", "--address",
                           f"127.0.0.1:{gcs}", "--domain", str(r.domain)])
        agent = r.start([r.exe("levyswarm-agent"), ROV_SCENARIO, "--id", "0",
                          "--domain", str(r.domain), "-q"])
        t0 = time.monotonic()
        time.sleep(12.0)
        for p in (emu, bridge, agent):
            if p.poll() is not None:
                raise Failure(f"{p.args[0]} exited early: {p.communicate()[1][-1500:]}")
        KILLED_SEGMENTS.update(shm_mapped_by(agent.pid))
        agent.kill()
        agent.wait()
        time.sleep(2.0)
        rc, _, berr = finish(bridge)
        check(rc == 0, f"bridge exit {rc}: {berr[-1500:]}")
        elapsed = time.monotonic() - t0
        rc, out, eerr = finish(emu)
        check(rc == 0, f"emulator exit {rc}: {eerr[-1500:]}")
        got = json.loads(out.strip().splitlines()[-1])
        print("emulator:", got)
        check(got["bad_crc"] == 0, "the emulator saw frames with a bad checksum")
        check(elapsed - 3 <= got["heartbeats"] <= elapsed + 2,
              f"{got['heartbeats']} heartbeats in {elapsed:.1f} s, expected about 1 Hz")
        check(got["forward_manual_control"] > 20, "the agent's commands never drove the vehicle forward")
        check(got["travelled_m"] > 0.5, f"the vehicle moved only {got['travelled_m']} m")
        check(got["last_x"] == 0 and got["last_r"] == 0 and got["last_z"] == 500,
              "the last MANUAL_CONTROL after the agent's death was not a stop")
        check(re.search(r"motors stopped: no command within the timeout", berr) is not None,
              f"the bridge did not log the watchdog stop: {berr[-1500:]}")

        p = subprocess.run(["node", os.path.join(NPM_DIR, "decode.cjs"), dump], cwd=NPM_DIR,
                           capture_output=True, text=True, timeout=120)
        check(p.returncode == 0, f"node-mavlink decoder failed: {p.stderr[-1500:]}")
        d = json.loads(p.stdout)
        print("node-mavlink:", json.dumps({k: {kk: v for kk, v in d[k].items() if kk != "last"}
                                           for k in ("rx", "tx")}))
        check(d["magic"] == {"0": 50, "20": 214, "22": 220, "30": 39, "36": 222, "69": 243, "132": 85},
              f"node-mavlink's CRC_EXTRA table differs from ours: {d['magic']}")
        rx, tx = d["rx"], d["tx"]
        # Every datagram the bridge sent is one valid v2 frame by node-mavlink's checks.
        check(rx["datagrams"] > 50 and rx["valid"] == rx["datagrams"] and rx["invalid"] == 0,
              f"bridge frames: {rx['valid']} valid, {rx['invalid']} invalid of {rx['datagrams']}")
        check(rx["v2"] == rx["valid"], "the bridge sent frames that are not MAVLink v2")
        check(set(rx["by_name"]) == {"HEARTBEAT", "MANUAL_CONTROL", "PARAM_REQUEST_READ"}, f"bridge sent {rx['by_name']}")
        hb, mc = rx["last"]["HEARTBEAT"], rx["last"]["MANUAL_CONTROL"]
        check(hb["type"] == 6 and hb["mavlinkVersion"] == 3 and hb["sysid"] == 255,
              f"heartbeat decoded as {hb}")
        check(mc["target"] == 1 and mc["x"] == 0 and mc["z"] == 500, f"last MANUAL_CONTROL decoded as {mc}")
        check(tx["valid"] == tx["datagrams"] and tx["invalid"] == 0, f"emulator frames: {tx}")
        check({"HEARTBEAT", "ATTITUDE", "DISTANCE_SENSOR", "PARAM_VALUE", "SERVO_OUTPUT_RAW"} <= set(tx["by_name"]),
              f"emulator sent {tx['by_name']}")
        m = re.search(r"(\d+) frames, (\d+) commands", berr)
        check(m is not None and int(m.group(1)) > 80 and int(m.group(2)) > 50,
              f"the bridge decoded too little of the vehicle's stream: {berr[-800:]}")
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_mixed_swarm(r):
    """A world that simulates robots 0-1 at real-time pace, with robot 2 a Thymio in
    asebaplayground on a bridge: the run completes with no held command, in real time, and the
    real robot's agent drives it until the run ends; then its motors stop."""
    exe = shutil.which("asebaplayground")
    check(exe is not None, "asebaplayground not installed (Debian package aseba)")
    tmp = tempfile.mkdtemp(prefix="levyswarm_mixed_")
    helpers = []
    try:
        playground, ports, _ = start_playground(exe, tmp)
        helpers.append(playground)
        AsebaObserver(ports[2]).close()  # up; the bridge's robot is not probed (see above)
        run = [THYMIO_SCENARIO, "--targets", "3", "--robots", "3", "--max-time", "12",
               "--domain", str(r.domain)]
        bridge = r.start([r.exe("levyswarm-bridge"), THYMIO_BRIDGE, "--id", "2", "--address",
                           f"127.0.0.1:{ports[0]}", "--domain", str(r.domain)])
        beacon = r.start([r.exe("levyswarm-beacon"), *run, "-q"])
        agents = [r.start([r.exe("levyswarm-agent"), *run, "--id", str(i)]) for i in range(3)]
        try:
            world = r.run_json([r.exe("levyswarm-world"), *run, "--simulate", "0-1", "--pace", "1", "-q"],
                               timeout=120)
        except Failure as e:
            logs = [f"{' '.join(p.args[1:2] + p.args[-3:])}: rc {p.poll()}: {finish(p, timeout=10)[2][-600:]}"
                    for p in agents + [bridge, beacon]]
            raise Failure(f"{e}\n" + "\n".join(logs))
        print("world:", json.dumps(world))
        check(world["robots"] == 3 and world["held_commands"] == 0, f"world result {world}")
        check(world["wall_time_s"] >= 0.95 * world["sim_time_s"],
              f"--pace 1 ran {world['sim_time_s']} s of simulation in {world['wall_time_s']} s")
        for i, a in enumerate(agents):
            rc, _, err = finish(a, timeout=20)
            check(rc == 0, f"agent {i} exit {rc}: {err[-800:]}")
            m = re.search(r"(\d+) frames answered", err)
            check(m is not None and int(m.group(1)) > 50, f"agent {i}: {err[-500:]}")
        finish(beacon)
        time.sleep(1.0)
        rc, _, err = finish(bridge)
        check(rc == 0, f"bridge exit {rc}: {err[-1500:]}")
        m = re.search(r"(\d+) frames, (\d+) commands", err)
        check(m is not None and int(m.group(2)) > 50, f"the real robot got too few commands: {err[-800:]}")
        check("motors stopped: no command publisher on the bus" in err or
              "motors stopped: no command within the timeout" in err or
              "motors stopped: the world's clock went silent" in err,
              f"the bridge did not stop the motors when the run ended: {err[-800:]}")

        # The same trial unpaced and with no real robot at all: the simulated part is the same
        # pure function of (scenario, seed), so the hash agrees.
        # (On the test's second domain: a fresh bus, as for any new run.)
        run2 = run[:-1] + [str(r.domain + 1)]
        beacon = r.start([r.exe("levyswarm-beacon"), *run2, "-q"])
        agents = [r.start([r.exe("levyswarm-agent"), *run2, "--id", str(i), "-q"]) for i in range(2)]
        alone = r.run_json([r.exe("levyswarm-world"), *run2, "--simulate", "0-1", "-q"], timeout=120)
        for a in agents + [beacon]:
            finish(a, timeout=20)
        check(alone["hash"] == world["hash"] and alone["finds"] == world["finds"],
              f"pace or the real robot changed the simulated result:\n{world}\n{alone}")
        check(alone["wall_time_s"] < world["wall_time_s"], "the unpaced run was not faster")
        return 2
    finally:
        for h in reversed(helpers):
            if h.poll() is None:
                h.terminate()
                try:
                    h.wait(10)
                except subprocess.TimeoutExpired:
                    h.kill()
                    h.wait()
        shutil.rmtree(tmp, ignore_errors=True)


def test_killed_world_stops_bridges(r):
    """kill -9 of the world while a bridged vehicle is driven: its agent lives on and keeps
    commanding, but the bridge stops the vehicle within 0.5 s (the world's clock went silent),
    as the vehicle emulator's own record of MANUAL_CONTROL shows."""
    tmp = tempfile.mkdtemp(prefix="levyswarm_kill_world_")
    try:
        gcs, vehicle = free_port(socket.SOCK_DGRAM), free_port(socket.SOCK_DGRAM)
        emu = r.start([r.exe("levyswarm-mav-emulator"), "--listen", f"127.0.0.1:{vehicle}",
                        "--gcs", f"127.0.0.1:{gcs}", "--tank", "6"])
        # Robot 0 is the vehicle on a bridge, robot 1 simulated; real time, a long run.
        run = [ROV_SCENARIO, "--robots", "2", "--targets", "2", "--max-time", "120",
               "--domain", str(r.domain)]
        bridge = r.start([r.exe("levyswarm-bridge"), ROV_BRIDGE, "--id", "0", "--address",
                           f"127.0.0.1:{gcs}", "--domain", str(r.domain)])
        beacon = r.start([r.exe("levyswarm-beacon"), *run, "-q"])
        agents = [r.start([r.exe("levyswarm-agent"), *run, "--id", str(i), "-q"]) for i in range(2)]
        world_log = os.path.join(tmp, "world.log")
        with open(world_log, "w") as log:  # progress lines, read while it runs
            world = subprocess.Popen([r.exe("levyswarm-world"), *run, "--simulate", "1", "--pace", "1"],
                                     stdout=subprocess.DEVNULL, stderr=log)
        r.started.append(world)
        said = lambda: open(world_log).read()
        # Wait until the world steps, then let the vehicle be driven for a while.
        deadline = time.monotonic() + 90
        while time.monotonic() < deadline and "t = " not in said():
            check(world.poll() is None, f"the world exited: {said()[-1500:]}")
            time.sleep(0.2)
        check("t = " in said(), f"the world never stepped: {said()[-1500:]}")
        time.sleep(6.0)
        for p in [emu, bridge, beacon, world] + agents:
            check(p.poll() is None, f"{p.args[0]} exited early (rc {p.poll()})")
        KILLED_SEGMENTS.update(shm_mapped_by(world.pid))
        t_kill = time.monotonic()
        world.kill()
        world.wait()
        time.sleep(3.0)
        # The agent of the real vehicle is still alive and still answering the bridge's frames.
        check(agents[0].poll() is None, "robot 0's agent died with the world (the test shows nothing)")
        rc, _, berr = finish(bridge)
        check(rc == 0, f"bridge exit {rc}: {berr[-1500:]}")
        rc, out, eerr = finish(emu)
        check(rc == 0, f"emulator exit {rc}: {eerr[-1500:]}")
        got = json.loads(out.strip().splitlines()[-1])
        print("emulator:", got)
        check(got["forward_manual_control"] > 20, "the vehicle was never driven before the kill")
        # The bridge sends MANUAL_CONTROL at its 10 Hz: the stop follows the last moving one by at
        # most one period.
        stopped_within = got["last_moving_s"] + 0.1 - t_kill
        print(f"the vehicle's last moving command came {got['last_moving_s'] - t_kill:+.3f} s after "
              f"the kill; stopped within {stopped_within:.3f} s")
        check(got["last_moving_s"] > t_kill - 1.0, "the vehicle was not moving when the world was killed")
        check(stopped_within <= 0.5, f"the vehicle was still driven {stopped_within:.2f} s after the kill")
        check(got["last_x"] == 0 and got["last_r"] == 0, "the last MANUAL_CONTROL was not a stop")
        check("motors stopped: the world's clock went silent" in berr,
              f"the bridge did not say why it stopped: {berr[-1500:]}")
        for a in agents + [beacon]:
            finish(a, timeout=20)
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)



def start_session_bus(tmp, helpers):
    """A private D-Bus session bus (dbus-daemon) for asebaplayground's interface to its world;
    returns its address. The daemon is stopped by pid with the other helpers."""
    exe = shutil.which("dbus-daemon")
    check(exe is not None, "dbus-daemon not installed (Debian package dbus)")
    d = subprocess.Popen([exe, "--session", "--nofork", "--nopidfile", "--print-address=1"],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=tmp)
    helpers.append(d)
    address = d.stdout.readline().strip()
    check(address.startswith("unix:"), f"dbus-daemon printed no address: {address!r}")
    return address


class TruePoses:
    """The playground's own poses of its Thymios, over its D-Bus interface
    (ch.epfl.mobots.EnkiWorld / EnkiPhysicalObject: x, y in cm, angle in rad; read-write)."""
    SERVICE, WORLD, OBJECT = "ch.epfl.mobots.AsebaPlayground", "ch.epfl.mobots.EnkiWorld", "ch.epfl.mobots.EnkiPhysicalObject"
    PROPS = "org.freedesktop.DBus.Properties"

    def __init__(self, address, timeout=20.0):
        import dbus  # python3-dbus, Debian's; only this test needs it
        self.dbus = dbus
        self.bus = dbus.bus.BusConnection(address)
        deadline = time.monotonic() + timeout
        while True:
            try:
                world = self.bus.get_object(self.SERVICE, "/world")
                ids = world.PhysicalObjectsByType("Thymio2", dbus_interface=self.WORLD)
                if ids:
                    break
            except dbus.exceptions.DBusException:
                pass
            check(time.monotonic() < deadline, "asebaplayground never offered its D-Bus interface")
            time.sleep(0.3)
        self.robots = [self.bus.get_object(self.SERVICE, world.PhysicalObject(i, dbus_interface=self.WORLD))
                       for i in ids]

    def pose(self, robot):
        p = robot.GetAll(self.OBJECT, dbus_interface=self.PROPS)
        return float(p["x"]), float(p["y"]), float(p["angle"])

    def place(self, robot, x, y, angle):
        for k, v in (("x", x), ("y", y), ("angle", angle)):
            robot.Set(self.OBJECT, k, self.dbus.Double(v), dbus_interface=self.PROPS)

    def nearest(self, x, y):
        return min(self.robots, key=lambda o: math.hypot(self.pose(o)[0] - x, self.pose(o)[1] - y))


def test_thymio_calibration(r):
    """The playground's calibration (config/bridges/thymio-playground.yaml) drives its Thymio at
    the commanded speed and yaw rate within 5%, by the playground's own true poses (D-Bus)."""
    exe = shutil.which("asebaplayground")
    check(exe is not None, "asebaplayground not installed (Debian package aseba)")
    tmp = tempfile.mkdtemp(prefix="levyswarm_calib_")
    helpers = []
    try:
        address = start_session_bus(tmp, helpers)
        os.environ["DBUS_SESSION_BUS_ADDRESS"] = address  # start_playground passes os.environ on
        playground, ports, _ = start_playground(exe, tmp)
        helpers.append(playground)
        AsebaObserver(ports[2]).close()  # served: up
        # The playground drops a client a moment after it closes: a client that connects at once
        # (and the D-Bus query below made that likelier on a quiet machine) got its connection reset
        # or no answer at all, 4 of 4 times; 0.5 s later it was served (2 of 2).
        time.sleep(1.0)
        poses = TruePoses(address)
        robot = poses.nearest(62, 16)  # the arena's third Thymio, on ports[2]
        results = []

        def drive(v, w, seconds):
            p = subprocess.Popen([r.exe("levyswarm-thymio-drive"), THYMIO_BRIDGE, "--address",
                                  f"127.0.0.1:{ports[2]}", "--linear", str(v), "--angular", str(w),
                                  "--seconds", str(seconds)], stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True)
            r.started.append(p)
            first = p.stdout.readline()
            if not first.startswith("{"):  # (a message built only then: communicate() waits for the end)
                raise Failure(f"levyswarm-thymio-drive did not start: {p.communicate()[1][-800:]}")
            samples = []
            while p.poll() is None:
                t = time.monotonic()
                samples.append((t, poses.pose(robot)))
                time.sleep(0.05)
            out, err = p.communicate()
            check(p.returncode == 0, f"levyswarm-thymio-drive exit {p.returncode}: {err[-800:]}")
            check('"confirmed":true' in out, f"the stop was not read back: {out}")
            check(len(samples) > 10, f"only {len(samples)} poses while driving: {first} {out} {err[-500:]}")
            # Steady state: from 1 s in to 0.5 s before the end (the wheels accelerate first).
            t0 = samples[0][0]
            return [(t - t0, p) for t, p in samples if 1.0 <= t - t0 <= seconds - 0.5]

        # Straight, along the top wall where nothing is in the way.
        for v in (0.04, 0.08, 0.12):
            poses.place(robot, 12.0, 72.0, 0.0)
            s = drive(v, 0.0, 4.0)
            (ta, a), (tb, b) = s[0], s[-1]
            got = math.hypot(b[0] - a[0], b[1] - a[1]) / 100.0 / (tb - ta)
            results.append(("straight", v, got))
        # Spins on the spot, both ways.
        for w in (1.0, -2.0):
            poses.place(robot, 40.0, 72.0, 0.0)
            s = drive(0.0, w, 4.0)
            turned = 0.0
            for (_, a), (_, b) in zip(s, s[1:]):
                turned += math.remainder(b[2] - a[2], 2 * math.pi)
            results.append(("spin", w, turned / (s[-1][0] - s[0][0])))
        for kind, want, got in results:
            unit = "m/s" if kind == "straight" else "rad/s"
            print(f"{kind}: commanded {want:+.3f} {unit}, true {got:+.4f} {unit} ({got / want:.1%})")
        for kind, want, got in results:
            check(abs(got / want - 1) <= 0.05, f"{kind} at {want}: the playground did {got:.4f}, off by "
                                               f"{got / want - 1:+.1%} (more than 5%)")
        return 1
    finally:
        os.environ.pop("DBUS_SESSION_BUS_ADDRESS", None)
        stop_helpers(helpers)
        shutil.rmtree(tmp, ignore_errors=True)


def stop_helpers(helpers):
    for h in reversed(helpers):
        if h.poll() is None:
            h.terminate()
            try:
                h.wait(10)
            except subprocess.TimeoutExpired:
                h.kill()
                h.wait()


def start_switch(env, tmp, robot_port, helpers):
    """An asebaswitch in front of one playground robot, and an observer through it; retried once
    (a switch sometimes never reaches its robot)."""
    for attempt in range(2):
        port = free_port()
        sw = subprocess.Popen([shutil.which("asebaswitch"), "-p", str(port), f"tcp:host=127.0.0.1;port={robot_port}"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, cwd=tmp)
        helpers.append(sw)
        try:
            return port, AsebaObserver(port, attempts=8)
        except Failure:
            sw.terminate()
            sw.wait(10)
            if attempt == 1:
                raise


def targets(o):
    m = o.get_block("motor.left.target", "motor.right.target")
    return m[0], m[-1]


def wait_moving(o, timeout, what):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if targets(o) != (0, 0):
            return
        time.sleep(0.02)
    raise Failure(f"the robot never moved {what}")


def time_to_stop(o, t0, limit=3.0):
    """Polls the targets as fast as the switch answers; the time from t0 to the first (0, 0)."""
    while time.monotonic() - t0 < limit:
        if targets(o) == (0, 0):
            return time.monotonic() - t0
    raise Failure(f"the motors still turned {limit} s after t0")


def bridge_port(pid, switch_port, timeout=10):
    """The local TCP port of process pid's connection to 127.0.0.1:switch_port."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        out = subprocess.run(["ss", "-tnpH", "state", "established"], capture_output=True, text=True).stdout
        for line in out.splitlines():
            f = line.split()
            if len(f) >= 4 and f"pid={pid}," in line and f[3].endswith(f":{switch_port}"):
                return int(f[2].rsplit(":", 1)[1])
        time.sleep(0.1)
    raise Failure(f"process {pid} has no connection to port {switch_port}")


class LinkDrop:
    """Drops every packet to or from one local TCP port (nftables, an own table) while open."""

    def __init__(self, port):
        self.table = f"levyswarm_linkdrop_{os.getpid()}"
        self.port = port

    def __enter__(self):
        rules = (f"table inet {self.table} {{\n chain out {{\n  type filter hook output priority 0;\n"
                 f"  tcp sport {self.port} drop\n  tcp dport {self.port} drop\n }}\n}}\n")
        subprocess.run(["nft", "-f", "-"], input=rules, text=True, check=True)
        return self

    def __exit__(self, *exc):
        subprocess.run(["nft", "delete", "table", "inet", self.table], check=False)


def test_thymio_stops(r):
    """What stops a playground Thymio behind an asebaswitch with other clients on it: 10 kills of
    its agent (the bridge's deadline, < 0.5 s each), 20 SIGTERMs of its bridge (a stop read back
    before the link closes: the motors are still when the bridge has exited, every time), and 5
    kills of the bridge (the failsafe program on the robot, within its heartbeat timeout), and 3
    drops of the link (nftables; the same failsafe, then the bridge reconnects)."""
    exe = shutil.which("asebaplayground")
    check(exe is not None and shutil.which("asebaswitch") is not None,
          "asebaplayground/asebaswitch not installed (Debian package aseba; deploy/scripts/setup.sh)")
    tmp = tempfile.mkdtemp(prefix="levyswarm_stops_")
    helpers, observers = [], []
    try:
        playground, ports, env = start_playground(exe, tmp)
        helpers.append(playground)
        AsebaObserver(ports[2]).close()  # served: up
        switch, eyes = start_switch(env, tmp, ports[0], helpers)
        observers.append(eyes)
        # A second client on the same switch, busy as Aseba Studio is: its answers reach the
        # bridge's socket too, unread.
        other = AsebaObserver(switch)
        observers.append(other)
        rec = Recorder(other)
        rec.start()

        def bridge():
            return r.start([r.exe("levyswarm-bridge"), THYMIO_BRIDGE, "--id", "0", "--address",
                            f"127.0.0.1:{switch}", "--domain", str(r.domain)])

        def agent():
            return r.start([r.exe("levyswarm-agent"), THYMIO_SCENARIO, "--id", "0", "--domain", str(r.domain), "-q"])

        b = bridge()
        agent_latencies = []
        for i in range(10):
            a = agent()
            wait_moving(eyes, 20, f"after agent start {i}")
            time.sleep(0.5)
            KILLED_SEGMENTS.update(shm_mapped_by(a.pid))
            t = time.monotonic()
            a.kill()
            agent_latencies.append(time_to_stop(eyes, t))
            a.wait()
        print("agent killed, motors stopped after (s):", " ".join(f"{x:.3f}" for x in agent_latencies))

        a = agent()
        sigterm_moving = []
        for i in range(20):
            if b is None:
                b = bridge()
            wait_moving(eyes, 20, f"before SIGTERM {i}")
            b.send_signal(signal.SIGTERM)
            rc, _, err = finish(b, signal.SIGTERM)
            # At once: the failsafe would stop it within its heartbeat timeout anyway.
            after = targets(eyes)
            sigterm_moving.append(after != (0, 0))
            check(rc == 0, f"bridge exit {rc}: {err[-800:]}")
            check("(confirmed by the robot)" in err, f"SIGTERM {i}: the stop was not confirmed: {err[-800:]}")
            b = None
        print(f"SIGTERM: motors still when the bridge had exited in {sigterm_moving.count(False)} of 20")

        bridge_latencies = []
        for i in range(5):
            b = bridge()
            wait_moving(eyes, 20, f"before kill -9 of bridge {i}")
            time.sleep(0.3)
            KILLED_SEGMENTS.update(shm_mapped_by(b.pid))
            t = time.monotonic()
            b.kill()
            bridge_latencies.append(time_to_stop(eyes, t))
            b.wait()
        print("bridge killed, the robot's failsafe stopped it after (s):",
              " ".join(f"{x:.3f}" for x in bridge_latencies))

        # The link drops (a cable, a radio): every packet of the bridge's connection is dropped
        # by nftables. The robot's failsafe stops it; once the link is back, the bridge drives it
        # again (its reconnect path).
        link_latencies = []
        b = bridge()
        for i in range(3):
            wait_moving(eyes, 30, f"before link drop {i}")
            time.sleep(0.3)
            port = bridge_port(b.pid, switch)
            with LinkDrop(port):
                t = time.monotonic()
                link_latencies.append(time_to_stop(eyes, t))
                time.sleep(1.5)  # longer than the bridge's robot_timeout_s: it gives the link up
        wait_moving(eyes, 30, "after the link came back")
        print("link dropped, the robot's failsafe stopped it after (s):",
              " ".join(f"{x:.3f}" for x in link_latencies))
        rec.stop.set()
        rec.join(5)
        check(rec.error is None, f"the second client failed: {rec.error}")
        finish(a)
        check(max(agent_latencies) < 0.5, f"an agent kill took {max(agent_latencies):.3f} s to stop the motors")
        check(not any(sigterm_moving), f"the motors kept turning after {sigterm_moving.count(True)} of 20 SIGTERMs")
        check(max(bridge_latencies) <= 0.3 + 0.1,
              f"a bridge kill took {max(bridge_latencies):.3f} s to stop the motors (heartbeat 0.3 s)")
        check(max(link_latencies) <= 0.3 + 0.1,
              f"a dropped link took {max(link_latencies):.3f} s to stop the motors (heartbeat 0.3 s)")
        return 1
    finally:
        for o in observers:
            o.close()
        stop_helpers(helpers)
        shutil.rmtree(tmp, ignore_errors=True)


def test_mavlink_failsafe(r):
    """The bridge refuses a vehicle with no failsafe of its own (one line), drives it only when
    told to, loudly; a vehicle whose FS_PILOT_INPUT disarms stops itself when the bridge is
    killed; SIGTERM's stop is acknowledged by the vehicle's thrusters at neutral."""
    def emulator(*flags):
        gcs, vehicle = free_port(socket.SOCK_DGRAM), free_port(socket.SOCK_DGRAM)
        emu = r.start([r.exe("levyswarm-mav-emulator"), "--listen", f"127.0.0.1:{vehicle}",
                       "--gcs", f"127.0.0.1:{gcs}", "--tank", "6", *flags])
        return emu, gcs

    def bridge(gcs, *flags):
        return r.start([r.exe("levyswarm-bridge"), ROV_BRIDGE, "--id", "0", "--address", f"127.0.0.1:{gcs}",
                        "--domain", str(r.domain), *flags])

    # 1. No failsafe on the vehicle: refused, in one line, and never driven.
    for flags in (["--fs-pilot-input", "1", "--fs-gcs-enable", "1"], ["--no-params"]):
        emu, gcs = emulator(*flags)
        b = bridge(gcs)
        try:
            _, err = b.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            raise Failure(f"the bridge drove a vehicle without a failsafe ({flags})")
        refusals = [l for l in err.splitlines() if "refusing to drive" in l]
        print(f"{' '.join(flags)}: exit {b.returncode}: {refusals[0] if refusals else err[-300:]}")
        check(b.returncode != 0 and len(refusals) == 1, f"no one-line refusal: {err[-800:]}")
        _, out, _ = finish(emu)
        got = json.loads(out.strip().splitlines()[-1])
        check(got["manual_control"] == 0 and got["param_requests"] >= 2, f"emulator: {got}")

    # 2. The same vehicle driven on purpose: a warning at start and in the connect line.
    emu, gcs = emulator("--fs-pilot-input", "0")
    b = bridge(gcs, "--allow-no-vehicle-failsafe")
    time.sleep(4)
    rc, _, err = finish(b)
    check(rc == 0 and err.count("WARNING") >= 2, f"no loud warning: {err[-800:]}")
    finish(emu)

    # 3. FS_PILOT_INPUT = 2 with a 0.5 s timeout: kill -9 of the bridge while driven; the vehicle
    #    disarms on its own.
    emu, gcs = emulator("--fs-pilot-input", "2", "--fs-pilot-timeout", "0.5")
    b = bridge(gcs)
    a = r.start([r.exe("levyswarm-agent"), ROV_SCENARIO, "--id", "0", "--domain", str(r.domain), "-q"])
    time.sleep(8)
    if b.poll() is not None:
        raise Failure(f"the bridge exited: {b.communicate()[1][-800:]}")
    KILLED_SEGMENTS.update(shm_mapped_by(b.pid))
    t_kill = time.monotonic()
    b.kill()
    b.wait()
    time.sleep(2)
    finish(a)
    _, out, _ = finish(emu)
    got = json.loads(out.strip().splitlines()[-1])
    print("emulator after kill -9 of the bridge:", got)
    check(got["forward_manual_control"] > 10, "the vehicle was never driven")
    check(got["failsafe"] == "pilot input" and not got["armed"], f"the vehicle's failsafe did not fire: {got}")
    stopped = got["failsafe_s"] - t_kill
    print(f"the vehicle's own failsafe stopped it {stopped:.3f} s after the bridge was killed (FS_PILOT_TIMEOUT 0.5 s)")
    check(0 < stopped <= 0.5 + 0.2, f"stopped {stopped:.3f} s after the kill")

    # 4. SIGTERM: the stop is acknowledged (SERVO_OUTPUT_RAW at neutral) before the bridge exits.
    emu, gcs = emulator()
    b = bridge(gcs)
    a = r.start([r.exe("levyswarm-agent"), ROV_SCENARIO, "--id", "0", "--domain", str(r.domain), "-q"])
    time.sleep(6)
    rc, _, err = finish(b, signal.SIGTERM)
    check(rc == 0 and "(confirmed by the robot)" in err, f"SIGTERM's stop not acknowledged: {err[-800:]}")
    finish(a)
    _, out, _ = finish(emu)
    got = json.loads(out.strip().splitlines()[-1])
    check(got["last_x"] == 0 and got["last_r"] == 0 and got["failsafe"] == "none", f"emulator: {got}")
    return 1

TESTS = {
    "killed_world_stops_bridges": test_killed_world_stops_bridges,
    "mixed_swarm": test_mixed_swarm,
    "thymio_playground": test_thymio_playground,
    "mavlink_emulator": test_mavlink_emulator,
    "thymio_calibration": test_thymio_calibration,
    "thymio_stops": test_thymio_stops,
    "mavlink_failsafe": test_mavlink_failsafe,
}


def remove_killed_segments(shm_before, domain):
    """What kill -9 left on purpose: the killed processes' segments, and the port semaphores
    that a killed peer keeps our survivors from unlinking (every port of this test's domain is
    ours, and all our processes are gone now)."""
    remove_segments(KILLED_SEGMENTS)
    remove_segments(set(f for f in shm_segments() - shm_before
                        if "fastrtps_port" in f and ours_by_port(f, domain, span=1)))


if __name__ == "__main__":
    run_main(TESTS, __doc__, default_domain=120, span=1,
             before_shm_check=remove_killed_segments)
