#!/usr/bin/python3
"""experiment/scripts/tuned_picks.py on synthetic folders: it picks each strategy's lowest-RMST
grid point (ties: the first), accepts a comparison run at the picks and refuses, naming the
strategy, one that is not.

usage: tuned_picks_test.py SCRIPTS_DIR
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPTS = sys.argv.pop(1) if len(sys.argv) > 1 else "experiment/scripts"


def write(path, obj):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(obj, f)


def group(rmst):
    return {"rmst_s": rmst, "rmst_ci_s": [rmst - 10, rmst + 10]}


def tuning(root, name, strategy, key, values, rmsts):
    conds = [{"id": f"c{i}", "factors": {"robots": 10, "targets": 8, key: v}, "groups": {strategy: group(r)}}
             for i, (v, r) in enumerate(zip(values, rmsts))]
    write(os.path.join(root, name, "summary.json"), {"strategies": [strategy], "conditions": conds})


class TunedPicksTest(unittest.TestCase):
    def run_script(self, settings):
        root = tempfile.mkdtemp(prefix="tuned-picks-")
        tuning(root, "tune_levy", "levy", "alpha", [0.5, 1, 2], [300, 180, 180])  # a tie: the first
        tuning(root, "tune_steps", "fixed", "controller.steps.fixed_step_m", [1, 5], [250, 160])
        tuning(root, "tune_crw", "crw", "controller.turn.mean_cosine", [0.5, 0.9], [140, 150])
        base = os.path.join(root, "baselines")
        write(os.path.join(base, "experiment.json"),
              {"strategies": ["levy", "fixed", "crw", "ballistic"], "strategy_settings": settings})
        write(os.path.join(base, "summary.json"),
              {"conditions": [{"groups": {s: group(100 + i) for i, s in enumerate(["levy", "fixed", "crw", "ballistic"])}}]})
        png = os.path.join(root, "picks.png")
        p = subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, "tuned_picks.py"), base, png],
                           capture_output=True, text=True)
        return p, png

    def test_the_picks_pass(self):
        p, png = self.run_script({"levy": {"controller.steps.alpha": 1}, "fixed": {"controller.steps.fixed_step_m": 5},
                                  "crw": {"controller.turn.mean_cosine": 0.5}})
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("| L | tune_levy.yaml, 3 points (RMST 300, 180, 180 s) | alpha 1 | 180 | 100 |", p.stdout)
        self.assertIn("| BA | none (no parameter) | - | - | 103 |", p.stdout)
        self.assertTrue(os.path.getsize(png) > 1000)

    def test_another_setting_is_refused(self):
        p, _ = self.run_script({"levy": {"controller.steps.alpha": 2}, "fixed": {"controller.steps.fixed_step_m": 5},
                                "crw": {"controller.turn.mean_cosine": 0.5}})
        self.assertEqual(p.returncode, 1)
        self.assertIn("levy: baselines.yaml sets {'controller.steps.alpha': 2}", p.stderr)
        self.assertEqual(len(p.stderr.strip().splitlines()), 1, p.stderr)

    def test_a_missing_pick_is_refused(self):
        p, _ = self.run_script({"levy": {"controller.steps.alpha": 1}, "fixed": {"controller.steps.fixed_step_m": 5}})
        self.assertEqual(p.returncode, 1)
        self.assertIn("crw: baselines.yaml sets {}", p.stderr)


if __name__ == "__main__":
    unittest.main()
