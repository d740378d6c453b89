#!/usr/bin/python3
"""The compose rigs run for real (issue 18): containers built from deploy/docker/Dockerfile,
started by deploy/docker-compose.yml (multicast) and deploy/docker-compose.discovery.yml
(Discovery Server), checked against the embedded run of the same seed.

1. multicast, --scale agent=10: the world's JSON equals the embedded run's, hash included;
2. the Discovery Server variant: the same;
3. `docker kill` of one agent's container mid-run: its body stands still from the next control
   step (within 0.5 s of simulated time), is counted as held, and `docker start` of the same
   container (the same robot id) drives it again; the run finishes;
4. the beacon's container off the network for 3 s (`docker network disconnect`, then `connect`
   with its own address): no claim is lost, the JSON equals the embedded run's.

It uses the running Docker engine, or starts `dockerd` and stops it (by pid, waiting until it
and its containerd are gone) at the end. Without a dockerd, or where it cannot start, it says
so in one line and exits 77 (ctest: skipped); anything else missing is a failure. Images: the
base levyswarm-base:bookworm made by debootstrap when missing (minutes; kept for the next run),
and levyswarm:ctest from the Dockerfile's `prebuilt` target with this build tree's executables
(seconds when the base layers are cached; kept). Everything else it made (containers, networks,
volumes, images a rebuild replaced, build containers) is removed, and checked to be gone.
"""
import argparse
import ipaddress
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from trajectory_csv import read_trajectory

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DEPLOY = os.path.join(ROOT, "deploy")
PAPER = os.path.join(ROOT, "config", "paper.yaml")
EXECUTABLES = ("levyswarm", "levyswarm-world", "levyswarm-beacon", "levyswarm-agent")
BASE_IMAGE = os.environ.get("LEVYSWARM_TEST_BASE_IMAGE", "levyswarm-base:bookworm")
IMAGE = "levyswarm:ctest"
MIRROR = os.environ.get("LEVYSWARM_DEBIAN_MIRROR", "http://deb.debian.org/debian")
# Debian's client (package docker.io), the daemon's own version: a newer client found first on
# PATH may lack what the classic builder path needs, and this one is what setup.sh installs.
DOCKER = "/usr/bin/docker" if os.access("/usr/bin/docker", os.X_OK) else shutil.which("docker")
PROJECT_PREFIX = "levyswarm_rig_"
# Fields that legitimately differ between an embedded and a distributed run of one trial, and
# the agents' controller counters, which `levyswarm run` adds from its agents' summaries and a
# world on its own does not print.
RUN_LOCAL_FIELDS = ("mode", "wall_time_s", "controller")
ROBOTS = 10
# Seed 1, 40 s: six claims, at 10.0 .. 36.4 s (embedded), so both the beacon and the agents matter.
RUN_ARGS = "--seed 1 --max-time 40"
EXIT_OK, EXIT_INCOMPLETE = 0, 4  # docs/exit-codes.md


class Failure(Exception):
    pass


