#!/usr/bin/python3
"""The comparisons of experiment/include/levyswarm/experiment/comparison.h against scipy and statsmodels.

usage: comparison_scipy_test.py PATH/TO/comparison_dump
Runs comparison_dump (tests/unit/experiment/comparison_dump.cc) on paired data sets censored at
their horizon and compares: the paired RMST difference with the mean of the pair differences of
min(T, tau); the exact sign-flip p with scipy.stats.permutation_test (permutation_type
"samples", every permutation); the paired bootstrap percentile CI with scipy.stats.bootstrap
(percentile, 20000 resamples each: within a tenth of the difference's standard error); TOST with
statsmodels' ttost_paired (1e-9); Holm with statsmodels' multipletests (1e-12); and where no
trial finished, the RMST interval with scipy's exact binomial bound.
"""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.stats import binomtest, bootstrap, permutation_test
from statsmodels.stats.multitest import multipletests
from statsmodels.stats.weightstats import ttost_paired


def censored_at(times, limit):
    t = np.minimum(times, limit)
    return {"time": [float(x) for x in t], "event": [int(x < limit) for x in times]}


def cases():
    rng = np.random.default_rng(20261224)
    out = []

    def add(name, a, b, tau, margin):
        out.append({"name": name, "tau": tau, "margin": margin, "resamples": 20000,
                    "a": censored_at(a, tau), "b": censored_at(b, tau)})

    add("hand", [10, 20, 30, 40], [15, 100, 35, 100], 100, 10)
    add("ties and zeros", [5, 5, 7, 9, 100, 3], [5, 6, 7, 12, 100, 2], 100, 4)
    for k in range(6):
        n = int(rng.integers(8, 17))
        a = rng.exponential(200, n) + rng.uniform(0, 50, n)
        b = a * rng.lognormal(0.1 * (k - 2), 0.4, n)
        add(f"random {k}", np.round(a, 3), np.round(b, 3), 600, 0.15 * 200)
    add("every trial censored", [1200] * 8, [1200] * 8, 1200, 180)
    return out


def main():
    dump = sys.argv[1]
    data = {"cases": cases(),
            "holm": [[0.01, 0.04, 0.03, 0.5], [0.2, 0.001, 0.049, 0.02, 0.7, 0.0005],
                     list(np.random.default_rng(5).uniform(0, 0.2, 30))]}
    with tempfile.NamedTemporaryFile("w", suffix=".json", delete=False) as f:
        json.dump(data, f)
        path = f.name
    try:
        got = json.loads(subprocess.run([dump, path], check=True, capture_output=True, text=True).stdout)
    finally:
        os.unlink(path)
    failures = []

    def expect(what, g, w, tol):
        if not (abs(g - w) <= tol):
            failures.append(f"{what}: C++ {g}, expected {w} (tolerance {tol:g})")

    for c, r in zip(data["cases"], got["cases"]):
        tau = c["tau"]
        xa = np.minimum(c["a"]["time"], tau)
        xb = np.minimum(c["b"]["time"], tau)
        d = xa - xb
        name = c["name"]
        expect(f"{name}: difference", r["difference"], float(np.mean(d)), 1e-9 * tau)
        if not r["exact"]:
            failures.append(f"{name}: expected the exact sign-flip p")
        perm = permutation_test((xa, xb), lambda x, y, axis: np.mean(x - y, axis=axis),
                                permutation_type="samples", n_resamples=np.inf, alternative="two-sided",
                                vectorized=True)
        expect(f"{name}: permutation p", r["p"], min(1.0, float(perm.pvalue)), 1e-12)
        if np.ptp(d) > 0:
            boot = bootstrap((d,), np.mean, n_resamples=20000, method="percentile", confidence_level=0.95,
                             random_state=np.random.default_rng(1))
            se = float(np.std(d, ddof=1) / math.sqrt(len(d)))
            expect(f"{name}: bootstrap CI low", r["ci"][0], float(boot.confidence_interval.low), 0.1 * se)
            expect(f"{name}: bootstrap CI high", r["ci"][1], float(boot.confidence_interval.high), 0.1 * se)
            p, _, _ = ttost_paired(xa, xb, -c["margin"], c["margin"])
            if not r["tost_tested"]:
                failures.append(f"{name}: TOST not tested")
            expect(f"{name}: TOST p", r["tost_p"], float(p), 1e-9)
        else:
            if not r["ci_widened"] or r["tost_tested"]:
                failures.append(f"{name}: a degenerate bootstrap must widen its CI and not test TOST")
        if not any(c["a"]["event"]):
            n = len(c["a"]["time"])
            low = binomtest(n, n).proportion_ci(0.95, "exact").low
            expect(f"{name}: RMST CI low with no finish", r["rmst_a_ci"][0], tau * low, 1e-9 * tau)
            expect(f"{name}: RMST CI high with no finish", r["rmst_a_ci"][1], tau, 1e-9 * tau)
    for p, h in zip(data["holm"], got["holm"]):
        want = multipletests(p, method="holm")[1]
        for g, w in zip(h, want):
            expect("Holm", g, float(w), 1e-12)
    for line in failures:
        print(line, file=sys.stderr)
    print(f"comparison_scipy_test: {len(data['cases'])} data sets, {len(data['holm'])} Holm families, "
          f"{len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
