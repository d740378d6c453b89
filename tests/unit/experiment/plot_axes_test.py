#!/usr/bin/python3
"""The figures' numeric x axes (experiment/scripts/figure_axes.py, used by plot_experiment.py and
plot_underwater.py): log only where positive values span a factor of 10, plain-number ticks.

usage: plot_axes_test.py SCRIPTS_DIR
"""
import json
import os
import sys
import tempfile
import unittest

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, sys.argv.pop(1) if len(sys.argv) > 1 else "experiment/scripts")
import figure_axes  # noqa: E402
import plot_experiment  # noqa: E402
import plot_underwater  # noqa: E402


def labels(ax, minor=False):
    """The x tick labels as drawn."""
    ax.figure.canvas.draw()
    return [t.get_text() for t in ax.get_xticklabels(minor=minor)]


class ScaleTest(unittest.TestCase):
    def test_a_factor_below_ten_is_linear(self):
        self.assertEqual(figure_axes.scale_for([5, 10]), "linear")
        self.assertEqual(figure_axes.scale_for([5, 10, 20]), "linear")
        self.assertEqual(figure_axes.scale_for([1, 9.99]), "linear")

    def test_a_factor_of_ten_or_more_is_log(self):
        self.assertEqual(figure_axes.scale_for([1, 10]), "log")
        self.assertEqual(figure_axes.scale_for([1, 2, 5, 10, 20, 30, 50]), "log")

    def test_zero_negative_empty_or_disallowed_is_linear(self):
        self.assertEqual(figure_axes.scale_for([0, 1, 100]), "linear")
        self.assertEqual(figure_axes.scale_for([-1, 100]), "linear")
        self.assertEqual(figure_axes.scale_for([]), "linear")
        self.assertEqual(figure_axes.scale_for([1, 100], log_allowed=False), "linear")

    def test_number_text_is_plain(self):
        self.assertEqual(figure_axes.number_text(5.0), "5")
        self.assertEqual(figure_axes.number_text(0.25), "0.25")
        self.assertEqual(figure_axes.number_text(1e6), "1000000")
        self.assertEqual(figure_axes.number_text(1 / 3), "0.333333")


class AxisTest(unittest.TestCase):
    def axis(self, values):
        fig, ax = plt.subplots()
        ax.plot(values, values)
        figure_axes.set_numeric_axis(ax, values, figure_axes.scale_for(values))
        self.addCleanup(plt.close, fig)
        return ax

    def test_five_and_ten_are_linear_with_the_values_as_ticks(self):
        ax = self.axis([5, 10])
        self.assertEqual(ax.get_xscale(), "linear")
        self.assertEqual(labels(ax), ["5", "10"])
        self.assertEqual([t for t in labels(ax, minor=True) if t], [])

    def test_log_ticks_are_the_values_in_plain_numbers(self):
        ax = self.axis([1, 2, 5, 10, 20, 50])
        self.assertEqual(ax.get_xscale(), "log")
        self.assertEqual(labels(ax), ["1", "2", "5", "10", "20", "50"])
        self.assertEqual([t for t in labels(ax, minor=True) if t], [])

    def test_many_values_keep_plain_labels(self):
        values = [2 ** k for k in range(14)]
        ax = self.axis(values)
        self.assertEqual(ax.get_xscale(), "log")
        for text in labels(ax) + labels(ax, minor=True):
            self.assertNotRegex(text, r"[\\^e$]", text)


def write_underwater_trials(folder, robots, found_per_trial):
    """Trials as `levyswarm experiment` writes them, with found_per_trial of 6 targets found."""
    os.makedirs(os.path.join(folder, "trials"))
    for r in robots:
        for s in ("levy+apf", "levy"):
            for seed, k in enumerate(found_per_trial, start=1):
                finds = [{"id": i, "found": i < k, "found_at_s": 10.0 * (i + 1)} for i in range(6)]
                with open(os.path.join(folder, "trials", f"r{r}-{s}-s{seed}.json"), "w") as f:
                    json.dump({"factors": {"robots": r}, "strategy": s, "seed": seed,
                               "run": {"sim_time_s": 1200.0, "finds": finds}}, f)


class UnderwaterFigureTest(unittest.TestCase):
    def figure(self, robots, found_per_trial):
        with tempfile.TemporaryDirectory() as d:
            write_underwater_trials(d, robots, found_per_trial)
            fig, _ = plot_underwater.underwater_figure(d)
        self.addCleanup(plt.close, fig)
        return fig

    def test_five_and_ten_auvs_on_a_linear_axis(self):
        for ax in self.figure([5, 10], [3, 4, 5]).axes:
            self.assertEqual(ax.get_xscale(), "linear")
            self.assertEqual(labels(ax), ["5", "10"])

    def test_wide_range_of_auvs_on_a_log_axis(self):
        for ax in self.figure([1, 10, 50], [3, 4, 5]).axes:
            self.assertEqual(ax.get_xscale(), "log")
            self.assertEqual(labels(ax), ["1", "10", "50"])


def swarm_summary(robots):
    """A summary.json of `levyswarm report` with x = robots, as plot_experiment.py reads it."""
    group = {"n": 3, "mean": 100.0, "median": 90.0, "ci95_low": 0.0, "ci95_high": 200.0,
             "max": 150.0, "censored": 0, "rmst_s": 100.0, "rmst_ci_s": [60.0, 140.0],
             "km_median_s": 90.0}
    conditions = [{"id": f"r{r}", "factors": {"robots": r, "targets": 8}, "x_value": r,
                   "groups": {"levy+apf": group, "levy": group}} for r in robots]
    return {"experiment": "axes", "description": "test", "kind": "swarm", "x": "robots",
            "strategies": ["levy+apf", "levy"], "trials_per_group": 3, "max_time_s": 1200.0,
            "varying_factors": ["robots"], "x_categorical": False, "conditions": conditions}


class ExperimentFigureTest(unittest.TestCase):
    def axis(self, robots):
        fig = plot_experiment.swarm_figure(swarm_summary(robots))
        self.addCleanup(plt.close, fig)
        return fig.axes[0]

    def test_five_and_ten_robots_on_a_linear_axis(self):
        ax = self.axis([5, 10])
        self.assertEqual(ax.get_xscale(), "linear")
        self.assertEqual(labels(ax), ["5", "10"])
        self.assertEqual([t for t in labels(ax, minor=True) if t], [])

    def test_fig9_robots_on_a_log_axis(self):
        ax = self.axis([1, 2, 5, 10, 20, 30, 50])
        self.assertEqual(ax.get_xscale(), "log")
        self.assertEqual(labels(ax), ["1", "2", "5", "10", "20", "30", "50"])
        self.assertEqual([t for t in labels(ax, minor=True) if t], [])


if __name__ == "__main__":
    unittest.main()
