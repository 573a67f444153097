#!/usr/bin/env python3
"""The rwpbench translations (resources/translations/*.ts; docs/gui.md "Translating").

  tools/translations.py update [--lupdate PATH]   refresh the .ts files from the sources
  tools/translations.py check  [--lupdate PATH]   exit 1 if a .ts is out of date with the
        sources (lupdate into a temporary copy finds a string the .ts lacks, or the .ts keeps
        one the sources no longer have) or holds an unfinished / empty translation

The sources are every .cpp/.hpp under ui/ and app/rwpbench/, and device/links/texts.cpp and
device/lab/experiment.cpp (the device layer's words shown in the window). Line numbers are not stored, so moving code does not make
the .ts out of date; only a changed, added or removed string does.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCES = ["ui", "app/rwpbench", "device/links/texts.cpp", "device/lab/experiment.cpp"]
TS_DIR = os.path.join(ROOT, "resources", "translations")


def ts_files():
    return sorted(os.path.join(TS_DIR, f) for f in os.listdir(TS_DIR) if f.endswith(".ts"))


def run_lupdate(lupdate, ts):
    cmd = [lupdate, "-locations", "none", "-no-obsolete", "-extensions", "cpp,hpp", "-I", ROOT,
           *[os.path.join(ROOT, s) for s in SOURCES], "-ts", ts]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stdout + r.stderr)
        raise SystemExit("lupdate failed: " + " ".join(cmd))
    return r.stdout + r.stderr


def messages(ts):
    """{(context, source, comment): (translation element, numerus)} of a .ts file."""
    out = {}
    for ctx in ET.parse(ts).getroot().iter("context"):
        name = ctx.findtext("name")
        for m in ctx.iter("message"):
            key = (name, m.findtext("source"), m.findtext("comment") or "")
            out[key] = (m.find("translation"), m.get("numerus") == "yes")
    return out


def problems_in(ts):
    bad = []
    for (ctx, src, _), (tr, numerus) in sorted(messages(ts).items()):
        kind = tr.get("type") if tr is not None else "missing"
        texts = [n.text for n in tr.iter("numerusform")] if numerus else [tr.text]
        if kind in ("unfinished", "vanished", "obsolete", "missing") or not all(t and t.strip() for t in texts):
            bad.append(f"{os.path.basename(ts)}: {kind or 'empty'}: [{ctx}] {src!r}")
    return bad


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("action", choices=["check", "update"])
    ap.add_argument("--lupdate", default=shutil.which("lupdate", path="/usr/lib/qt6/bin") or "lupdate")
    a = ap.parse_args()
    if a.action == "update":
        for ts in ts_files():
            print(run_lupdate(a.lupdate, ts).strip())
        return 0
    failures = []
    for ts in ts_files():
        with tempfile.TemporaryDirectory() as tmp:
            copy = os.path.join(tmp, os.path.basename(ts))
            shutil.copy(ts, copy)
            run_lupdate(a.lupdate, copy)
            # -no-obsolete drops strings the sources lost; new ones come in unfinished
            have, want = set(messages(ts)), set(messages(copy))
            for k in sorted(want - have):
                failures.append(f"{os.path.basename(ts)}: not in the .ts (run tools/translations.py update, then translate): [{k[0]}] {k[1]!r}")
            for k in sorted(have - want):
                failures.append(f"{os.path.basename(ts)}: no longer in the sources (run tools/translations.py update): [{k[0]}] {k[1]!r}")
        failures += problems_in(ts)
        print(f"{os.path.basename(ts)}: {len(messages(ts))} strings")
    for f in failures:
        print("FAIL", f)
    print(f"{len(failures)} problem(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
