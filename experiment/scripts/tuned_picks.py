#!/usr/bin/python3
"""The tuning behind baselines.yaml: each strategy's pick on the tuning seeds, checked against the
settings the comparison on fresh seeds ran with.

Usage: tuned_picks.py BASELINES_DIR OUT.png
BASELINES_DIR is the results folder of baselines.yaml (`levyswarm experiment`, then `report`);
the tuning folders tune_levy, tune_steps and tune_crw are its siblings. The rule, declared in
the tuning files: a strategy's pick is its grid point with the lowest RMST to the limit (ties:
the first in the file's order). Prints markdown (one row per strategy: grid, pick, tuning RMST,
fresh-seed RMST) and draws RMST against the grid per strategy. Exits 1, naming the strategy, if
baselines.yaml's strategy_settings are not the picks.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_axes  # noqa: E402  (beside this script)

TUNING = ["tune_levy", "tune_steps", "tune_crw"]
LABEL = figure_axes.SHORT_LABEL
# A tuning condition's factor as a scenario key (alpha: is controller.steps.alpha).
KEY = {"alpha": "controller.steps.alpha"}
NOT_TUNED = {"robots", "targets"}


def load(path):
    with open(path) as f:
        return json.load(f)


def grid_points(summary, strategy):
    """[(settings, rmst, ci)] of one strategy over a tuning summary's conditions, in file order."""
    out = []
    for c in summary["conditions"]:
        g = c["groups"].get(strategy)
        if g is None:
            continue
        settings = {KEY.get(k, k): v for k, v in c["factors"].items() if k not in NOT_TUNED}
        out.append((settings, g["rmst_s"], g["rmst_ci_s"]))
    return out


def picks(base_dir):
    """strategy -> (tuning experiment, grid, index of the pick)."""
    out = {}
    for name in TUNING:
        path = os.path.join(os.path.dirname(os.path.abspath(base_dir)), name, "summary.json")
        if not os.path.exists(path):
            sys.exit(f"tuned_picks.py: {path} is missing: run the tuning first (reproduce --only {name})")
        s = load(path)
        for strategy in s["strategies"]:
            grid = grid_points(s, strategy)
            best = min(range(len(grid)), key=lambda i: (grid[i][1], i))
            out[strategy] = (name, grid, best)
    return out


def text(settings):
    return ", ".join(f"{k.split('.')[-1]} {v:g}" if isinstance(v, (int, float)) else f"{k.split('.')[-1]} {v}"
                     for k, v in settings.items())


SHORT = {"alpha": "a", "length_unit_m": "u", "fixed_step_m": "step", "mean_cosine": "cos"}


def short(settings):
    """A grid point as a tick label: "a 1.5 u 2"."""
    return " ".join(f"{SHORT.get(k.split('.')[-1], k.split('.')[-1])} {v:g}" for k, v in settings.items())


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    base_dir, out_png = sys.argv[1], sys.argv[2]
    manifest = load(os.path.join(base_dir, "experiment.json"))
    summary = load(os.path.join(base_dir, "summary.json"))
    declared = manifest.get("strategy_settings", {})
    found = picks(base_dir)
    fresh = {st: g for c in summary["conditions"] for st, g in c["groups"].items()}
    wrong = []
    rows = []
    for strategy in manifest["strategies"]:
        f = fresh[strategy]
        if strategy not in found:
            if declared.get(strategy):
                wrong.append(f"{strategy} is not tuned, yet baselines.yaml sets {declared[strategy]}")
            rows.append(f"| {LABEL.get(strategy, strategy)} | none (no parameter) | - | - | {f['rmst_s']:.0f} |")
            continue
        name, grid, best = found[strategy]
        pick = grid[best][0]
        if declared.get(strategy, {}) != pick:
            wrong.append(f"{strategy}: baselines.yaml sets {declared.get(strategy, {})}, the tuning picks {pick}")
        rmsts = ", ".join(f"{r:.0f}" for _, r, _ in grid)
        rows.append(f"| {LABEL.get(strategy, strategy)} | {name}.yaml, {len(grid)} points (RMST {rmsts} s) | "
                    f"{text(pick)} | {grid[best][1]:.0f} | {f['rmst_s']:.0f} |")
    if wrong:
        sys.exit("tuned_picks.py: the comparison did not run at the tuning's picks: " + "; ".join(wrong))

    print("**The tuning behind it** (`experiment/scripts/tuned_picks.py`, which fails the reproduction when "
          "baselines.yaml's settings are not these picks): each strategy's grid on the tuning seeds "
          "200001-200020, its pick (the lowest RMST), the pick's RMST there and on the 100 fresh seeds.\n")
    print("| strategy | grid (RMST per point, file order) | pick | RMST tuning s | RMST fresh s |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(r)
    print()

    tuned = [s for s in manifest["strategies"] if s in found]
    cols = 3
    rows_n = (len(tuned) + 1 + cols - 1) // cols
    fig, grid_axes = plt.subplots(rows_n, cols, figsize=(4.2 * cols, 3.4 * rows_n), squeeze=False)
    axes = [a for row in grid_axes for a in row]
    for ax in axes[len(tuned) + 1:]:
        ax.axis("off")
    for ax, strategy in zip(axes, tuned):
        name, grid, best = found[strategy]
        xs = range(len(grid))
        ys = [r for _, r, _ in grid]
        lo = [r - ci[0] for _, r, ci in grid]
        hi = [ci[1] - r for _, r, ci in grid]
        ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o", color="tab:gray", ms=4, capsize=2)
        ax.plot([best], [ys[best]], "o", color="tab:red", ms=8, label="pick")
        ax.set_xticks(list(xs))
        ax.set_xticklabels([short(g[0]) for g in grid], fontsize=6, rotation=90)
        ax.set_title(f"{LABEL.get(strategy, strategy)} ({name})", fontsize=8)
        ax.set_ylabel("RMST on tuning seeds (s)", fontsize=7)
        ax.tick_params(axis="y", labelsize=7)
    ax = axes[len(tuned)]
    names = manifest["strategies"]
    ys = [fresh[s]["rmst_s"] for s in names]
    lo = [fresh[s]["rmst_s"] - fresh[s]["rmst_ci_s"][0] for s in names]
    hi = [fresh[s]["rmst_ci_s"][1] - fresh[s]["rmst_s"] for s in names]
    ax.errorbar(range(len(names)), ys, yerr=[lo, hi], fmt="s", color="tab:blue", ms=5, capsize=3)
    ax.set_xticks(range(len(names)))
    ax.set_xticklabels([LABEL.get(s, s) for s in names], fontsize=7)
    ax.set_title("at the picks, 100 fresh seeds", fontsize=8)
    ax.set_ylabel("RMST (s), 95% CI", fontsize=7)
    ax.tick_params(axis="y", labelsize=7)
    fig.tight_layout()
    figure_axes.save_figure(fig, out_png, dpi=130)


if __name__ == "__main__":
    main()
