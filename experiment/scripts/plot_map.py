#!/usr/bin/python3
"""The map of where Levy search pays off: every regime of map.yaml (arena x targets) and of
patches.yaml (clustered targets), one row each, every strategy a column.

Usage: plot_map.py PATCHES_DIR OUT.png
PATCHES_DIR is the results folder of patches.yaml (`levyswarm experiment`, then `report`); the
map's folder is its sibling `map`. Each cell shows the strategy's RMST to the limit; its colour
is that RMST over the row's lowest (1 = the fastest). A cell is marked where the report's
verdict (Holm-corrected, the experiment's own family) says the row's fastest strategy is faster
than it. Prints markdown: per regime, the fastest strategy, L's RMST and its ratio to the
fastest, and every verdict involving L that is not inconclusive. Reads only the reports'
summary.json: every number and verdict is the report's.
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
        sys.exit(f"plot_map.py: {path} is missing: run that experiment first (reproduce --only map,patches)")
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
    return f"{experiment}: " + ", ".join(parts)


def rows_of(summary):
    """[(label, strategies, {strategy: rmst}, tests)] per condition, in file order."""
    out = []
    for c in summary["conditions"]:
        rmst = {s: g["rmst_s"] for s, g in c["groups"].items()}
        out.append((regime_name(summary["experiment"], c["factors"]), summary["strategies"], rmst, c["tests"]))
    return out


def beaten(tests, best, other):
    """The verdict of best vs other, if the report says best is faster; else None."""
    for t in tests:
        if {t["a"], t["b"]} == {best, other} and t["verdict"].startswith(LABEL.get(best, best) + " faster"):
            return t["verdict"]
    return None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    patches_dir, out_png = sys.argv[1], sys.argv[2]
    map_dir = os.path.join(os.path.dirname(os.path.abspath(patches_dir)), "map")
    rows = rows_of(load(os.path.join(map_dir, "summary.json"))) + rows_of(load(os.path.join(patches_dir, "summary.json")))
    strategies = rows[0][1]
    if any(r[1] != strategies for r in rows):
        sys.exit("plot_map.py: map.yaml and patches.yaml must run the same strategies, in one order")

    print("**The map** (`experiment/scripts/plot_map.py`, from the two reports' summaries): per regime, "
          "the strategy with the lowest RMST, L's RMST and its ratio to that, and every verdict of L "
          "that is not inconclusive (Holm within each experiment's strategies family).\n")
    print("| regime | fastest | its RMST s | L's RMST s | L / fastest | L's verdicts |")
    print("|---|---|---|---|---|---|")
    ratio = np.zeros((len(rows), len(strategies)))
    marks = []
    for i, (label, _, rmst, tests) in enumerate(rows):
        best = min(strategies, key=lambda s: rmst[s])
        for j, s in enumerate(strategies):
            ratio[i, j] = rmst[s] / rmst[best]
            if s != best and beaten(tests, best, s):
                marks.append((i, j))
        verdicts = [f"vs {LABEL.get(t['b'] if t['a'] == 'levy' else t['a'])}: {t['verdict']}" for t in tests
                    if "levy" in (t["a"], t["b"]) and t["verdict"] != "inconclusive"]
        print(f"| {label} | {LABEL.get(best, best)} | {rmst[best]:.0f} | {rmst['levy']:.0f} | "
              f"{rmst['levy'] / rmst[best]:.2f} | {'; '.join(verdicts) or 'all inconclusive'} |")
    print()
    wins = [label for label, _, rmst, _ in rows if min(strategies, key=lambda s: rmst[s]) == "levy"]
    print(f"L has the lowest RMST in {len(wins)} of {len(rows)} regimes" + (f": {', '.join(wins)}." if wins else "."))
    print()

    fig, ax = plt.subplots(figsize=(1.3 * len(strategies) + 4.5, 0.42 * len(rows) + 1.6))
    vmax = max(2.0, float(ratio.max()))
    im = ax.imshow(ratio, cmap="Reds", vmin=1.0, vmax=vmax, aspect="auto")
    for i, (_, _, rmst, _) in enumerate(rows):
        for j, s in enumerate(strategies):
            best = ratio[i, j] == 1.0
            ax.text(j, i, f"{rmst[s]:.0f}" + (" (best)" if best else ""), ha="center", va="center",
                    fontsize=7, fontweight="bold" if best else "normal",
                    color="white" if (ratio[i, j] - 1.0) / (vmax - 1.0) > 0.55 else "black")
    for i, j in marks:
        ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor="black", lw=1.2, ls="--"))
    ax.set_xticks(range(len(strategies)))
    ax.set_xticklabels([LABEL.get(s, s) for s in strategies], fontsize=8)
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([r[0] for r in rows], fontsize=7)
    ax.set_title("Where Levy (L) pays off: RMST (s) per regime and strategy, 10 robots, 20 seeds per cell\n"
                 "colour: RMST / the row's lowest; dashed: the row's fastest is faster (Holm)", fontsize=8)
    fig.colorbar(im, ax=ax, fraction=0.04, pad=0.02).set_label("RMST / fastest", fontsize=7)
    fig.tight_layout()
    figure_axes.save_figure(fig, out_png, dpi=130)


if __name__ == "__main__":
    main()
