#!/usr/bin/python3
"""Figures of an experiment from the summary that `levyswarm report DIR` writes.

usage: plot_experiment.py DIR/summary.json OUT_DIR
Writes OUT_DIR/<experiment>.png and .svg: search time vs the x factor per strategy with 95% CI
error bars (swarm experiments), or eta x lambda vs mu per lambda/r_v with the predicted optimum
of eqs. 4-5 marked (theory).
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LABELS = {"levy+apf": "L+P (Levy + potential field)", "levy": "L (Levy)", "fixed": "FL (fixed length)"}
STYLE = {"levy+apf": ("tab:blue", "o"), "levy": ("tab:orange", "s"), "fixed": ("tab:gray", "^")}
X_LABELS = {"targets": "number of targets", "robots": "number of robots",
            "alpha": "stability index alpha of the step generator (mu = alpha + 1)"}


def swarm_figure(s, ax):
    x = s["x"]
    auto = [c for c in s["conditions"] if c["factors"].get("alpha") == "auto"]
    plain = [c for c in s["conditions"] if c not in auto]
    n_strat = len(s["strategies"])
    for k, strategy in enumerate(s["strategies"]):
        color, marker = STYLE.get(strategy, (None, "o"))
        xs, ys, lo, hi, cens = [], [], [], [], []
        for c in plain:
            g = c["groups"][strategy]
            if g["n"] == 0:
                continue
            xs.append(c["x_value"])
            ys.append(g["mean"])
            lo.append(g["mean"] - g["ci95_low"])
            hi.append(g["ci95_high"] - g["mean"])
            cens.append(g["censored"])
        # Small horizontal offsets keep the error bars of the strategies apart.
        span = (max(xs) - min(xs)) if len(xs) > 1 else 1.0
        off = (k - (n_strat - 1) / 2) * 0.008 * span if x != "robots" else 0
        xo = [v * (1 + (k - (n_strat - 1) / 2) * 0.03) if x == "robots" else v + off for v in xs]
        ax.errorbar(xo, ys, yerr=[lo, hi], color=color, marker=marker, capsize=3, lw=1.5,
                    label=LABELS.get(strategy, strategy))
        for xv, yv, cv in zip(xo, ys, cens):
            if cv:
                ax.annotate(f"{cv}c", (xv, yv), textcoords="offset points", xytext=(4, 4),
                            fontsize=7, color=color)
        for c in auto:
            g = c["groups"][strategy]
            if g["n"]:
                ax.errorbar([c["alpha_resolved"]], [g["mean"]],
                            yerr=[[g["mean"] - g["ci95_low"]], [g["ci95_high"] - g["mean"]]],
                            color=color, marker="*", ms=12, mfc="white", capsize=3, ls="none",
                            label=f"{LABELS.get(strategy, strategy)}, alpha auto "
                                  f"({c['alpha_resolved']:.3f}, eqs. 3-5)")
    if x == "robots":
        ax.set_xscale("log")
        ax.set_xticks([c["x_value"] for c in plain])
        ax.get_xaxis().set_major_formatter(matplotlib.ticker.ScalarFormatter())
    ax.set_xlabel(X_LABELS.get(x, x))
    ax.set_ylabel("time until all targets are found (s)")
    ax.set_ylim(bottom=0)
    limit = s.get("max_time_s")
    if limit and any(g["max"] >= limit for c in s["conditions"] for g in c["groups"].values()):
        ax.axhline(limit, color="k", lw=0.8, ls=":", label=f"time limit {limit:g} s (censored: 'Nc')")
    ax.set_title(f"{s['experiment']}: {s['description']}\n"
                 f"mean of {s['trials_per_group']} paired trials, error bars 95% CI (t)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)


def theory_figure(s, fig):
    ratios = sorted({c["factors"]["lambda_over_rv"] for c in s["conditions"]})
    axes = fig.subplots(1, len(ratios), sharey=False)
    if len(ratios) == 1:
        axes = [axes]
    for ax, ratio in zip(axes, ratios):
        cs = [c for c in s["conditions"] if c["factors"]["lambda_over_rv"] == ratio]
        mu = [c["factors"]["mu"] for c in cs]
        g = [c["groups"]["theory"] for c in cs]
        ax.errorbar(mu, [x["mean"] for x in g],
                    yerr=[[x["mean"] - x["ci95_low"] for x in g], [x["ci95_high"] - x["mean"] for x in g]],
                    marker="o", capsize=2, color="tab:blue", label="simulation (95% CI)")
        ax.plot(mu, [c["mean_field_eta_lambda"] for c in cs], ls="--", color="tab:gray",
                label="mean field (Viswanathan eq. 2)")
        t = next(x for x in s["theory"] if x["lambda_over_rv"] == ratio)
        ax.axvline(t["predicted_mu_opt"], color="tab:red", ls=":",
                   label=f"predicted mu_opt = {t['predicted_mu_opt']:.3f} (eqs. 4-5)")
        best = t.get("fitted_mu_opt", t["best_mu_on_grid"])
        ax.axvline(best, color="tab:blue", ls="-.", lw=0.8, label=f"simulated optimum {best:.2f}")
        ax.set_title(f"lambda / r_v = {ratio:g}")
        ax.set_xlabel("power-law exponent mu")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("efficiency eta x lambda (finds per lambda travelled)")
    fig.suptitle("Viswanathan et al. (1999): revisitable targets, one searcher, "
                 f"{s['trials_per_group']} trials per point", fontsize=10)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        s = json.load(f)
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    if s["kind"] == "theory":
        fig = plt.figure(figsize=(15, 4.8))
        theory_figure(s, fig)
    else:
        fig, ax = plt.subplots(figsize=(7.5, 5))
        swarm_figure(s, ax)
    fig.tight_layout()
    for ext in ("png", "svg"):
        path = os.path.join(out, f"{s['experiment']}.{ext}")
        fig.savefig(path, dpi=130)
        print(path)


if __name__ == "__main__":
    main()
