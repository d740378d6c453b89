#!/usr/bin/python3
"""System tests of recordings and the live view (issue 10): `levyswarm run --record`, the
standalone `levyswarm-recorder`, `levyswarm replay`, `levyswarm view`, each checked from outside:
the MCAP files by an independent reader (tests/js/mcap_check.js: @mcap/core and Foxglove's CDR
deserializer), the page in headless Chromium (tests/js/view_check.js: playwright-core).
"""
import csv
import json
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time

from system_tests import PAPER, ROOT, Failure, check, run_main

JS = os.path.join(ROOT, "tests", "js")
NODE = shutil.which("node") or "/usr/bin/node"
# A short trial every test shares: small enough for a few seconds, with finds to compare.
def trial(max_time=30):
    return [PAPER, "--seed", "3", "--robots", "4", "--targets", "6", "--max-time", str(max_time)]


TRIAL = trial()


def npm_ready():
    """The test-only npm packages of tests/js, installed once from package-lock.json."""
    rc = subprocess.run([os.path.join(JS, "install.sh")], timeout=600).returncode
    check(rc == 0, "tests/js/install.sh failed: node and npm (Debian nodejs) and the npm registry are needed")


def mcap_check(r, path):
    _, out, _ = r.run([NODE, os.path.join(JS, "mcap_check.js"), path], timeout=300)
    return json.loads(out)


def check_readable(report, what):
    """The independent reader's verdict on a complete recording."""
    s = report["stream"]
    check(s["done"] and s["has_footer"] and s["data_end"], f"{what}: stream reader did not reach the end: {s}")
    for rec in ("Header", "Schema", "Channel", "Chunk", "MessageIndex", "ChunkIndex", "Statistics",
                "SummaryOffset", "DataEnd", "Footer"):
        check(s["records"].get(rec, 0) > 0, f"{what}: no {rec} record: {s['records']}")
    check(s["profile"] == "ros2", f"{what}: profile {s['profile']}")
    i = report["indexed"]
    check(i["statistics"]["message_count"] == i["messages"] > 0,
          f"{what}: statistics say {i['statistics']['message_count']} messages, the index gave {i['messages']}")
    check(i["chunk_indexes"] == i["statistics"]["chunk_count"], f"{what}: chunk index count")
    check(i["summary_offsets"] >= 4, f"{what}: summary offsets {i['summary_offsets']}")
    check(report["errors"] == [], f"{what}: {report['errors'][:5]}")
    for topic, c in report["channels"].items():
        # Foxglove's 3D scene beside the bus's topics (issue 26): JSON with a JSON schema.
        scene = topic in ("/swarm/scene", "/swarm/transforms")
        check(c["message_encoding"] == ("json" if scene else "cdr"), f"{what}: {topic} encoding {c['message_encoding']}")
        check(c["schema_encoding"] == ("jsonschema" if scene else "ros2idl"), f"{what}: {topic} schema {c['schema_encoding']}")
        check(c["decoded"] == c["count"], f"{what}: {topic}: {c['decoded']} of {c['count']} decoded")


