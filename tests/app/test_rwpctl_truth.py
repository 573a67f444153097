#!/usr/bin/python3
"""Issue 24: every file and exit code tells the truth. rwpctl (and its recorder) against the
simulated board and rwp-fw-sil over its PTY:

- an experiment beyond the limits is refused when it is parsed; one at the limit runs in bounded
  memory and stops within a second of SIGTERM, without a report;
- a summary (stdout --json, experiment.json) is what pandas reads from the file left behind: a
  file-size limit, a full disk (a tmpfs; skipped without the right to mount), a board killed
  with SIGKILL;
- experiment.json is written like a recording (never a 0-byte file), its directory is created;
- a second client on the port is refused at once, in words; a change made behind the first
  client's back (a client that ignores the lock) is in the first one's recording with its time;
- refusals name the parameter, the value and the reason; clear-fault names what is still
  present; info shows the firmware's STATS counters.

usage: test_rwpctl_truth.py RWPCTL RWP_FW_SIL PARAM_POKE"""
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
POKE = sys.argv.pop(1) if len(sys.argv) > 1 else "build/bin/rwp_param_poke"
MAX_RECORDINGS = 200  # device/lab/experiment.hpp experiment_limits::kMaxRecordings (docs/experiments.md)


def built_with_asan(path):
    """The tool under test is the AddressSanitizer build (it carries the ASan runtime)."""
    with open(path, "rb") as f:
        return b"__asan_init" in f.read()


def rwpctl(*args, timeout=120, **kw):
    return subprocess.run([RWPCTL, *args], capture_output=True, text=True, timeout=timeout, **kw)


def sweep(n, wait_s, name="sweep"):
    """n recordings of wait_s board seconds each, the board armed throughout."""
    return {"name": name, "steps": [
        {"arm": True},
        {"repeat": {"gamma": list(range(1, n + 1))}, "steps": [
            {"record": "g-{n}.csv"}, {"wait": wait_s}, {"stop_record": True}]},
        {"disarm": True}]}


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)
    return path


def load_json(path):
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def file_rows(path):
    """What pandas reads: the data rows and the empty (gap) rows."""
    d = pd.read_csv(path, comment="#")
    data = d[d.alpha_rad.notna()]
    return data, len(d) - len(data)


class Sil:
    """rwp-fw-sil --ideal with a 1 s link timeout (a loaded test machine can pause the host's
    heartbeat for longer than the default 0.2 s)."""

    def __init__(self):
        self.p = subprocess.Popen([SIL, "--ideal", "--quiet"], stdout=subprocess.PIPE, text=True)
        line = self.p.stdout.readline().strip()
        assert line.startswith("serial: "), line
        self.port = line[len("serial: "):]
        r = rwpctl("--port", self.port, "set", "link_timeout=1", timeout=30)
        if r.returncode != 0:
            self.kill()  # a board left running would keep ctest waiting for its output
        assert r.returncode == 0, r.stderr

    def kill(self, sig=signal.SIGKILL):
        if self.p.poll() is None:
            self.p.send_signal(sig)
            self.p.wait(timeout=10)
        self.p.stdout.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.kill(signal.SIGTERM)


class TestCase(unittest.TestCase):
    def assert_summary_is_the_file(self, summary, path):
        """summary: rwpctl's JSON recording summary; path: the file left behind."""
        data, gaps = file_rows(path)
        self.assertEqual(summary["samples"], len(data), path)
        self.assertEqual(summary["gap_rows"], gaps, path)
        if len(data):
            self.assertAlmostEqual(summary["first_t_s"], data.t_s.iloc[0], places=9)
            self.assertAlmostEqual(summary["last_t_s"], data.t_s.iloc[-1], places=9)
        with open(path, "rb") as f:
            self.assertTrue(f.read().endswith(b"\n"), "no cut line at the end")


