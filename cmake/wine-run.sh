#!/bin/sh
# The cross-compiling emulator of the preset windows: runs a Windows test program under wine64,
# quietly (WINEDEBUG=-all), in a prefix of the build tree's own (created on first use), so a
# test run never touches the user's ~/.wine.
: "${WINEPREFIX:=${RWP_WINEPREFIX:-$(dirname "$0")/../build-windows/wineprefix}}"
export WINEPREFIX
export WINEDEBUG=-all
for w in /usr/lib/wine/wine64 /usr/bin/wine64 /usr/bin/wine; do
    if [ -x "$w" ]; then exec "$w" "$@"; fi
done
echo "wine-run.sh: wine64 is not installed (Debian package wine64)" >&2
exit 127