def test_run_records_the_bus(r):
    """`run --record` writes every topic; the independent reader decodes all of it, and the
    decoded ground truth and beacons equal what levyswarm itself reports."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-rec-")
    try:
        rec, traj = os.path.join(tmp, "run.mcap"), os.path.join(tmp, "traj.csv")
        res = r.run_json([r.exe("levyswarm"), "run", *TRIAL, "-q", "--domain", str(r.domain),
                          "--record", rec, "--trajectory", traj], timeout=300)
        emb = r.run_json([r.exe("levyswarm"), "run", *TRIAL, "-q", "--embedded"])
        check(res["hash"] == emb["hash"], f"recording changed the run: {res['hash']} vs {emb['hash']}")
        check(os.path.exists(rec) and not os.path.exists(rec + ".part"), "no final recording, or a .part left")
        rep = mcap_check(r, rec)
        check_readable(rep, "run --record")
        ch = rep["channels"]
        want = ["rt/clock", "rt/swarm/status", "rt/swarm/arena", "rt/swarm/beacons",
                "rt/swarm/ground_truth", "rt/swarm/claims", "rt/swarm/claim_acks"]
        for i in range(4):
            want += [f"rt/robot_{i}/sensors", f"rt/robot_{i}/cmd_motion", f"rt/robot_{i}/state"]
        missing = [t for t in want if t not in ch]
        check(not missing, f"topics not recorded: {missing}; have {sorted(ch)}")
        # The beacon's topics from step 0 too (they were once subscribed but empty: the run
        # ended before the beacon's writers matched the recorder): a state per control step,
        # and an ack per claim.
        check(ch["rt/swarm/beacons"]["count"] >= res["steps"],
              f"{ch['rt/swarm/beacons']['count']} beacon states recorded for {res['steps']} steps")
        check(ch["rt/swarm/claims"]["count"] >= 1 and
              ch["rt/swarm/claim_acks"]["count"] == ch["rt/swarm/claims"]["count"],
              f"{ch['rt/swarm/claims']['count']} claims and {ch['rt/swarm/claim_acks']['count']} acks recorded")
        check(ch["rt/swarm/ground_truth"]["schema"] == "levyswarm_msgs/msg/GroundTruth", "schema name")
        check(ch["rt/swarm/ground_truth"]["metadata"]["dds_type"] == "levyswarm_msgs::msg::dds_::GroundTruth_",
              "dds_type metadata")
        # One ground truth per control step, every one of them recorded.
        gt = ch["rt/swarm/ground_truth"]
        check(gt["count"] == res["steps"], f"{gt['count']} ground truths for {res['steps']} steps")
        last = gt["last"]
        # Simulated time: the log time is the step's stamp, k * dt.
        check(gt["last_log_time_ns"] == last["step"] * 32_000_000,
              f"log time {gt['last_log_time_ns']} for step {last['step']}")
        # The decoded poses equal levyswarm's own trajectory at that step.
        rows = {}
        with open(traj) as f:
            for row in csv.DictReader(f):
                if int(row["step"]) == last["step"]:
                    rows[int(row["robot"])] = row
        check(len(rows) == 4, f"trajectory has {len(rows)} robots at step {last['step']}")
        for b in last["bodies"]:
            row = rows[b["id"]]
            for k in ("x", "y", "yaw"):
                check(abs(b[k] - float(row[k + ("_rad" if k == "yaw" else "_m")])) < 2e-5,
                      f"robot {b['id']} {k}: recorded {b[k]}, trajectory {row}")
        # The decoded beacons say what the JSON line says.
        beacons = ch["rt/swarm/beacons"]["last"]["targets"]
        finds = {f["id"]: f for f in res["finds"]}
        for t in beacons:
            check(t["found"] == finds[t["id"]]["found"], f"target {t['id']} found")
            if t["found"]:
                check(t["found_by"] == finds[t["id"]]["found_by"], f"target {t['id']} found_by")
        # The beacons are logged at their step's simulated time (the last judged step), not at 0.
        bc = ch["rt/swarm/beacons"]
        bstamp = bc["last"]["header"]["stamp"]
        bstamp_ns = bstamp["sec"] * 1_000_000_000 + bstamp.get("nanosec", bstamp.get("nsec", -1))
        check(bc["count"] > 10, f"only {bc['count']} beacon states recorded")
        # At time 0: the states from before the first step (the beacon's first, and one per
        # change of its matches) and the close of step 0; every later one at its step's time.
        pre_run = bc["count"] - res["steps"]
        check(bc["zero_log_times"] <= pre_run + 1,
              f"{bc['zero_log_times']} of {bc['count']} beacon states logged at time 0 ({res['steps']} steps)")
        check(bc["last_log_time_ns"] == bc["last"]["closed_step"] * 32_000_000 == bstamp_ns and bstamp_ns > 0,
              f"beacons: log time {bc['last_log_time_ns']}, stamp {bstamp}, closed step {bc['last']['closed_step']}")
        check(ch["rt/swarm/status"]["last"]["phase"] == 2, "the last status is not 'finished'")
        arena = ch["rt/swarm/arena"]["last"]
        check(arena["width"] == 20.0 and arena["seed"] == 3 and len(arena["walls"]) == 4, f"arena {arena}")
        modes = {m for i in range(4) for m in [ch[f"rt/robot_{i}/state"]["last"]["mode"]]}
        check(all(0 <= m <= 4 for m in modes), f"modes {modes}")
        return 6
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_robot_groups_are_recorded(r):
    """lockstep.robots_per_topic = 4 on 10 robots: the bus carries a group's frames and commands
    on rt/swarm/robots_<first>_<last>/ (0-3, 4-7 and the shorter 8-9), one sample per step, and
    no robot's own sensors or cmd_motion topic exists; the independent reader decodes them all
    (their schemas travel in the recording) and the run equals the embedded one."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-rec-")
    try:
        rec = os.path.join(tmp, "groups.mcap")
        trial_args = [PAPER, "--seed", "3", "--robots", "10", "--max-time", "20", "-q",
                      "--set", "lockstep.robots_per_topic=4"]
        res = r.run_json([r.exe("levyswarm"), "run", *trial_args, "--domain", str(r.domain),
                          "--robots-per-process", "4", "--record", rec], timeout=300)
        emb = r.run_json([r.exe("levyswarm"), "run", *trial_args, "--embedded"])
        check(res["hash"] == emb["hash"] and res["complete"], f"groups: {res} vs embedded {emb['hash']}")
        rep = mcap_check(r, rec)
        check_readable(rep, "groups")
        ch = rep["channels"]
        for first, last in ((0, 3), (4, 7), (8, 9)):
            ids = list(range(first, last + 1))
            sensors, cmd = ch.get(f"rt/swarm/robots_{first}_{last}/sensors"), ch.get(f"rt/swarm/robots_{first}_{last}/cmd_motion")
            check(sensors and cmd, f"group {first}-{last} not on the bus: {sorted(ch)}")
            check(sensors["schema"] == "levyswarm_msgs/msg/SensorsBatch" and cmd["schema"] == "levyswarm_msgs/msg/CommandBatch",
                  f"group {first}-{last}: schemas {sensors['schema']}, {cmd['schema']}")
            # A sample per control step (a resend adds one of the silent robots only).
            check(sensors["count"] >= res["steps"], f"group {first}-{last}: {sensors['count']} samples for {res['steps']} steps")
            last_frames = sensors["last"]
            check(last_frames["robot_ids"] == ids and len(last_frames["frames"]) == len(ids),
                  f"group {first}-{last}: last sample has ids {last_frames['robot_ids']}")
            check(set(cmd["last"]["robot_ids"]) <= set(ids) and cmd["last"]["robot_ids"],
                  f"group {first}-{last}: commands of {cmd['last']['robot_ids']}")
        own = [t for t in ch if t.startswith("rt/robot_") and not t.endswith("/state")]
        check(not own, f"robots' own lockstep topics exist beside the groups': {own}")
        check(all(f"rt/robot_{i}/state" in ch for i in range(10)), f"a robot's state topic is missing: {sorted(ch)}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 3


def test_recorder_joins_a_running_swarm(r):
    """levyswarm-recorder, started on its own beside a run, records it and stops by itself at
    the world's 'finished'."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-rec-")
    try:
        rec = os.path.join(tmp, "joined.mcap")
        server = f"127.0.0.1:{7400 + 250 * r.domain + 2}"  # the run's own Discovery Server
        recorder = subprocess.Popen([r.exe("levyswarm-recorder"), rec, "--domain", str(r.domain),
                                     "--discovery-server", server, "--until-finished"],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        r.started.append(recorder)
        res = r.run_json([r.exe("levyswarm"), "run", *TRIAL, "-q", "--domain", str(r.domain),
                          "--pace", "10"], timeout=300)
        try:
            _, err = recorder.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            raise Failure("the recorder did not stop at the end of the run")
        check(recorder.returncode == 0, f"recorder exit {recorder.returncode}: {err}")
        check("messages on" in err, f"recorder summary: {err}")
        rep = mcap_check(r, rec)
        check_readable(rep, "levyswarm-recorder")
        gt = rep["channels"].get("rt/swarm/ground_truth")
        check(gt is not None and gt["count"] > 0.5 * res["steps"],
              f"ground truth: {gt and gt['count']} of {res['steps']} steps")
        check(gt["last"]["step"] == res["steps"] - 1, f"last step {gt['last']['step']} vs {res['steps']}")
        return 3
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_replay_republishes_a_recording(r):
    """`levyswarm replay` puts a recording back on the bus: a recorder on the replay's domain
    gets the same ground truth, sample for sample."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-rec-")
    try:
        rec, again = os.path.join(tmp, "a.mcap"), os.path.join(tmp, "b.mcap")
        r.run_json([r.exe("levyswarm"), "run", *trial(10), "-q", "--domain", str(r.domain),
                    "--record", rec], timeout=300)
        d2 = str(r.domain + 1)
        recorder = subprocess.Popen([r.exe("levyswarm-recorder"), again, "--domain", d2, "--until-finished"],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        r.started.append(recorder)
        time.sleep(1.0)
        _, _, err = r.run([r.exe("levyswarm"), "replay", rec, "--domain", d2, "--rate", "20",
                           "--wait-for-readers", "20"], timeout=120)
        check("republished" in err, f"replay summary: {err}")
        try:
            _, rerr = recorder.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            raise Failure("the recorder of the replay did not stop at the replayed 'finished'")
        check(recorder.returncode == 0, f"recorder exit {recorder.returncode}: {rerr}")
        a, b = mcap_check(r, rec), mcap_check(r, again)
        check_readable(b, "recording of the replay")
        ga, gb = a["channels"]["rt/swarm/ground_truth"], b["channels"]["rt/swarm/ground_truth"]
        check(ga["count"] == gb["count"], f"ground truth: {ga['count']} recorded, {gb['count']} replayed")
        check(ga["last"] == gb["last"] and ga["first"] == gb["first"], "replayed ground truth differs")
        check(gb["last_log_time_ns"] == ga["last_log_time_ns"], "replayed stamps differ")
        return 3
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def moved(first, second):
    """Largest drawn displacement, in pixels, of a robot seen in both readings."""
    a = {b["id"]: b for b in first}
    return max((abs(b["px"] - a[b["id"]]["px"]) + abs(b["py"] - a[b["id"]]["py"])
                for b in second if b["id"] in a), default=0.0)


def view_in_browser(r, url, shot, what, extra=()):
    _, out, err = r.run([NODE, os.path.join(JS, "view_check.js"), url, shot, "--gap-ms", "1500", *extra],
                        timeout=180)
    v = json.loads(out)
    check(v["console_errors"] == [], f"{what}: page errors {v['console_errors']}")
    check(len(v["first"]["robots"]) == 4, f"{what}: {len(v['first']['robots'])} robots drawn")
    check(v["first"]["data_robots"] == v["first"]["robots"], f"{what}: data attribute differs from the hook")
    check(v["second"]["frames"] > v["first"]["frames"], f"{what}: no new frame in 1.5 s")
    check(v["second"]["t"] > v["first"]["t"], f"{what}: simulated time did not advance")
    d = moved(v["first"]["robots"], v["second"]["robots"])
    check(d > 2.0, f"{what}: drawn robots moved only {d:.1f} px between frames")
    check(v["first"]["targets"] == 6, f"{what}: {v['first']['targets']} targets")
    check(os.path.getsize(shot) > 10000, f"{what}: screenshot too small")
    return v


def url_from(stderr_file, pattern, timeout=60):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        with open(stderr_file) as f:
            m = re.search(pattern, f.read())
        if m:
            return m.group(1)
        time.sleep(0.1)
    with open(stderr_file) as f:
        raise Failure(f"no view URL on stderr: {f.read()[-2000:]}")


def test_view_in_a_browser(r):
    """`run --view` serves a page that headless Chromium draws: robots appear and move; then
    `view --open` plays the run's recording the same way."""
    npm_ready()
    check(os.path.exists("/usr/bin/chromium"), "Debian chromium is not installed (deploy/scripts/setup.sh)")
    tmp = tempfile.mkdtemp(prefix="levyswarm-view-")
    shots = os.environ.get("LEVYSWARM_SCREENSHOT_DIR", tmp)
    try:
        rec = os.path.join(tmp, "viewed.mcap")
        err_path = os.path.join(tmp, "run.err")
        with open(err_path, "w") as err_file:
            run = subprocess.Popen([r.exe("levyswarm"), "run", *trial(300), "--domain", str(r.domain),
                                    "--view", "--view-port", "0", "--pace", "3", "--view-linger", "0",
                                    "--record", rec],
                                   stdout=subprocess.PIPE, stderr=err_file, text=True)
        r.started.append(run)
        url = url_from(err_path, r"live view on (http://127\.0\.0\.1:\d+/)")
        # A page opened 4 s into the run draws the trails from before it came: the server sends
        # them on connecting. Without them a trail has at most one point per frame received.
        live = view_in_browser(r, url, os.path.join(shots, "view-live.png"), "live", ["--late-ms", "4000"])
        check("live" in live["hud"], f"HUD: {live['hud']}")
        first = live["first"]
        check(first["history"] > 4 * 10 and first["longest_trail"] > first["frames"] + 10,
              f"late page: {first['history']} trail points sent, longest trail {first['longest_trail']} "
              f"after {first['frames']} frames")
        run.send_signal(signal.SIGINT)
        try:
            run.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            raise Failure("the run with a view did not stop on SIGINT")
        check(run.returncode == 130, f"run exit {run.returncode}")
        # A stopped run still leaves a complete recording.
        check(os.path.exists(rec), "no recording after SIGINT")
        err_path = os.path.join(tmp, "view.err")
        with open(err_path, "w") as err_file:
            view = subprocess.Popen([r.exe("levyswarm"), "view", "--open", rec, "--port", "0", "--rate", "2",
                                     "--domain", str(r.domain)],
                                    stdout=subprocess.PIPE, stderr=err_file, text=True)
        r.started.append(view)
        url = url_from(err_path, r" on (http://127\.0\.0\.1:\d+/)")
        # Opened 4 s late at rate 2, the page still sees the recording from its start: playing
        # waits for the first page (else it would be 8 simulated s in).
        played = view_in_browser(r, url, os.path.join(shots, "view-recording.png"), "recording",
                                 ["--late-ms", "4000"])
        check("recording" in played["hud"], f"HUD: {played['hud']}")
        check(played["first"]["t"] < 3.0, f"recording: the first page met it at t = {played['first']['t']} s")
        view.send_signal(signal.SIGINT)
        view.communicate(timeout=30)
        check(view.returncode == 130, f"view exit {view.returncode}")
        return 2
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_view_says_a_run_finished(r):
    """A finished run's page says "run finished" where the real-time factor was (not "0.0x")."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-view-")
    try:
        rec = os.path.join(tmp, "short.mcap")
        r.run_json([r.exe("levyswarm"), "run", *trial(20), "-q", "--domain", str(r.domain), "--record", rec],
                   timeout=300)
        err_path = os.path.join(tmp, "view.err")
        with open(err_path, "w") as err_file:
            view = subprocess.Popen([r.exe("levyswarm"), "view", "--open", rec, "--port", "0", "--rate", "2"],
                                    stdout=subprocess.PIPE, stderr=err_file, text=True)
        r.started.append(view)
        url = url_from(err_path, r" on (http://127\.0\.0\.1:\d+/)")
        _, out, _ = r.run([NODE, os.path.join(JS, "view_check.js"), url, os.path.join(tmp, "end.png"),
                           "--gap-ms", "2500", "--until-phase", "finished"], timeout=180)
        v = json.loads(out)
        check("x real time" in v["hud"], f"while playing the HUD shows no real-time factor: {v['hud']}")
        check("run finished" in v["end_hud"] and "x real time" not in v["end_hud"], f"finished: HUD {v['end_hud']!r}")
        view.send_signal(signal.SIGINT)
        view.communicate(timeout=30)
        return 2
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def one_line(err):
    return [l for l in err.splitlines() if l.strip()]


def test_truncated_recording_is_refused(r):
    """A recording cut short is refused by replay and view (exit 2, one line) unless
    --allow-partial, which uses what can be recovered and says how much."""
    tmp = tempfile.mkdtemp(prefix="levyswarm-rec-")
    try:
        rec, cut = os.path.join(tmp, "whole.mcap"), os.path.join(tmp, "cut.mcap")
        res = r.run_json([r.exe("levyswarm"), "run", *trial(120), "-q", "--domain", str(r.domain),
                          "--record", rec], timeout=300)
        with open(rec, "rb") as f:
            data = f.read()
        # Chunks are about 1 MiB: cut within the second one (the case was the first 2 MB).
        check(len(data) > 1.5 * 2**20, f"the recording is only {len(data)} bytes: no complete chunk to recover")
        with open(cut, "wb") as f:
            f.write(data[:min(2_000_000, len(data) * 3 // 4)])
        d = str(r.domain + 1)
        for args in (["replay", cut, "--domain", d, "--wait-for-readers", "0"], ["view", "--open", cut, "--port", "0"]):
            rc, _, err = r.run([r.exe("levyswarm"), *args], timeout=60, check_rc=False)
            lines = one_line(err)
            check(rc == 2, f"{args[0]} of a truncated file: exit {rc}: {err}")
            check(len(lines) == 1 and "truncated" in lines[0] and "--allow-partial" in lines[0], f"{args[0]}: {err!r}")
        # Allowed: the replay republishes what is there and says how much, of what limit.
        rc, _, err = r.run([r.exe("levyswarm"), "replay", cut, "--domain", d, "--rate", "0",
                            "--wait-for-readers", "0", "--allow-partial"], timeout=120, check_rc=False)
        check(rc == 0, f"replay --allow-partial: exit {rc}: {err}")
        m = re.search(r"is truncated: recovered (\d+) messages, t = 0\.00 \.\. ([\d.]+) simulated s of the run's "
                      r"time limit 120\.00 s", err)
        check(m, f"replay --allow-partial says nothing of what it recovered: {err!r}")
        got = int(m.group(1))
        rep = re.search(r"(\d+) messages on \d+ topics republished", err)
        off_bus = re.search(r"(\d+) messages of \d+ channels that are not bus topics", err)
        check(rep and int(rep.group(1)) + (int(off_bus.group(1)) if off_bus else 0) == got,
              f"recovered {got}, republished (and not on the bus): {err!r}")
        # Fewer messages than the whole file, and not reaching its end.
        whole = re.search(r"(\d+) messages on", r.run([r.exe("levyswarm"), "replay", rec, "--domain", d, "--rate", "0",
                                                        "--wait-for-readers", "0"], timeout=120)[2])
        check(0 < got < int(whole.group(1)), f"recovered {got} of {whole.group(1)} messages")
        check(float(m.group(2)) < res["steps"] * 0.032, f"recovered up to t = {m.group(2)} s")
        rc, _, err = r.run([r.exe("levyswarm"), "view", "--open", cut, "--port", "0", "--allow-partial",
                            "--duration", "1"], timeout=60, check_rc=False)
        check(rc == 0 and f"recovered {got} messages" in err, f"view --allow-partial: exit {rc}: {err!r}")
        return 6
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def domain_line(err, who):
    m = re.search(who + r": DDS domain (\d+) \(", err)
    check(m, f"{who} does not say which DDS domain it uses: {err!r}")
    return int(m.group(1))


def record_without_flags(r, rec, timeout=90):
    """levyswarm-recorder with no --domain and no --discovery-server."""
    return subprocess.run([r.exe("levyswarm-recorder"), rec, "--until-finished"], capture_output=True, text=True,
                          timeout=timeout)


def test_observers_find_the_swarm(r):
    """Without --domain, `levyswarm replay` takes a free domain and prints the view command to
    watch it; `levyswarm-recorder` (the same code as `levyswarm view`) joins the one swarm on
    this host, a `levyswarm run` with its own Discovery Server included, or lists the domains in
    use and asks for --domain."""
    npm_ready()
    tmp = tempfile.mkdtemp(prefix="levyswarm-rec-")
    try:
        rec = os.path.join(tmp, "a.mcap")
        r.run_json([r.exe("levyswarm"), "run", *trial(10), "-q", "--domain", str(r.domain), "--record", rec],
                   timeout=300)
        checks = 0
        # 1. A replay on a free domain, and a recorder with no flags.
        err_path = os.path.join(tmp, "replay.err")
        with open(err_path, "w") as err_file:
            replay = subprocess.Popen([r.exe("levyswarm"), "replay", rec, "--rate", "5", "--wait-for-readers", "30"],
                                      stdout=subprocess.PIPE, stderr=err_file, text=True)
        r.started.append(replay)
        url_from(err_path, r"(watch it with: levyswarm view --domain \d+)")
        with open(err_path) as f:
            d = domain_line(f.read(), "levyswarm replay")
        with open(err_path) as f:
            check(f"watch it with: levyswarm view --domain {d}\n" in f.read(), "replay: no exact view command")
        again = os.path.join(tmp, "b.mcap")
        p = record_without_flags(r, again)
        if p.returncode == 2:
            # Other levyswarm processes on this host: the recorder must name ours among them.
            check(re.search(rf"DDS domains [\d, ]*\b{d}\b", p.stderr) and len(one_line(p.stderr)) == 1,
                  f"recorder: {p.stderr!r}")
            p = subprocess.run([r.exe("levyswarm-recorder"), again, "--until-finished", "--domain", str(d)],
                               capture_output=True, text=True, timeout=90)
        check(p.returncode == 0, f"recorder of the replay: exit {p.returncode}: {p.stderr}")
        check(domain_line(p.stderr, "levyswarm-recorder") == d, f"recorder joined another domain: {p.stderr}")
        replay.communicate(timeout=60)
        check(replay.returncode == 0, f"replay exit {replay.returncode}")
        b = mcap_check(r, again)
        check(b["channels"].get("rt/swarm/ground_truth", {}).get("count", 0) > 100,
              f"the recorder did not meet the replay: {sorted(b['channels'])}")
        checks += 4
        # 2. A `levyswarm run` with its own Discovery Server: a recorder given only its domain
        # finds the server (without it, it would see nothing of the run).
        d2 = r.domain + 1
        run = subprocess.Popen([r.exe("levyswarm"), "run", *trial(30), "-q", "--pace", "6", "--domain", str(d2)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        r.started.append(run)
        time.sleep(1.0)  # the run's server is up before its world takes a step
        third = os.path.join(tmp, "c.mcap")
        p = subprocess.run([r.exe("levyswarm-recorder"), third, "--until-finished", "--domain", str(d2)],
                           capture_output=True, text=True, timeout=120)
        out, err = run.communicate(timeout=120)
        check(p.returncode == 0, f"recorder of the run: exit {p.returncode}: {p.stderr}")
        check(f"Discovery Server 127.0.0.1:{7400 + 250 * d2 + 2}" in p.stderr,
              f"recorder did not use the run's server: {p.stderr}")
        res = json.loads(out)
        gt = mcap_check(r, third)["channels"].get("rt/swarm/ground_truth")
        check(gt is not None and gt["last"]["step"] == res["steps"] - 1,
              f"the recorder did not follow the run to its end: {gt and gt['last']['step']} of {res['steps']}")
        checks += 3
        return checks
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def test_observe_errors_are_one_line(r):
    """Bad recording names and files give one clear line and a non-zero exit."""
    tmp = tempfile.mkdtemp(prefix="levyswarm-rec-")
    try:
        bad = os.path.join(tmp, "bad.mcap")
        with open(bad, "w") as f:
            f.write("this is not a recording\n")
        cases = [
            ([r.exe("levyswarm"), "run", *TRIAL, "--embedded", "--record", os.path.join(tmp, "x.mcap")],
             "distributed mode"),
            ([r.exe("levyswarm"), "run", *TRIAL, "--record", os.path.join(tmp, "x.txt")], ".mcap"),
            ([r.exe("levyswarm"), "view", "--open", bad, "--port", "0"], "not an MCAP file"),
            ([r.exe("levyswarm"), "replay", bad, "--domain", str(r.domain)], "not an MCAP file"),
            ([r.exe("levyswarm-recorder"), os.path.join(tmp, "y.txt"), "--domain", str(r.domain)], ".mcap"),
        ]
        for args, text in cases:
            rc, out, err = r.run(args, timeout=60, check_rc=False)
            lines = [l for l in err.splitlines() if l.strip()]
            check(rc != 0, f"{args[1:3]}: exit 0")
            # A bad recording is a bad input file: 2, as a bad scenario (docs/exit-codes.md).
            check(rc == 2 or text != "not an MCAP file", f"{args[1:3]}: exit {rc} for a bad recording")
            check(len(lines) == 1 and text in lines[0], f"{' '.join(args[-3:])}: stderr {err!r}")
        return len(cases)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}


if __name__ == "__main__":
    run_main(TESTS, __doc__, span=2, domains_used=2)
