#!/usr/bin/env python3
"""rwpctl flash end to end, with a stand-in for teensy_loader_cli on PATH and rwp-fw-sil as the
board that comes back (docs/rwpctl.md "flash").

The stand-in (tests/common/stand_in_teensy_loader.py) behaves like the real loader as far as
rwpctl can see, then "boots the new firmware": a fresh rwp-fw-sil behind the port path rwpctl was
given. rwpctl must then reconnect there and compare the board's IDENTITY with the image's record.

Images: the real Teensy 3.2 image when the teensy31 preset built one (argv[3]), and images made
here: a good one carrying this build's identity (read from the demo board), one whose schema hash
differs (the board that comes back does not run it), and one bad image per refusal rule. A bad
image must be refused before the loader is ever started.

usage: test_rwpctl_flash.py RWPCTL RWP_FW_SIL [TEENSY_HEX]
"""
import json
import os
import subprocess
import sys
import tempfile
import time

RWPCTL, SIL = sys.argv[1], sys.argv[2]
REAL_HEX = sys.argv[3] if len(sys.argv) > 3 and os.path.isfile(sys.argv[3]) else None
failures = []
passed = 0


def check(cond, what):
    global passed
    if cond:
        passed += 1
        print("ok  ", what)
    else:
        failures.append(what)
        print("FAIL", what)


# --- Intel HEX images -------------------------------------------------------------------------
def ihex(mem):
    """mem: {address: byte}; 16-byte data records with extended linear address records."""
    lines, base = [], None
    addrs = sorted(mem)
    i = 0
    while i < len(addrs):
        a = addrs[i]
        if base != a >> 16:
            base = a >> 16
            rec = [2, 0, 0, 4, base >> 8, base & 0xFF]
            lines.append(rec)
        chunk = [a]
        while len(chunk) < 16 and i + len(chunk) < len(addrs) and addrs[i + len(chunk)] == a + len(chunk) \
                and (a + len(chunk)) >> 16 == base:
            chunk.append(a + len(chunk))
        lo = a & 0xFFFF
        lines.append([len(chunk), lo >> 8, lo & 0xFF, 0] + [mem[x] for x in chunk])
        i += len(chunk)
    lines.append([0, 0, 0, 1])
    out = []
    for r in lines:
        out.append(":" + "".join("%02X" % b for b in r) + "%02X" % ((-sum(r)) & 0xFF))
    return "\n".join(out) + "\n"


def le32(v):
    return [(v >> s) & 0xFF for s in (0, 8, 16, 24)]


def image(sp=0x20008000, fsec=0xDE, identity=None, target=1, extra=None):
    mem = {a: 0x00 for a in range(0, 0x600)}
    for k, b in enumerate(le32(sp) + le32(0x1BD)):
        mem[k] = b
    cfg = [0xFF] * 12 + [fsec, 0xF9, 0xFF, 0xFF]
    for k, b in enumerate(cfg):
        mem[0x400 + k] = b
    if identity is not None:
        major, minor, patch, proto, params, schema = identity
        rec = list(b"RWPBENCH-IMAGE\x00\x01") + [major, minor, patch, target] + \
            [proto & 0xFF, proto >> 8, params & 0xFF, params >> 8] + le32(schema) + [0, 0, 0, 0]
        for k, b in enumerate(rec):
            mem[0x2000 + k] = b
    for a, b in (extra or {}).items():
        mem[a] = b
    return ihex(mem)


def run(args, env=None, timeout=90):
    return subprocess.run([RWPCTL] + args, capture_output=True, text=True, timeout=timeout, env=env)


work = tempfile.mkdtemp(prefix="rwp-flash-")
info = run(["--demo", "--json", "info"])
fw = json.loads(info.stdout)["firmware"]
major, minor, patch = (int(x) for x in fw["version"].split("."))
ident = (major, minor, patch, int(fw["protocol_version"]), int(fw["param_count"]), int(fw["schema_hash"], 16))
print("this build's identity:", ident)

images = {}
def write(name, text):
    p = os.path.join(work, name)
    with open(p, "w") as f:
        f.write(text)
    images[name] = p
    return p

good = REAL_HEX or write("good.hex", image(identity=ident))
if REAL_HEX:
    write("synthetic-good.hex", image(identity=ident))
