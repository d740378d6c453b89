#!/usr/bin/python3
"""System tests of `levyswarm experiment` and `levyswarm report`; ctest runs each by name.

Every process a test starts is stopped by its pid whatever happens.
"""
import argparse
import json
import re
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TINY = os.path.join(HERE, "data", "tiny_experiment.yaml")
TINY_DISTRIBUTED = os.path.join(HERE, "data", "tiny_distributed.yaml")


class Failure(Exception):
    pass


def check(cond, what):
    if not cond:
        raise Failure(what)


class Runner:
    def __init__(self, bin_dir):
        self.exe = os.path.join(bin_dir, "levyswarm")
        self.started = []

    def start(self, args):
        p = subprocess.Popen([self.exe] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        self.started.append(p)
        return p

    def run(self, args, timeout=300, expect_rc=0):
        p = self.start(args)
        try:
            out, err = p.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
            raise Failure(f"timed out: {args}")
        if expect_rc is not None and p.returncode != expect_rc:
            raise Failure(f"exit {p.returncode} (wanted {expect_rc}): {args}\n{err[-3000:]}")
        return p.returncode, out, err

    def cleanup(self):
        for p in self.started:
            if p.poll() is None:
                p.kill()
                p.wait()


def trial_files(out):
    d = os.path.join(out, "trials")
    return sorted(os.listdir(d)) if os.path.isdir(d) else []


def report_md(r, out):
    r.run(["report", out, "--no-figures", "-q"])
    with open(os.path.join(out, "report.md")) as f:
        return f.read()


def test_resume_after_kill(r, tmp):
    """kill -9 at random moments, rerun: the same table as an uninterrupted run."""
    whole = os.path.join(tmp, "whole")
    t0 = time.monotonic()
    r.run(["experiment", TINY, "--out", whole, "-j", "2", "-q"])
    duration = time.monotonic() - t0
    expected = report_md(r, whole)
    n = len(trial_files(whole))
    check(n == 12, f"expected 12 trial files, got {n}")

    rng = random.Random(int(os.environ.get("LEVYSWARM_TEST_SEED", time.time_ns())))
    killed = os.path.join(tmp, "killed")
    kills = 0
    done_before = 0
    # Several kills at random moments of one batch, each resumed: what is on disk only grows,
    # every resume runs exactly what is missing (nothing done twice), and no file is partial.
    for _ in range(5):
        p = r.start(["experiment", TINY, "--out", killed, "-j", "2"])
        time.sleep(rng.uniform(0.02, max(0.05, 0.9 * duration)))
        if p.poll() is None:
            os.kill(p.pid, signal.SIGKILL)
            kills += 1
        _, err = p.communicate()
        m = re.search(r"(\d+) trials, (\d+) already in .*, (\d+) to run", err)
        # Killed before it planned: nothing may have been written.
        check(m or err.strip() == "", f"no plan line: {err[-500:]}")
        if m:
            total, already, to_run = map(int, m.groups())
            check(total == 12 and already == done_before and to_run == 12 - done_before,
                  f"resume planned {m.group(0)} with {done_before} trials on disk")
        done = [n for n in trial_files(killed) if n.endswith(".json")]
        check(len(done) >= done_before, f"trials lost: {len(done)} < {done_before}")
        for name in done:
            with open(os.path.join(killed, "trials", name)) as f:
                json.loads(f.read())  # never a partial file
        done_before = len(done)
    _, _, err = r.run(["experiment", TINY, "--out", killed, "-j", "2"])
    m = re.search(r"(\d+) already in .*, (\d+) to run", err)
    check(m and int(m.group(1)) == done_before and int(m.group(2)) == 12 - done_before,
          f"last resume: {err[-300:]}")
    files = trial_files(killed)
    check(all(".tmp." not in f for f in files), f"leftover temporary files: {files}")
    check(len(files) == 12, f"after resume: {len(files)} trial files")
    got = report_md(r, killed)
    check(got == expected, f"report after {kills} kill(s) and resume differs:\n{got}\n---\n{expected}")
    # A finished folder runs nothing more.
    _, _, err = r.run(["experiment", TINY, "--out", killed, "-j", "2"])
    check("12 already" in err and "0 to run" in err, f"rerun of a finished folder: {err}")
    return kills


def test_censored_reported(r, tmp):
    """Trials that reach the time limit are kept, counted and shown as censored."""
    out = os.path.join(tmp, "c")
    r.run(["experiment", TINY, "--out", out, "-j", "2", "-q"])
    censored = 0
    for name in trial_files(out):
        with open(os.path.join(out, "trials", name)) as f:
            t = json.load(f)
        check(t["censored"] == (not t["run"]["all_found"]), f"{name}: censored flag")
        if t["censored"]:
            check(t["run"]["search_time_s"] == 120.0, f"{name}: a censored time is the limit")
        censored += t["censored"]
    check(censored > 0, "the tiny experiment is meant to censor some trials")
    md = report_md(r, out)
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    check(s["totals"]["censored"] == censored, f"summary censored {s['totals']['censored']} != {censored}")
    check(s["totals"]["trials"] == 12, "every trial is in the summary, censored ones too")
    check(f"censored: {censored}." in md and "counted at the limit" in md, md)
    return censored


def test_interrupt_keeps_finished(r, tmp):
    """SIGINT stops cleanly (exit 130) and keeps what was finished; a rerun completes."""
    out = os.path.join(tmp, "i")
    p = r.start(["experiment", TINY, "--out", out, "-j", "1"])
    time.sleep(0.6)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    if p.returncode == 0:
        return 0  # finished before the signal: nothing to check on this machine's speed
    check(p.returncode == 130, f"exit {p.returncode} after SIGINT\n{err}")
    check("stopped" in err, err)
    kept = len(trial_files(out))
    r.run(["experiment", TINY, "--out", out, "-j", "2", "-q"])
    check(len(trial_files(out)) == 12, "rerun after SIGINT")
    return kept


def test_distributed_equals_embedded(r, tmp):
    """The same trials through the launcher (DDS processes) and embedded: the same hashes."""
    emb = os.path.join(tmp, "emb")
    dist = os.path.join(tmp, "dist")
    r.run(["experiment", TINY_DISTRIBUTED, "--out", emb, "-q"])
    r.run(["experiment", TINY_DISTRIBUTED, "--out", dist, "--distributed", "-j", "2", "-q"], timeout=600)
    for name in trial_files(emb):
        with open(os.path.join(emb, "trials", name)) as f:
            a = json.load(f)["run"]
        with open(os.path.join(dist, "trials", name)) as f:
            b = json.load(f)["run"]
        check(b["mode"] == "distributed" and a["mode"] == "embedded", "modes")
        for k in ("mode", "wall_time_s"):
            a.pop(k)
            b.pop(k)
        check(a == b, f"{name}: embedded and distributed differ:\n{a}\n{b}")
    return len(trial_files(emb))


def test_bad_file_is_one_line(r, tmp):
    bad = os.path.join(tmp, "bad.yaml")
    with open(bad, "w") as f:
        f.write("name: bad\nscenario: ../nowhere.yaml\ntrails: 3\n")
    _, out, err = r.run(["experiment", bad], expect_rc=2)  # a bad file: usage (docs/exit-codes.md)
    lines = [l for l in err.splitlines() if l.strip()]
    check(len(lines) == 1 and lines[0].startswith("levyswarm: "), f"expected one line, got {err!r}")
    return 1


def test_stale_trials_refused(r, tmp):
    """A trial of other code stops a resume in one line naming both fingerprints; --rerun-stale reruns it."""
    out = os.path.join(tmp, "s")
    r.run(["experiment", TINY, "--out", out, "-j", "2", "-q"])
    names = trial_files(out)
    with open(os.path.join(out, "trials", names[0])) as f:
        t = json.load(f)
    ours = t["code"]["fingerprint"]
    check(re.fullmatch(r"[0-9a-f]{12}(\+dirty)?|unknown", ours), f"fingerprint {ours!r}")
    check(re.fullmatch(r"[0-9a-f]{16}", t["scenario_hash"]), f"scenario_hash {t['scenario_hash']!r}")
    t["code"]["fingerprint"], t["code"]["commit"] = "0123456789ab", "feedfacecafe"
    with open(os.path.join(out, "trials", names[0]), "w") as f:
        json.dump(t, f)
    rc, _, err = r.run(["experiment", TINY, "--out", out, "-q"], expect_rc=None)
    lines = [l for l in err.splitlines() if l.strip()]
    check(rc != 0 and len(lines) == 1, f"expected one line and a failure, got exit {rc}: {err!r}")
    check("0123456789ab (commit feedfacecafe)" in lines[0] and f"this binary is {ours}" in lines[0]
          and "--rerun-stale" in lines[0], lines[0])
    r.run(["experiment", TINY, "--out", out, "-q", "--rerun-stale"])
    with open(os.path.join(out, "trials", names[0])) as f:
        check(json.load(f)["code"]["fingerprint"] == ours, "rerun with this binary's fingerprint")
    md = report_md(r, out)
    check(f"12 made by code {ours}" in md, md[:2000])
    return 1


def test_strategy_settings_reach_the_trial(r, tmp):
    """A strategy's own settings: its trials equal `levyswarm run --set` of them; the other's do not see them."""
    exp = os.path.join(tmp, "tuned.yaml")
    with open(TINY) as f:
        text = f.read().replace("name: tiny", "name: tuned").replace("[levy+apf, fixed]", "[crw, fixed]")
    text = text.replace("scenario: ../../../config/paper.yaml", "scenario: " + os.path.join(HERE, "..", "..", "config", "paper.yaml"))
    text += "strategy_settings:\n  fixed: {controller.steps.fixed_step_m: 5}\n  crw: {controller.turn.mean_cosine: 0.5}\n"
    with open(exp, "w") as f:
        f.write(text)
    out = os.path.join(tmp, "o")
    r.run(["experiment", exp, "--out", out, "-j", "2", "-q"])
    scen = sorted(os.listdir(os.path.join(out, "scenarios")))
    check(scen == ["r4-t2-crw.yaml", "r4-t2-fixed.yaml", "r4-t3-crw.yaml", "r4-t3-fixed.yaml"], f"scenarios {scen}")
    paper = os.path.join(HERE, "..", "..", "config", "paper.yaml")
    checked = 0
    for name in trial_files(out):
        with open(os.path.join(out, "trials", name)) as f:
            run = json.load(f)["run"]
        strategy, setting = (("fixed", "controller.steps.fixed_step_m=5") if "-fixed-" in name
                             else ("crw", "controller.turn.mean_cosine=0.5"))
        common = ["run", paper, "--embedded", "-q", "--seed", str(run["seed"]), "--robots", "4",
                  "--targets", str(run["targets"]), "--strategy", strategy, "--max-time", "120"]
        _, line, _ = r.run(common + ["--set", setting])
        check(json.loads(line)["hash"] == run["hash"], f"{name}: the trial is not the run with {setting}")
        _, plain, _ = r.run(common)
        check(json.loads(plain)["hash"] != run["hash"], f"{name}: {setting} changed nothing")
        checked += 1
    md = report_md(r, out)
    check("**Strategy settings.** CRW: controller.turn.mean_cosine = 0.5; FL: controller.steps.fixed_step_m = 5" in md,
          md[:1500])
    return checked


def test_underwater_survey_targets_detectable(r, tmp):
    """Every target of every trial of underwater-survey.yaml is detectable at its survey altitude
    (a lawnmower over each seed's arena finds it), and none is from 2 m, where the free walk spends
    most of its time: the experiment's design rests on both."""
    path = os.path.join(HERE, "..", "..", "config", "experiments", "underwater-survey.yaml")
    with open(path) as f:
        text = f.read()
    first = int(re.search(r"^first_seed: (\d+)", text, re.M).group(1))
    trials = int(re.search(r"^trials: (\d+)", text, re.M).group(1))
    altitude = re.search(r"controller\.survey_altitude_m: \[([0-9.]+)\]", text).group(1)
    targets = re.search(r"^targets: \[(\d+)\]", text, re.M).group(1)
    scenario = os.path.join(HERE, "..", "..", "config", "underwater.yaml")
    seeds = f"{first}-{first + trials - 1}"
    common = ["survey", scenario, "--seeds", seeds, "--targets", targets]
    _, out, _ = r.run(common + ["--set", f"controller.survey_altitude_m={altitude}"], timeout=300)
    rows = [l for l in out.splitlines() if re.match(r"\| \d+ \|", l)]
    check(len(rows) == trials, f"{len(rows)} rows for {trials} seeds:\n{out}")
    check(all(f"| {targets} of {targets} |" in l for l in rows) and "every target was detected" in out, out)
    _, high, _ = r.run(common + ["--altitude", "2"], timeout=300, expect_rc=1)
    high_rows = [l for l in high.splitlines() if re.match(r"\| \d+ \|", l)]
    check(len(high_rows) == trials and all(f"| 0 of {targets} |" in l for l in high_rows), high)
    return trials


def test_fig8_matches_docs(r, tmp):
    """fig8 from an empty folder: its generated tables equal docs/experiments.md's (stamp aside)."""
    rc, _, err = r.run(["reproduce", "--only", "fig8", "--out", os.path.join(tmp, "r"), "--check-docs", "-q"],
                       timeout=600, expect_rc=None)
    check(rc == 0, f"exit {rc}: {err[-3000:]}")
    return 360


TESTS = {name[5:]: fn for name, fn in globals().items() if name.startswith("test_")}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("test", choices=sorted(TESTS))
    ap.add_argument("--bin", required=True)
    a = ap.parse_args()
    r = Runner(a.bin)
    tmp = tempfile.mkdtemp(prefix="levyswarm-exp-")
    try:
        n = TESTS[a.test](r, tmp)
        print(f"{a.test}: ok ({n})")
        return 0
    except Failure as e:
        print(f"{a.test}: FAILED: {e}", file=sys.stderr)
        return 1
    finally:
        r.cleanup()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
