#!/usr/bin/python3
"""System tests of `levyswarm foxglove` (issue 26): a Foxglove WebSocket server on a live run and
on a recording, checked from outside by tests/js/foxglove_check.js (@foxglove/ws-protocol's
client over `ws`, every CDR message decoded by @foxglove/rosmsg2-serialization)."""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import tempfile
import threading
import time

from observe_tests import JS, NODE, check_readable, mcap_check, npm_ready, trial
from system_tests import UNDERWATER, Failure, check, run_main

SUBPROTOCOLS = ["foxglove.websocket.v1", "foxglove.sdk.v1"]
DT_NS = 32_000_000


class Server:
    """`levyswarm foxglove ...` in the background; its stderr read by a thread, its port from it."""

    def __init__(self, r, args):
        self.p = r.start([r.exe("levyswarm"), "foxglove", *args, "--port", "0"])
        self.err = []
        self.when = []  # (wall time, line) of every stderr line
        self.t = threading.Thread(target=self._read, daemon=True)
        self.t.start()
        self.port = None
        deadline = time.time() + 60
        while time.time() < deadline and self.port is None:
            m = re.search(r"ws://127\.0\.0\.1:(\d+)", "".join(self.err))
            if m:
                self.port = int(m.group(1))
            elif self.p.poll() is not None:
                raise Failure(f"levyswarm foxglove exited {self.p.returncode}: {''.join(self.err)}")
            time.sleep(0.05)
        check(self.port, f"levyswarm foxglove printed no ws:// URL: {''.join(self.err)}")
        self.url = f"ws://127.0.0.1:{self.port}"

    def _read(self):
        for line in self.p.stderr:
            self.when.append((time.time(), line))
            self.err.append(line)

    def stop(self):
        """SIGINT, as Ctrl-C; returns (exit code, stderr)."""
        if self.p.poll() is None:
            self.p.send_signal(2)
        try:
            self.p.wait(timeout=30)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
            raise Failure("levyswarm foxglove did not stop at SIGINT")
        self.t.join(timeout=5)
        return self.p.returncode, "".join(self.err)


def client_check(r, url, extra, timeout=180):
    _, out, err = r.run([NODE, os.path.join(JS, "foxglove_check.js"), url,
                         *[a for s in SUBPROTOCOLS for a in ("--client", s)], *extra,
                         "--timeout", str(timeout - 20)], timeout=timeout)
    return json.loads(out)


def trajectory(path):
    """(step, robot) -> (x, y, yaw) of the world's own --trajectory."""
    rows = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            rows[(int(row["step"]), int(row["robot"]))] = (float(row["x_m"]), float(row["y_m"]), float(row["yaw_rad"]))
    return rows


