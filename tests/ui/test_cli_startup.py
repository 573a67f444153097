#!/usr/bin/env python3
"""Start-up failures of rwpbench speak: --help and --version answer without a display, a wrong
argument says what is wrong, and a malformed --replay file names the file, the line and what
is wrong on stderr (exit 2).
usage: test_cli_startup.py XVFB_RUN RWPBENCH"""
import os
import subprocess
import sys
import tempfile

xvfb, rwpbench = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as d:
    env = dict(os.environ, XDG_CONFIG_HOME=d, XDG_RUNTIME_DIR=d, RWP_NO_DIALOGS="1")
    nodisplay = {k: v for k, v in env.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    nodisplay["QT_QPA_PLATFORM"] = "xcb"  # would abort if a display were opened
    r = subprocess.run([rwpbench, "--help"], env=nodisplay, capture_output=True, text=True, timeout=30)
    assert r.returncode == 0, (r.returncode, r.stderr)
    assert "--replay" in r.stdout and "Usage: rwpbench" in r.stdout, r.stdout
    r = subprocess.run([rwpbench, "--version"], env=nodisplay, capture_output=True, text=True, timeout=30)
    assert r.returncode == 0 and r.stdout.startswith("rwpbench "), (r.returncode, r.stdout, r.stderr)
    r = subprocess.run([rwpbench, "--mode", "fast"], env=nodisplay, capture_output=True, text=True, timeout=30)
    assert r.returncode == 1 and "--mode" in r.stderr, (r.returncode, r.stderr)

    broken = os.path.join(d, "broken.csv")
    with open(broken, "w") as f:
        f.write("# rwp-recording 1\nt_s,alpha\n1,2\n")
    r = subprocess.run([xvfb, "-a", rwpbench, "--no-settings", "--replay", broken], env=env,
                       capture_output=True, text=True, timeout=60)
    print(r.stderr, file=sys.stderr)
    assert r.returncode == 2, f"exit code {r.returncode}"
    assert "broken.csv:2" in r.stderr and "header" in r.stderr, r.stderr

    missing = os.path.join(d, "missing.csv")
    r = subprocess.run([xvfb, "-a", rwpbench, "--no-settings", "--replay", missing], env=env,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and "missing.csv" in r.stderr, (r.returncode, r.stderr)
    print("ok: --help, --version without a display; broken and missing --replay explained")
