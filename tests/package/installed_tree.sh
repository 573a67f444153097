#!/usr/bin/env bash
# The installed-tree test (docs/install.md): unpack the Debian package into a temporary root
# (dpkg-deb -x) and run the tools from there only, in an empty working directory, with none of
# the build's or the source tree's variables. A file the tools need that the package lacks fails
# a step; a file the package should ship (every shipped scenario, lab, guide page, translation,
# the firmware images, the desktop entry, the udev rule, a man page per tool) is also checked by
# name against the source tree. Then it removes the translation and the guide from a copy of the
# tree and checks that rwpbench notices (so the positive checks can fail).
#
# usage: tests/package/installed_tree.sh dist/rwp-bench_<version>_<arch>.deb
set -euo pipefail
deb=$(readlink -f "$1")
src=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d /tmp/rwp-installed.XXXXXX)
sil_pid=""
cleanup() {
    if [ -n "$sil_pid" ]; then kill "$sil_pid" 2>/dev/null || true; fi
    rm -rf "$work"
}
trap cleanup EXIT
root=$work/root
mkdir -p "$root" "$work/cwd"
dpkg-deb -x "$deb" "$root"
bin=$root/usr/bin
data=$root/usr/share/rwp-bench
passed=0
failed=0
ok() { echo "ok   $*"; passed=$((passed + 1)); }
bad() { echo "FAIL $*"; failed=$((failed + 1)); }
# the tools run with a clean environment: nothing points at the build or the source tree
clean_env=(env -i PATH=/usr/bin:/bin HOME="$work" QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-}"
    DISPLAY="${DISPLAY:-}" XAUTHORITY="${XAUTHORITY:-}")
run() { (cd "$work/cwd" && exec "${clean_env[@]}" "$@"); }

# 1. Files the package must hold, named from the source tree.
expect=(usr/bin/rwpbench usr/bin/rwpsim usr/bin/rwpctl usr/bin/rwp-fw-sil
        usr/share/applications/rwpbench.desktop usr/share/icons/hicolor/256x256/apps/rwpbench.png
        usr/lib/udev/rules.d/60-rwp-bench-teensy.rules usr/share/doc/rwp-bench/copyright
        usr/share/doc/rwp-bench/changelog.gz usr/share/rwp-bench/firmware/rwp-fw-teensy31.hex
        usr/share/rwp-bench/translations/rwpbench_pt_BR.qm)