def check_client(c, truth, robots, what, from_recording=False):
    """One well-behaved client: the subprotocol it asked for, a schema on every channel, every
    message decoded, the clock, and the scene's robots where the run's ground truth has them."""
    who = f"{what} ({c['subprotocol']})"
    check(c["errors"] == [], f"{who}: {c['errors'][:5]}")
    check(c["negotiated"] == c["subprotocol"], f"{who}: negotiated {c['negotiated']}")
    check(c["server_info"] and "time" in c["server_info"]["capabilities"], f"{who}: serverInfo {c['server_info']}")
    check(c["finished"], f"{who}: never saw /swarm/status say finished")
    ch = c["channels"]
    want = ["/clock", "/swarm/status", "/swarm/arena", "/swarm/beacons", "/swarm/ground_truth", "/swarm/claims",
            "/swarm/claim_acks", "/swarm/scene", "/swarm/transforms"]
    for i in range(robots):
        want += [f"/robot_{i}/sensors", f"/robot_{i}/cmd_motion", f"/robot_{i}/state"]
    missing = [t for t in want if t not in ch]
    check(not missing, f"{who}: channels not advertised: {missing}; have {sorted(ch)}")
    for topic, e in ch.items():
        check(e["schema_bytes"] > 0 and e["schema_name"], f"{who}: {topic} has no schema: {e}")
        scene = topic in ("/swarm/scene", "/swarm/transforms")
        check(e["encoding"] == ("json" if scene else "cdr"), f"{who}: {topic} encoding {e['encoding']}")
        check(e["schema_encoding"] == ("jsonschema" if scene else "ros2idl"),
              f"{who}: {topic} schema encoding {e['schema_encoding']}")
        check(e["decoded"] == e["count"], f"{who}: {topic}: {e['decoded']} of {e['count']} decoded")
    check(ch["/swarm/scene"]["schema_name"] == "foxglove.SceneUpdate", f"{who}: scene schema")
    check(ch["/swarm/transforms"]["schema_name"] == "foxglove.FrameTransform", f"{who}: transforms schema")
    check(ch["/swarm/ground_truth"]["schema_name"] == "levyswarm_msgs/msg/GroundTruth", f"{who}: ground truth schema")
    gt = ch["/swarm/ground_truth"]
    check(gt["count"] > 100, f"{who}: only {gt['count']} ground truths")
    # A transform per robot and step; the entities when they change, and all once a simulated second.
    seconds = (gt["last_ns"] - gt["first_ns"]) // 1_000_000_000
    check(ch["/swarm/transforms"]["count"] == robots * gt["count"],
          f"{who}: {ch['/swarm/transforms']['count']} transforms for {gt['count']} ground truths")
    # (once a simulated second: every 32 steps of 32 ms)
    check(ch["/swarm/scene"].get("with_arena", 0) >= seconds / 1.024 - 1, f"{who}: the arena came {ch['/swarm/scene'].get('with_arena')} times in {seconds} s")
    check(ch["/swarm/scene"].get("robot_entities", 0) >= robots * (seconds / 1.024 - 1), f"{who}: robot entities {ch['/swarm/scene']}")
    # The sim clock: monotonic, from the run's steps, and no message stamped after it.
    t = c["time"]
    check(t["count"] > 100 and t["monotonic"], f"{who}: time {t}")
    check(gt["last_ns"] <= t["last_ns"] <= gt["last_ns"] + DT_NS,
          f"{who}: clock ends at {t['last_ns']}, the last ground truth at {gt['last_ns']}")
    check(c["message_time_after_clock"] == 0, f"{who}: {c['message_time_after_clock']} messages after the clock")
    # The 3D scene's robots at each stamp = the world's trajectory at that step.
    poses = c["scene_poses"]
    check(len(poses) >= robots * 100, f"{who}: {len(poses)} robot poses in the scene")
    worst, compared = 0.0, 0
    for stamp, rid, x, y, _z, yaw in poses:
        check(stamp % DT_NS == 0, f"{who}: scene stamp {stamp} is not a step's")
        if (stamp // DT_NS, rid) not in truth:  # step 0: the trajectory starts after the first step
            continue
        compared += 1
        tx, ty, tyaw = truth[(stamp // DT_NS, rid)]
        dyaw = abs(math.atan2(math.sin(yaw - tyaw), math.cos(yaw - tyaw)))
        worst = max(worst, abs(x - tx), abs(y - ty), dyaw)
    check(compared >= len(poses) - 2 * robots, f"{who}: {compared} of {len(poses)} scene poses have a trajectory row")
    # The scene is rounded to 0.1 mm (and 1e-6 of a quaternion), the trajectory to 0.01 mm.
    check(worst < 1.5e-4, f"{who}: a scene pose is {worst} off the trajectory")
    print(f"{who}: {compared} robot poses of the scene within {worst:.1e} m/rad of the trajectory")
    return 1


def test_foxglove_serves_a_live_run(r):
    """Two clients (one per subprotocol), a client that never reads and a client with bad input,
    all at once on a live run: every topic with its schema, every message decoded, the scene =
    the ground truth, the slow one dropped and named, the run's hash unchanged."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-fox-")
    try:
        traj = os.path.join(tmp, "traj.csv")
        # Started before the run, so its Discovery Server is named (levyswarm foxglove would take
        # multicast when none is bound yet).
        ds = f"127.0.0.1:{7400 + 250 * r.domain + 2}"
        server = Server(r, ["--domain", str(r.domain), "--discovery-server", ds, "--wait-for-client",
                            "--max-backlog", "1"])
        # The run waits for the server's reader of the arena, which waits for the first client.
        run = r.start([r.exe("levyswarm"), "run", *trial(120), "-q", "--domain", str(r.domain),
                       "--observers", "1", "--pace", "10", "--trajectory", traj])
        time.sleep(1.0)
        check(run.poll() is None, "the run did not wait for its observer")
        rep = client_check(r, server.url, ["--slow", "--bad"])
        out, err = run.communicate(timeout=300)
        run_ended = time.time()
        check(run.returncode == 0, f"run exit {run.returncode}: {err[-2000:]}")
        res = json.loads([l for l in out.splitlines() if l.startswith("{")][0])
        emb = r.run_json([r.exe("levyswarm"), "run", *trial(120), "-q", "--embedded"])
        check(res["hash"] == emb["hash"], f"the Foxglove clients changed the run: {res['hash']} vs {emb['hash']}")
        truth = trajectory(traj)
        n = 0
        for c in rep["clients"]:
            n += check_client(c, truth, 4, "live")
        # The first client to connect (the three connect at once) released the arena: some saw the
        # run from step 0, the others from a few steps later, and every one to its end.
        gts = [c["channels"]["/swarm/ground_truth"] for c in rep["clients"]]
        check(min(g["first_ns"] for g in gts) == 0, f"live: no client saw step 0: {[g['first_ns'] for g in gts]}")
        for c, g in zip(rep["clients"], gts):
            check(g["count"] == res["steps"] - g["first_ns"] // DT_NS and g["last_ns"] == (res["steps"] - 1) * DT_NS,
                  f"live ({c['subprotocol']}): {g['count']} ground truths from {g['first_ns']} ns to {g['last_ns']} ns "
                  f"for {res['steps']} steps")
            check(g["first_ns"] <= 2_000_000_000, f"live ({c['subprotocol']}): the first ground truth at {g['first_ns']} ns")
        # The client that never reads: dropped and named, while the run went on.
        slow = rep["slow"]
        rc, serr = server.stop()
        check(rc == 130, f"levyswarm foxglove exit {rc} after SIGINT: {serr}")
        check(slow["paused"] and slow["closed"] is not None, f"the slow client was never dropped: {slow}; {serr}")
        named = re.search(rf"client 127\.0\.0\.1:{slow['local_port']} \(foxglove\.websocket\.v1\) is [0-9.]+ MiB behind: dropped", serr)
        check(named, f"the slow client (port {slow['local_port']}) is not named on stderr: {serr}")
        # ... while the run went on: dropped before it ended.
        dropped_at = [t for t, line in server.when if "behind: dropped" in line]
        check(dropped_at and dropped_at[0] < run_ended,
              f"the slow client was dropped {dropped_at[0] - run_ended if dropped_at else None} s after the run ended")
        print(f"slow client dropped {run_ended - dropped_at[0]:.1f} s before the run ended")
        # Bad input: the protocol's status, and the server goes on.
        bad = rep["bad"]
        u = bad["unknown_subprotocol"]
        check(u["closed"] == 1002 and len(u["statuses"]) == 1 and u["statuses"][0]["level"] == 2 and
              "subprotocol" in u["statuses"][0]["message"], f"unknown subprotocol: {u}")
        b = bad["bad_requests"]
        levels = [s["level"] for s in b["statuses"]]
        check(levels == [2] * 6, f"bad requests: {len(levels)} statuses {b['statuses']}")
        said = " | ".join(s["message"] for s in b["statuses"])
        for part in ("not a JSON object", "at most", "no channel 999999", "no subscription 42", "'callService'",
                     "binary client message"):
            check(part in said, f"bad requests: no status says {part!r}: {said}")
        check(b["messages"] > 0, f"the connection that sent bad input got no scene after it: {b}")
        check(bad["oversized"]["closed"] in (1006, 1009), f"oversized frame: {bad['oversized']}")
        check("terminate" not in serr and "Segmentation" not in serr, f"server stderr: {serr}")
        return n + 4  # and the slow client, the bad input, the hash, the drop while running
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_foxglove_serves_a_recording(r):
    """`run --record` holds the scene; `levyswarm foxglove run.mcap` serves the recording with its
    time to both subprotocols, its scene = the run's trajectory."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-fox-")
    try:
        rec, traj = os.path.join(tmp, "run.mcap"), os.path.join(tmp, "traj.csv")
        res = r.run_json([r.exe("levyswarm"), "run", *trial(30), "-q", "--domain", str(r.domain),
                          "--record", rec, "--trajectory", traj], timeout=300)
        m = mcap_check(r, rec)
        check_readable(m, "run --record")
        # The recorded scene: the entities at least once a simulated second, a transform per robot
        # and step.
        sc, tf = m["channels"].get("/swarm/scene"), m["channels"].get("/swarm/transforms")
        check(sc and sc["count"] >= res["sim_time_s"] / 1.024 - 1 and sc["decoded"] == sc["count"],
              f"recorded scene: {sc and sc['count']} updates in {res['sim_time_s']} s")
        check(tf and tf["count"] == 4 * res["steps"] and tf["decoded"] == tf["count"],
              f"recorded transforms: {tf and tf['count']} for {res['steps']} steps")
        server = Server(r, [rec, "--rate", "20"])
        rep = client_check(r, server.url, [])
        rc, serr = server.stop()
        check(rc == 130, f"levyswarm foxglove exit {rc}: {serr}")
        truth = trajectory(traj)
        n = 0
        for c in rep["clients"]:
            n += check_client(c, truth, 4, "recording", from_recording=True)
            check(c["server_info"]["metadata"].get("source") == "recording", f"serverInfo {c['server_info']}")
        # The first client to connect saw it from its start (the second may come a moment later).
        counts = sorted(c["channels"]["/swarm/ground_truth"]["count"] for c in rep["clients"])
        check(counts[-1] == res["steps"], f"ground truths served {counts} of {res['steps']}")
        return n + 2  # and the recorded scene and transforms
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_foxglove_underwater_scene(r):
    """The underwater world in 3D: a seabed at the scenario's depth, rocks on it, a surface at 0,
    AUVs at depth, from a short recording served again."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-fox-")
    try:
        rec = os.path.join(tmp, "uw.mcap")
        r.run_json([r.exe("levyswarm"), "run", UNDERWATER, "--robots", "3", "--max-time", "4", "-q",
                    "--domain", str(r.domain), "--record", rec], timeout=300)
        _, out, _ = r.run([NODE, "-e", SCENE_DUMP, rec], timeout=120)
        s = json.loads(out)
        arena = s["arena"]
        zs = sorted(c["pose"]["position"]["z"] for c in arena["cubes"])
        check(abs(zs[0] + 10.05) < 1e-9, f"seabed at {zs[0]}, depth 10 m")
        check(abs(zs[-1] + 0.005) < 1e-9, f"surface at {zs[-1]}")
        rocks = [c for c in arena["cubes"] + arena["cylinders"] if c["color"]["a"] == 1 and c["size"]["x"] < 10]
        check(len(rocks) == 12, f"{len(rocks)} rocks, config/underwater.yaml has 12")
        for k in rocks:
            bottom = k["pose"]["position"]["z"] - k["size"]["z"] / 2
            check(abs(bottom + 10) < 2e-4 and 0.5 <= k["size"]["z"] <= 2.5, f"rock {k}")  # 0.1 mm rounding
        depths = [p[2] for p in s["robots"]]
        check(len(depths) == 3 and all(-10 < z < -0.5 for z in depths), f"AUV depths {depths}")
        return 4
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# The last scene of a recording, read with @mcap/core: the arena entity and the robots' hulls.
SCENE_DUMP = r"""
const { McapIndexedReader } = require(process.env.JS + "/node_modules/@mcap/core");
const fs = require("fs");
(async () => {
  const buf = fs.readFileSync(process.argv[1]);
  const readable = { size: async () => BigInt(buf.length),
                     read: async (o, n) => buf.subarray(Number(o), Number(o + n)) };
  const reader = await McapIndexedReader.Initialize({ readable });
  let arena = null;
  const robots = new Map();
  for await (const m of reader.readMessages({ topics: ["/swarm/scene", "/swarm/transforms"] })) {
    const u = JSON.parse(new TextDecoder().decode(m.data));
    if (u.entities) { for (const e of u.entities) if (e.id === "arena") arena = e; }
    else robots.set(u.child_frame_id, [u.child_frame_id, 0, u.translation.z]);
  }
  process.stdout.write(JSON.stringify({ arena, robots: [...robots.values()] }) + "\n");
})();
"""


def test_foxglove_errors_are_one_line(r):
    """Bad flags and files: one line and the documented exit code."""
    tmp = tempfile.mkdtemp(prefix="levyswarm-fox-")
    try:
        bad = os.path.join(tmp, "bad.mcap")
        with open(bad, "w") as f:
            f.write("this is not a recording\n")
        cases = [
            (["foxglove", bad, "--port", "0"], 2, "not an MCAP file"),
            (["foxglove", os.path.join(tmp, "x.txt")], 2, ".mcap"),
            (["foxglove", os.path.join(tmp, "none.mcap")], 2, "does not exist"),
            (["foxglove", "--host", "nowhere", "--domain", str(r.domain)], 1, "is not an IP address"),
            (["foxglove", "--port", "70000"], 2, "70000"),
        ]
        for args, code, text in cases:
            rc, _, err = r.run([r.exe("levyswarm"), *args], timeout=60, check_rc=False)
            lines = [l for l in err.splitlines() if l.strip() and not l.startswith("levyswarm foxglove: DDS domain")]
            check(rc == code, f"{args}: exit {rc}, not {code}: {err}")
            check(len(lines) == 1 and text in lines[0], f"{args}: stderr {err!r}")
        rc, out, _ = r.run([r.exe("levyswarm"), "foxglove", "--help"], timeout=30)
        check("--wait-for-client" in out and "--max-backlog" in out, "foxglove --help")
        return len(cases) + 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}


if __name__ == "__main__":
    os.environ["JS"] = JS
    run_main(TESTS, __doc__)
