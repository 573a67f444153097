#!/usr/bin/env python3
"""`rwpbench --demo --record FILE.csv --quit-after SECONDS` records a demo run without
interaction; the file is complete (.csv, no .part), reads with pandas, and has ~1 kHz rows.
usage: test_cli_record.py XVFB_RUN RWPBENCH"""
import math
import os
import subprocess
import sys
import tempfile

import pandas as pd

xvfb, rwpbench = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "demo.csv")
    env = dict(os.environ, XDG_CONFIG_HOME=d, XDG_RUNTIME_DIR=d)
    r = subprocess.run([xvfb, "-a", rwpbench, "--demo", "--record", path, "--quit-after", "3",
                        "--no-settings", "--lang", "en"], env=env, capture_output=True, text=True, timeout=90)
    print(r.stdout)
    print(r.stderr, file=sys.stderr)
    assert r.returncode == 0, f"exit code {r.returncode}"
    assert os.path.exists(path), "no recording"
    assert not os.path.exists(path + ".part"), "recording not finished"
    df = pd.read_csv(path, comment="#")
    expected = ["t_s", "alpha_rad", "alpha_dot_rad_s", "theta_rad", "theta_dot_rad_s",
                "alpha_ref_rad", "u_duty", "u_nom_duty", "voltage_V", "barrier", "mode",
                "cbf_active", "qp_iterations", "qp_status", "faults",
                "alpha_measured_rad", "alpha_dot_measured_rad_s"]
    assert list(df.columns) == expected, list(df.columns)
    # The demo board boots disarmed and runs its first 0.55 s of simulated time at once (the
    # firmware accepts ARM after 0.5 s of a healthy link), then 3 s in real time. The recording
    # starts once the parameters are read back (its param_initial lines are the board's), which
    # may come after part of that fast start: 3 s at 1 kHz less a little, up to 0.55 s + 3 s.
    n = len(df)
    assert 2800 <= n <= 4100, f"{n} rows for up to 0.55 s + 3 s at 1 kHz"
    assert df["t_s"].is_monotonic_increasing
    span = df["t_s"].iloc[-1] - df["t_s"].iloc[0]
    assert 2.8 <= span <= 4.05, f"{span} s of board time for up to 0.55 s + 3 s"
    # The board boots in its default mode (LQR only) like a real one; the host's MODE_SET for the
    # scenario (continuous CBF) lands during that warm-up, before the ARM. Nothing may drive the
    # motor before the scenario's mode is in force, and it stays in force once it is.
    first_cbf = df.index[df["mode"] == 1][0]
    assert df["t_s"].iloc[first_cbf] <= 0.7, "continuous CBF in force by the end of the warm-up"
    assert (df["mode"].iloc[first_cbf:] == 1).all(), "continuous CBF from then on"
    assert (df["u_duty"].iloc[:first_cbf] == 0).all(), "disarmed until the scenario's mode is in force"
    late = df[df["t_s"] >= 0.7]
    assert (late["u_duty"] != 0).any(), "armed after the warm-up"
    assert df["alpha_rad"].abs().max() < 0.2
    # The demo has the realistic 2048-count pendulum encoder and the Kalman filter by default:
    # the measured angle is a whole number of counts, the estimate is not, and the two stay
    # within a few counts of each other.
    count = 2 * math.pi / 2048
    counts = df["alpha_measured_rad"] / count
    assert ((counts - counts.round()).abs() < 1e-3).all(), "measured angle off the count grid"
    off_grid = ((df["alpha_rad"] / count) - (df["alpha_rad"] / count).round()).abs() > 1e-3
    assert off_grid[late.index].mean() > 0.5, "the estimate is not the raw count"
    gap = (late["alpha_rad"] - late["alpha_measured_rad"]).abs().max()
    assert gap < 3 * count, f"estimate {gap:.5f} rad from the encoder"
    assert "run summary" in r.stdout and "max |alpha|" in r.stdout
    print(f"ok: {n} rows, max |alpha| = {df['alpha_rad'].abs().max():.4f} rad")
