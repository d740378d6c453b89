#!/usr/bin/python3
"""Figures of an experiment from the summary that `levyswarm report DIR` writes.

usage: plot_experiment.py DIR/summary.json OUT_DIR
Writes OUT_DIR/<experiment>.png and .svg: search time vs the x factor per strategy (swarm
experiments: the RMST up to the time limit with its 95% CI as error bars, and the Kaplan-Meier
median), or eta x lambda vs mu per lambda/r_v with the predicted optimum of eqs. 4-5 marked
(theory); and for swarm experiments OUT_DIR/<experiment>-survival.png and .svg: the fraction of
trials finished vs time (1 - Kaplan-Meier) per strategy, a panel per condition, censorings
marked.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.lines  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import figure_axes  # noqa: E402  (beside this script)

LABELS = {"levy+apf": "L+P (Levy + potential field)", "levy": "L (Levy)", "fixed": "FL (fixed length)",
          "brownian": "BW (Brownian: exponential steps)", "crw": "CRW (correlated random walk)",
          "ballistic": "BA (ballistic)"}
STYLE = {"levy+apf": ("tab:blue", "o"), "levy": ("tab:orange", "s"), "fixed": ("tab:gray", "^"),
         "brownian": ("tab:green", "v"), "crw": ("tab:purple", "D"), "ballistic": ("tab:brown", "P")}
NOT_REACHED = r"$\uparrow$"  # marker of a KM median beyond the time limit
X_LABELS = {"targets": "number of targets", "robots": "number of robots",
            "alpha": "stability index alpha of the step generator (mu = alpha + 1)"}


def has_survival(s):
    """Summaries written before the survival statistics have no km_* fields."""
    return all("rmst_s" in g for c in s["conditions"] for g in c["groups"].values())


def any_ci_cut(s):
    """Whether a mean's t interval was cut at 0 (`levyswarm report`: a time cannot be negative)."""
    return any(g.get("ci95_low_cut") for c in s["conditions"] for g in c["groups"].values())


def center_and_ci(g, survival):
    """The value shown with its 95% CI: the RMST (censoring-aware), else the mean (t CI)."""
    if survival:
        return g["rmst_s"], g["rmst_ci_s"][0], g["rmst_ci_s"][1]
    return g["mean"], g["ci95_low"], g["ci95_high"]


# Unit suffixes of the scenario's keys, longest first ("_mps" before "_s").
UNITS = [("_mps_per_n", "m/s per N"), ("_kgpm3", "kg/m^3"), ("_mps2", "m/s^2"), ("_radps", "rad/s"),
         ("_per_s", "1/s"), ("_mps", "m/s"), ("_deg", "deg"), ("_rad", "rad"), ("_m", "m"), ("_s", "s")]


def name_and_unit(key):
    """A dotted key's last component without its unit suffix, and the unit ('' if none)."""
    last = key.rsplit(".", 1)[-1]
    for suffix, unit in UNITS:
        if last.endswith(suffix) and len(last) > len(suffix):
            return last[: -len(suffix)], unit
    return last, ""


def short_label(key):
    """'sensors.targets.pheromone_radius_m' -> 'pheromone_radius (m)'."""
    name, unit = name_and_unit(key)
    return f"{name} ({unit})" if unit else name


def value_text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return f"{v:g}"
    if isinstance(v, str):
        return v
    if isinstance(v, dict):  # a map, as the report writes it: "width_m 50\nheight_m 50"
        return "\n".join(f"{k} {value_text(x)}" for k, x in v.items())
    return json.dumps(v, separators=(",", ":"))


def setting_text(key, c):
    """One factor of a condition for a title or legend: 'pheromone_radius 1.5 m', 'model off'."""
    v = c["factors"][key]
    name, unit = name_and_unit(key)
    text = f"{name} {value_text(v)}" + (f" {unit}" if unit else "")
    if key == "alpha" and v == "auto" and c.get("alpha_resolved") is not None:
        text += f" ({c['alpha_resolved']:.3f})"
    return text


def varying(s):
    """The factors that differ between conditions (summaries before report2 lack the list)."""
    if "varying_factors" in s:
        return s["varying_factors"]
    first = s["conditions"][0]["factors"]
    return [k for k in first if any(c["factors"].get(k) != first[k] for c in s["conditions"])]


