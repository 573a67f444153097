#!/usr/bin/env python3
"""A stand-in for teensy_loader_cli (tests of rwpctl flash and Board > Update firmware).

As far as its caller can see it behaves like the real loader: the same arguments (--mcu=TEENSY32
-w -v FILE.hex), the same lines (waiting for the device, HalfKay found, 'Programming' with one '.'
per 1 KiB block of the image, 'Booting'), exit 0. Then it "boots the new firmware": it stops the
board process named in $RWP_STANDIN_STATE (a file holding its PID), starts a fresh $RWP_STANDIN_SIL,
and points the port path $RWP_STANDIN_PORT (a symlink, as a udev name would be) at the new
board's pseudo-terminal. Each call is appended to $RWP_STANDIN_CALLS, so a test can check that a
refused image never reached the loader. Install it on PATH as teensy_loader_cli.
"""
import os
import signal
import subprocess
import sys
import time

args = sys.argv[1:]
with open(os.environ["RWP_STANDIN_CALLS"], "a") as calls:
    calls.write(" ".join(args) + "\n")
if "--mcu=TEENSY32" not in args or "-w" not in args or not args or not os.path.isfile(args[-1]):
    print("stand-in loader: unexpected arguments", args)
    sys.exit(1)
blocks = set()
base = 0
for line in open(args[-1]):
    rec = bytes.fromhex(line.strip()[1:])
    if rec[3] == 4:
        base = (rec[4] << 24) | (rec[5] << 16)
    elif rec[3] == 0:
        blocks.add((base + ((rec[1] << 8) | rec[2])) // 1024)
print("Teensy Loader, Command Line, Version 2.2", flush=True)
print("Waiting for Teensy device...", flush=True)
print(" (hint: press the reset button)", flush=True)
time.sleep(0.3)
print("Found HalfKay Bootloader", flush=True)
sys.stdout.write("Programming")
for _ in sorted(blocks):
    sys.stdout.write(".")
    sys.stdout.flush()
    time.sleep(0.002)
print("\nBooting", flush=True)
state = os.environ["RWP_STANDIN_STATE"]
try:
    os.kill(int(open(state).read()), signal.SIGTERM)
except (OSError, ValueError):
    pass
board = subprocess.Popen([os.environ["RWP_STANDIN_SIL"], "--quiet"], stdout=subprocess.PIPE, text=True,
                         start_new_session=True)
pts = board.stdout.readline().split("serial:", 1)[1].strip()
port = os.environ["RWP_STANDIN_PORT"]
os.symlink(pts, port + ".new")
os.replace(port + ".new", port)
with open(state, "w") as f:
    f.write(str(board.pid))