if [ -e "$root/usr/bin/rwp-fw-qemu" ]; then expect+=(usr/lib/rwp-bench/rwp-fw-qemu.elf); fi
for f in "$src"/resources/scenarios/*.json; do expect+=("usr/share/rwp-bench/scenarios/$(basename "$f")"); done
for f in "$src"/resources/labs/*.json; do expect+=("usr/share/rwp-bench/labs/$(basename "$f")"); done
for f in "$src"/resources/help/*.html; do expect+=("usr/share/rwp-bench/help/$(basename "$f")"); done
for f in "$src"/resources/translations/*.ts; do
    n=$(basename "$f" .ts); expect+=("usr/share/rwp-bench/translations/$n.qm")
done
for t in "$root"/usr/bin/*; do expect+=("usr/share/man/man1/$(basename "$t").1.gz"); done
missing=0
for f in "${expect[@]}"; do
    if [ ! -e "$root/$f" ]; then bad "package lacks $f"; missing=1; fi
done
[ $missing -eq 0 ] && ok "package holds the ${#expect[@]} files named from the source tree"

# 2. rwpsim finds its scenarios from the package, from an unrelated working directory.
if out=$(run "$bin/rwpsim" run --scenario paper-fig6 --json 2>"$work/rwpsim.err") &&
    python3 -c 'import json,sys; d=json.loads(sys.argv[1]); assert d["scenario"]=="paper-fig6" and d["max_abs_alpha"]>0' "$out"; then
    ok "rwpsim run --scenario paper-fig6 --json"
else
    bad "rwpsim run --scenario paper-fig6 --json: $(cat "$work/rwpsim.err")"
fi

# 3. rwpctl on the in-process demo board.
if run "$bin/rwpctl" --demo info >"$work/info.out" 2>&1; then
    ok "rwpctl --demo info"
else
    bad "rwpctl --demo info: $(cat "$work/info.out")"
fi

# 4. A shipped lab, run from the package's labs folder, its scenario found by name.
lab=$data/labs/lab1-lqr.json
if run "$bin/rwpctl" --demo --speed 20 experiment "$lab" --out "$work/lab1" >"$work/lab.out" 2>&1 &&
    [ -s "$work/lab1/report.html" ] && [ -s "$work/lab1/lqr-pulses.csv" ]; then
    ok "rwpctl --demo experiment labs/lab1-lqr.json (report and recording written)"
else
    bad "rwpctl --demo experiment lab1-lqr: $(tail -5 "$work/lab.out")"
fi

# 5. rwp-fw-sil from the package, and rwpctl --port against it.
# not through run(): a backgrounded function is a subshell of its own, and $! would be that
# subshell, not the program (kill would leave rwp-fw-sil running); this subshell execs it
(cd "$work/cwd" && exec "${clean_env[@]}" "$bin/rwp-fw-sil" --quiet) >"$work/sil.out" 2>"$work/sil.err" &
sil_pid=$!
port=""
for _ in $(seq 1 100); do
    port=$(sed -n 's/^serial: //p' "$work/sil.out" | head -1)
    [ -n "$port" ] && break
    sleep 0.05
done
if [ -n "$port" ] && run "$bin/rwpctl" --port "$port" info >"$work/port.out" 2>&1; then
    ok "rwp-fw-sil + rwpctl --port $port info"
else
    bad "rwp-fw-sil + rwpctl --port: $(cat "$work/sil.err" "$work/port.out" 2>/dev/null | tail -5)"
fi
kill "$sil_pid" 2>/dev/null || true
wait "$sil_pid" 2>/dev/null || true
sil_pid=""

# 6. The window in Portuguese with the guide open, under Xvfb: the translation and the guide
#    load from the package (rwpbench says on stderr when either is missing: checked in 7).
shot() { # root outfile
    # xvfb-run sets DISPLAY and XAUTHORITY; everything else is cleared
    xvfb-run -a -s "-screen 0 1280x720x24" sh -c 'cd "$3" && exec env -i PATH=/usr/bin:/bin HOME="$4" \
        DISPLAY="$DISPLAY" XAUTHORITY="$XAUTHORITY" "$1/usr/bin/rwpbench" --demo --lang pt_BR \
        --no-settings --guide --screenshot "$2" --screenshot-after 2 --size 1280x720' sh "$1" "$2" "$work/cwd" "$work"
}
if shot "$root" "$work/pt_BR.png" 2>"$work/gui.err" && [ -s "$work/pt_BR.png" ] &&
    ! grep -q "no translation\|guide is not installed" "$work/gui.err"; then
    ok "rwpbench --demo --lang pt_BR --guide --screenshot (translation and guide from the package)"
    if [ -n "${RWP_INSTALLED_SCREENSHOT:-}" ]; then cp "$work/pt_BR.png" "$RWP_INSTALLED_SCREENSHOT"; fi
else
    bad "rwpbench --demo --lang pt_BR --screenshot: $(tail -5 "$work/gui.err")"
fi

# 7. The same tree without its translation and guide: rwpbench must notice (so 6 can fail).
cp -a "$root" "$work/broken"
rm -f "$work/broken/usr/share/rwp-bench/translations/"*.qm "$work/broken/usr/share/rwp-bench/help/"*.html
if shot "$work/broken" "$work/broken.png" 2>"$work/broken.err"; then :; fi
if grep -q "no translation" "$work/broken.err" && grep -q "guide is not installed" "$work/broken.err"; then
    ok "without its translation and guide the unpacked tree is noticed"
else
    bad "a tree without translation and guide went unnoticed: $(tail -5 "$work/broken.err")"
fi

echo "installed-tree: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
