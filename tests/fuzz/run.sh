#!/usr/bin/env bash
# Builds the libFuzzer targets of core/protocol with clang (ASan + UBSan) and runs each for a
# bounded time on a scratch copy of the committed seed corpus.
#
#   tests/fuzz/run.sh [SECONDS]        run every target SECONDS (default 60) each
#   tests/fuzz/run.sh --make-corpus    regenerate tests/fuzz/corpus/ (then commit it)
#
# Environment: CXX (default clang++-14, else clang++), FUZZ_OUT (build dir, default
# <repo>/build-fuzz), FUZZ_TARGETS (default "frame_decoder messages cobs").
# Exit status: non-zero if any target fails to build, crashes, leaks, times out or trips a
# sanitizer (libFuzzer exits non-zero and leaves crash-* / leak-* / timeout-* in FUZZ_OUT).
set -euo pipefail

ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
OUT="${FUZZ_OUT:-$ROOT/build-fuzz}"
TARGETS="${FUZZ_TARGETS:-frame_decoder messages cobs}"
if [[ -z "${CXX:-}" ]]; then
    if command -v clang++-14 >/dev/null; then CXX=clang++-14; else CXX=clang++; fi
fi
EIGEN_INC="${EIGEN_INC:-/usr/include/eigen3}"
COMMON=(-std=c++17 -g -O1 -fno-omit-frame-pointer -I"$ROOT" -isystem "$EIGEN_INC"
        -DRWP_REAL_TYPE=double -DRWP_VERSION_STRING=\"fuzz\" -Wall -Wextra)
SAN=(-fsanitize=address,undefined -fno-sanitize-recover=all)

mkdir -p "$OUT/obj"

if [[ "${1:-}" == "--make-corpus" ]]; then
    "$CXX" "${COMMON[@]}" -O0 "$ROOT/tests/fuzz/make_corpus.cpp" "$ROOT"/core/protocol/*.cpp \
        -o "$OUT/make_corpus"
    for t in frame_decoder messages cobs; do
        rm -rf "$ROOT/tests/fuzz/corpus/$t"
        mkdir -p "$ROOT/tests/fuzz/corpus/$t"
    done
    "$OUT/make_corpus" "$ROOT/tests/fuzz/corpus"
    exit 0
fi

SECONDS_PER_TARGET="${1:-60}"

# Library objects once, instrumented for coverage (fuzzer-no-link) and the sanitizers.
objs=()
for src in "$ROOT"/core/protocol/*.cpp; do
    obj="$OUT/obj/$(basename "$src" .cpp).o"
    "$CXX" "${COMMON[@]}" "${SAN[@]}" -fsanitize=fuzzer-no-link -c "$src" -o "$obj"
    objs+=("$obj")
done

status=0
summary=()
for t in $TARGETS; do
    exe="$OUT/fuzz_$t"
    "$CXX" "${COMMON[@]}" "${SAN[@]}" -fsanitize=fuzzer "$ROOT/tests/fuzz/fuzz_$t.cpp" \
        "${objs[@]}" -o "$exe"
    work="$OUT/corpus_$t"
    mkdir -p "$work"
    log="$OUT/fuzz_$t.log"
    echo "== fuzz_$t for ${SECONDS_PER_TARGET}s (log: $log)"
    set +e
    (cd "$OUT" && "$exe" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 "$work" "$ROOT/tests/fuzz/corpus/$t") >"$log" 2>&1
    rc=$?
    set -e
    execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
    cov="$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)"
    if [[ $rc -ne 0 ]]; then
        status=1
        echo "!! fuzz_$t FAILED (exit $rc); last lines of the log:"
        tail -40 "$log"
    fi
    summary+=("fuzz_$t: exit $rc, ${execs:-?} executions, ${cov:-cov: ?}, corpus $(ls "$work" | wc -l) + $(ls "$ROOT/tests/fuzz/corpus/$t" | wc -l) seeds")
done

echo "== summary"
printf '%s\n' "${summary[@]}"
exit $status