class Interrupted(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


def log(msg):
    print(f"docker_rig_test: {msg}", flush=True)


def run(args, timeout=120, check_rc=True, **kw):
    """Runs a command; returns (rc, stdout, stderr). A non-zero exit is a failure unless told."""
    try:
        p = subprocess.run(args, capture_output=True, text=True, timeout=timeout, **kw)
    except subprocess.TimeoutExpired:
        raise Failure(f"{' '.join(args[:4])} ... did not end within {timeout} s")
    if check_rc and p.returncode != 0:
        raise Failure(f"{' '.join(args)}: exit {p.returncode}: {(p.stderr or p.stdout)[-1500:]}")
    return p.returncode, p.stdout, p.stderr


def docker(*args, timeout=120, check_rc=True):
    return run([DOCKER, *args], timeout=timeout, check_rc=check_rc)


def docker_lines(*args):
    return [l for l in docker(*args)[1].splitlines() if l.strip()]


def comparable(result):
    return {k: v for k, v in result.items() if k not in RUN_LOCAL_FIELDS}


def json_of(out, what):
    lines = [l for l in out.splitlines() if l.startswith("{")]
    check(lines, f"{what}: no JSON line on stdout: {out[-500:]!r}")
    return json.loads(lines[-1])


# --- the engine ---------------------------------------------------------------------------------

def engine_answers():
    try:
        return subprocess.run([DOCKER, "info"], capture_output=True, timeout=20).returncode == 0
    except subprocess.TimeoutExpired:
        return False


def children_of(pid):
    try:
        with open(f"/proc/{pid}/task/{pid}/children") as f:
            return [int(c) for c in f.read().split()]
    except OSError:
        return []


def alive(pid):
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


class Engine:
    """The Docker engine: the one that runs, or a dockerd of ours, stopped by stop()."""

    def __init__(self, workdir):
        self.proc = None
        self.log_path = os.path.join(workdir, "dockerd.log")

    def start(self):
        """True when an engine answers. Exits 77 (skip) only when no engine can start."""
        if engine_answers():
            log("using the running Docker engine")
            return
        dockerd = shutil.which("dockerd") or ("/usr/sbin/dockerd" if os.access("/usr/sbin/dockerd", os.X_OK) else None)
        if not dockerd:
            print("docker_rig_test: SKIPPED: no Docker engine: dockerd not found (apt-get install docker.io)")
            sys.exit(77)
        with open(self.log_path, "w") as logf:
            self.proc = subprocess.Popen([dockerd], stdout=logf, stderr=subprocess.STDOUT,
                                         start_new_session=True)
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if self.proc.poll() is not None:
                break
            if engine_answers():
                log(f"started {dockerd} (pid {self.proc.pid}); it stops it at the end")
                return
            time.sleep(0.5)
        with open(self.log_path) as f:
            last = [l.strip() for l in f if l.strip()][-1:] or ["(no output)"]
        self.stop(quiet=True)
        print(f"docker_rig_test: SKIPPED: no Docker engine: dockerd did not start: {last[0][-300:]}")
        sys.exit(77)

    def stop(self, quiet=False):
        """Stops the dockerd this test started (nothing else), and waits until it and the
        containerd it started are gone."""
        if self.proc is None:
            return
        pids = [self.proc.pid] + children_of(self.proc.pid)
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGTERM)
            try:
                self.proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)
        deadline = time.monotonic() + 30
        while any(alive(p) for p in pids) and time.monotonic() < deadline:
            time.sleep(0.2)
        left = [p for p in pids if alive(p)]
        for p in left:
            os.kill(p, signal.SIGKILL)
        self.proc = None
        check(not left, f"dockerd's processes {left} outlived SIGTERM by 30 s (killed)")
        if not quiet:
            log("stopped the dockerd it started; it and its containerd are gone")


# --- the images ---------------------------------------------------------------------------------

def image_id(name):
    rc, out, _ = docker("image", "inspect", "-f", "{{.Id}}", name, check_rc=False)
    return out.strip() if rc == 0 else None


def build_base_image(workdir):
    """Debian 12 without a registry: debootstrap's minimal system imported as an image."""
    debootstrap = shutil.which("debootstrap") or "/usr/sbin/debootstrap"
    check(os.access(debootstrap, os.X_OK),
          f"{BASE_IMAGE} is missing and debootstrap is not installed (apt-get install debootstrap)")
    rootfs = os.path.join(workdir, "rootfs")
    log(f"{BASE_IMAGE} is missing: debootstrap --variant=minbase bookworm (a few minutes)")
    t0 = time.monotonic()
    try:
        run([debootstrap, "--variant=minbase", "bookworm", rootfs, MIRROR], timeout=1200)
        tar = subprocess.Popen(["tar", "-C", rootfs, "-c", "."], stdout=subprocess.PIPE)
        imp = subprocess.run([DOCKER, "import", "-c", 'CMD ["/bin/bash"]', "-", BASE_IMAGE],
                             stdin=tar.stdout, capture_output=True, text=True, timeout=300)
        tar.stdout.close()
        check(tar.wait() == 0 and imp.returncode == 0, f"docker import: {imp.stderr[-500:]}")
    finally:
        shutil.rmtree(rootfs, ignore_errors=True)
    log(f"{BASE_IMAGE} built in {time.monotonic() - t0:.0f} s")


