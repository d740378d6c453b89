#!/usr/bin/python3
"""The survival statistics of experiment/include/levyswarm/experiment/stats.h against statsmodels (0.13), within 1e-9 relative.

usage: survival_statsmodels_test.py PATH/TO/survival_dump
Runs survival_dump (tests/unit/experiment/survival_dump.cc) on the data sets below and compares
per sample: the Kaplan-Meier survival and Greenwood SE at each event time (SurvfuncRight), the
median and its 95% CI (SurvfuncRight.quantile / quantile_ci, method cloglog), and per pair the
log-rank chi-square and p (survdiff). statsmodels has no RMST: it is computed here by integrating
statsmodels' KM step function up to tau, with Klein & Moeschberger's variance, written anew;
where nothing finished by tau, its CI from scipy's exact binomial interval of S(tau).
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import warnings

import numpy as np
from scipy.stats import binomtest
from statsmodels.duration.survfunc import SurvfuncRight, survdiff

REL = 1e-9
ABS = 1e-14  # p-values near 0: statsmodels' 1 - cdf loses the relative digits there
Z = 1.959963984540054  # scipy.stats.norm.ppf(0.975)


def sample(time, event):
    return {"time": [float(t) for t in time], "event": [int(bool(e)) for e in event]}


def censored_at(times, limit):
    """Times of a search: those >= limit are censored at the limit (as levyswarm's trials)."""
    t = np.minimum(times, limit)
    return sample(t, np.asarray(times) < limit)


def cases():
    rng = np.random.default_rng(20240515)
    out = []

    def add(name, a, b, tau):
        out.append({"name": name, "a": a, "b": b, "tau": float(tau)})

    add("ties, events and censorings at one time",
        sample([1, 2, 2, 2, 3, 3, 4, 5, 5, 6], [1, 1, 1, 0, 1, 0, 1, 0, 1, 1]),
        sample([2, 2, 3, 3, 3, 5, 7, 7], [1, 1, 1, 1, 0, 1, 1, 0]), 7)
    add("heavy censoring at the limit",
        censored_at([50, 120, 300, 300, 300, 300, 300, 300, 300, 300, 290], 300),
        censored_at([20, 30, 80, 200, 300, 300, 300, 300], 300), 300)
    add("no censoring",
        sample(rng.exponential(100, 15).round(1), [1] * 15),
        sample(rng.exponential(150, 15).round(1), [1] * 15), 600)
    add("all censored against some finished",
        sample([300] * 6, [0] * 6), censored_at([10, 40, 300, 300, 90, 300], 300), 300)
    add("all censored in both",
        sample([300] * 4, [0] * 4), sample([300] * 3, [0] * 3), 300)
    add("n = 1 finished against n = 1 censored", sample([42], [1]), sample([100], [0]), 100)
    add("n = 1 each, both finished", sample([5], [1]), sample([7], [1]), 10)
    add("unequal groups",
        censored_at(rng.exponential(80, 5).round(2), 250),
        censored_at(rng.exponential(120, 23).round(2), 250), 250)
    add("20 of 40 finished, distinct times: S = 0.5 exactly",
        censored_at(list(range(1, 21)) + [100] * 20, 100),
        censored_at(list(range(1, 41)), 100), 100)
    add("median not reached, its CI open",
        censored_at([1, 2, 3] + [10] * 7, 10), censored_at([1, 2, 3, 4, 5, 6] + [10] * 4, 10), 10)
    add("event exactly at tau", sample([3, 5, 8, 8], [1, 1, 1, 0]), sample([8, 8], [1, 1]), 8)
    add("censorings before events (not at the limit)",
        sample([1, 1, 2, 4, 4, 6, 9, 9, 9], [0, 1, 0, 1, 1, 0, 1, 0, 0]),
        sample([2, 3, 3, 8, 9], [1, 0, 1, 0, 1]), 9)
    add("last observation before tau (S held flat to tau)",
        sample([1, 2, 3], [1, 0, 1]), sample([1, 4], [0, 0]), 10)
    add("all finished at one time", sample([5] * 5, [1] * 5), sample([5, 5, 6], [1, 1, 1]), 6)
    for k in range(12):
        n1, n2 = (int(x) for x in rng.integers(2, 60, 2))
        limit = float(rng.choice([100, 300, 3600]))
        scale = limit * float(rng.uniform(0.2, 2))
        # Rounded to whole seconds: many ties, as a simulation's step gives.
        add(f"random {k}: n = {n1}, {n2}, limit {limit:g}",
            censored_at(rng.exponential(scale, n1).round(0), limit),
            censored_at(rng.weibull(1.5, n2).round(3) * scale, limit), limit)
    return out


def value(x):
    return {"nan": math.nan, "inf": math.inf, "-inf": -math.inf}.get(x, x) if isinstance(x, str) else x


def close(got, want):
    got, want = value(got), float(want)
    if math.isnan(want) or math.isnan(got):
        return math.isnan(want) and math.isnan(got)
    if math.isinf(want) or math.isinf(got):
        return got == want
    return abs(got - want) <= REL * max(abs(got), abs(want)) + ABS


def rmst(sf, tau):
    """Area under statsmodels' KM step function on [0, tau], and its K&M variance."""
    t = np.asarray(sf.surv_times, float)
    s = np.asarray(sf.surv_prob, float)
    keep = t <= tau
    t, s = t[keep], s[keep]
    n, d = np.asarray(sf.n_risk, float)[keep], np.asarray(sf.n_events, float)[keep]
    edges = np.concatenate(([0.0], t, [tau]))
    heights = np.concatenate(([1.0], s))
    widths = np.diff(edges)
    mean = float(np.sum(heights * widths))
    var = 0.0
    for i in range(len(t)):
        a_i = float(np.sum(heights[i + 1:] * widths[i + 1:]))  # integral of S from t_i to tau
        if n[i] > d[i]:
            var += a_i * a_i * d[i] / (n[i] * (n[i] - d[i]))
    se = math.sqrt(var)
    if len(t) == 0:
        # No finish by tau: S(tau) >= the exact (Clopper-Pearson) lower bound with n of n still
        # searching at tau, and S >= S(tau) on [0, tau] (stats.h).
        at_tau = int(np.sum(np.asarray(times_of(sf)) >= tau))
        low = binomtest(at_tau, at_tau).proportion_ci(0.95, "exact").low if at_tau else 0.0
        return mean, se, (tau * low, tau)
    return mean, se, (max(0.0, mean - Z * se), min(tau, mean + Z * se))


def times_of(sf):
    return sf.time


def check_sample(name, which, data, got, tau, fail):
    def expect(what, g, w):
        if not close(g, w):
            fail(f"{name} [{which}] {what}: C++ {g}, expected {w}")

    sf = SurvfuncRight(np.asarray(data["time"]), np.asarray(data["event"]))
    events = [s for s in got["steps"] if s["events"] > 0]
    if len(events) != len(sf.surv_times):
        fail(f"{name} [{which}]: {len(events)} event times, statsmodels {len(sf.surv_times)}")
        return
    for s, t, p, se, nr, ne in zip(events, sf.surv_times, sf.surv_prob, sf.surv_prob_se,
                                   sf.n_risk, sf.n_events):
        expect("time", s["time"], t)
        expect(f"S({t:g})", s["survival"], p)
        expect(f"se S({t:g})", s["se"], se)
        expect(f"at risk at {t:g}", s["at_risk"], nr)
        expect(f"events at {t:g}", s["events"], ne)
    # statsmodels gives NaN where the median is not reached; the C++ says +infinity.
    m = sf.quantile(0.5)
    expect("median", got["median"], math.inf if math.isnan(m) else m)
    lo, hi = sf.quantile_ci(0.5)
    expect("median CI low", got["median_ci"][0], lo)
    expect("median CI high", got["median_ci"][1], hi)
    mean, se, ci = rmst(sf, tau)
    expect("RMST", got["rmst"], mean)
    expect("RMST se", got["rmst_se"], se)
    expect("RMST CI low", got["rmst_ci"][0], ci[0])
    expect("RMST CI high", got["rmst_ci"][1], ci[1])
    # Where every censoring is at tau or later, the RMST is the plain mean of min(T, tau).
    t, e = np.asarray(data["time"]), np.asarray(data["event"])
    if np.all((e == 1) | (t >= tau)):
        expect("RMST = mean of min(T, tau)", got["rmst"], float(np.mean(np.minimum(t, tau))))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    # statsmodels takes log(0) where S = 0 (and drops that time, as it should): not a problem.
    warnings.filterwarnings("ignore", category=RuntimeWarning, module="statsmodels")
    cs = cases()
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "cases.json")
        with open(path, "w") as f:
            json.dump({"cases": cs}, f)
        run = subprocess.run([sys.argv[1], path], capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit(f"survival_dump failed ({run.returncode}): {run.stderr}")
    results = json.loads(run.stdout)["results"]
    failures = []
    checked = 0
    for c, r in zip(cs, results):
        for which in ("a", "b"):
            check_sample(c["name"], which, c[which], r[which], c["tau"],
                         lambda text, name=c["name"]: failures.append((name, text)))
        a, b = c["a"], c["b"]
        time = np.concatenate((a["time"], b["time"]))
        status = np.concatenate((a["event"], b["event"]))
        group = np.array([0] * len(a["time"]) + [1] * len(b["time"]))
        try:
            chi2, p = survdiff(time, status, group)
        except np.linalg.LinAlgError:
            chi2, p = 0.0, 1.0  # no information (variance 0): the C++ reports chi2 0, p 1
        for what, g, w in (("log-rank chi2", r["logrank_chi2"], chi2), ("log-rank p", r["logrank_p"], p)):
            if not close(g, w):
                failures.append((c["name"], f"{c['name']}: {what}: C++ {g}, statsmodels {w}"))
        checked += 1
    for _, text in failures:
        print("FAIL", text)
    failed = len({name for name, _ in failures})
    print(f"statsmodels: {checked - failed} passed, {failed} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
