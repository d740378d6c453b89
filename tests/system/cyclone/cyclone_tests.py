#!/usr/bin/python3
"""levyswarm's bus seen by another DDS vendor (issue 18): Cyclone DDS programs built from idl/
read every topic of a run, and drive robot 0 as its brain. Skips (exit 77) without Cyclone.

  cyclone_tests.py TEST --bin DIR --domain D --cyclone-bin DIR
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from system_tests import PAPER, Failure, check, run_main  # noqa: E402

# Cyclone as a ROS 2 user on one host would set it up, kept off the network: unicast discovery
# to this host's ports (participant indices 0..20 cover the run's world, beacon and agents), a
# participant index of our own clear of those, no multicast. No shared memory: Cyclone's
# iceoryx transport is off unless asked for.
CYCLONE_URI = ("<CycloneDDS><Domain><General><AllowMulticast>false</AllowMulticast></General>"
               "<Discovery><ParticipantIndex>{index}</ParticipantIndex>"
               "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex>"
               "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>")
MAX_TIME_READER_S = 20    # long enough for claims in config/paper.yaml seed 1 (3 accepted)
MAX_TIME_CONTROLLER_S = 120
SHM_BEFORE = set(os.listdir("/dev/shm")) if os.path.isdir("/dev/shm") else set()
cyclone_bin = None


def cyclone(name):
    return os.path.join(cyclone_bin, name)


def cyclone_env(index):
    return dict(os.environ, CYCLONEDDS_URI=CYCLONE_URI.format(index=index))


def start_swarm(r, max_time_s, ids, world_args=()):
    """The world, the beacon and levyswarm-agents for ids, by hand (docs/multi-host.md)."""
    common = [PAPER, "--max-time", str(max_time_s), "--domain", str(r.domain)]
    world = r.start([r.exe("levyswarm-world"), *common, "--discovery-timeout", "60", "-q", *world_args])
    r.start([r.exe("levyswarm-beacon"), *common, "-q"])
    for i in ids:
        r.start([r.exe("levyswarm-agent"), *common, "--id", str(i), "-q"])
    return world


def finish(p, what, timeout=300):
    try:
        out, err = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Failure(f"{what} did not end within {timeout} s")
    lines = [l for l in out.splitlines() if l.startswith("{")]
    check(p.returncode == 0 and len(lines) == 1, f"{what}: exit {p.returncode}, {out[-500:]!r}\n{err[-2000:]}")
    return json.loads(lines[0]), err


def test_reader_decodes_every_topic(r):
    """A Cyclone observer of a whole run decodes all ten topics, from step 0 to the end, and
    what it read agrees with the world's result."""
    world = start_swarm(r, MAX_TIME_READER_S, range(10), ["--observers", "1"])
    reader = r.start([cyclone("cyclone_reader"), "--domain", str(r.domain), "--robots", "10",
                      "--timeout", "240"], env=cyclone_env(100))
    res, _ = finish(world, "the world")
    seen, err = finish(reader, "cyclone_reader")
    print(f"cyclone_reader: {json.dumps(seen)}")
    c, steps = seen["counts"], res["steps"]
    check(seen["errors"] == 0, f"cyclone_reader's checks failed:\n{err}")
    check(res["claims_accepted"] > 0, "the run accepted no claim: claims and acks cannot be checked")
    for topic in ("clock", "status", "arena", "ground_truth", "beacons", "claims", "claim_acks",
                  "sensors", "cmd_motion", "state"):
        check(c[topic] > 0, f"no sample of {topic} decoded")
    # From step 0: the world waited for us. Reliable ground truth: every step.
    check(c["ground_truth"] == steps, f"{c['ground_truth']} ground truths of {steps} steps")
    # Best effort: a sample lost to us alone is not resent; allow 1 %.
    for topic in ("sensors", "cmd_motion"):
        check(c[f"{topic}_steps_fewest"] >= 0.99 * steps,
              f"{topic}: a robot's {c[topic + '_steps_fewest']} steps of {steps}")
    check(c["state_fewest"] >= 1, "a robot's state never decoded")
    check(c["claims"] >= res["claims_accepted"] + res["claims_rejected"] and
          c["claim_acks"] >= c["claims"], f"claims {c['claims']}, acks {c['claim_acks']}, result {res}")
    check(seen["phase"] == 2 and seen["step"] == steps, f"final status {seen['phase']} at {seen['step']}")
    finds = sorted(res["finds"], key=lambda f: f["id"])
    check(seen["found"] == [f["found"] for f in finds], f"found flags {seen['found']} != {finds}")
    check(seen["found_by"] == [f["found_by"] for f in finds], f"found_by {seen['found_by']} != {finds}")
    check(seen["claims_accepted"] == res["claims_accepted"], "claims_accepted differs")
    return 1