def build_image(bin_dir, workdir):
    """levyswarm:ctest: the Dockerfile's `prebuilt` target from a small context holding this build
    tree's executables, config/ and the entrypoint (the Dockerfile's own paths)."""
    ctx = os.path.join(workdir, "context")
    os.makedirs(os.path.join(ctx, "bin"))
    for exe in EXECUTABLES:
        path = os.path.join(bin_dir, exe)
        check(os.access(path, os.X_OK), f"{path} is not built")
        shutil.copy2(path, os.path.join(ctx, "bin", exe))
    shutil.copytree(os.path.join(ROOT, "config"), os.path.join(ctx, "config"))
    os.makedirs(os.path.join(ctx, "deploy", "docker"))
    shutil.copy2(os.path.join(DEPLOY, "docker", "entrypoint.sh"),
                 os.path.join(ctx, "deploy", "docker", "entrypoint.sh"))
    old = image_id(IMAGE)
    t0 = time.monotonic()
    docker("build", "-q", "--force-rm", "-f", os.path.join(DEPLOY, "docker", "Dockerfile"),
           "--target", "prebuilt", "--build-arg", f"BASE={BASE_IMAGE}", "-t", IMAGE, ctx,
           timeout=900)
    new = image_id(IMAGE)
    # The image this build replaced is nobody's now: remove it, not leave it dangling.
    if old and old != new:
        docker("rmi", old, check_rc=False)
    log(f"{IMAGE} built in {time.monotonic() - t0:.1f} s")


# --- the rigs -----------------------------------------------------------------------------------

def free_subnets(count):
    """/24s in 10.218.200.0/21 that neither a route of this host nor a Docker network uses."""
    used = []
    for line in run(["ip", "-o", "route", "show", "table", "all"], check_rc=False)[1].splitlines():
        try:
            used.append(ipaddress.ip_network(line.split()[0], strict=False))
        except ValueError:
            pass
    for net in docker_lines("network", "ls", "-q"):
        for s in docker("network", "inspect", "-f", "{{range .IPAM.Config}}{{.Subnet}} {{end}}",
                        net)[1].split():
            try:
                used.append(ipaddress.ip_network(s, strict=False))
            except ValueError:
                pass
    free = [n for n in ipaddress.ip_network("10.218.200.0/21").subnets(new_prefix=24)
            if not any(n.overlaps(u) for u in used if u.prefixlen > 0)]
    check(len(free) >= count, f"no free /24 in 10.218.200.0/21 for the compose networks: {used}")
    return [str(n) for n in free[:count]]


