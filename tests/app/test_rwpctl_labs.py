#!/usr/bin/python3
"""Issue 23: the shipped labs run to completion from any state of the bench, through rwpctl:
on the demo as rwpctl starts it, and on rwp-fw-sil left armed and then fallen (rwpctl exits
after `arm --seconds 2`, the board's link timeout latches link_lost and the pendulum falls).
The experiment stands the virtual pendulum up (PLANT_RESET), clears the fault and arms, and
says so; a value equal to the one in force is not written.
usage: test_rwpctl_labs.py RWPCTL RWP_FW_SIL SOURCE_DIR"""
import json
import os
import subprocess
import sys
import tempfile
import time

rwpctl, sil_path, src = sys.argv[1], sys.argv[2], sys.argv[3]
labs = ["lab1-lqr", "lab2-cbf-gamma", "lab3-discrete-cbf"]


def run(args, timeout=300):
    r = subprocess.run([rwpctl, *args], capture_output=True, text=True, timeout=timeout)
    return r


def check_lab(where, args, out, lab):
    r = run([*args, "experiment", os.path.join(src, "resources", "labs", lab + ".json"), "--out", out])
    assert r.returncode == 0, f"{where} {lab}: exit {r.returncode}\n{r.stdout}\n{r.stderr}"
    res = json.load(open(os.path.join(out, "experiment.json")))
    assert res.get("completed") is True and not res.get("aborted"), f"{where} {lab}: {res.get('message')}"
    return r.stdout


with tempfile.TemporaryDirectory() as d:
    for lab in labs:
        check_lab("demo", ["--demo", "--speed", "10"], os.path.join(d, "demo-" + lab), lab)
        print(f"ok: rwpctl --demo: {lab} completed")
    sil = subprocess.Popen([sil_path, "--quiet"], stdout=subprocess.PIPE, text=True)
    try:
        port = sil.stdout.readline().strip()[len("serial: "):]
        r = run(["--port", port, "arm", "--seconds", "2"], timeout=60)
        assert r.returncode == 0, r.stdout + r.stderr
        time.sleep(2.0)  # rwpctl is gone: link_lost latches, the pendulum falls
        r = run(["--port", port, "info"], timeout=30)
        assert "fault" in r.stdout.lower(), "the board should show its fault: " + r.stdout
        out = check_lab("sil", ["--port", port], os.path.join(d, "sil-lab1"), "lab1-lqr")
        assert "the virtual pendulum was stood up and the fault cleared first" in out, out
        print("ok: rwp-fw-sil armed, then fallen: lab1-lqr stood the pendulum up and completed")
        for lab in labs[1:]:
            run(["--port", port, "arm", "--seconds", "1"], timeout=60)
            time.sleep(2.0)
            check_lab("sil", ["--port", port], os.path.join(d, "sil-" + lab), lab)
            print(f"ok: rwp-fw-sil armed, then fallen: {lab} completed")
    finally:
        sil.terminate()
        sil.wait(timeout=10)
print("6 passed, 0 failed")
