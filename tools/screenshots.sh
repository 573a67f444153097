#!/usr/bin/env bash
# Takes the README / docs screenshots of rwpbench under Xvfb (no display needed) into
# docs/screenshots/. Each shot is the real main window at 1280x720 on the offline demo,
# grabbed by rwpbench itself (--screenshot) after the given number of seconds.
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

shot() { # file seconds args...
    local file=$1 after=$2
    shift 2
    xvfb-run -a -s "-screen 0 2200x1400x24 -dpi 96" \
        "$APP" --no-settings --size 1280x720 --screenshot "$OUT/$file" --screenshot-after "$after" "$@" \
        | grep '^screenshot:' || { echo "failed: $file" >&2; exit 1; }
}

# The pulses of the paper's reference hit at 2, 4, 6, 8 s: grab just before the window scrolls.
shot main-demo.png 9.5 --demo
shot mode-lqr-only.png 9.5 --demo --mode lqr
shot mode-continuous-cbf.png 9.5 --demo --mode ccbf
shot mode-discrete-cbf.png 9.5 --demo --mode dcbf
shot mode-continuous-cbf-deg.png 9.5 --demo --mode ccbf --units deg
shot phase-portrait.png 9.5 --demo --tab phase
shot phase-portrait-lqr-only.png 9.5 --demo --mode lqr --tab phase
# high DPI: the same 1280x720 logical window at 150 % (1920x1080 pixels)
QT_SCALE_FACTOR=1.5 shot hidpi-150.png 9.5 --demo

# Without arguments: the start page (ports found + offline demo). It never connects, and
# --screenshot waits for a connection, so the X screen is grabbed instead (ImageMagick import).
xvfb-run -a -s "-screen 0 1280x720x24 -dpi 96" bash -c "
    '$APP' --no-settings --size 1280x720 & pid=\$!
    sleep 4
    import -window root '$OUT/welcome.png'
    kill \$pid" && echo "screenshot: $OUT/welcome.png saved"
ls -la "$OUT"