class Rig:
    """One `docker-compose up` of a compose file under a project name of its own."""

    def __init__(self, name, compose_file, subnet, domain, world_args=""):
        self.project = f"{PROJECT_PREFIX}{os.getpid()}_{name}"
        self.file = os.path.join(DEPLOY, compose_file)
        self.env = dict(os.environ, LEVYSWARM_IMAGE=IMAGE, LEVYSWARM_DOMAIN=str(domain),
                        LEVYSWARM_SUBNET=subnet, LEVYSWARM_ARGS=RUN_ARGS,
                        LEVYSWARM_WORLD_ARGS=world_args)
        self.up_done = False
        self.ids = {}

    def compose(self, *args, timeout=180, check_rc=True):
        return run(["docker-compose", "-p", self.project, "-f", self.file, *args], timeout=timeout,
                   check_rc=check_rc, env=self.env, cwd=DEPLOY)

    def up(self):
        self.up_done = True
        self.ids = {}
        t0 = time.monotonic()
        self.compose("up", "-d", "--no-build", "--scale", f"agent={ROBOTS}", timeout=300)
        log(f"{self.project}: up in {time.monotonic() - t0:.1f} s")

    def container(self, service, index=1):
        """A container's id, by its service and replica number (from one `docker ps`, not
        docker-compose, which takes seconds to start: the kill must come mid-run)."""
        if not self.ids:
            for row in docker_lines("ps", "-a", "--filter",
                                    f"label=com.docker.compose.project={self.project}", "--format",
                                    '{{.ID}} {{.Label "com.docker.compose.service"}} '
                                    '{{.Label "com.docker.compose.container-number"}}'):
                cid, svc, n = row.split()
                self.ids[(svc, int(n))] = cid
        check((service, index) in self.ids,
              f"{self.project}: no container {service}_{index} (has {sorted(self.ids)})")
        return self.ids[(service, index)]

    def world_log(self):
        return docker("logs", self.container("world"), check_rc=False)[2]

    def wait_world(self, timeout=240):
        """The world's exit code and JSON, once it has ended."""
        world = self.container("world")
        rc, out, _ = docker("wait", world, timeout=timeout)
        code = int(out.strip())
        _, stdout, stderr = docker("logs", world)
        if code not in (EXIT_OK, EXIT_INCOMPLETE):
            beacon = docker("logs", "--tail", "5", self.container("beacon"), check_rc=False)[2]
            raise Failure(f"{self.project}: the world exited with {code}: {stderr[-2000:]}\n"
                          f"the beacon's last lines: {beacon}")
        log(f"{self.project}: world: {[l for l in stderr.splitlines() if 'timing:' in l][-1:]}")
        return code, json_of(stdout, f"{self.project} world"), stderr

    def wait_stepping(self, timeout=120):
        """Until the world's progress shows it stepping (its first line comes at t = 8 s)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if "levyswarm-world: t = " in self.world_log():
                return
            time.sleep(0.2)
        raise Failure(f"{self.project}: the world never stepped: {self.world_log()[-1500:]}")

    def down(self):
        if self.up_done:
            self.compose("down", "-v", "--remove-orphans", "-t", "5", timeout=180, check_rc=False)
            self.up_done = False


def leftovers(project):
    label = f"label=com.docker.compose.project={project}"
    return (docker_lines("ps", "-a", "-q", "--filter", label) +
            docker_lines("network", "ls", "-q", "--filter", label) +
            docker_lines("volume", "ls", "-q", "--filter", label))


def embedded(bin_dir):
    out = run([os.path.join(bin_dir, "levyswarm"), "run", PAPER, "--embedded", "-q",
               *RUN_ARGS.split()])[1]
    return json_of(out, "embedded run")


def test_equals_embedded(rig, ref):
    rig.up()
    code, res, _ = rig.wait_world()
    check(res["mode"] == "distributed", f"mode {res['mode']}")
    check(code == EXIT_OK, f"{rig.project}: exit {code}")
    check(comparable(res) == comparable(ref),
          f"{rig.project}: differs from the embedded run:\n{res}\n{ref}")
    check(res["held_commands"] == 0, f"{rig.project}: held commands: {res['held_robots']}")
    log(f"{rig.project}: hash {res['hash']} = embedded")


def trajectory(path):
    try:
        return read_trajectory(path)
    except ValueError as e:
        raise Failure(str(e))


def test_killed_agent(rig, workdir):
    """docker kill of agent_4 (robot 3) a little after t = 8 s, docker start 3 s later."""
    victim, robot = 4, 3
    rig.up()
    agent, world = rig.container("agent", victim), rig.container("world")
    rig.wait_stepping()
    docker("kill", agent)
    t_kill = time.monotonic()
    time.sleep(3.0)
    check(docker("inspect", "-f", "{{.State.Running}}", world)[1].strip() == "true",
          f"{rig.project}: the world ended while agent_{victim} was dead: {rig.world_log()[-1500:]}")
    docker("start", agent)
    log(f"{rig.project}: killed agent_{victim}, started it again {time.monotonic() - t_kill:.1f} s later")
    code, res, err = rig.wait_world()
    # A run that lost samples may end incomplete (exit 4); the body's stop is what is checked.
    check(res["sim_time_s"] >= 39.9 or res["all_found"], f"the run did not go on: {res}")
    held = {h["id"]: h for h in res["held_robots"]}
    check(robot in held, f"robot {robot} not counted as held: {res['held_robots']}")
    h = held[robot]
    check(h["held_steps"] >= 2, f"robot {robot} held only {h['held_steps']} steps")
    csv = os.path.join(workdir, "kill.csv")
    docker("cp", f"{rig.container('world')}:/tmp/run.csv", csv)
    rows = trajectory(csv)[robot]
    dt = rows[1][1] - rows[0][1]
    first = [p for p in rows if abs(p[1] - h["first_held_s"]) < dt / 2]
    check(first, f"no pose at first_held_s {h['first_held_s']}")
    k0 = first[0][0]
    # Standing still from the first held step to the last, within 1 mm.
    still = [p for p in rows if h["first_held_s"] <= p[1] <= h["last_held_s"] + dt / 2]
    x0, y0 = still[0][2], still[0][3]
    drift = max(abs(p[2] - x0) + abs(p[3] - y0) for p in still)
    check(drift < 1e-3, f"robot {robot} moved {drift} m while its container was dead")
    # Driving just before the kill (else this proves nothing), and again after the restart.
    before = [p for p in rows if p[0] < k0][-20:]
    check(max(abs(p[2] - before[-1][2]) + abs(p[3] - before[-1][3]) for p in before) > 1e-3,
          f"robot {robot} stood still before the kill: the test proves nothing")
    after = [p for p in rows if p[1] > h["last_held_s"] + dt / 2]
    check(after and max(abs(p[2] - x0) + abs(p[3] - y0) for p in after) > 1e-2,
          f"robot {robot} never moved again after its container restarted")
    # Held from the first step without a command: within 0.5 s of simulated time of its last
    # commanded step.
    prev = [p for p in rows if p[0] == k0 - 1]
    check(prev and h["first_held_s"] - prev[0][1] <= 0.5,
          f"robot {robot}'s stop came {h['first_held_s'] - prev[0][1] if prev else '?'} s after its last command")
    check(after and after[-1][1] >= res["sim_time_s"] - dt, "robot 3's trajectory ends early")
    log(f"{rig.project}: robot {robot} held {h['held_steps']} steps, {h['first_held_s']:.3f} .. "
        f"{h['last_held_s']:.3f} s, still within {drift:.2e} m, exit {code}")


def test_beacon_disconnected(rig, ref):
    """The beacon's container off its network for 3 s mid-run, then back with its own address."""
    rig.up()
    beacon, world = rig.container("beacon"), rig.container("world")
    net = f"{rig.project}_swarm"
    ip = docker("inspect", "-f", f'{{{{(index .NetworkSettings.Networks "{net}").IPAddress}}}}',
                beacon)[1].strip()
    check(ip, f"{rig.project}: the beacon has no address on {net}")
    rig.wait_stepping()
    t_off = time.monotonic()
    docker("network", "disconnect", net, beacon)
    time.sleep(3.0)
    running = docker("inspect", "-f", "{{.State.Running}}", world)[1].strip()
    # Back with its own address (the explicit subnet allows --ip): its peers know that one.
    docker("network", "connect", "--ip", ip, "--alias", "beacon", net, beacon)
    off = time.monotonic() - t_off
    check(running == "true", f"{rig.project}: the world ended while the beacon was away: "
                             f"{rig.world_log()[-1500:]}")
    log(f"{rig.project}: the beacon ({ip}) was off {net} for {off:.1f} s")
    code, res, _ = rig.wait_world()
    docker("wait", beacon, timeout=60, check_rc=False)
    summary = [l for l in docker("logs", beacon, check_rc=False)[2].splitlines() if "claims," in l]
    log(f"{rig.project}: {summary[-1:]}")
    check(code == EXIT_OK, f"{rig.project}: exit {code}")
    check(res["claims_accepted"] == ref["claims_accepted"] and res["finds"] == ref["finds"],
          f"{rig.project}: claims lost: {res['claims_accepted']} accepted, finds {res['finds']}; "
          f"embedded {ref['claims_accepted']}, {ref['finds']}")
    check(comparable(res) == comparable(ref),
          f"{rig.project}: differs from the embedded run:\n{res}\n{ref}")
    log(f"{rig.project}: {res['claims_accepted']} claims accepted, hash {res['hash']} = embedded")


