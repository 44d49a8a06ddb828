#!/usr/bin/env bash
# bench/workflow.sh [--build DIR] [--repeat N] [WORKFLOW] [run options...]
#   The whole workflow (default: workflows/bleb_cell.yaml on the bundled cell, what `make demo`
#   runs), cold: a fresh temporary cache and results folder each time.  Prints the load average,
#   the run's wall, user and system time, max RSS and minor page faults (/usr/bin/time), then
#   from provenance.json every stage's wall, CPU and peak memory (sorted), the critical path
#   and the engine's own time (bench/workflow_stats.py).  Figures, not pass/fail; on a shared
#   machine quote the CPU times beside the wall and repeat (--repeat) taking the minimum.
#   Example:  bench/workflow.sh --repeat 2 workflows/bleb_cell.yaml -j 2
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
repeat=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$(realpath "$2"); shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    *) break ;;
  esac
done
wf=$root/workflows/bleb_cell.yaml
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then wf=$(realpath "$1"); shift; fi
[ -x "$build/unwrapflow" ] || { echo "workflow.sh: no $build/unwrapflow (build first, or --build DIR)" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "workflow.sh: needs GNU time (/usr/bin/time: Debian package 'time')" >&2; exit 2; }
tmp=$(mktemp -d /tmp/uf-bench-workflow.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
for r in $(seq "$repeat"); do
  rm -rf "$tmp/cache" "$tmp/results"
  echo "== run $r/$repeat: $(basename "$wf") $* (cold cache); load before: $(uptime | sed 's/.*load average: //')"
  if ! /usr/bin/time -f '%e %U %S %M %R' -o "$tmp/time" \
      "$build/unwrapflow" run "$wf" --cache "$tmp/cache" --results "$tmp/results" "$@" >"$tmp/log" 2>&1; then
    tail -20 "$tmp/log" >&2
    echo "workflow.sh: the run failed (its log above)" >&2
    exit 1
  fi
  read -r wall user sys rss flt <"$tmp/time"
  echo "wall ${wall} s, user ${user} s, sys ${sys} s, max RSS $((rss / 1024)) MB, minor page faults ${flt}; load after: $(uptime | sed 's/.*load average: //')"
  python3 "$root/bench/workflow_stats.py" "$tmp/results/provenance.json" --wall "$wall"
done
