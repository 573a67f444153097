#!/usr/bin/env bash
# Takes the README / docs screenshots of rwpbench under Xvfb (no display needed) into
# docs/screenshots/. Each shot is the real main window on the offline demo, grabbed by
# rwpbench itself (--screenshot) after the given number of seconds, in English and in
# Brazilian Portuguese (--lang), at 1280x720 and at 1920x1080: LQR only, both CBF modes, the
# phase portrait, a fault, the start page (disconnected) and the guide.
#   tools/screenshots.sh [BUILD_DIR]      (default: build)
# Names: VIEW.png (English, 1280x720), VIEW-1080p.png, VIEW-pt_BR.png, VIEW-1080p-pt_BR.png.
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

# Without arguments: the start page (ports found + offline demo). It never connects, and
# --screenshot waits for a connection, so the X screen (of the window's size) is grabbed
# instead (ImageMagick import).
welcome() { # size file args...
    local size=$1 file=$2 try
    shift 2
    for try in 1 2 3; do # a slow start (busy machine) leaves a black screen: try again
        xvfb-run -a -s "-screen 0 ${size}x24 -dpi 96" bash -c "
            '$APP' --no-settings --size $size $* & pid=\$!
            sleep $((3 + 2 * try))
            import -window root '$OUT/$file'
            kill \$pid"
        if [ "$(convert "$OUT/$file" -format '%[fx:standard_deviation>0.01]' info:)" = 1 ]; then
            echo "screenshot: $OUT/$file saved"
            return
        fi
    done
    echo "failed: $file (blank screen)" >&2
    exit 1
}

# The pulses of the paper's reference hit at 2, 4, 6, 8 s: grab just before the window scrolls.
for lang in en pt_BR; do
    lsfx=""
    [ "$lang" = pt_BR ] && lsfx="-pt_BR"
    for size in 1280x720 1920x1080; do
        sfx=""
        [ "$size" = 1920x1080 ] && sfx="-1080p"
        s="$sfx$lsfx"
        shot "$size" "mode-lqr-only$s.png" 9.5 --lang "$lang" --demo --mode lqr
        shot "$size" "mode-continuous-cbf$s.png" 9.5 --lang "$lang" --demo --mode ccbf
        shot "$size" "mode-discrete-cbf$s.png" 9.5 --lang "$lang" --demo --mode dcbf
        shot "$size" "phase-portrait$s.png" 9.5 --lang "$lang" --demo --tab phase
        # A fault, honestly: the supervisor's wheel-speed limit lowered to 10 rad/s (its table
        # minimum) through the field, as a user would; the first pulse at 2 s spins the wheel past
        # it and the board latches wheel_overspeed and stops the motor.
        shot "$size" "fault-overspeed$s.png" 4 --lang "$lang" --demo --mode lqr --set wheel_overspeed=10
        welcome "$size" "welcome$s.png" --lang "$lang"
    done
    shot 1280x720 "guide$lsfx.png" 2 --lang "$lang" --demo --guide
done
# English only: the same window in degrees, the other phase portraits, the README's first view
shot 1280x720 main-demo.png 9.5 --lang en --demo
shot 1280x720 mode-continuous-cbf-deg.png 9.5 --lang en --demo --mode ccbf --units deg
shot 1280x720 phase-portrait-lqr-only.png 9.5 --lang en --demo --mode lqr --tab phase
shot 1280x720 phase-portrait-discrete.png 9.5 --lang en --demo --mode dcbf --tab phase
# high DPI: the same 1280x720 logical window at 150 % (1920x1080 pixels)
QT_SCALE_FACTOR=1.5 shot 1280x720 hidpi-150.png 9.5 --lang en --demo
ls -la "$OUT"
