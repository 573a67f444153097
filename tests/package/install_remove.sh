#!/usr/bin/env bash
# Install the Debian package on this machine as a lab PC would (apt-get resolves its computed
# dependencies), start rwpbench --demo from the desktop entry's command line under Xvfb, run
# rwpsim from / and a scratch folder, then remove the package and check that every file it
# installed is gone. Needs root; ./rwp test runs it only as root (CI is).
#
# usage: tests/package/install_remove.sh dist/rwp-bench_<version>_<arch>.deb [screenshot.png]
set -euo pipefail
deb=$(readlink -f "$1")
shot_out=${2:-}
pkg=$(dpkg-deb -f "$deb" Package)
work=$(mktemp -d /tmp/rwp-install.XXXXXX)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }

if dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    echo "install_remove: $pkg is already installed here; not touching it" >&2
    exit 2
fi
# Files (not folders) the package installs, from its own listing.
dpkg-deb -c "$deb" | awk '$1 !~ /^d/ {sub(/^\./, "", $6); print $6}' >"$work/files"

DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "$deb" >"$work/apt.log" 2>&1 ||
    { cat "$work/apt.log"; bad "apt-get install $deb"; echo "install-remove: $passed passed, $failed failed"; exit 1; }
ok "apt-get install $(basename "$deb")"

absent=$(while read -r f; do [ -e "$f" ] || echo "$f"; done <"$work/files")
[ -z "$absent" ] && ok "all $(wc -l <"$work/files") files in place" || bad "not installed: $absent"

# The menu entry's command line (Exec= without its field codes), plus --demo.
exec_line=$(sed -n 's/^Exec=//p' /usr/share/applications/rwpbench.desktop | sed 's/ %[fFuU]//g')
cmd=$(command -v "${exec_line%% *}" || true)
if [ "$cmd" = /usr/bin/rwpbench ] &&
    (cd "$work" && HOME="$work" xvfb-run -a -s "-screen 0 1280x720x24" $exec_line --demo --no-settings \
        --screenshot "$work/menu.png" --screenshot-after 3 --size 1280x720) >"$work/gui.log" 2>&1 &&
    [ -s "$work/menu.png" ]; then
    ok "'$exec_line --demo' from the menu entry opens the window"
    [ -n "$shot_out" ] && cp "$work/menu.png" "$shot_out"
else
    bad "'$exec_line --demo': $(tail -3 "$work/gui.log" 2>/dev/null)"
fi
for d in / "$work"; do
    if (cd "$d" && rwpsim run --scenario paper-fig10 --json >/dev/null 2>"$work/sim.err"); then
        ok "rwpsim finds paper-fig10 from $d"
    else
        bad "rwpsim from $d: $(cat "$work/sim.err")"
    fi
done

dpkg -r "$pkg" >"$work/remove.log" 2>&1 || bad "dpkg -r $pkg: $(tail -3 "$work/remove.log")"
left=$(while read -r f; do [ -e "$f" ] && echo "$f"; done <"$work/files" || true)
[ -z "$left" ] && ok "dpkg -r removed every file it installed" || bad "left behind: $left"
[ ! -d /usr/share/rwp-bench ] && [ ! -d /usr/lib/rwp-bench ] && ok "its folders are gone too" ||
    bad "folders left: $(ls -d /usr/share/rwp-bench /usr/lib/rwp-bench 2>/dev/null)"

echo "install-remove: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
