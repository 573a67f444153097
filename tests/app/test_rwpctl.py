#!/usr/bin/python3
"""rwpctl (docs/rwpctl.md) as a user runs it: against the simulated board (--demo) and against
rwp-fw-sil over its PTY. The lab 2 gamma sweep gives one CSV per gamma with its '# param_initial
gamma' line and a report on both; aborts (SIGTERM, a killed SIL, a board fault, a file-size
limit) leave the board disarmed, finished CSVs complete and the current one closed; a locked
limit is refused with nothing sent; get/set print the board's readback; killing rwpctl makes
the board fail safe through its link timeout.

usage: test_rwpctl.py RWPCTL RWP_FW_SIL SOURCE_DIR"""
import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import pandas as pd

RWPCTL = sys.argv.pop(1) if len(sys.argv) > 1 else "build/bin/rwpctl"
SIL = sys.argv.pop(1) if len(sys.argv) > 1 else "build/bin/rwp-fw-sil"
SOURCE = sys.argv.pop(1) if len(sys.argv) > 1 else "."
LAB2 = os.path.join(SOURCE, "resources", "labs", "lab2-cbf-gamma.json")
GAMMAS = ["1", "5", "14", "55"]


# LeakSanitizer's own stop-the-world tracer sometimes crashes at exit on a loaded machine
# ("Tracer caught signal 11 ... LeakSanitizer has encountered a fatal error", google/sanitizers
# #1353): the command's work is done and no leak was found or reported (a leak reads "ERROR:
# LeakSanitizer: detected memory leaks"). Such a run is repeated once, and says so.
LSAN_TRACER_CRASH = "LeakSanitizer has encountered a fatal error"


def rwpctl(*args, timeout=120, **kw):
    r = subprocess.run([RWPCTL, *args], capture_output=True, text=True, timeout=timeout, **kw)
    if LSAN_TRACER_CRASH in r.stderr and "detected memory leaks" not in r.stderr:
        print(f"rwpctl {' '.join(args)}: the LeakSanitizer tracer crashed at exit; once more",
              file=sys.stderr)
        r = subprocess.run([RWPCTL, *args], capture_output=True, text=True, timeout=timeout, **kw)
    return r


def header(path):
    """'# key=value' metadata and '# param_initial name=value' lines of a recording."""
    meta, initial = {}, {}
    with open(path) as f:
        for line in f:
            if not line.startswith("#"):
                break
            body = line[1:].strip()
            if body.startswith("param_initial "):
                k, v = body[len("param_initial "):].split("=", 1)
                initial[k] = v
            elif "=" in body and " " not in body.split("=", 1)[0]:
                k, v = body.split("=", 1)
                meta[k] = v
    return meta, initial


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def read_text(path):
    with open(path, encoding="utf-8") as f:
        return f.read()


def rows(path):
    d = pd.read_csv(path, comment="#")
    return d.dropna(subset=["alpha_rad"])


def wait_for(pred, timeout):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if pred():
            return True
        time.sleep(0.05)
    return pred()


class Sil:
    """rwp-fw-sil --ideal; .port is its PTY. rwp-fw-sil runs in real time: on a loaded test
    machine the host's heartbeat can pause for longer than the default link_timeout (0.2 s),
    and the board then latches link_lost (as it should), so the tests give it a longer one
    (link_timeout is not part of the labs: they do not set it) unless link_timeout=None."""

    def __init__(self, link_timeout=1.0):
        self.p = subprocess.Popen([SIL, "--ideal", "--quiet"], stdout=subprocess.PIPE, text=True)
        line = self.p.stdout.readline().strip()
        assert line.startswith("serial: "), line
        self.port = line[len("serial: "):]
        if link_timeout is not None:
            r = rwpctl("--port", self.port, "set", f"link_timeout={link_timeout}", timeout=30)
            assert r.returncode == 0, r.stderr
            assert float(r.stdout.strip().split("=")[1]) == link_timeout, r.stdout

    def kill(self, sig=signal.SIGKILL):
        if self.p.poll() is None:
            self.p.send_signal(sig)
            self.p.wait(timeout=10)
        self.p.stdout.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.kill(signal.SIGTERM)


