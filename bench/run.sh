#!/usr/bin/env bash
# bench/run.sh BUILD_DIR: builds and runs every benchmark (figures, not pass/fail).
#   `make bench` calls it.  The benchmarks registered in cmake/bench.cmake run through the
#   `bench` target; the engine's no-op reruns are also timed with hyperfine when installed.
set -euo pipefail
BUILD=${1:-build}
cd "$(dirname "$0")/.."
cmake --build "$BUILD" -j "$(nproc 2>/dev/null || echo 2)" --target bench uf_test_cli
if command -v hyperfine >/dev/null 2>&1; then
  dir=$(mktemp -d /tmp/uf_bench.XXXXXX)
  trap 'rm -rf "$dir"' EXIT
  {
    echo "name: chain20"; echo "results: res"; echo "stages:"
    for i in $(seq 0 19); do
      echo "  s$i:"; echo "    run: t_count"
      [ "$i" -gt 0 ] && echo "    inputs: {in: s$((i - 1)).out}"
      echo "    params: {counter: /dev/null, tag: s$i}"
    done
  } > "$dir/chain20.yaml"
  UNWRAPFLOW_DURABLE=0 "$BUILD/uf_test_cli" run "$dir/chain20.yaml" 2>/dev/null
  echo "hyperfine: no-op rerun of a 20-stage workflow, all cached"
  hyperfine -N --warmup 3 --min-runs 30 "$BUILD/uf_test_cli run $dir/chain20.yaml" "/bin/true"
fi
