#!/usr/bin/env python3
"""Serial-port failures in plain words (device/links/port_diagnosis): rwpctl against a port that is not
there, and, as root, against rwp-fw-sil's real pseudo-terminal opened by an unprivileged user
(setpriv): a device only its owner may open, a device of the group 'dialout' the user is not in
(the message names the group and the fixes), and the same device once the user is in the group
(the advice works: it connects).

usage: test_port_errors.py RWPCTL RWP_FW_SIL
"""
import grp
import os
import shutil
import subprocess
import sys

RWPCTL, SIL = sys.argv[1], sys.argv[2]
failures, passed = [], 0


def check(cond, what):
    global passed
    print("ok  " if cond else "FAIL", what)
    if cond:
        passed += 1
    else:
        failures.append(what)


def rwpctl(args, as_user=None, groups=None):
    cmd = [RWPCTL] + args
    if as_user:
        pre = ["setpriv", "--reuid=" + as_user, "--regid=nogroup"]
        pre += ["--groups=" + ",".join(groups)] if groups else ["--clear-groups"]
        cmd = pre + cmd
    return subprocess.run(cmd, capture_output=True, text=True, timeout=30, env=dict(os.environ, HOME="/tmp"))


r = rwpctl(["--port", "/tmp/rwp-no-such-port", "--timeout", "1", "info"])
check(r.returncode == 3 and "is not there" in r.stderr, "a missing port is 'not there': " + r.stderr.strip()[:120])

if os.geteuid() != 0 or shutil.which("setpriv") is None:
    print("not root (or no setpriv): the permission cases need a second user; skipped")
else:
    sil = subprocess.Popen([SIL, "--quiet"], stdout=subprocess.PIPE, text=True)
    try:
        pts = sil.stdout.readline().split("serial:", 1)[1].strip()
        os.chmod(pts, 0o600)
        r = rwpctl(["--port", pts, "--timeout", "1", "info"], as_user="nobody")
        check(r.returncode == 3 and "only its owner (root)" in r.stderr, "owner-only device: " + r.stderr.strip()[:160])
        os.chown(pts, 0, grp.getgrnam("dialout").gr_gid)
        os.chmod(pts, 0o660)
        r = rwpctl(["--port", pts, "--timeout", "1", "info"], as_user="nobody")
        check(r.returncode == 3 and "belongs to the group 'dialout'" in r.stderr and "usermod -aG dialout" in r.stderr,
              "group device, user not in it: " + r.stderr.strip()[:200])
        r = rwpctl(["--port", pts, "--timeout", "3", "info"], as_user="nobody", groups=["dialout"])
        check(r.returncode == 0 and "firmware:" in r.stdout, "in the group, it connects (exit %d)" % r.returncode)
    finally:
        sil.terminate()
        sil.wait(5)

print(f"port-errors: {passed} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