def series_groups(s):
    """The conditions grouped by the values of the varying factors other than x, first seen
    first: one panel each, so that a line runs along x only."""
    others = [k for k in varying(s) if k != s["x"]]
    groups = {}
    for c in s["conditions"]:
        groups.setdefault(tuple(json.dumps(c["factors"].get(k)) for k in others), []).append(c)
    return others, list(groups.values())


def x_scale(s):
    """'categorical', 'log' (figure_figure_axes.scale_for: positive values spanning at least a factor of 10;
    not for targets or alpha, whose paper axes are linear) or 'linear'."""
    if s.get("x_categorical"):
        return "categorical"
    xs = [c["x_value"] for c in s["conditions"] if c["factors"].get("alpha") != "auto"]
    return figure_axes.scale_for(xs, log_allowed=s["x"] not in ("targets", "alpha"))


def set_x_axis(s, ax, scale):
    x = s["x"]
    plain = sorted({c["x_value"] for c in s["conditions"] if c["factors"].get("alpha") != "auto"})
    if scale == "categorical":
        labels = [str(lab).replace(", ", "\n") for lab in s["x_labels"]]  # a map: a line per key
        ax.set_xticks(range(len(labels)))
        ax.set_xticklabels(labels)
        ax.set_xlim(-0.5, len(labels) - 0.5)
    else:
        figure_axes.set_numeric_axis(ax, plain, scale)
    if x in X_LABELS:
        ax.set_xlabel(X_LABELS[x])
    else:
        ax.set_xlabel(short_label(x) + (f"  [{x}]" if "." in x else ""))


def swarm_panel(s, ax, conditions, scale):
    """Search time vs x per strategy for conditions that differ in x only. Returns whether a KM
    median was not reached."""
    survival = has_survival(s)
    limit = s.get("max_time_s")
    auto = [c for c in conditions if c["factors"].get("alpha") == "auto"]
    plain = sorted((c for c in conditions if c not in auto), key=lambda c: c["x_value"])
    all_x = [c["x_value"] for c in s["conditions"] if c["factors"].get("alpha") != "auto"] or [0]
    span = (max(all_x) - min(all_x)) or 1.0
    n_strat = len(s["strategies"])
    median_not_reached = False
    for k, strategy in enumerate(s["strategies"]):
        color, marker = STYLE.get(strategy, (None, "o"))
        xs, ys, lo, hi, cens, med = [], [], [], [], [], []
        for c in plain:
            g = c["groups"][strategy]
            if g["n"] == 0:
                continue
            y, y_lo, y_hi = center_and_ci(g, survival)
            xs.append(c["x_value"])
            ys.append(y)
            lo.append(y - y_lo)
            hi.append(y_hi - y)
            cens.append(g["censored"])
            med.append(g.get("km_median_s"))
        # Small horizontal offsets keep the error bars of the strategies apart.
        shift = k - (n_strat - 1) / 2
        if scale == "log":
            xo = [v * (1 + 0.03 * shift) for v in xs]
        elif scale == "categorical":
            xo = [v + 0.06 * shift for v in xs]
        else:
            xo = [v + 0.008 * span * shift for v in xs]
        if xs:
            ax.errorbar(xo, ys, yerr=[lo, hi], color=color, marker=marker, capsize=3, lw=1.5,
                        label=LABELS.get(strategy, strategy))
        if survival and xs:
            # KM median: hollow markers on a dashed line; not reached: a triangle at the limit.
            reached = [(xv, m) for xv, m in zip(xo, med) if m is not None]
            if reached:
                ax.plot(*zip(*reached), color=color, marker=marker, mfc="white", ls="--", lw=1,
                        alpha=0.9)
            missing = [xv for xv, m in zip(xo, med) if m is None]
            if missing:
                median_not_reached = True
                ax.plot(missing, [limit * 1.035] * len(missing), color=color, marker=NOT_REACHED,
                        ls="none", ms=12)
        # Right of the point, left for every second strategy, and stacked: at the limit
        # the points of all strategies coincide.
        for xv, yv, cv in zip(xo, ys, cens):
            if cv:
                ax.annotate(f"{cv}c", (xv, yv), textcoords="offset points",
                            xytext=(5 if k % 2 == 0 else -5, -3 - 9 * k), fontsize=7,
                            color=color, ha="left" if k % 2 == 0 else "right")
        for c in auto:
            g = c["groups"][strategy]
            if g["n"]:
                y, y_lo, y_hi = center_and_ci(g, survival)
                ax.errorbar([c["alpha_resolved"]], [y], yerr=[[y - y_lo], [y_hi - y]],
                            color=color, marker="*", ms=12, mfc="white", capsize=3, ls="none",
                            label=f"{LABELS.get(strategy, strategy)}, alpha auto "
                                  f"({c['alpha_resolved']:.3f}, eqs. 3-5)")
    ax.set_ylim(bottom=0)
    if median_not_reached:
        ax.set_ylim(top=limit * 1.08)
    rate = s.get("measure") == "finds_per_hour"  # targets regrow: no limit on the y axis
    if limit and not rate and any(g["max"] >= limit for c in conditions for g in c["groups"].values()):
        ax.axhline(limit, color="k", lw=0.8, ls=":", label=f"time limit {limit:g} s (censored: 'Nc')")
        ax.set_ylim(top=max(ax.get_ylim()[1], limit * 1.04))  # the limit line in sight
    ax.grid(alpha=0.3)
    return median_not_reached


