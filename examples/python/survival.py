#!/usr/bin/python3
"""Runs a small sweep with `levyswarm experiment`, reads it back with levyswarm.load_experiment
and draws the Kaplan-Meier curve of each strategy's search time (the share of trials still
searching at time t; a trial that reaches the limit is censored, drawn as a tick).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/survival.py --out results/sweep
"""
import argparse
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import levyswarm  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def kaplan_meier(times):
    """[(t, S(t))] steps of the estimator from [(time, censored)], and the censored times."""
    at_risk, s, curve = len(times), 1.0, [(0.0, 1.0)]
    for t in sorted({t for t, _ in times}):
        ended = sum(1 for u, c in times if u == t and not c)
        if ended:
            s *= 1.0 - ended / at_risk
            curve.append((t, s))
        at_risk -= sum(1 for u, _ in times if u == t)
    return curve, [t for t, c in times if c]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--experiment", default=os.path.join(HERE, "sweep.yaml"), help="experiment YAML")
    ap.add_argument("--out", default="results/sweep", help="the experiment's folder; survival.png goes there")
    ap.add_argument("--levyswarm", default="levyswarm", help="the levyswarm command (default: on PATH)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    # A rerun resumes: finished trials are kept.
    subprocess.run([a.levyswarm, "experiment", a.experiment, "--embedded", "--out", a.out, "--jobs", str(a.jobs)],
                   check=True)
    e = levyswarm.load_experiment(a.out)
    fig, ax = plt.subplots(figsize=(6, 4))
    for (strategy,) in e.groups("strategy"):
        times = e.times(strategy=strategy)
        curve, censored = kaplan_meier(times)
        xs = [t for t, _ in curve] + [max(t for t, _ in times)]
        ys = [s for _, s in curve] + [curve[-1][1]]
        line, = ax.step(xs, ys, where="post", label=f"{strategy} ({len(times)} trials)")
        last = curve[-1][1]
        ax.plot(censored, [last] * len(censored), "|", color=line.get_color(), markersize=10)
        print(f"{strategy}: {sum(1 for _, c in times if not c)} of {len(times)} searches ended; "
              f"still searching at the end: {last:.2f}")
    ax.set_xlabel("time (simulated s)")
    ax.set_ylabel("share of trials still searching")
    ax.set_title(f"{e.name}: {e.manifest.get('description', '')}", fontsize=9)
    ax.legend()
    ax.grid(alpha=0.3)
    png = os.path.join(a.out, "survival.png")
    fig.tight_layout()
    fig.savefig(png + ".tmp.png", dpi=120)
    os.replace(png + ".tmp.png", png)  # written whole or not at all
    print(f"wrote {png}")


if __name__ == "__main__":
    sys.exit(main())
