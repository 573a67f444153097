#!/usr/bin/env bash
# Screenshots of rwpbench driving the firmware on the software-in-the-loop board (rwp-fw-sil,
# its default realistic plant: 2048 / 237.6 counts per rev, 0.13 duty dead zone), under Xvfb,
# into docs/screenshots/sil-*.png. For each mode the window loads the paper's preset of that
# mode (Control > Load preset: the default parameters plus the paper's pulse reference and a
# 0.5 s CBF start delay), applies it (Ctrl+Return) and arms (Ctrl+Shift+A), as a student would;
# the keys are typed with xdotool. Each mode twice: the firmware's default estimator (Kalman
# filter + robust barrier) and the paper's backward Euler (the SIL boots on a saved parameter
# record with estimator = 0: rwp-fw-sil --storage FILE --save-param estimator=0).
#   tools/screenshots-sil.sh [BUILD_DIR]      (default: build; needs rwpbench and rwp-fw-sil)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
APP="$BUILD/bin/rwpbench"
SIL="$BUILD/bin/rwp-fw-sil"
OUT=docs/screenshots
for b in "$APP" "$SIL"; do
    [ -x "$b" ] || { echo "no $b: build the rwpbench and rwp-fw-sil targets first" >&2; exit 1; }
done
for t in xvfb-run xdotool; do
    command -v "$t" >/dev/null || { echo "$t missing (Debian packages xvfb, xdotool)" >&2; exit 1; }
done
mkdir -p "$OUT"
TMP=$(mktemp -d)
SILPID=""
cleanup() {
    if [ -n "$SILPID" ]; then kill "$SILPID" 2>/dev/null || true; fi
    rm -rf "$TMP"
}
trap cleanup EXIT
export XDG_CONFIG_HOME="$TMP" XDG_RUNTIME_DIR="$TMP" RWP_NO_DIALOGS=1

# Runs inside the X server: start rwpbench on the PTY, load + apply the preset, arm, wait for
# the screenshot. Timeline (s after start): ~1 connected, 3 preset applied (reference t = 0),
# 4 armed (the board wants 0.5 s of a healthy link), pulses at 5, 7, 9, 11, shot at 15 with a
# 14 s plot window.
cat > "$TMP/drive.sh" <<'EOF'
set -euo pipefail
app=$1 pty=$2 file=$3 downs=$4 tab=$5
"$app" --no-settings --size 1280x720 --window 14 --tab "$tab" --port "$pty" \
    --screenshot "$file" --screenshot-after 14 & pid=$!
win=""
for _ in $(seq 100); do
    win=$(xdotool search --onlyvisible --pid "$pid" 2>/dev/null | head -1 || true)
    [ -n "$win" ] && break
    sleep 0.1
done
[ -n "$win" ] || { echo "no rwpbench window" >&2; kill "$pid"; exit 1; }
sleep 2
xdotool windowfocus --sync "$win"
# Control menu, Up wraps to its last entry "Load preset", Right opens it at paper-fig5
xdotool key --delay 150 alt+c Up Right
for _ in $(seq "$downs"); do xdotool key --delay 150 Down; done
xdotool key --delay 300 Return ctrl+Return
sleep 1
xdotool key ctrl+shift+a
wait "$pid"
EOF

shot() { # file preset-downs estimator tab
    local file=$1 downs=$2 est=$3 tab=$4
    local args=(--quiet)
    if [ "$est" = backward_euler ]; then
        rm -f "$TMP/store"
        args+=(--storage "$TMP/store" --save-param estimator=0)
    fi
    : > "$TMP/sil.out"
    "$SIL" "${args[@]}" > "$TMP/sil.out" &
    SILPID=$!
    local pty=""
    for _ in $(seq 100); do
        pty=$(sed -n 's/^serial: //p' "$TMP/sil.out")
        [ -n "$pty" ] && break
        sleep 0.05
    done
    [ -n "$pty" ] || { echo "rwp-fw-sil printed no serial line" >&2; exit 1; }
    xvfb-run -a -s "-screen 0 1400x900x24 -dpi 96" bash "$TMP/drive.sh" "$APP" "$pty" \
        "$OUT/$file" "$downs" "$tab" | grep '^screenshot:' || { echo "failed: $file" >&2; exit 1; }
    kill "$SILPID" 2>/dev/null || true
    wait "$SILPID" 2>/dev/null || true
    SILPID=""
}

# Control > Load preset order: paper-fig5 (LQR only), paper-fig6 (continuous CBF),
# paper-fig9, paper-fig10 (discrete CBF).
for est in ${RWP_SIL_ESTIMATORS:-kalman backward_euler}; do
    sfx=""
    [ "$est" = backward_euler ] && sfx="-backward-euler"
    shot "sil-lqr-only$sfx.png" 0 "$est" signals
    shot "sil-continuous-cbf$sfx.png" 1 "$est" signals
    shot "sil-discrete-cbf$sfx.png" 3 "$est" signals
done
# the phase portrait: the Kalman estimate (trajectory) over the measurement (grey dots: encoder
# angle against its backward-Euler difference); with backward Euler the two are the same
shot "sil-continuous-cbf-phase.png" 1 kalman phase
shot "sil-lqr-only-phase-backward-euler.png" 0 backward_euler phase
ls -la "$OUT"/sil-*.png