class Limits(TestCase):
    def test_the_5000_recording_experiment_is_refused_when_parsed(self):
        with tempfile.TemporaryDirectory() as tmp:
            exp = write_json(os.path.join(tmp, "big.json"), sweep(5000, 0.001))
            out = os.path.join(tmp, "out")
            r = rwpctl("--demo", "experiment", exp, "--out", out)
            self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
            self.assertIn(f"limit: {MAX_RECORDINGS} recordings", r.stderr)
            self.assertIn("big.json:1:", r.stderr, "named with its line")
            self.assertFalse(os.path.exists(out), "nothing was made")

    def _peak_rss_mib(self, n, tmp):
        """rwpctl's own high-water mark (VmHWM, read until it exits: it never decreases)."""
        exp = write_json(os.path.join(tmp, f"s{n}.json"), sweep(n, 0.001))
        p = subprocess.Popen([RWPCTL, "--demo", "--speed", "10", "experiment", exp, "--out",
                              os.path.join(tmp, f"o{n}")],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        peak = 0
        while p.poll() is None:
            try:
                with open(f"/proc/{p.pid}/status") as f:
                    for line in f:
                        if line.startswith("VmHWM:"):
                            peak = max(peak, int(line.split()[1]))
            except OSError:
                pass
            time.sleep(0.005)
        err = p.stderr.read()
        p.stderr.close()
        self.assertEqual(p.returncode, 0, err)
        self.assertTrue(os.path.exists(os.path.join(tmp, f"o{n}", "report.pdf")))
        return peak / 1024.0

    def test_memory_does_not_grow_with_the_number_of_recordings(self):
        if built_with_asan(RWPCTL):
            self.skipTest("peak RSS is measured on the release build (AddressSanitizer's "
                          "quarantine and shadow memory grow with every allocation)")
        with tempfile.TemporaryDirectory() as tmp:
            small = self._peak_rss_mib(10, tmp)
            limit = self._peak_rss_mib(MAX_RECORDINGS, tmp)
            print(f"peak RSS: 10 recordings {small:.1f} MiB, {MAX_RECORDINGS} recordings "
                  f"{limit:.1f} MiB", file=sys.stderr)
            # it used to grow by about 6.5 MB per recording (every run and figure held for the
            # report): 1.3 GB at the limit. Measured now: +10-20 MiB.
            self.assertLess(limit, small + 40.0)

    def test_sigterm_ends_an_experiment_at_the_limit_within_a_second(self):
        with tempfile.TemporaryDirectory() as tmp:
            exp = write_json(os.path.join(tmp, "s.json"), sweep(MAX_RECORDINGS, 0.2))
            out = os.path.join(tmp, "out")
            p = subprocess.Popen([RWPCTL, "--demo", "experiment", exp, "--out", out],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            deadline = time.time() + 30
            while not os.path.exists(os.path.join(out, "g-3.csv")) and time.time() < deadline:
                time.sleep(0.02)
            self.assertTrue(os.path.exists(os.path.join(out, "g-3.csv")))
            t0 = time.monotonic()
            p.send_signal(signal.SIGTERM)
            stdout, stderr = p.communicate(timeout=30)
            took = time.monotonic() - t0
            print(f"exit {p.returncode} {took:.3f} s after SIGTERM", file=sys.stderr)
            self.assertEqual(p.returncode, 6, stdout + stderr)
            # a second on the release build; AddressSanitizer runs the same code 2-3x slower,
            # on a CI machine that runs two suites at once (it used to take 127 s)
            bound = 3.0 if built_with_asan(RWPCTL) else 1.0
            self.assertLess(took, bound)
            self.assertIn("interrupted (SIGTERM)", stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "report.html")), "no report")
            self.assertFalse(os.path.exists(os.path.join(out, "report.pdf")), "no report")
            summary = load_json(os.path.join(out, "experiment.json"))
            self.assertTrue(summary["interrupted"])
            self.assertTrue(summary["disarm_confirmed"])
            self.assertFalse([f for f in os.listdir(out) if f.endswith(".part")])
            for rec in summary["recordings"]:
                self.assert_summary_is_the_file(rec["summary"], os.path.join(out, rec["file"]))


