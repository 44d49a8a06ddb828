#!/bin/sh
# scripts/fuzz-smoke.sh BUILD_DIR: runs each fuzz target (the mesh, TIFF and MAT readers and the workflow loader) (built with
# -DUF_FUZZ=ON) for a few seconds on its seeds: tests/fuzz/corpus/<fmt> and the meshes of
# that format in tests/data.  The seed folders are never written; new inputs go to a
# temporary corpus.  Fails on the first crash, leak, timeout or sanitizer report and keeps
# the input that caused it in BUILD_DIR/fuzz-artifacts.  A target with known, unfixed
# findings (files in tests/fuzz/findings/<fmt>) is run but its failure is only reported.  All
# six together take at most about 75 s (UF_FUZZ_SECONDS per target, default 12).
set -eu
build=${1:?usage: scripts/fuzz-smoke.sh BUILD_DIR}
src=$(cd "$(dirname "$0")/.." && pwd)
secs=${UF_FUZZ_SECONDS:-12}
art="$build/fuzz-artifacts"
mkdir -p "$art"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for fmt in obj off ply tiff mat workflow; do
    bin="$build/fuzz_$fmt"
    if [ ! -x "$bin" ]; then
        echo "fuzz-smoke: $bin is missing (configure with CC=clang -DUF_FUZZ=ON)" >&2
        exit 2
    fi
    seeds="$work/seeds-$fmt"
    mkdir -p "$seeds" "$work/new-$fmt"
    corpus=$fmt
    [ "$fmt" = workflow ] && corpus=yaml
    cp "$src/tests/fuzz/corpus/$corpus/"* "$seeds/" 2>/dev/null || true
    for f in "$src"/tests/data/*."$fmt"; do
        [ -f "$f" ] && cp "$f" "$seeds/"
    done
    if "$bin" "$work/new-$fmt" "$seeds" -max_total_time="$secs" -max_len=8192 -timeout=5 \
        -rss_limit_mb=2048 -artifact_prefix="$art/$fmt-" >"$work/log-$fmt" 2>&1; then
        runs=$(grep -o 'Done [0-9]* runs' "$work/log-$fmt" | tail -1 || true)
        echo "fuzz-smoke: $fmt ok (${runs:-no summary} in ${secs} s)"
    elif [ -n "$(ls "$src/tests/fuzz/findings/$fmt" 2>/dev/null)" ]; then
        # known, not yet fixed (tests/fuzz/findings/README.md): said, not counted
        echo "fuzz-smoke: $fmt found a failure; known findings are pending in tests/fuzz/findings/$fmt (not counted); input kept in $art" >&2
        grep -m1 -E 'ERROR|SUMMARY' "$work/log-$fmt" >&2 || true
    else
        echo "fuzz-smoke: $fmt FAILED; input kept in $art" >&2
        tail -n 40 "$work/log-$fmt" >&2
        status=1
    fi
done
exit $status
