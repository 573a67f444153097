#!/usr/bin/env bash
# Takes the lab-workflow screenshots (issue 12) into docs/screenshots/: the replay bar, the
# A/B cursors with their readout, the pulse metrics table, Compare, and the experiment dialog
# running and done. They come from the GUI test itself (tests/ui/test_lab_gui.cpp) under Xvfb,
# so every picture shows a state the test has checked.
#   tools/screenshots-lab.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
TEST="$BUILD/bin/test_lab_gui"
OUT=docs/screenshots
[ -x "$TEST" ] || { echo "no $TEST: build the test_lab_gui target first" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "xvfb-run missing (Debian package xvfb)" >&2; exit 1; }
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir -m 700 "$TMP/run"
XDG_CONFIG_HOME="$TMP" XDG_RUNTIME_DIR="$TMP/run" RWP_NO_DIALOGS=1 RWP_LAB_SCREENSHOTS="$OUT" \
    xvfb-run -a -s "-screen 0 1600x1000x24 -dpi 96" "$TEST" -platform xcb 2>&1 | grep -E '^(QINFO|PASS|FAIL|Totals)|screenshot:'
ls -la "$OUT"/lab-*.png
