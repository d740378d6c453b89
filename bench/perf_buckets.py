#!/usr/bin/python3
"""Where a distributed run's CPU goes, per robot-step: reads `perf report --no-children
--sort comm,dso,sym -g none --stdio` (a system-wide `perf record -a` of the step loop) and sums
the samples into buckets by process kind and by what the code does.

    bench/perf_buckets.py REPORT.txt --robots 3000 --step-ms 23.1 [--cores 2]

The microseconds per robot-step are the share of every core's time (cores x step ms per step)
that the bucket took, divided by the robots. Kernel time is split by its symbols' names into
scheduling (context switches, futexes, timers: the wake-ups) and the rest (sockets, copies,
interrupts); that split is a name match, not a call graph.
"""
import argparse
import re
import sys

SCHEDULING = re.compile(r"schedul|switch|futex|pvm_irq|wake|hrtimer|idle|poll|select|epoll|tick|rcu|clock")
LINE = re.compile(r"^\s*([0-9.]+)%\s+(\S+)\s+(\S+)\s+\[(.)\]\s+(.*)$")

KINDS = {"levyswarm-world": "world", "levyswarm-agent": "agents", "levyswarm-beaco": "beacon",
         "levyswarm": "launcher and Discovery Server", "swapper": "idle"}


def bucket(comm, dso, sym):
    kind = KINDS.get(comm, "other processes")
    if kind in ("idle", "other processes", "beacon", "launcher and Discovery Server"):
        return kind, ""
    if dso.startswith("[kernel"):
        return kind, "kernel: scheduling, wake-ups" if SCHEDULING.search(sym) else "kernel: sockets, copies, other"
    if "fastcdr" in dso or re.search(r"serialize|getCdrSerializedSize|PubSubType|fastcdr", sym):
        return kind, "CDR (de)serialisation"
    if "fastrtps" in dso:
        return kind, "Fast DDS (history, send and receive paths, listeners)"
    if re.search(r"levyswarm::codec::", sym):
        return kind, "message <-> frame copies (codec)"
    if re.search(r"agent_node::|check_sensors|check_group_ids|_Hashtable", sym):
        return kind, "node bookkeeping (checks, lookups, frames in order, answers kept)"
    if dso.startswith("libc.") or "libstdc++" in dso:
        return kind, "libc, libstdc++ (memcpy, malloc, locks)"
    if kind == "world":
        return kind, "physics and sensing (the world's own work)"
    return kind, "brains (controllers) and their maths"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("report")
    ap.add_argument("--robots", type=int, required=True)
    ap.add_argument("--step-ms", type=float, required=True, help="the run's ms per physics step")
    ap.add_argument("--cores", type=int, default=2)
    a = ap.parse_args()
    sums = {}
    total = 0.0
    with open(a.report) as f:
        for line in f:
            m = LINE.match(line)
            if not m:
                continue
            pct, comm, dso, _, sym = m.groups()
            key = bucket(comm, dso, sym)
            sums[key] = sums.get(key, 0.0) + float(pct)
            total += float(pct)
    if total < 50:
        sys.exit(f"{a.report}: only {total:.1f}% of samples read; is it `perf report --sort comm,dso,sym -g none`?")
    per_step_us = a.cores * a.step_ms * 1e3  # every core's time in one physics step
    print(f"| process | what | share of {a.cores} cores | us per robot-step |")
    print("|---|---|---|---|")
    order = ["world", "agents", "beacon", "launcher and Discovery Server", "other processes", "idle"]
    for kind in order:
        rows = sorted(((k[1], v) for k, v in sums.items() if k[0] == kind), key=lambda r: -r[1])
        for what, v in rows:
            share = v / total
            print(f"| {kind} | {what or '-'} | {100 * share:.1f}% | {share * per_step_us / a.robots:.2f} |")
    busy = sum(v for k, v in sums.items() if k[0] != "idle") / total
    print(f"| all but idle | | {100 * busy:.1f}% | {busy * per_step_us / a.robots:.2f} |")


if __name__ == "__main__":
    main()
