#!/usr/bin/python3
"""Black-box checks of `rwpsim design`: the JSON contract and the rejection of bad options."""
import json
import subprocess
import sys
import unittest

RWPSIM = sys.argv.pop(1) if len(sys.argv) > 1 else "build/bin/rwpsim"


def run(*args):
    return subprocess.run([RWPSIM, "design", *args], capture_output=True, text=True, timeout=30)


class DesignJson(unittest.TestCase):
    def test_json_is_one_object_with_the_contract_keys(self):
        p = run("--json")
        self.assertEqual(p.returncode, 0, p.stderr)
        obj = json.loads(p.stdout)  # raises if there is anything but one JSON document
        for key in ("A", "B", "K", "K_paper", "G", "H", "Kd", "Ts"):
            self.assertIn(key, obj)
        self.assertEqual(len(obj["A"]), 3)
        self.assertTrue(all(len(row) == 3 for row in obj["A"]))
        self.assertEqual([len(r) for r in obj["B"]], [1, 1, 1])
        self.assertEqual(len(obj["K"]), 1)
        self.assertEqual(len(obj["K"][0]), 3)
        self.assertEqual(obj["Ts"], 0.02)

    def test_overrides_change_the_design(self):
        base = json.loads(run("--json").stdout)
        heavier = json.loads(run("--json", "--m_r", "0.2").stdout)
        self.assertNotEqual(base["A"][1][0], heavier["A"][1][0])
        slower = json.loads(run("--json", "--Ts", "0.01").stdout)
        self.assertEqual(slower["Ts"], 0.01)
        self.assertLess(abs(slower["G"][0][1]), abs(base["G"][0][1]))
        cheap = json.loads(run("--json", "--R", "3").stdout)
        self.assertGreater(abs(cheap["K"][0][0]), abs(base["K"][0][0]))

    def test_text_output_names_every_matrix(self):
        p = run()
        self.assertEqual(p.returncode, 0, p.stderr)
        for label in ("A (eq. 28)", "B (eq. 28)", "K designed", "K as printed", "G (eq. 33)",
                      "H (eq. 33)", "K_d designed", "Ts = 0.02"):
            self.assertIn(label, p.stdout)

    def test_bad_values_are_rejected_naming_the_option(self):
        cases = [
            (("--R", "abc"), "--R"),
            (("--R", "0"), "--R"),
            (("--R", "-1"), "--R"),
            (("--m_p", "-0.1"), "--m_p"),
            (("--Q", "1,-1,1"), "--Q"),
            (("--Q", "1,2"), "--Q"),
            (("--Qd", "nan,1,1"), "--Qd"),
            (("--Ts", "0"), "--Ts"),
            (("--bogus", "1"), "--bogus"),
            (("--Rd",), "--Rd"),
        ]
        for args, name in cases:
            with self.subTest(args=args):
                p = run(*args)
                self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
                self.assertIn(name, p.stderr)
                self.assertEqual(p.stdout, "")


if __name__ == "__main__":
    unittest.main(verbosity=2)
