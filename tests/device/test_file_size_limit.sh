#!/bin/bash
# A recording and a report that hit a file-size limit (ulimit -f): the program is not killed by
# SIGXFSZ, says "File too large" in words, exits non-zero promptly, and the recording keeps every
# row written before the limit (readable by pandas).
# usage: test_file_size_limit.sh RECORD_TOOL REPORT_TOOL
set -u
record_tool=$1
report_tool=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; for f in "$dir"/*.txt; do echo "--- $f"; cat "$f"; done; exit 1; }

# 1. recording: 64 KiB limit (bash counts ulimit -f in 1024-byte blocks), 1 kHz demo for 20 s
start=$(date +%s)
( ulimit -f 64; exec timeout 30 "$record_tool" "$dir/rec.csv" --seconds 20 --ideal \
    >"$dir/rec_out.txt" 2>"$dir/rec_err.txt" )
rc=$?
elapsed=$(( $(date +%s) - start ))
[ "$rc" -eq 3 ] || fail "record_tool exit status $rc, expected 3 (124 = hung, 153 = killed by SIGXFSZ)"
[ "$elapsed" -lt 15 ] || fail "the write error took ${elapsed} s to end the recording"
grep -q "File too large" "$dir/rec_err.txt" || fail "no 'File too large' in the error"
grep -q "WRITE ERROR" "$dir/rec_out.txt" || fail "the run summary does not state the write error"
[ -f "$dir/rec.csv" ] || fail "the rows written before the limit are not in rec.csv"
size=$(stat -c %s "$dir/rec.csv")
[ "$size" -le 65536 ] || fail "rec.csv is $size bytes, more than the 65536-byte limit"
# the summary describes the file as it is on disk: what pandas reads from it (issue 24)
check_summary() { # FILE OUT_TXT
    /usr/bin/python3 - "$1" "$2" <<'PY'
import re, sys, pandas as pd
path, out = sys.argv[1], sys.argv[2]
raw = open(path, "rb").read()
assert raw.endswith(b"\n"), "the file ends inside a line: %r" % raw[-40:]
m = re.search(r"counts: samples=(\d+) first_t=(\S+) last_t=(\S+) gap_rows=(\d+)", open(out).read())
assert m, "no counts line in the tool's output"
samples, first, last, gaps = int(m[1]), float(m[2]), float(m[3]), int(m[4])
d = pd.read_csv(path, comment="#")
data = d[d.alpha_rad.notna()]
assert len(data) == samples, "summary: %d samples, the file: %d" % (samples, len(data))
assert len(d) - len(data) == gaps, "summary: %d gap rows, the file: %d" % (gaps, len(d) - len(data))
if samples:
    # the file holds the shortest round-trip text of each time; pandas' default (fast) float
    # parser may land one unit in the last place away from it, so 1 ns is equality here
    assert abs(data.t_s.iloc[0] - first) < 1e-9 and abs(data.t_s.iloc[-1] - last) < 1e-9, (first, last, data.t_s.iloc[0], data.t_s.iloc[-1])
assert data.iloc[:, :10].notna().all().all(), "a complete row has an empty field"
assert d.t_s.is_monotonic_increasing
print("rows kept:", len(data), "t =", first, "..", last, "= the summary")
PY
}
check_summary "$dir/rec.csv" "$dir/rec_out.txt" >"$dir/check1.txt" 2>&1 || fail "file-size limit: $(cat "$dir/check1.txt")"
cp "$dir/rec.csv" "$dir/rec.csv.ok"

# 1b. a full disk (a 256 KiB tmpfs; needs the right to mount, else skipped): the same
full="$dir/full"
mkdir -p "$full"
if mount -t tmpfs -o size=256k tmpfs "$full" 2>/dev/null; then
    trap 'umount "$full" 2>/dev/null; rm -rf "$dir"' EXIT
    timeout 30 "$record_tool" "$full/rec.csv" --seconds 20 --ideal >"$dir/full_out.txt" 2>"$dir/full_err.txt"
    rc=$?
    [ "$rc" -eq 3 ] || fail "full disk: record_tool exit status $rc, expected 3"
    grep -q "No space left on device" "$dir/full_err.txt" || fail "full disk: no 'No space left on device' in the error"
    check_summary "$full/rec.csv" "$dir/full_out.txt" >"$dir/check2.txt" 2>&1 || fail "full disk: $(cat "$dir/check2.txt")"
    full_note="; full disk: $(cat "$dir/check2.txt")"
    umount "$full"
else
    full_note="; full disk: skipped (cannot mount a tmpfs here)"
fi

# 2. report: a 16 KiB limit is hit by the HTML (inline SVG figures)
mv "$dir/rec.csv.ok" "$dir/rec_ok.csv"
( ulimit -f 16; export QT_QPA_PLATFORM=offscreen; exec timeout 60 "$report_tool" "$dir" "Group 1" "$dir/rec_ok.csv" \
    >"$dir/rep_out.txt" 2>"$dir/rep_err.txt" )
rc=$?
[ "$rc" -eq 3 ] || fail "report_tool exit status $rc, expected 3"
grep -q "File too large" "$dir/rep_err.txt" || fail "no 'File too large' in the report error"
[ ! -e "$dir/report.html" ] || fail "a half-written report.html was left"
[ ! -e "$dir/report.html.part" ] || fail "report.html.part was left"
# and without a limit the same report is written
QT_QPA_PLATFORM=offscreen timeout 60 "$report_tool" "$dir" "Group 1" "$dir/rec_ok.csv" \
    >"$dir/rep_out.txt" 2>"$dir/rep_err.txt" || fail "report_tool failed without a limit"
[ -s "$dir/report.html" ] && [ -s "$dir/report.pdf" ] || fail "report files missing"
echo "ok: recording stopped at the limit after ${elapsed} s: $(cat "$dir/check1.txt")${full_note}; report refused in words"