class ResultsFile(TestCase):
    def test_an_output_directory_that_does_not_exist_is_created(self):
        with tempfile.TemporaryDirectory() as tmp:
            exp = write_json(os.path.join(tmp, "e.json"), {"steps": [{"wait": 0.05}]})
            out = os.path.join(tmp, "new", "dir")
            r = rwpctl("--demo", "--speed", "10", "experiment", exp, "--out", out)
            self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
            self.assertTrue(load_json(os.path.join(out, "experiment.json"))["completed"])

    def test_a_file_size_limit_summary_is_the_file(self):
        limit = 120 * 1024

        def lim():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

        with tempfile.TemporaryDirectory() as tmp:
            exp = write_json(os.path.join(tmp, "e.json"), sweep(2, 3.0))
            out = os.path.join(tmp, "out")
            r = rwpctl("--demo", "--speed", "10", "--json", "experiment", exp, "--out", out,
                       preexec_fn=lim)
            self.assertEqual(r.returncode, 4, r.stderr)
            self.assertIn("File too large", r.stderr)
            stdout = json.loads(r.stdout)
            summary = load_json(os.path.join(out, "experiment.json"))
            rec = summary["recordings"][0]
            self.assertTrue(rec["summary"]["write_failed"])
            self.assertGreater(rec["rows"], 100)
            self.assertEqual(rec["rows"], rec["summary"]["samples"])
            self.assert_summary_is_the_file(rec["summary"], os.path.join(out, rec["file"]))
            self.assertEqual(stdout["recordings"][0]["summary"], rec["summary"], "stdout = experiment.json")

    def test_a_full_disk_summary_is_the_file_and_no_half_results(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "full")
            os.mkdir(out)
            m = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=200k", "tmpfs", out],
                               capture_output=True, text=True)
            if m.returncode != 0:
                self.skipTest("cannot mount a tmpfs here: " + m.stderr.strip())
            try:
                exp = write_json(os.path.join(tmp, "e.json"), sweep(2, 3.0))
                r = rwpctl("--demo", "--speed", "10", "--json", "experiment", exp, "--out", out)
                self.assertEqual(r.returncode, 4, r.stderr)
                self.assertIn("No space left on device", r.stderr)
                result = json.loads(r.stdout)
                rec = result["recordings"][0]
                self.assertTrue(rec["summary"]["write_failed"])
                self.assert_summary_is_the_file(rec["summary"], os.path.join(out, rec["file"]))
                # experiment.json: complete or absent, never a 0-byte file or a .part
                path = os.path.join(out, "experiment.json")
                if os.path.exists(path):
                    self.assertEqual(load_json(path)["recordings"][0]["summary"], rec["summary"])
                else:
                    self.assertIn("experiment.json", r.stderr)
                self.assertFalse([f for f in os.listdir(out) if f.endswith(".part")])
            finally:
                subprocess.run(["umount", out])


