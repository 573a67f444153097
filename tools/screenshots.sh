#!/usr/bin/env bash
# Takes the README / docs screenshots of rwpbench under Xvfb (no display needed) into
# docs/screenshots/. Each shot is the real main window on the offline demo, grabbed by
# rwpbench itself (--screenshot) after the given number of seconds, at 1280x720 and at
# 1920x1080: LQR only, both CBF modes, degrees, the phase portrait, the guide, and the start
# page (disconnected).
#   tools/screenshots.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD=${1:-build}
APP="$BUILD/bin/rwpbench"
OUT=docs/screenshots
[ -x "$APP" ] || { echo "no $APP: build the rwpbench target first" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "xvfb-run missing (Debian package xvfb)" >&2; exit 1; }
mkdir -p "$OUT"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
export XDG_CONFIG_HOME="$TMP" XDG_RUNTIME_DIR="$TMP" RWP_NO_DIALOGS=1

shot() { # size file seconds args...
    local size=$1 file=$2 after=$3
    shift 3
    xvfb-run -a -s "-screen 0 2200x1400x24 -dpi 96" \
        "$APP" --no-settings --size "$size" --screenshot "$OUT/$file" --screenshot-after "$after" "$@" \
        | grep '^screenshot:' || { echo "failed: $file" >&2; exit 1; }
}

# The pulses of the paper's reference hit at 2, 4, 6, 8 s: grab just before the window scrolls.
for size in 1280x720 1920x1080; do
    sfx=""
    [ "$size" = 1920x1080 ] && sfx="-1080p"
    shot "$size" "main-demo$sfx.png" 9.5 --demo
    shot "$size" "mode-lqr-only$sfx.png" 9.5 --demo --mode lqr
    shot "$size" "mode-continuous-cbf$sfx.png" 9.5 --demo --mode ccbf
    shot "$size" "mode-discrete-cbf$sfx.png" 9.5 --demo --mode dcbf
    shot "$size" "mode-continuous-cbf-deg$sfx.png" 9.5 --demo --mode ccbf --units deg
    shot "$size" "phase-portrait$sfx.png" 9.5 --demo --tab phase
    shot "$size" "phase-portrait-lqr-only$sfx.png" 9.5 --demo --mode lqr --tab phase
    shot "$size" "phase-portrait-discrete$sfx.png" 9.5 --demo --mode dcbf --tab phase
done
shot 1280x720 guide.png 2 --demo --guide
# high DPI: the same 1280x720 logical window at 150 % (1920x1080 pixels)
QT_SCALE_FACTOR=1.5 shot 1280x720 hidpi-150.png 9.5 --demo

# Without arguments: the start page (ports found + offline demo). It never connects, and
# --screenshot waits for a connection, so the X screen is grabbed instead (ImageMagick import).
xvfb-run -a -s "-screen 0 1280x720x24 -dpi 96" bash -c "
    '$APP' --no-settings --size 1280x720 & pid=\$!
    sleep 4
    import -window root '$OUT/welcome.png'
    kill \$pid" && echo "screenshot: $OUT/welcome.png saved"
ls -la "$OUT"