def statistic_keys(median_not_reached):
    """Legend entries that say which statistic each mark is."""
    keys = [matplotlib.lines.Line2D([], [], color="k", marker="o", lw=1.5,
                                    label="RMST to the limit, error bars its 95% CI"),
            matplotlib.lines.Line2D([], [], color="k", marker="o", mfc="white", ls="--", lw=1,
                                    label="Kaplan-Meier median")]
    if median_not_reached:
        keys.append(matplotlib.lines.Line2D([], [], color="k", marker=NOT_REACHED, ms=12,
                                            ls="none", label="KM median not reached (> limit)"))
    return keys


def swarm_figure(s):
    """Search time vs x per strategy; a panel per combination of the other varying factors."""
    survival = has_survival(s)
    scale = x_scale(s)
    others, groups = series_groups(s)
    n = len(groups)
    cols = 1 if n == 1 else 2 if n in (2, 4) else 3
    rows = (n + cols - 1) // cols
    size = (7.5, 5.6) if n == 1 else (4.6 * cols + 0.4, 3.7 * rows + 1.6)
    fig, axes = plt.subplots(rows, cols, figsize=size, sharex=True, sharey=True, squeeze=False)
    not_reached = False
    for ax, conditions in zip(axes.flat, groups):
        not_reached |= swarm_panel(s, ax, conditions, scale)
        set_x_axis(s, ax, scale)
        figure_axes.plain_y(ax)
        if others:
            ax.set_title(", ".join(setting_text(k, conditions[0]) for k in others), fontsize=9)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    # A panel's set_ylim(bottom=0) froze the shared y axis at the panels drawn so far: the top
    # from every panel's data (and the limit line), the bottom at 0.
    top = max(max(a.dataLim.y1, a.get_ylim()[1]) for a in axes.flat[:n])
    for ax in axes.flat[:n]:
        ax.set_ylim(0, max(ax.get_ylim()[1], top * 1.04))
    for ax in axes[:, 0]:
        ax.set_ylabel(s.get("value_label", "time until all targets are found (s)"))
    if n > 1:
        for ax in axes.flat:
            ax.label_outer()  # shared axes: labels on the outer panels only
        for ax in axes[-1]:
            ax.xaxis.set_tick_params(labelbottom=True)
    if not_reached:
        for ax in axes.flat[:n]:
            ax.set_ylim(top=s["max_time_s"] * 1.08)
    # The strategies' legend and the statistics' key: in and under the one panel, or both
    # under the figure where panels would hide data behind a legend.
    handles, labels = [], []
    for ax in axes.flat[:n]:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    keys = statistic_keys(not_reached) if survival else []
    shown = ("RMST (restricted mean up to the limit) with 95% CI, and KM median" if survival
             else "mean, error bars 95% CI (t" + (", cut at 0)" if any_ci_cut(s) else ")"))
    title = (f"{s['experiment']}: {s['description']}\n"
             f"{s['trials_per_group']} paired trials per point: {shown}")
    if n == 1:
        axes[0, 0].legend(handles, labels, fontsize=8, loc="best", title="strategy", title_fontsize=8)
        if keys:
            fig.legend(handles=keys, fontsize=8, loc="lower center", ncol=len(keys), frameon=False)
        axes[0, 0].set_title(title, fontsize=10)
        fig.tight_layout(rect=(0, 0.05 if keys else 0, 1, 1))
    else:
        # A row of strategies above a row of the statistics' marks.
        inch = 1 / fig.get_figheight()
        fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=min(len(handles), 4),
                   frameon=False, bbox_to_anchor=(0.5, 0.3 * inch if keys else 0))
        if keys:
            fig.legend(handles=keys, fontsize=8, loc="lower center", ncol=len(keys), frameon=False)
        rows_of_legend = (len(handles) + 3) // 4 + (1 if keys else 0)
        bottom = (0.1 + 0.3 * rows_of_legend) * inch
        fig.suptitle(title + "\npanels: " + ", ".join(short_label(k) for k in others), fontsize=10)
        fig.tight_layout(rect=(0, bottom, 1, 1))
    return fig


