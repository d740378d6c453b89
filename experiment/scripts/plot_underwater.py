#!/usr/bin/python3
"""Figure and table of the underwater experiment: targets found by the time limit and the time
of the first and of the last find, per number of AUVs and strategy.

Usage: plot_underwater.py RESULTS_DIR OUT.png   (RESULTS_DIR written by `levyswarm experiment`)
Prints a markdown table; paired Wilcoxon signed-rank tests (scipy) of targets found between
strategies, over the same seeds.
"""
import collections
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import stats  # noqa: E402
import warnings  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_axes  # noqa: E402  (beside this script)

warnings.simplefilter("ignore", UserWarning)  # small paired samples: scipy says so, we know

LABEL = figure_axes.SHORT_LABEL


def underwater_figure(results):
    """The figure and the markdown lines of a results folder."""
    lines = []
    found = collections.defaultdict(dict)   # (robots, strategy) -> seed -> targets found
    first = collections.defaultdict(list)   # (robots, strategy) -> first find time (limit if none)
    limit = 0.0
    for path in sorted(glob.glob(os.path.join(results, "trials", "*.json"))):
        with open(path) as f:
            t = json.load(f)
        run = t["run"]
        key = (t["factors"]["robots"], t["strategy"])
        limit = max(limit, run["sim_time_s"])
        times = [e["found_at_s"] for e in run["finds"] if e["found"]]
        found[key][t["seed"]] = len(times)
        first[key].append(min(times) if times else run["sim_time_s"])
    robots = sorted({k[0] for k in found})
    strategies = [s for s in LABEL if any(k[1] == s for k in found)]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    lines.append("| AUVs | strategy | trials | targets found (mean of 6) | all found | first find, median (s) |")
    lines.append("|---|---|---|---|---|---|")
    for s in strategies:
        means = [np.mean(list(found[(r, s)].values())) for r in robots]
        sems = [np.std(list(found[(r, s)].values()), ddof=1) / np.sqrt(len(found[(r, s)]))
                for r in robots]
        # Mean +- one s.e. of counts in [0, 6] stays in [0, 6] (se <= mean and <= 6 - mean).
        a.errorbar(robots, means, yerr=sems, marker="o", capsize=3, label=LABEL[s])
        b.plot(robots, [np.median(first[(r, s)]) for r in robots], marker="o", label=LABEL[s])
        for r in robots:
            v = list(found[(r, s)].values())
            lines.append(f"| {r} | {LABEL[s]} | {len(v)} | {np.mean(v):.2f} | "
                         f"{sum(1 for x in v if x == 6)} | {np.median(first[(r, s)]):.0f} |")
    lines.append("")
    rows = []
    for r in robots:
        for x, y in (("levy+apf", "levy"), ("levy", "fixed"), ("levy+apf", "fixed")):
            if (r, x) not in found or (r, y) not in found:
                continue
            seeds = sorted(set(found[(r, x)]) & set(found[(r, y)]))
            dx = [found[(r, x)][k] for k in seeds]
            dy = [found[(r, y)][k] for k in seeds]
            diff = [p - q for p, q in zip(dx, dy)]
            p = stats.wilcoxon(dx, dy).pvalue if any(diff) else 1.0
            rows.append((r, x, y, np.mean(diff), p, len(seeds)))
    # These comparisons are one family: Holm's step-down correction over their p.
    holm = holm_adjust([row[4] for row in rows])
    if rows:
        lines.append(f"Targets found by the limit, paired Wilcoxon signed-rank test of the counts (not "
                     f"times: nothing censored), the {len(rows)} comparisons one family, Holm-corrected:")
        lines.append("")
    for (r, x, y, mean, p, n), h in zip(rows, holm):
        lines.append(f"- {r} AUVs, {LABEL[x]} vs {LABEL[y]}: mean difference "
                     f"{mean:+.2f} targets, p = {p:.3f}, Holm p = {h:.3f} (n = {n})")
    scale = figure_axes.scale_for(robots)
    for ax in (a, b):
        ax.set_xlabel("AUVs")
        figure_axes.set_numeric_axis(ax, robots, scale)
        figure_axes.plain_y(ax)
        ax.legend()
    a.set_ylabel(f"targets found by {limit:.0f} s (of 6)")
    a.set_title("3D search: targets found (mean, s.e.)", fontsize=10)
    b.set_ylabel("first find, median (s)")
    b.set_title("time to the first find", fontsize=10)
    fig.tight_layout()
    return fig, lines


def holm_adjust(p):
    """Holm's step-down adjusted p-values, in the order given."""
    order = sorted(range(len(p)), key=lambda i: p[i])
    out = [1.0] * len(p)
    running = 0.0
    for j, i in enumerate(order):
        running = max(running, min(1.0, (len(p) - j) * p[i]))
        out[i] = running
    return out


def main(results, out_file):
    fig, lines = underwater_figure(results)
    print("\n".join(lines))
    figure_axes.save_figure(fig, out_file, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
