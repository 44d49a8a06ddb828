#!/usr/bin/env bash
# bench/run.sh BUILD_DIR: builds and runs every benchmark (figures, not pass/fail).
#   `make bench` calls it.  The benchmarks registered in cmake/bench.cmake are built in
#   parallel (`bench_build`) and run one after another (`bench`, -j 1); the engine's no-op
#   reruns are also timed with hyperfine when installed.
set -euo pipefail
BUILD=${1:-build}
cd "$(dirname "$0")/.."
# build in parallel, then run the benchmarks one at a time (two at once share the cores)
cmake --build "$BUILD" -j "$(nproc 2>/dev/null || echo 2)" --target bench_build uf_test_cli unwrapflow
cmake --build "$BUILD" -j 1 --target bench
if command -v hyperfine >/dev/null 2>&1; then
  dir=$(mktemp -d /tmp/uf_bench.XXXXXX)
  trap 'rm -rf "$dir"' EXIT
  # t_count_workflow NAME N chain|tree: N t_count stages; stage i reads stage i-1 (chain)
  # or (i-1)/2 (tree), as engine_bench's
  t_count_workflow() {
    echo "name: $1"; echo "results: res_$1"; echo "stages:"
    for i in $(seq 0 $(($2 - 1))); do
      echo "  s$i:"; echo "    run: t_count"
      if [ "$i" -gt 0 ]; then
        echo "    inputs: {in: s$([ "$3" = chain ] && echo $((i - 1)) || echo $(((i - 1) / 2))).out}"
      fi
      echo "    params: {counter: /dev/null, tag: s$i}"
    done
  }
  t_count_workflow chain20 20 chain > "$dir/chain20.yaml"
  UNWRAPFLOW_DURABLE=0 "$BUILD/uf_test_cli" run "$dir/chain20.yaml" 2>/dev/null
  echo "hyperfine: no-op rerun of a 20-stage workflow, all cached"
  hyperfine -N --warmup 3 --min-runs 30 "$BUILD/uf_test_cli run $dir/chain20.yaml" "/bin/true"
  # the same with the real executable and real stages: read a mesh, measure it 19 times
  {
    echo "name: real20"; echo "results: res_real"; echo "stages:"
    echo "  s0:"; echo "    run: read_mesh"; echo "    params: {meshfile: $PWD/tests/data/sphere966.off}"
    for i in $(seq 1 19); do
      echo "  s$i:"; echo "    run: measure_props_trimesh"; echo "    inputs: {mesh: s0.mesh}"
      echo "    params: {clean: $([ $((i % 2)) -eq 0 ] && echo true || echo false), main_component: $([ $((i % 4)) -lt 2 ] && echo true || echo false)}"
    done
  } > "$dir/real20.yaml"
  UNWRAPFLOW_DURABLE=0 "$BUILD/unwrapflow" run "$dir/real20.yaml" 2>/dev/null
  echo "hyperfine: no-op rerun of a 20-stage workflow of real stages with the unwrapflow executable"
  hyperfine -N --warmup 3 --min-runs 30 "$BUILD/unwrapflow run $dir/real20.yaml"
  # side by side with ninja (the issue's yardstick: 5000 no-op edges), when it is installed:
  # the same binary tree (stage i reads stage (i-1)/2) as a workflow and as a build.ninja
  if command -v ninja >/dev/null 2>&1; then
    mkdir -p "$dir/ninja"
    t_count_workflow tree5000 5000 tree > "$dir/tree5000.yaml"
    {
      printf 'rule cp\n  command = cp $in $out\nbuild s0.out: cp seed\n'
      for i in $(seq 1 4999); do echo "build s$i.out: cp s$(((i - 1) / 2)).out"; done
    } > "$dir/ninja/build.ninja"
    echo x > "$dir/ninja/seed"
    UNWRAPFLOW_DURABLE=0 "$BUILD/uf_test_cli" run "$dir/tree5000.yaml" 2>/dev/null
    ninja -C "$dir/ninja" >/dev/null
    echo "hyperfine: no-op rerun of 5000 stages, unwrapflow and ninja (5000 edges)"
    hyperfine -N --warmup 3 --min-runs 30 "$BUILD/uf_test_cli run $dir/tree5000.yaml" "ninja -C $dir/ninja"
  fi
fi
