#!/usr/bin/env bash
# bench/batch.sh [UNWRAPFLOW] [N]: a batch of N (default 20) synthetic cells of the fast workflow
# (tests/data/batch/fast_cell.yaml), each on a fresh cache: wall time locally with -j 1 and -j 2,
# and through a single-node Slurm on localhost with 2 CPUs (tests/slurm/slurm-local.sh; needs
# root and Debian's slurm packages), the jobs submitted, and the scheduling overhead per stage:
# the Slurm run's extra wall time over the local -j 2 run, times the 2 workers, over the
# stages run (worker-seconds lost per stage).
set -Eeuo pipefail
SRC=$(cd "$(dirname "$0")/.." && pwd)
UF=$(realpath "${1:-$SRC/build/unwrapflow}")
N=${2:-20}
export UNWRAPFLOW_DURABLE=0 PATH="$PATH:/usr/sbin:/sbin"
W=$(mktemp -d /tmp/uf-bench-batch.XXXXXX)
chmod 0755 "$W"
export SLURM_LOCAL_DIR=$W/cluster SLURM_LOCAL_CPUS=2 SLURM_LOCAL_NO_INSTALL=1
trap 'bash "$SRC/tests/slurm/slurm-local.sh" stop >/dev/null 2>&1 || true; rm -rf "$W"' EXIT
cp "$SRC/tests/data/batch/fast_cell.yaml" "$W/"
mkdir "$W/cells"
for i in $(seq "$N"); do printf 'extends: ../fast_cell.yaml\nvars: {seed: %d}\n' "$i" >"$W/cells/c$i.yaml"; done
cd "$W"
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN{printf "%.2f", b-a}'; }
stages=$((N * 7))
echo "batch of $N cells x 7 stages = $stages stages; load: $(uptime | sed 's/.*load average: //')"
for j in 1 2; do
	rm -rf cells/results
	t=$(now); "$UF" batch fast_cell.yaml cells/*.yaml -j $j --cache "$W/c$j" >/dev/null 2>&1; w=$(since "$t")
	echo "local -j $j: ${w} s"
	eval "T$j=$w"
done
if [ "$(id -u)" = 0 ] && command -v slurmctld >/dev/null && SLURM_LOCAL_PORT=$((20000 + (RANDOM % 20000) * 2)) \
	bash "$SRC/tests/slurm/slurm-local.sh" start >"$W/start.log" 2>&1; then
	eval "$(bash "$SRC/tests/slurm/slurm-local.sh" env)"
	rm -rf cells/results
	t=$(now); "$UF" batch fast_cell.yaml cells/*.yaml --executor slurm --slurm-poll 0.2 --cache "$W/cs" >/dev/null 2>"$W/slurm.err"
	w=$(since "$t")
	echo "slurm (1 node, 2 CPUs): ${w} s; $(grep -o 'slurm: .*' "$W/slurm.err")"
	awk -v s="$w" -v l="$T2" -v n="$stages" 'BEGIN{printf "scheduling overhead: %.3f worker-s per stage ((%.2f - %.2f) s x 2 workers / %d stages)\n", (s-l)*2/n, s, l, n}'
	rm -rf cells/results
	t=$(now); "$UF" batch fast_cell.yaml cells/*.yaml --executor slurm --slurm-poll 0.2 --cache "$W/cs" >/dev/null 2>"$W/slurm2.err"
	echo "slurm, all cached (nothing submitted): $(since "$t") s"
else
	echo "slurm: skipped (needs root and slurmctld; $(tail -1 "$W/start.log" 2>/dev/null))"
fi