def test_reader_joins_levyswarm_run(r):
    """The reader as a ROS 2 user runs it: `levyswarm run --multicast --observers 1` waits for it
    (a Discovery Server is Fast DDS's own: another vendor joins by multicast), and it sees the
    run from step 0 to the end, as the run's JSON line says."""
    run = r.start([r.exe("levyswarm"), "run", PAPER, "--max-time", str(MAX_TIME_READER_S), "-q",
                   "--multicast", "--observers", "1", "--domain", str(r.domain)])
    reader = r.start([cyclone("cyclone_reader"), "--domain", str(r.domain), "--robots", "10",
                      "--timeout", "240"], env=cyclone_env(100))
    res, _ = finish(run, "levyswarm run")
    seen, err = finish(reader, "cyclone_reader")
    c, steps = seen["counts"], res["steps"]
    check(seen["errors"] == 0, f"cyclone_reader's checks failed:\n{err}")
    check(c["ground_truth"] == steps, f"{c['ground_truth']} ground truths of {steps} steps: not from step 0")
    check(seen["phase"] == 2 and seen["step"] == steps, f"final status {seen['phase']} at {seen['step']}")
    finds = sorted(res["finds"], key=lambda f: f["id"])
    check(seen["found"] == [f["found"] for f in finds], f"found flags {seen['found']} != {finds}")
    return 1


def test_controller_drives_robot_0(r):
    """A Cyclone program is robot 0's brain for a whole lockstep run: every step answered in
    time, no command rejected, and the body drove."""
    with tempfile.TemporaryDirectory() as d:
        traj = os.path.join(d, "run.csv")
        world = start_swarm(r, MAX_TIME_CONTROLLER_S, range(1, 10), ["--trajectory", traj])
        brain = r.start([cyclone("cyclone_controller"), "--domain", str(r.domain), "--id", "0",
                         "--timeout", "300"], env=cyclone_env(101))
        # About 5 s here; a brain whose answers the world cannot use costs it the step deadline
        # (5 s) per step, and fails here.
        res, _ = finish(world, "the world", timeout=180)
        ctl, _ = finish(brain, "cyclone_controller")
        print(f"world: {json.dumps({k: res[k] for k in ('steps', 'held_commands', 'rejected_commands', 'sim_time_s', 'wall_time_s')})}")
        print(f"cyclone_controller: {json.dumps(ctl)}")
        check(res["sim_time_s"] >= MAX_TIME_CONTROLLER_S - 1e-6 or res["all_found"], f"the run ended early: {res}")
        check(res["held_commands"] == 0, f"held_commands {res['held_commands']}: {res['held_robots']}")
        check(res["rejected_commands"] == 0, f"rejected_commands {res['rejected_commands']}")
        check(ctl["phase"] == 2 and ctl["frames"] == res["steps"] and ctl["last_step"] == res["steps"] - 1,
              f"the brain answered {ctl['frames']} frames of {res['steps']} steps")
        check(ctl["turns"] > 0, "the brain never turned: its IR never saw anything")
        with open(traj) as f:
            poses = [(float(row["x_m"]), float(row["y_m"])) for row in csv.DictReader(f) if row["robot"] == "0"]
    check(len(poses) == res["steps"], f"{len(poses)} poses of robot 0")
    path = sum(math.dist(a, b) for a, b in zip(poses, poses[1:]))
    print(f"robot 0 drove {path:.2f} m, ended {math.dist(poses[0], poses[-1]):.2f} m from its start")
    check(path > 5.0, f"robot 0 drove only {path:.2f} m")
    return 1


def no_new_shm(_shm_before, _domain):
    """Cyclone's own leftovers (iceoryx segments, were it on): anything new in /dev/shm that is
    not Fast DDS's (run_main checks those) and no process maps."""
    from system_tests import mapped_shm
    live = mapped_shm()
    new = [f for f in set(os.listdir("/dev/shm")) - SHM_BEFORE
           if "fastrtps" not in f and "fast_datasharing" not in f and f not in live]
    if new:
        print(f"FAIL: left in /dev/shm: {sorted(new)[:5]}")
        sys.exit(1)


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}

if __name__ == "__main__":
    if "--cyclone-bin" in sys.argv:
        i = sys.argv.index("--cyclone-bin")
        cyclone_bin = sys.argv[i + 1] if i + 1 < len(sys.argv) else ""
        del sys.argv[i:i + 2]
    if not cyclone_bin or not all(os.access(os.path.join(cyclone_bin, p), os.X_OK)
                                  for p in ("cyclone_reader", "cyclone_controller")):
        print("SKIP: Cyclone DDS is not installed (apt-get install cyclonedds-dev cyclonedds-tools, then cmake again)")
        sys.exit(77)
    run_main(TESTS, __doc__, before_shm_check=no_new_shm)