def info(port):
    r = rwpctl("--port", port, "--json", "info", timeout=30)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def check_sweep(test, out):
    """The lab 2 outcome: one complete CSV per gamma with its param line, the report."""
    files = sorted(f for f in os.listdir(out) if f.endswith(".csv"))
    test.assertEqual(files, sorted(f"gamma-{g}.csv" for g in GAMMAS))
    test.assertFalse([f for f in os.listdir(out) if f.endswith(".part")])
    initials = {}
    for g in GAMMAS:
        path = os.path.join(out, f"gamma-{g}.csv")
        meta, initial = header(path)
        test.assertEqual(float(initial["gamma"]), float(g), path)
        test.assertEqual(initial["mode"], "1", "continuous CBF")
        test.assertEqual(meta["experiment"], "lab2-cbf-gamma")
        test.assertEqual(float(meta["experiment_gamma"]), float(g))
        d = rows(path)
        test.assertGreater(d.t_s.iloc[-1] - d.t_s.iloc[0], 2.1, path)
        test.assertTrue((d.alpha_ref_rad > 0.1).any() and (d.alpha_ref_rad < -0.1).any(), "both pulses")
        test.assertLess(d.alpha_rad.abs().max(), 0.087 + 0.003, "the CBF holds alpha_max")
        test.assertTrue((d.faults == 0).all())
        initials[g] = initial
    summary = load_json(os.path.join(out, "experiment.json"))
    test.assertTrue(summary["completed"])
    test.assertTrue(summary["disarm_confirmed"])
    test.assertEqual([r["file"] for r in summary["recordings"]], [f"gamma-{g}.csv" for g in GAMMAS])
    test.assertTrue(all(r["complete"] for r in summary["recordings"]))
    html = read_text(os.path.join(out, "report.html"))
    for g in GAMMAS:
        test.assertIn(f"gamma = {g}", html, "each run named by its gamma in the report")
    with open(os.path.join(out, "report.pdf"), "rb") as f:
        test.assertEqual(f.read(5), b"%PDF-")
    test.assertGreater(os.path.getsize(os.path.join(out, "report.pdf")), 1000)
    return initials


