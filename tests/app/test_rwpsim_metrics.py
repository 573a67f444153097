#!/usr/bin/python3
"""Black-box checks of the chatter metric in `rwpsim run --json` and `rwpsim montecarlo --json`,
and of the estimator / robust-barrier scenario keys."""
import json
import subprocess
import sys
import unittest

RWPSIM = sys.argv.pop(1) if len(sys.argv) > 1 else "build/bin/rwpsim"


def run(*args):
    p = subprocess.run([RWPSIM, *args], capture_output=True, text=True, timeout=120)
    return p


class ChatterMetric(unittest.TestCase):
    def test_run_reports_mean_abs_du_and_the_filter_lowers_it(self):
        be = run("run", "--scenario", "paper-fig6", "--set", "sensors.model=quantize", "--json")
        self.assertEqual(be.returncode, 0, be.stderr)
        kf = run("run", "--scenario", "paper-fig6", "--set", "sensors.model=quantize",
                 "--set", "sensors.velocity=kalman", "--set", "cbf.robust=true", "--json")
        self.assertEqual(kf.returncode, 0, kf.stderr)
        a, b = json.loads(be.stdout), json.loads(kf.stdout)
        self.assertEqual(b["velocity"], "kalman")
        self.assertGreaterEqual(a["mean_abs_du"], 0.0)
        self.assertLessEqual(a["mean_abs_du"], 2.0)  # |u| <= 1: a step is at most 2
        self.assertLess(b["mean_abs_du"], a["mean_abs_du"])
        self.assertTrue(b["safe"])

    def test_montecarlo_reports_the_median(self):
        p = run("montecarlo", "--scenario", "paper-fig10", "--runs", "6", "--threads", "1",
                "--quiet", "--set", "sensors.velocity=kalman", "--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        obj = json.loads(p.stdout)
        for key in ("mean_abs_du_p50", "mean_abs_du_p95", "max_abs_alpha_p50"):
            self.assertIn(key, obj)
        self.assertLessEqual(obj["mean_abs_du_p50"], obj["mean_abs_du_p95"])

    def test_bad_estimator_is_rejected_with_the_key(self):
        p = run("run", "--scenario", "paper-fig6", "--set", "sensors.velocity=magic")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("sensors.velocity", p.stderr)


if __name__ == "__main__":
    unittest.main()
