#!/usr/bin/python3
"""Issue 24: `rwpbench --port P --record F --quit-after S` with the board killed mid-run exits
non-zero (7), says so on stderr at once, marks the cut in the file ('# link_lost' and an empty
row) and ends it with a footer whose coverage matches the rows (the time without a link counts
as missing); the summary it prints is what pandas reads from the file.
usage: test_rwpbench_board_killed.py RWPBENCH RWP_FW_SIL"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import pandas as pd

rwpbench, sil_path = sys.argv[1], sys.argv[2]
with tempfile.TemporaryDirectory() as d:
    sil = subprocess.Popen([sil_path, "--ideal", "--quiet"], stdout=subprocess.PIPE, text=True)
    port = sil.stdout.readline().strip()[len("serial: "):]
    path = os.path.join(d, "run.csv")
    env = dict(os.environ, XDG_CONFIG_HOME=d, XDG_RUNTIME_DIR=d, QT_QPA_PLATFORM="offscreen",
               RWP_NO_DIALOGS="1")
    bench = subprocess.Popen([rwpbench, "--port", port, "--record", path, "--quit-after", "6",
                              "--no-settings", "--lang", "en"], env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 30
    while not os.path.exists(path + ".part") and time.time() < deadline:
        time.sleep(0.02)
    assert os.path.exists(path + ".part"), "the recording never started"
    time.sleep(2.5)
    sil.send_signal(signal.SIGKILL)
    sil.wait(timeout=10)
    sil.stdout.close()
    out, err = bench.communicate(timeout=60)
    print(out)
    print(err, file=sys.stderr)
    assert bench.returncode == 7, f"exit code {bench.returncode}, expected 7 (the link was lost)"
    assert "rwpbench: the link to " + port + " was lost at t = " in err, "no stderr line"
    assert os.path.exists(path) and not os.path.exists(path + ".part")
    text = open(path).read()
    assert text.count("\n# link_lost t_s=") == 1, "the cut is not marked"
    footer = re.search(r"\n# frames received=(\d+) .*link_down=1 link_down_s=([\d.]+) missing=(\d+) "
                       r"coverage=([\d.]+)\n$", text)
    assert footer, "no footer with the time without a link: " + text[-300:]
    received, down_s, missing, coverage = (int(footer[1]), float(footer[2]), int(footer[3]),
                                           float(footer[4]))
    df = pd.read_csv(path, comment="#")
    data = df[df.alpha_rad.notna()]
    assert len(df) - len(data) == 1, "one empty row: the mark of the cut"
    rows = len(data)
    assert received == rows, (received, rows)
    assert abs(coverage - rows / (rows + missing)) < 1e-6, "coverage = rows / (rows + missing)"
    span = data.t_s.iloc[-1] - data.t_s.iloc[0]
    # about 2.5 s recorded, about 3.5 s without the board: the coverage says so (it was 1.0)
    assert 1.5 < down_s < 6.0, down_s
    assert coverage < 0.8, coverage
    assert abs(missing - down_s * rows / span) < 0.25 * missing + 50, (missing, down_s, rows, span)
    m = re.search(r"recorded: .* \((\d+) samples\)", out)
    assert m and int(m[1]) == rows, "the printed summary is the file"
    print(f"ok: exit 7, {rows} rows over {span:.3f} s, {down_s:.3f} s without a link, "
          f"missing={missing}, coverage={coverage:.3f}")

# and a file-size limit: exit 4, the error on stderr, and every summary printed (the recorder's
# and the run summary) is the file on disk
import resource  # noqa: E402
with tempfile.TemporaryDirectory() as d:
    path = os.path.join(d, "small.csv")
    env = dict(os.environ, XDG_CONFIG_HOME=d, XDG_RUNTIME_DIR=d, QT_QPA_PLATFORM="offscreen",
               RWP_NO_DIALOGS="1")

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (96 * 1024, 96 * 1024))

    r = subprocess.run([rwpbench, "--demo", "--record", path, "--quit-after", "3", "--no-settings",
                        "--lang", "en"], env=env, capture_output=True, text=True, timeout=90,
                       preexec_fn=limit)
    print(r.stdout)
    print(r.stderr, file=sys.stderr)
    assert r.returncode == 4, f"exit code {r.returncode}, expected 4 (the recording failed)"
    assert "File too large" in r.stderr
    df = pd.read_csv(path, comment="#")
    data = df[df.alpha_rad.notna()]
    with open(path, "rb") as f:
        assert f.read().endswith(b"\n"), "the file ends with a whole line"
    m = re.search(r"recorded: .* \((\d+) samples\)", r.stdout)
    assert m and int(m[1]) == len(data), (m and m[1], len(data))
    m = re.search(r"duration: [\d.]+ s \((\d+) samples\)", r.stdout)
    assert m and int(m[1]) == len(data), ("run summary", m and m[1], len(data))
    print(f"ok: file-size limit: exit 4, {len(data)} rows = both summaries")