def remove_old_rigs():
    """Rigs a killed earlier run of this test left behind (its projects' prefix)."""
    for kind in ("ps -a", "network ls", "volume ls"):
        for row in docker_lines(*kind.split(), "--filter", "label=com.docker.compose.project",
                                "--format", '{{.ID}} {{.Label "com.docker.compose.project"}}'
                                if kind != "volume ls" else '{{.Name}} {{.Label "com.docker.compose.project"}}'):
            obj, _, project = row.partition(" ")
            if project.startswith(PROJECT_PREFIX):
                log(f"removing {obj} of an earlier run ({project})")
                cmd = {"ps -a": ("rm", "-f"), "network ls": ("network", "rm"),
                       "volume ls": ("volume", "rm", "-f")}[kind]
                docker(*cmd, obj, check_rc=False)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", required=True, help="folder of the levyswarm executables")
    ap.add_argument("--domain", type=int, required=True, help="DDS domain inside the containers")
    ap.add_argument("--only", nargs="*", help="run only these cases (by hand, to look at one)")
    a = ap.parse_args()
    check(DOCKER, "no docker client (apt-get install docker.io)")
    check(shutil.which("docker-compose"), "no docker-compose (apt-get install docker-compose)")

    def interrupted(signum, frame):
        raise Interrupted(f"signal {signum}")
    signal.signal(signal.SIGTERM, interrupted)
    signal.signal(signal.SIGINT, interrupted)

    t_start = time.monotonic()
    workdir = tempfile.mkdtemp(prefix="levyswarm_docker_rig_", dir="/var/tmp")
    engine = Engine(workdir)
    rigs = []
    failed = []
    try:
        engine.start()
        remove_old_rigs()
        # What our builds leave: images with the Dockerfile's label, containers of any kind
        # (a failed build's). A from-source build running meanwhile on this engine could show
        # up here too; the dds lock keeps ours apart, not a user's.
        dangling_before = set(docker_lines("images", "-q", "--no-trunc", "--filter", "dangling=true",
                                           "--filter", "label=org.levyswarm.image"))
        containers_before = set(docker_lines("ps", "-a", "-q", "--no-trunc"))
        if image_id(BASE_IMAGE) is None:
            build_base_image(workdir)
        build_image(a.bin, workdir)
        ref = embedded(a.bin)
        subnets = free_subnets(4)
        # --pace 2: 40 simulated seconds last 20 s of wall time, long enough to act mid-run.
        paced = "--pace 2 --step-deadline 0.5"
        cases = [
            ("multicast", lambda rig: test_equals_embedded(rig, ref),
             Rig("multicast", "docker-compose.yml", subnets[0], a.domain)),
            ("discovery_server", lambda rig: test_equals_embedded(rig, ref),
             Rig("discovery", "docker-compose.discovery.yml", subnets[1], a.domain)),
            ("killed_agent", lambda rig: test_killed_agent(rig, workdir),
             Rig("kill", "docker-compose.yml", subnets[2], a.domain,
                 paced + " --trajectory /tmp/run.csv")),
            ("beacon_disconnected", lambda rig: test_beacon_disconnected(rig, ref),
             Rig("disconnect", "docker-compose.discovery.yml", subnets[3], a.domain, paced)),
        ]
        for name, test, rig in cases:
            if a.only and name not in a.only:
                continue
            rigs.append(rig)
            t0 = time.monotonic()
            try:
                test(rig)
                log(f"PASS {name} ({time.monotonic() - t0:.0f} s)")
            except Failure as e:
                log(f"FAIL {name}: {e}")
                failed.append(name)
            finally:
                rig.down()
            left = leftovers(rig.project)
            if left:
                log(f"FAIL {name}: left behind after down: {left}")
                failed.append(name + " (leftovers)")
        new_dangling = set(docker_lines("images", "-q", "--no-trunc", "--filter", "dangling=true",
                                        "--filter", "label=org.levyswarm.image")) - dangling_before
        new_containers = set(docker_lines("ps", "-a", "-q", "--no-trunc")) - containers_before
        if new_dangling or new_containers:
            log(f"FAIL: left behind: images {sorted(new_dangling)}, containers {sorted(new_containers)}")
            failed.append("leftovers")
    except (Failure, Interrupted) as e:
        log(f"FAIL: {e}")
        failed.append("setup")
    finally:
        for rig in rigs:
            rig.down()
        try:
            engine.stop()
        except Failure as e:
            log(f"FAIL: {e}")
            failed.append("engine")
        shutil.rmtree(workdir, ignore_errors=True)
    log(f"{'FAIL' if failed else 'PASS'} in {time.monotonic() - t_start:.0f} s"
        + (f": {', '.join(failed)}" if failed else ""))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