class AgainstSil(TestCase):
    def test_a_killed_board_summary_is_the_file_and_the_file_says_it_was_cut(self):
        with Sil() as sil, tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "r.csv")
            p = subprocess.Popen([RWPCTL, "--port", sil.port, "--json", "record", path, "--seconds", "10"],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            deadline = time.time() + 20
            while not os.path.exists(path + ".part") and time.time() < deadline:
                time.sleep(0.02)
            time.sleep(1.5)
            sil.kill(signal.SIGKILL)
            stdout, stderr = p.communicate(timeout=30)
            self.assertEqual(p.returncode, 6, stderr)
            self.assertIn("the link was lost", stderr)
            self.assertNotIn("reconnecting", stderr, "rwpctl exits, it does not reconnect")
            result = json.loads(stdout)
            self.assertGreater(result["recording"]["samples"], 500)
            self.assertEqual(result["rows"], result["recording"]["samples"])
            self.assert_summary_is_the_file(result["recording"], path)
            with open(path) as f:
                text = f.read()
            self.assertIn("\n# link_lost t_s=", text)
            self.assertEqual(text.count("\n# aborted the link was lost"), 1, "cut short, and why")

    def test_a_second_client_is_refused_and_every_change_behind_the_back_is_recorded(self):
        with Sil() as sil, tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "first.csv")
            first = subprocess.Popen([RWPCTL, "--port", sil.port, "record", path, "--seconds", "4"],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            deadline = time.time() + 20
            while not os.path.exists(path + ".part") and time.time() < deadline:
                time.sleep(0.02)
            time.sleep(0.5)
            t0 = time.monotonic()
            second = rwpctl("--port", sil.port, "set", "gamma=11")
            self.assertEqual(second.returncode, 3, second.stdout + second.stderr)
            self.assertLess(time.monotonic() - t0, 2.0, "refused at once, not after --timeout")
            self.assertIn("in use by another client", second.stderr)
            # a client that ignores the lock (a terminal, a script) changes gamma three times
            poke = subprocess.run([POKE, sil.port, "gamma=11", "--pause-ms", "400", "gamma=12",
                                   "--pause-ms", "400", "gamma=13"], capture_output=True, text=True,
                                  timeout=20)
            self.assertEqual(poke.returncode, 0, poke.stderr)
            stdout, stderr = first.communicate(timeout=30)
            self.assertEqual(first.returncode, 0, stderr)
            changes = []
            with open(path) as f:
                for line in f:
                    if line.startswith("# param "):
                        t, kv = line[len("# param "):].split()
                        changes.append((float(t.split("=")[1]), kv))
            self.assertEqual([kv for _, kv in changes], ["gamma=11", "gamma=12", "gamma=13"], changes)
            data, _ = file_rows(path)
            times = [t for t, _ in changes]
            self.assertTrue(data.t_s.iloc[0] < times[0] < times[1] < times[2] < data.t_s.iloc[-1])
            for a, b in zip(times, times[1:]):
                self.assertAlmostEqual(b - a, 0.4, delta=0.25, msg="each with the time it took effect")
            # and the board has the last one
            r = rwpctl("--port", sil.port, "get", "gamma")
            self.assertEqual(r.stdout.strip(), "gamma=13")

    def test_refusals_name_the_parameter_the_value_and_the_reason(self):
        with Sil() as sil:
            r = rwpctl("--port", sil.port, "set", "control_period=0.002")
            self.assertEqual(r.returncode, 5, r.stderr)
            self.assertIn("control_period = 0.002", r.stderr)
            self.assertIn("Kalman estimator has no gains for this period", r.stderr)
            self.assertNotIn("id 0", r.stderr)
            # the deciding value is one in force: named as such
            r = rwpctl("--port", sil.port, "set", "estimator=0", "control_period=0.002")
            self.assertEqual(r.returncode, 0, r.stderr)
            r = rwpctl("--port", sil.port, "set", "estimator=1")
            self.assertEqual(r.returncode, 5, r.stderr)
            self.assertIn("control_period (the value in force)", r.stderr)

    def test_info_shows_the_firmware_stats(self):
        with Sil() as sil:
            r = rwpctl("--port", sil.port, "info")
            self.assertEqual(r.returncode, 0, r.stderr)
            line = [l for l in r.stdout.splitlines() if l.startswith("firmware STATS: ")]
            self.assertEqual(len(line), 1, r.stdout)
            for k in ("rx_bad_crc=", "rx_cobs_error=", "rx_overflow=", "rx_bad_length=", "tx_dropped="):
                self.assertIn(k, line[0])
            j = json.loads(rwpctl("--port", sil.port, "--json", "info").stdout)
            self.assertGreater(j["firmware_stats"]["rx_ok"], 0)
            self.assertEqual(j["firmware_stats"]["rx_bad_crc"], 0)

    def test_clear_fault_clears_and_a_refusal_names_the_condition(self):
        with Sil() as sil:
            r = rwpctl("--port", sil.port, "set", "fallen_alpha=0.1", "link_timeout=0.2")
            self.assertEqual(r.returncode, 0, r.stderr)
            p = subprocess.Popen([RWPCTL, "--port", sil.port, "arm", "--seconds", "60"],
                                 stdout=subprocess.PIPE, text=True)
            self.assertEqual(p.stdout.readline().strip(), "state=armed")
            p.kill()  # the board latches link_lost, the output goes to 0, the pendulum falls
            p.wait(timeout=10)
            p.stdout.close()
            time.sleep(2.0)
            r = rwpctl("--port", sil.port, "--json", "clear-fault")
            self.assertEqual(r.returncode, 5, r.stdout + r.stderr)
            self.assertIn("still present: pendulum_fallen", r.stderr)
            self.assertEqual(json.loads(r.stdout)["still_present"], ["pendulum_fallen"])
            r = rwpctl("--port", sil.port, "clear-fault", "link_lost")
            self.assertEqual(r.returncode, 0, r.stderr)
            j = json.loads(rwpctl("--port", sil.port, "--json", "info").stdout)
            self.assertEqual(j["faults"], [], "link_lost cleared (the fallen pendulum was never latched)")
            self.assertEqual(j["state"], "disarmed")
            r = rwpctl("--port", sil.port, "clear-fault", "no_such_fault")
            self.assertEqual(r.returncode, 2)
            self.assertIn("pendulum_fallen", r.stderr, "the names are listed")


if __name__ == "__main__":
    unittest.main(verbosity=2)
