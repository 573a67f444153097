#!/usr/bin/python3
"""`rwpsim run --csv` writes the recording format (docs/device.md "CSV recordings") and
`rwpsim metrics` reads it: the metrics agree with `rwpsim run --json`, and the per-pulse
settling time and overshoot agree with an independent pandas computation (docs/metrics.md rule)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import pandas as pd

RWPSIM = sys.argv.pop(1) if len(sys.argv) > 1 else "build/bin/rwpsim"
STANDARD = ("t_s,alpha_rad,alpha_dot_rad_s,theta_rad,theta_dot_rad_s,alpha_ref_rad,u_duty,"
            "u_nom_duty,voltage_V,barrier,mode,cbf_active,qp_iterations,qp_status,faults")


def run(*args):
    return subprocess.run([RWPSIM, *args], capture_output=True, text=True, timeout=120)


def pandas_pulses(path, band, rest=0.0, tol=1e-6):
    """The pulse rule of docs/metrics.md, written again with pandas."""
    d = pd.read_csv(path, comment="#")
    d = d.dropna(subset=["alpha_rad"]).reset_index(drop=True)  # gap rows
    # the metrics read the recording's float32 values: do the same
    for c in ("alpha_rad", "alpha_ref_rad"):
        d[c] = d[c].astype("float32").astype("float64")
    off = (d.alpha_ref_rad - rest).abs() > tol
    starts = list(d.index[off & ~off.shift(1, fill_value=False)])
    out = []
    for i, st in enumerate(starts):
        end = starts[i + 1] if i + 1 < len(starts) else len(d)
        w = d.iloc[st:end]
        # the in-pulse run is the leading stretch of off-rest samples
        first_rest = (~off.iloc[st:end]).idxmax() if (~off.iloc[st:end]).any() else end
        on = d.iloc[st:first_rest]
        amp = (on.alpha_ref_rad - rest)
        amp = amp.loc[amp.abs().idxmax()]
        sign = 1.0 if amp > 0 else -1.0
        peak = (sign * (w.alpha_rad - rest)).max()
        outside = ~((w.alpha_rad - w.alpha_ref_rad).abs() <= band)
        settled = not bool(outside.iloc[-1])
        settle = None
        if settled:
            if outside.any():
                last = outside[outside].index.max()
                settle = d.t_s.loc[last + 1] - w.t_s.iloc[0]
            else:
                settle = 0.0
        out.append({"amplitude": amp, "overshoot": max(0.0, peak / abs(amp) - 1.0),
                    "settled": settled, "settling_time_s": settle, "t_on_s": w.t_s.iloc[0]})
    return out


class RecordingFormat(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.csv = os.path.join(cls.dir.name, "fig6.csv")
        p = run("run", "--scenario", "paper-fig6", "--ideal", "--csv", cls.csv, "--json")
        assert p.returncode == 0, p.stderr
        cls.run_json = json.loads(p.stdout)
        m = run("metrics", cls.csv, "--json")
        assert m.returncode == 0, m.stderr
        cls.metrics = json.loads(m.stdout)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def test_the_file_is_a_recording_with_metadata_and_extra_columns_after_the_standard(self):
        with open(self.csv) as f:
            lines = f.read().splitlines()
        self.assertEqual(lines[0], "# rwp-recording 1")
        header = next(l for l in lines if not l.startswith("#"))
        self.assertTrue(header.startswith(STANDARD + ","), header[:200])
        self.assertIn("alpha_true_rad", header.split(","))
        self.assertIn("# scenario=paper-fig6", lines)
        self.assertIn("# param_initial gamma=55", lines)
        self.assertIn("# param_initial alpha_max=0.087", lines)
        self.assertTrue(any(l.startswith("# param_initial plant.m_p=") for l in lines))
        d = pd.read_csv(self.csv, comment="#")
        self.assertEqual(len(d), self.run_json["samples"])
        # ideal sensors: the controller's view equals the truth
        self.assertLess((d.alpha_rad - d.alpha_true_rad).abs().max(), 1e-6)

    def test_metrics_agree_with_run_json_and_find_four_pulses(self):
        r = self.metrics["run"]
        self.assertAlmostEqual(r["peak_abs_alpha"], self.run_json["max_abs_alpha"], delta=1e-6)
        self.assertAlmostEqual(r["min_barrier"], self.run_json["min_barrier"], delta=1e-6)
        self.assertAlmostEqual(r["peak_abs_u"], self.run_json["max_abs_u"], delta=1e-6)
        self.assertEqual(self.metrics["pulse_count"], 4)
        self.assertEqual(len(self.metrics["pulses"]), 4)
        self.assertAlmostEqual(self.metrics["recording"]["coverage"], 1.0)
        # the barrier kept every pulse inside alpha_max
        for p in self.metrics["pulses"]:
            self.assertGreater(p["margin"], 0.0)

    def check_against_pandas(self, path, metrics, band):
        ref = pandas_pulses(path, band)
        self.assertEqual(len(ref), len(metrics["pulses"]))
        for mine, theirs in zip(metrics["pulses"], ref):
            self.assertAlmostEqual(mine["t_on_s"], theirs["t_on_s"], delta=1e-9)
            self.assertAlmostEqual(mine["amplitude"], theirs["amplitude"], delta=1e-9)
            self.assertAlmostEqual(mine["overshoot"], theirs["overshoot"], delta=1e-9)
            self.assertEqual(mine["settled"], theirs["settled"])
            if theirs["settled"]:
                self.assertAlmostEqual(mine["settling_time_s"], theirs["settling_time_s"],
                                       delta=1e-9)

    def test_settling_and_overshoot_agree_with_pandas(self):
        self.check_against_pandas(self.csv, self.metrics, 0.005)

    def test_a_wider_band_settles_sooner_and_still_agrees(self):
        m = json.loads(run("metrics", self.csv, "--json", "--band", "0.02").stdout)
        self.check_against_pandas(self.csv, m, 0.02)
        for wide, narrow in zip(m["pulses"], self.metrics["pulses"]):
            self.assertLess(wide["settling_time_s"], narrow["settling_time_s"])

    def test_an_lqr_run_that_overshoots_agrees_with_pandas(self):
        path = os.path.join(self.dir.name, "lqr.csv")
        p = run("run", "--scenario", "paper-fig6", "--ideal", "--set", "mode=lqr",
                "--set", "reference.pulses=1:2:0.03,4:2:-0.03", "--set", "duration_s=7",
                "--csv", path)
        self.assertEqual(p.returncode, 0, p.stderr)
        m = json.loads(run("metrics", path, "--json").stdout)
        self.assertEqual(m["pulse_count"], 2)
        self.assertGreater(m["pulses"][0]["overshoot"], 0.0)
        self.check_against_pandas(path, m, 0.005)

    def test_text_output_and_csv_tables(self):
        out = os.path.join(self.dir.name, "tables.csv")
        p = run("metrics", self.csv, "--csv", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("4 pulses", p.stdout)
        with open(out) as f:
            text = f.read()
        pulses, whole = text.split("\n\n")
        t = pd.read_csv(pd.io.common.StringIO(pulses))
        self.assertEqual(list(t.pulse), [1, 2, 3, 4])

    def test_a_malformed_file_names_the_line(self):
        bad = os.path.join(self.dir.name, "bad.csv")
        with open(bad, "w") as f:
            f.write("# rwp-recording 1\n" + STANDARD + "\n0.1,x\n")
        p = run("metrics", bad)
        self.assertEqual(p.returncode, 1)
        self.assertIn("bad.csv:3:", p.stderr)


if __name__ == "__main__":
    unittest.main()
