#!/usr/bin/python3
"""A recording says what the link lost: rwp-fw-sil behind a relay that flips one bit in ~1 % of
the bytes towards the host. The relay counts the frames it damaged; the recording's '# gap ...
reason=link' lines and its '# frames' footer must agree with that count (approximately: one
damaged byte kills one frame; a damaged delimiter can kill two, a byte turned into 0x00 can
split one frame into two rejected pieces).

usage: test_corrupting_relay.py RWP_FW_SIL RECORD_TOOL"""
import os
import random
import re
import select
import subprocess
import sys
import tempfile
import threading
import time
import tty

import pandas as pd

SIL, RECORD_TOOL = sys.argv[1], sys.argv[2]
RATE = 0.01
SECONDS = 6


class Relay:
    """Bytes SIL -> host pass through a bit flipper; host -> SIL unchanged."""

    def __init__(self, sil_path):
        self.sil = os.open(sil_path, os.O_RDWR | os.O_NOCTTY)
        tty.setraw(self.sil)
        self.master, slave = os.openpty()
        tty.setraw(slave)
        self.host_path = os.ttyname(slave)
        self.slave = slave  # kept open so the PTY exists before the host opens it
        self.corrupting = False
        self.stop = False
        self.damaged_bytes = 0
        self.damaged_frames = 0
        self.frames = 0
        self.bad_pieces = 0  # frames as the host sees them (split at 0x00) with a damaged byte
        self.rng = random.Random(12)
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def run(self):
        frame_damaged = False
        piece_damaged = False
        piece_len = 0
        while not self.stop:
            r, _, _ = select.select([self.sil, self.master], [], [], 0.05)
            for fd in r:
                try:
                    data = os.read(fd, 4096)
                except OSError:
                    continue
                if fd == self.master:
                    os.write(self.sil, data)
                    continue
                out = bytearray(data)
                for i, b in enumerate(data):
                    if self.corrupting and self.rng.random() < RATE:
                        out[i] = b ^ (1 << self.rng.randrange(8))
                        self.damaged_bytes += 1
                        frame_damaged = True
                        piece_damaged = True
                    if out[i] == 0:  # the host's decoder ends a frame here
                        if piece_damaged and piece_len > 0 and self.corrupting:
                            self.bad_pieces += 1
                        # a 0x00 made by a flip starts a piece that is a frame's tail: bad too
                        piece_damaged = b != 0
                        piece_len = 0
                    else:
                        piece_len += 1
                    if b == 0:  # end of a frame in the original stream
                        if self.corrupting:
                            self.frames += 1
                            if frame_damaged:
                                self.damaged_frames += 1
                        frame_damaged = False
                try:
                    os.write(self.master, bytes(out))
                except OSError:
                    pass


def main():
    sil = subprocess.Popen([SIL, "--ideal", "--quiet"], stdout=subprocess.PIPE, text=True)
    try:
        line = sil.stdout.readline().strip()
        assert line.startswith("serial: "), line
        relay = Relay(line[len("serial: "):])
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "relay.csv")
            rec = subprocess.Popen([RECORD_TOOL, path, "--port", relay.host_path,
                                    "--seconds", str(SECONDS)],
                                   stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
            first = rec.stdout.readline()
            assert first.startswith("recording"), first + rec.stderr.read()
            relay.corrupting = True  # the link is up and recording: damage from now on
            out, err = rec.communicate(timeout=SECONDS + 30)
            relay.corrupting = False
            relay.stop = True
            print(out.strip())
            assert rec.returncode == 0, (rec.returncode, err)
            text = open(path).read()
            gaps = re.findall(r"^# gap t_s=(\S+) until_s=(\S+) lost=(\d+) reason=link$", text, re.M)
            # the handshake can be hit too: the link is then lost for a moment ('# link_lost',
            # an empty row; the footer says how long and the frames missing meanwhile)
            downs = re.findall(r"^# link_lost t_s=", text, re.M)
            foot = re.search(r"^# frames received=(\d+) lost=(\d+) rejected=(\d+) dropped=(\d+)"
                             r"(?: link_down=(\d+) link_down_s=\S+ missing=(\d+))? coverage=(\S+)$",
                             text, re.M)
            assert foot, "no '# frames' footer"
            received, lost, rejected, dropped = map(int, foot.groups()[:4])
            link_down = int(foot.group(5) or 0)
            missing = int(foot.group(6) or 0)
            coverage = float(foot.group(7))
            assert link_down == len(downs), "footer and link_lost lines disagree"
            lost_in_gaps = sum(int(g[2]) for g in gaps)
            df = pd.read_csv(path, comment="#")
            rows = int(df.alpha_rad.notna().sum())
            holes = int(df.alpha_rad.isna().sum())
            print(f"relay: {relay.frames} frames, damaged {relay.damaged_frames} frames "
                  f"({relay.damaged_bytes} bytes), {relay.bad_pieces} damaged frames as the host "
                  f"splits them")
            print(f"file: {rows} rows, {len(gaps)} link gaps ({holes} empty rows), lost "
                  f"{lost} (in gaps {lost_in_gaps}), rejected {rejected}, coverage {coverage}")
            assert relay.damaged_frames > 500, "the relay damaged too little to judge"
            assert lost == lost_in_gaps, "footer and gap lines disagree"
            assert holes == len(gaps) + len(downs), "one empty row per gap"
            assert dropped == 0
            assert received == rows
            # one frame lost per damaged frame, one rejected per damaged piece the host sees
            # (a byte turned into 0x00 splits a frame in two); the margin covers the frames
            # damaged while the recorder started and stopped
            assert abs(lost - relay.damaged_frames) <= 0.05 * relay.damaged_frames, \
                (lost, relay.damaged_frames)
            assert abs(rejected - relay.bad_pieces) <= 0.05 * relay.bad_pieces, \
                (rejected, relay.bad_pieces)
            assert abs(coverage - rows / (rows + lost + missing)) < 1e-5
            assert 0.3 < coverage < 0.8, coverage
            # every gap spans real time, in order, between two recorded samples
            for a, b, n in gaps:
                assert float(a) < float(b), (a, b)
            assert "the link lost" in out and "covers" in out
    finally:
        sil.kill()
        sil.wait()
    print("ok")


if __name__ == "__main__":
    main()