class Usage(unittest.TestCase):
    def test_usage_errors_exit_2_and_say_why(self):
        for args, words in [((), "no command"),
                            (("--demo",), "no command"),
                            (("info",), "--port"),
                            (("--demo", "--port", "/dev/null", "info"), "exactly one"),
                            (("--demo", "fly"), "unknown command"),
                            (("--demo", "set"), "NAME=VALUE"),
                            (("--demo", "record", "x.csv"), "--seconds"),
                            (("--demo", "experiment", LAB2), "--out")]:
            r = rwpctl(*args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(words, r.stderr, args)
        r = rwpctl("--demo", "get", "gama")
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown parameter 'gama'", r.stderr)

    def test_no_board_is_a_link_error(self):
        r = rwpctl("--port", "/dev/rwpctl-no-such-port", "--timeout", "1", "--json", "get", "gamma")
        self.assertEqual(r.returncode, 3)
        out = json.loads(r.stdout)
        self.assertFalse(out["ok"])
        self.assertIn("No such file", out["error"])
        self.assertNotIn("params", out)

    def test_malformed_experiment_names_line_and_step(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "bad.json")
            with open(bad, "w") as f:
                f.write('{"steps": [\n  {"arm": true},\n  {"set": {"gamma": "fast"}}\n]}\n')
            r = rwpctl("--demo", "experiment", bad, "--out", d)
            self.assertEqual(r.returncode, 2)
            self.assertIn(f"{bad}:3: steps[1].set.gamma:", r.stderr)
            self.assertFalse([f for f in os.listdir(d) if f != "bad.json"], "nothing written")


class Demo(unittest.TestCase):
    def test_lab2_on_the_demo(self):
        with tempfile.TemporaryDirectory() as out:
            r = rwpctl("--demo", "--speed", "10", "experiment", LAB2, "--out", out, "--student", "Group 3")
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            check_sweep(self, out)
            self.assertIn("Group 3", read_text(os.path.join(out, "report.html")))

    def test_lab1_and_lab3_complete_on_the_demo(self):
        for lab, files, param in [("lab1-lqr.json", ["lqr-pulses.csv"], None),
                                  ("lab3-discrete-cbf.json",
                                   [f"gamma_d-{g}.csv" for g in ("0.05", "0.1", "0.25", "0.5")], "gamma_d")]:
            with tempfile.TemporaryDirectory() as out:
                r = rwpctl("--demo", "--speed", "10", "experiment",
                           os.path.join(SOURCE, "resources", "labs", lab), "--out", out)
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
                self.assertEqual(sorted(f for f in os.listdir(out) if f.endswith(".csv")), sorted(files))
                for f in files:
                    meta, initial = header(os.path.join(out, f))
                    if param:
                        self.assertEqual(float(initial[param]), float(meta["experiment_" + param]))
                        self.assertEqual(initial["mode"], "2", "discrete CBF")
                    else:
                        self.assertEqual(initial["mode"], "0", "LQR only")
                    d = rows(os.path.join(out, f))
                    self.assertTrue((d.faults == 0).all())
                    self.assertTrue((d.alpha_ref_rad.abs() > 0.1).any())
                self.assertTrue(os.path.exists(os.path.join(out, "report.pdf")))

    def test_file_size_limit_aborts_in_words_and_keeps_the_rows(self):
        limit = 120 * 1024  # less than one recording of the sweep

        def lim():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

        with tempfile.TemporaryDirectory() as out:
            r = rwpctl("--demo", "--speed", "10", "experiment", LAB2, "--out", out, preexec_fn=lim)
            self.assertEqual(r.returncode, 4, r.stdout + r.stderr)
            self.assertIn("gamma-1.csv", r.stderr)
            self.assertRegex(r.stderr, "(?i)too large|no space|limit")
            d = rows(os.path.join(out, "gamma-1.csv"))
            self.assertGreater(len(d), 100, "the rows written before the limit are kept")
            self.assertFalse(os.path.exists(os.path.join(out, "gamma-5.csv")), "aborted: nothing after")
            summary = load_json(os.path.join(out, "experiment.json"))
            self.assertTrue(summary["aborted"])
            self.assertTrue(summary["disarm_confirmed"], "disarmed on the abort")


class AgainstSil(unittest.TestCase):
    def test_lab2_on_rwp_fw_sil_gives_the_same_files_as_the_demo(self):
        with tempfile.TemporaryDirectory() as demo_out, tempfile.TemporaryDirectory() as sil_out:
            r = rwpctl("--demo", "--speed", "10", "experiment", LAB2, "--out", demo_out)
            self.assertEqual(r.returncode, 0, r.stderr)
            demo = check_sweep(self, demo_out)
            with Sil() as sil:
                r = rwpctl("--port", sil.port, "experiment", LAB2, "--out", sil_out)
                self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
                sil_initials = check_sweep(self, sil_out)
                for d in (demo, sil_initials):
                    for initial in d.values():
                        initial.pop("link_timeout")  # the tests' own (class Sil)
                self.assertEqual(sil_initials, demo, "the same parameters in force in every file")
                board = info(sil.port)
                self.assertEqual(board["state"], "disarmed")
                self.assertEqual(board["firmware"]["target"], "host-sil")

    def test_get_and_set_print_the_readback(self):
        with Sil() as sil:
            r = rwpctl("--port", sil.port, "set", "gamma=7.5", "c1=0.25")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(r.stdout.split(), ["gamma=7.5", "c1=0.25"])
            r = rwpctl("--port", sil.port, "--json", "get", "gamma", "c1", "u_max")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(json.loads(r.stdout)["params"], {"gamma": 7.5, "c1": 0.25, "u_max": 1})
            # refused by the firmware: exit 5, the old value stays and is printed
            r = rwpctl("--port", sil.port, "set", "gamma=5000")
            self.assertEqual(r.returncode, 5)
            self.assertIn("out of range", r.stderr)
            self.assertTrue(r.stdout.startswith("gamma=7.5"), r.stdout)
            r = rwpctl("--port", sil.port, "--json", "mode", "dcbf")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(json.loads(r.stdout)["mode"], "dcbf")
            r = rwpctl("--port", sil.port, "get", "mode", "gamma")
            self.assertEqual(r.stdout.split(), ["mode=2", "gamma=7.5"])
            r = rwpctl("--port", sil.port, "--json", "disarm")
            self.assertEqual(json.loads(r.stdout)["state"], "disarmed")

    def test_locked_limit_is_refused_with_nothing_sent(self):
        with Sil() as sil, tempfile.TemporaryDirectory() as out:
            before = info(sil.port)["firmware"]["param_hash"]
            inst = os.path.join(out, "instructor.json")
            with open(inst, "w") as f:
                json.dump({"locked": ["gamma"]}, f)
            r = rwpctl("--port", sil.port, "experiment", LAB2, "--out", out, "--instructor", inst)
            self.assertEqual(r.returncode, 5)
            self.assertIn("gamma is locked by the instructor", r.stderr)
            self.assertEqual(os.listdir(out), ["instructor.json"])
            r = rwpctl("--port", sil.port, "set", "c1=0.3", "gamma=3", "--instructor", inst)
            self.assertEqual(r.returncode, 5)
            self.assertIn("nothing sent", r.stderr)
            after = info(sil.port)
            self.assertEqual(after["firmware"]["param_hash"], before, "no parameter changed")
            self.assertEqual(after["state"], "disarmed")
            # the lab's own list: u_max locked in the file
            lab = load_json(LAB2)
            lab["steps"].insert(1, {"set": {"u_max": 0.5}})
            mine = os.path.join(out, "mine.json")
            with open(mine, "w") as f:
                json.dump(lab, f)
            r = rwpctl("--port", sil.port, "experiment", mine, "--out", out)
            self.assertEqual(r.returncode, 5)
            self.assertIn("u_max is locked", r.stderr)
            self.assertEqual(info(sil.port)["firmware"]["param_hash"], before)

    def _start(self, port, out):
        return subprocess.Popen([RWPCTL, "--port", port, "experiment", LAB2, "--out", out],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def _second_recording_running(self, out):
        return wait_for(lambda: os.path.exists(os.path.join(out, "gamma-1.csv")) and
                        os.path.exists(os.path.join(out, "gamma-5.csv.part")), 30)

    def _check_closed(self, out):
        first = rows(os.path.join(out, "gamma-1.csv"))
        self.assertGreater(first.t_s.iloc[-1] - first.t_s.iloc[0], 2.1, "finished CSV complete")
        self.assertFalse(os.path.exists(os.path.join(out, "gamma-5.csv.part")), "current one closed")
        cut = rows(os.path.join(out, "gamma-5.csv"))
        self.assertGreater(len(cut), 50, "its rows so far kept")
        with open(os.path.join(out, "gamma-5.csv")) as f:
            aborted = [l for l in f if l.startswith("# aborted ")]
        self.assertEqual(len(aborted), 1, "the cut file says so itself")
        _, initial = header(os.path.join(out, "gamma-5.csv"))
        self.assertEqual(float(initial["gamma"]), 5.0)
        self.assertFalse(os.path.exists(os.path.join(out, "gamma-14.csv")))
        summary = load_json(os.path.join(out, "experiment.json"))
        self.assertTrue(summary["aborted"])
        self.assertEqual([r["complete"] for r in summary["recordings"]], [True, False])
        return summary

    def test_sigterm_aborts_disarms_and_closes_the_recording(self):
        with Sil() as sil, tempfile.TemporaryDirectory() as out:
            p = self._start(sil.port, out)
            self.assertTrue(self._second_recording_running(out))
            time.sleep(0.3)
            p.send_signal(signal.SIGTERM)
            stdout, stderr = p.communicate(timeout=20)
            self.assertEqual(p.returncode, 6, stdout + stderr)
            self.assertIn("interrupted (SIGTERM)", stderr)
            summary = self._check_closed(out)
            self.assertTrue(summary["disarm_confirmed"])
            board = info(sil.port)
            self.assertEqual(board["state"], "disarmed", "read from the board after the abort")
            self.assertEqual(board["faults"], [])

    def test_killed_sil_aborts_and_closes_the_recording(self):
        # On a loaded machine the run can end on its own before the kill (a heartbeat timeout:
        # aborted, disarmed and confirmed, rwpctl exits). That run says nothing about the kill,
        # so it is tried again, twice at most.
        for attempt in range(3):
            with Sil() as sil, tempfile.TemporaryDirectory() as out:
                p = self._start(sil.port, out)
                self.assertTrue(self._second_recording_running(out))
                time.sleep(0.3)
                if p.poll() is not None:
                    stdout, stderr = p.communicate()
                    print(f"attempt {attempt + 1}: the run ended before the kill "
                          f"(rc {p.returncode}): {stderr.strip()[-300:]}", file=sys.stderr)
                    continue
                sil.kill(signal.SIGKILL)
                stdout, stderr = p.communicate(timeout=30)
                self.assertEqual(p.returncode, 6, stdout + stderr)
                self.assertIn("lost", stderr)
                summary = self._check_closed(out)
                if summary["disarm_confirmed"] and attempt < 2:
                    # the board answered a DISARM, so the run was already ending before the kill
                    # (a heartbeat lapse under a sanitizer or load aborts it, the link comes back
                    # and the disarm is confirmed): that run says nothing about the kill either
                    print(f"attempt {attempt + 1}: disarmed before the kill: {stderr.strip()[-300:]}",
                          file=sys.stderr)
                    continue
                self.assertFalse(summary["disarm_confirmed"], "nobody left to confirm it")
                return
        self.fail("the run ended before the kill three times")

    def test_board_fault_aborts_the_run(self):
        with Sil() as sil, tempfile.TemporaryDirectory() as out:
            exp = os.path.join(out, "fault.json")
            with open(exp, "w") as f:
                json.dump({"steps": [
                    {"mode": "lqr"}, {"set": {"fallen_alpha": 0.1}}, {"arm": True},
                    {"record": "f.csv"},
                    {"reference": {"pulses": [{"start_s": 0.1, "width_s": 0.5, "amplitude_rad": 0.3}]}},
                    {"wait": 5}, {"stop_record": True}]}, f)
            r = rwpctl("--port", sil.port, "experiment", exp, "--out", out)
            self.assertEqual(r.returncode, 6, r.stdout + r.stderr)
            self.assertIn("pendulum_fallen", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "f.csv.part")))
            d = rows(os.path.join(out, "f.csv"))
            self.assertNotEqual(int(d.faults.iloc[-1]) & 2, 0, "the file ends with the fault")
            self.assertEqual(float(d.u_duty.iloc[-1]), 0.0)
            board = info(sil.port)
            self.assertEqual(board["state"], "fault_latched", "output held at 0")
            self.assertIn("pendulum_fallen", board["faults"])

    def test_killing_rwpctl_makes_the_board_fail_safe(self):
        with Sil(link_timeout=None) as sil:  # the board's default: 0.2 s
            p = subprocess.Popen([RWPCTL, "--port", sil.port, "arm", "--seconds", "60"],
                                 stdout=subprocess.PIPE, text=True)
            self.assertEqual(p.stdout.readline().strip(), "state=armed")
            p.kill()
            p.wait(timeout=10)
            p.stdout.close()
            time.sleep(0.5)  # > link_timeout (0.2 s)
            board = info(sil.port)
            self.assertEqual(board["state"], "fault_latched")
            self.assertEqual(board["faults"], ["link_lost"])


if __name__ == "__main__":
    unittest.main(verbosity=2)