def condition_label(s, c):
    """A survival panel's title: the values of the varying factors (all where none varies)."""
    keys = varying(s) or list(c["factors"])
    return ", ".join(setting_text(k, c) for k in keys)


def survival_figure(s):
    """Fraction of trials finished vs time (1 - Kaplan-Meier), a panel per condition."""
    conditions = s["conditions"]
    limit = s["max_time_s"]
    # A row per combination of the other factors, a column per x value, where that fits.
    others, groups = series_groups(s)
    per_row = len(groups[0])
    cols = per_row if others and 2 <= per_row <= 5 and all(len(g) == per_row for g in groups) \
        else min(4, len(conditions))
    rows = (len(conditions) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols + 0.6, 2.7 * rows + 1.1),
                             sharex=True, sharey=True, squeeze=False)
    for ax, c in zip(axes.flat, conditions):
        ends = []  # (fraction finished at the limit, censored count, colour) per strategy
        for strategy in s["strategies"]:
            g = c["groups"][strategy]
            if not g["n"]:
                continue
            color, _ = STYLE.get(strategy, (None, "o"))
            curve = g["km_curve"]
            t = [p[0] for p in curve] + [limit]
            f = [p[1] for p in curve] + [curve[-1][1]]
            ax.step(t, f, where="post", color=color, lw=1.6, label=LABELS.get(strategy, strategy))
            marks = g["km_censored"]
            if marks:
                ax.plot([m[0] for m in marks], [m[1] for m in marks], marker="+", ms=8, mew=1.4,
                        color=color, ls="none", clip_on=False)
            if marks:
                ends.append([f[-1], sum(m[2] for m in marks), color])
        # The censored count beside each curve's end, spread apart where the ends coincide.
        ends.sort(key=lambda e: e[0])
        for i in range(1, len(ends)):
            ends[i][0] = max(ends[i][0], ends[i - 1][0] + 0.09)
        for y, count, color in ends:
            ax.annotate(f"{count}c", (limit * 1.02, y), va="center", fontsize=7, color=color,
                        annotation_clip=False)
        ax.axhline(0.5, color="gray", lw=0.6, ls=":")
        ax.set_title(condition_label(s, c), fontsize=8.5)
        ax.set_xlim(0, limit * 1.12)
        ax.set_ylim(-0.03, 1.05)
        ax.grid(alpha=0.25)
    for ax in axes.flat[len(conditions):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)")
    for ax in axes[:, 0]:
        ax.set_ylabel("fraction of trials finished")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    handles.append(matplotlib.lines.Line2D([], [], color="k", marker="+", ms=8, mew=1.4, ls="none"))
    labels.append(f"censored: still searching at the limit ({limit:g} s); 'Nc': how many")
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.suptitle(f"{s['experiment']}: fraction of trials that found every target by time t "
                 f"(1 - Kaplan-Meier), {s['trials_per_group']} trials per strategy\n"
                 f"dotted: half finished (where a curve crosses it: the KM median)", fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 0.95))
    return fig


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
                    marker="o", capsize=2, color="tab:blue",
                    label="simulation (95% CI" + (", cut at 0)" if any_ci_cut(s) else ")"))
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
        fig.tight_layout()
    else:
        fig = swarm_figure(s)
    save(fig, out, s["experiment"])
    if s["kind"] == "swarm" and has_survival(s):
        save(survival_figure(s), out, f"{s['experiment']}-survival")


def save(fig, out, name):
    for ext in ("png", "svg"):
        path = os.path.join(out, f"{name}.{ext}")
        fig.savefig(path, dpi=130)
        print(path)


if __name__ == "__main__":
    main()
