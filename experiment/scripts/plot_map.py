#!/usr/bin/python3
"""The map of where Levy search pays off: every regime of map.yaml (arena x targets),
patches.yaml (clustered targets) and revisit.yaml (targets that regrow), one row each, every
strategy a column.

Usage: plot_map.py RESULTS_DIR OUT.png
RESULTS_DIR is the results folder of one of them (`levyswarm experiment`, then `report`); the
three are its siblings `map`, `patches` and `revisit`. Each cell shows the strategy's RMST to
the limit (s), or where targets regrow its mean finds per hour; its colour is how many times
worse it is than the row's best (RMST over the lowest, or the highest rate over its rate; 1 =
the best). A cell is marked where the report's verdict (Holm-corrected, the experiment's own
family) says the row's best strategy beats it. Prints markdown: per regime, the best strategy,
L's value and how many times worse it is, and every verdict involving L that is not
inconclusive. Reads only the reports' summary.json: every number and verdict is the report's.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_axes  # noqa: E402  (beside this script)

LABEL = figure_axes.SHORT_LABEL


def load(path):
    if not os.path.exists(path):
        sys.exit(f"plot_map.py: {path} is missing: run that experiment first (reproduce --only map,patches,revisit)")
    with open(path) as f:
        return json.load(f)


def regime_name(experiment, factors):
    """One row's label: the factors that vary in the map (arena side, targets, patches)."""
    parts = []
    arena = factors.get("arena")
    if isinstance(arena, dict):
        parts.append(f"{arena['width_m']:g} m")
    parts.append(f"{factors['targets']} targets")
    patches = factors.get("target_patches")
    if isinstance(patches, dict):
        n = patches.get("count", 0)
        parts.append("uniform" if n == 0 else f"{n} patch{'es' if n > 1 else ''} of {patches.get('radius_m', 2):g} m")
    regrow = factors.get("sensors.targets.regrow_s")
    if regrow is not None:
        parts.append(f"regrow {regrow:g} s")
    return f"{experiment}: " + ", ".join(parts)


class Row:
    """One regime: its label, strategies, value per strategy (RMST s, or finds per hour where
    rate), and the report's tests."""

    def __init__(self, summary, c):
        self.rate = summary.get("measure") == "finds_per_hour"
        self.label = regime_name(summary["experiment"], c["factors"])
        self.strategies = summary["strategies"]
        self.value = {s: g["mean" if self.rate else "rmst_s"] for s, g in c["groups"].items()}
        self.tests = c["tests"]

    def best(self):
        pick = max if self.rate else min
        return pick(self.strategies, key=lambda s: self.value[s])

    def worse(self, s):
        """How many times worse s is than the row's best (1 = the best)."""
        b = self.value[self.best()]
        return b / self.value[s] if self.rate else self.value[s] / b

    def text(self, s):
        return f"{self.value[s]:.0f}/h" if self.rate else f"{self.value[s]:.0f} s"


def rows_of(summary):
    """A Row per condition, in file order."""
    return [Row(summary, c) for c in summary["conditions"]]


def beaten(row, best, other):
    """The verdict of best vs other, if the report says best beats it; else None."""
    win = LABEL.get(best, best) + (" finds more" if row.rate else " faster")
    for t in row.tests:
        if {t["a"], t["b"]} == {best, other} and t["verdict"].startswith(win):
            return t["verdict"]
    return None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    parent = os.path.dirname(os.path.abspath(sys.argv[1]))
    out_png = sys.argv[2]
    rows = []
    for name in ("map", "patches", "revisit"):
        rows += rows_of(load(os.path.join(parent, name, "summary.json")))
    strategies = rows[0].strategies
    if any(r.strategies != strategies for r in rows):
        sys.exit("plot_map.py: map.yaml, patches.yaml and revisit.yaml must run the same strategies, in one order")

    print("**The map** (`experiment/scripts/plot_map.py`, from the three reports' summaries): per regime, "
          "the best strategy (lowest RMST; where targets regrow, most finds per hour), L's value and how "
          "many times worse it is (RMST over the lowest, or the highest rate over L's), and every verdict "
          "of L that is not inconclusive (Holm within each experiment's strategies family).\n")
    print("| regime | best | its value | L's value | L's shortfall (x) | L's verdicts |")
    print("|---|---|---|---|---|---|")
    ratio = np.zeros((len(rows), len(strategies)))
    marks = []
    for i, row in enumerate(rows):
        best = row.best()
        for j, s in enumerate(strategies):
            ratio[i, j] = row.worse(s)
            if s != best and beaten(row, best, s):
                marks.append((i, j))
        verdicts = [f"vs {LABEL.get(t['b'] if t['a'] == 'levy' else t['a'])}: {t['verdict']}" for t in row.tests
                    if "levy" in (t["a"], t["b"]) and t["verdict"] != "inconclusive"]
        print(f"| {row.label} | {LABEL.get(best, best)} | {row.text(best)} | {row.text('levy')} | "
              f"{row.worse('levy'):.2f} | {'; '.join(verdicts) or 'all inconclusive'} |")
    print()
    wins = [row.label for row in rows if row.best() == "levy"]
    print(f"L is the best in {len(wins)} of {len(rows)} regimes" + (f": {', '.join(wins)}." if wins else "."))
    print()

    fig, ax = plt.subplots(figsize=(1.3 * len(strategies) + 4.5, 0.42 * len(rows) + 1.6))
    vmax = max(2.0, float(ratio.max()))
    im = ax.imshow(ratio, cmap="Reds", vmin=1.0, vmax=vmax, aspect="auto")
    for i, row in enumerate(rows):
        for j, s in enumerate(strategies):
            best = s == row.best()
            ax.text(j, i, row.text(s) + (" (best)" if best else ""), ha="center", va="center",
                    fontsize=7, fontweight="bold" if best else "normal",
                    color="white" if (ratio[i, j] - 1.0) / (vmax - 1.0) > 0.55 else "black")
    for i, j in marks:
        ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="black", lw=1.2, ls="--"))
    ax.set_xticks(range(len(strategies)))
    ax.set_xticklabels([LABEL.get(s, s) for s in strategies], fontsize=8)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([r.label for r in rows], fontsize=7)
    ax.set_title("Where Levy (L) pays off: RMST (s), or finds per hour where targets regrow, per regime and "
                 "strategy, 10 robots, 20 seeds per cell\ncolour: times worse than the row's best; dashed: the "
                 "row's best beats it (Holm)", fontsize=8)
    fig.colorbar(im, ax=ax, fraction=0.04, pad=0.02).set_label("times worse than the best", fontsize=7)
    fig.tight_layout()
    figure_axes.save_figure(fig, out_png, dpi=130)


if __name__ == "__main__":
    main()