other = write("other-schema.hex", image(identity=ident[:5] + (ident[5] ^ 1,)))
g = image(identity=ident)
bad = {
    "not-hex.hex": ("this is a text file\n", "not an Intel HEX file"),
    "truncated.hex": ("\n".join(g.splitlines()[:-3]) + "\n", "truncated"),
    "checksum.hex": (g.replace(g.splitlines()[3], g.splitlines()[3][:-2] + ("00" if g.splitlines()[3][-2:] != "00" else "01")), "checksum"),
    "teensy-lc.hex": (image(sp=0x20001800, identity=ident), "Teensy LC"),
    "teensy40.hex": (image(identity=ident, extra={0x60000000 + k: 0xAA for k in range(32)}), "Teensy 4"),
    "avr.hex": (image(sp=0x940C940C, identity=ident), "not an ARM Cortex-M image"),
    "no-identity.hex": (image(identity=None), "not RWP Bench firmware"),
    "secured.hex": (image(fsec=0x00, identity=ident), "secure"),
    "other-target.hex": (image(identity=ident, target=2), "another target"),
}
for name, (text, _) in bad.items():
    write(name, text)

# --- the stand-in loader and the board --------------------------------------------------------
bindir = os.path.join(work, "bin")
os.makedirs(bindir)
port_link = os.path.join(work, "ttyACM0")
calls = os.path.join(work, "loader-calls")
state = os.path.join(work, "board.pid")
loader = os.path.join(bindir, "teensy_loader_cli")
os.symlink(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "common", "stand_in_teensy_loader.py"), loader)

boards = []
def start_board():
    p = subprocess.Popen([SIL, "--quiet"], stdout=subprocess.PIPE, text=True, start_new_session=True)
    pts = p.stdout.readline().split("serial:", 1)[1].strip()
    if os.path.lexists(port_link):
        os.remove(port_link)
    os.symlink(pts, port_link)
    with open(state, "w") as f:
        f.write(str(p.pid))
    boards.append(p)
    return p

env = dict(os.environ)
env["PATH"] = bindir + os.pathsep + env.get("PATH", "")
env.update(RWP_STANDIN_SIL=SIL, RWP_STANDIN_PORT=port_link, RWP_STANDIN_STATE=state, RWP_STANDIN_CALLS=calls)
env.pop("RWP_TEENSY_LOADER", None)

def loader_calls():
    return open(calls).read().count("\n") if os.path.exists(calls) else 0

try:
    start_board()
    # 1. Every bad image is refused with its reason, and the loader never runs.
    for name, (_, reason) in bad.items():
        before = loader_calls()
        r = run(["--port", port_link, "flash", images[name]], env=env)
        check(r.returncode == 5 and reason.lower() in r.stderr.lower() and loader_calls() == before,
              f"{name} refused (exit {r.returncode}): {r.stderr.strip()[:150]}")

    # 2. The good image: programmed, the board comes back, its identity matches.
    r = run(["--port", port_link, "--json", "flash", good], env=env)
    out = json.loads(r.stdout) if r.stdout.strip().startswith("{") else {}
    stages = [s["stage"] for s in out.get("stages", [])]
    check(r.returncode == 0 and out.get("ok") is True, f"good image flashed and verified (exit {r.returncode}): {out.get('message')}")
    check(stages[:2] == ["checking", "finding-loader"] and "programming" in stages and stages.index("programming") < stages.index("reconnecting") < stages.index("verifying"),
          f"stages in order: {stages}")
    check(loader_calls() >= 1, "the loader ran for the good image")
    # the port now leads to a different board process than before (the one the loader booted)
    check(int(open(state).read()) != boards[0].pid, "the board that answered is the one that came back")
    r = run(["--port", port_link, "flash", good], env=env)
    check(r.returncode == 0 and "programming: 100 %" in r.stderr and "flashed and verified" in r.stdout,
          "text mode shows progress to 100 % and the verdict")

    # 3. An image the board that comes back does not run: caught at verification.
    r = run(["--port", port_link, "flash", other], env=env)
    check(r.returncode == 3 and "does not run the image" in r.stderr and "schema" in r.stderr,
          f"identity mismatch after flashing caught (exit {r.returncode}): {r.stderr.strip()[:160]}")

    # 4. No loader installed: nothing written, and it says how to get one.
    env2 = dict(env)
    env2["PATH"] = "/usr/local/nonexistent"
    r = run(["--port", port_link, "flash", good], env=env2)
    check(r.returncode == 4 and "teensy-loader-cli" in r.stderr, f"missing loader explained (exit {r.returncode})")
finally:
    try:
        pid = int(open(state).read())
        os.kill(pid, 15)
    except Exception:
        pass
    for p in boards:
        if p.poll() is None:
            p.terminate()

print(f"rwpctl-flash: {passed} passed, {len(failures)} failed")
sys.exit(1 if failures else 0)
