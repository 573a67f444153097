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
[ "$size" -eq 65536 ] || fail "rec.csv is $size bytes, expected exactly the 65536-byte limit"
/usr/bin/python3 - "$dir/rec.csv" <<'PY' || fail "rec.csv does not read back"
import sys, pandas as pd
path = sys.argv[1]
text = open(path).read()
lines = text.split("\n")
complete = "\n".join(lines[:-1]) + "\n"   # the cut last line is dropped
open(path + ".ok", "w").write(complete)
d = pd.read_csv(path + ".ok", comment="#")
assert len(d) > 200, len(d)
assert d.iloc[:, :10].notna().all().all(), "a complete row has an empty field"
assert d.t_s.is_monotonic_increasing
print("rows kept:", len(d), "over", d.t_s.iloc[-1] - d.t_s.iloc[0], "s")
PY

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
echo "ok: recording stopped at the limit after ${elapsed} s with $(grep -c . "$dir/rec_ok.csv") lines kept; report refused in words"
