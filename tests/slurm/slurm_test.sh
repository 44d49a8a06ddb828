#!/usr/bin/env bash
# tests/slurm/slurm_test.sh UNWRAPFLOW SRC: the Slurm executor on a real single-node Slurm
# started here (tests/slurm/slurm-local.sh: munged, slurmctld, slurmd on localhost, no
# systemd, no cgroups, no accounting).  Skips (exit 77, CTest's SKIP_RETURN_CODE) with the
# reason when Slurm is not installed or cannot start; never passes without running.
#   1. `run --executor slurm` of tests/data/batch/fast_cell.yaml: the published files and the
#      provenance's hashes are those of a local run; every stage records its job and node.
#   2. a 3-dataset batch (--var-from meshfile=...) through Slurm: one submission per stage,
#      each dataset identical to the local batch's, never more than --slurm-max-jobs at once.
#   3. a job killed (SIGKILL of its process) and a job scancel'ed mid-stage: those datasets
#      fail, the cache stays consistent (fsck), the next batch completes them.
#   4. the engine interrupted (SIGINT) mid-stage: it cancels exactly its own jobs (a
#      bystander job stays), the cache is consistent, the next batch completes.
#   5. two datasets with the same inputs and new keys: the two jobs of each key run at once, one
#      computes, the other waits on the key's lock and hits; fsck finds one valid entry each.
TEST_NAME=slurm_test
UF=$1 SRC=$2
. "$SRC/tests/e2e/batch_lib.sh"
export PATH="$PATH:/usr/sbin:/sbin"
skip() { say "SKIP: $*"; exit 77; }
[ "$(id -u)" = 0 ] || skip "needs root (slurmd runs the jobs as the submitting user)"
for c in slurmctld slurmd sbatch squeue scancel scontrol munged munge; do
	command -v "$c" >/dev/null || skip "'$c' is not installed (scripts/install-deps.sh installs slurmctld slurmd slurm-client munge)"
done
W=$(mktemp -d /tmp/uf-slurm.XXXXXX)
chmod 0755 "$W"
LOCAL="$SRC/tests/slurm/slurm-local.sh"
export SLURM_LOCAL_DIR=$W/cluster SLURM_LOCAL_NO_INSTALL=1 SLURM_LOCAL_CPUS=4 SLURM_LOCAL_TIMEOUT=30
cleanup() { bash "$LOCAL" stop >/dev/null 2>&1 || true; rm -rf "$W"; }
trap cleanup EXIT
started=0
for try in 1 2 3; do # a free pair of ports
	export SLURM_LOCAL_PORT=$((20000 + (RANDOM % 20000) * 2))
	if bash "$LOCAL" start >"$W/start.log" 2>&1; then started=1; break; fi
done
[ "$started" = 1 ] || { cat "$W/start.log" >&2; skip "the local Slurm cluster did not start (log above)"; }
eval "$(bash "$LOCAL" env)"
say "local Slurm up on port $SLURM_LOCAL_PORT ($SLURM_CONF)"

cp -r "$SRC/tests/data/batch" "$W/data"
cd "$W/data"
POLL=(--slurm-poll 0.2)

# ---- 1. one workflow, with resources (the workflow's for every stage, cmcf's own)
cat >fast_cell_res.yaml <<'YAML'
extends: fast_cell.yaml
resources: {time: "5", sbatch: ["--comment=uf-all"]}
stages:
  cmcf:
    resources: {mem: 100M, cpus_per_task: 1, time: "00:07:00", sbatch: ["--comment=uf-cmcf"]}
YAML
"$UF" run fast_cell_res.yaml --cache "$W/lc" --results "$W/local/single" 2>/dev/null
"$UF" run fast_cell_res.yaml --cache "$W/lc2" --results "$W/local2/single" 2>/dev/null
EX=$(nondeterministic_files "$W/local/single" "$W/local2/single")
say "files whose bytes vary between two local runs (left out): ${EX:-none}"
rc=0; "$UF" run fast_cell_res.yaml --executor slurm "${POLL[@]}" --cache "$W/sc" --results "$W/slurm/single" 2>"$W/e1" || rc=$?
check "run --executor slurm: exit 0" is "$rc" 0
check "  one submission per stage (7)" grep -q "slurm: 7 submissions, 7 tasks" "$W/e1"
# shellcheck disable=SC2086
check "  published files identical to the local run" same_results "$W/local/single" "$W/slurm/single" $EX
# shellcheck disable=SC2086
check "  provenance keys and hashes identical to the local run" \
	same_hashes "$W/local/single/provenance.json" "$W/slurm/single/provenance.json" $EX
check "  every stage ran (a miss) in a job, with its job id and node" python3 - "$W/slurm/single/provenance.json" <<'PY'
import json, sys
st = json.load(open(sys.argv[1]))["stages"]
sys.exit(not all(s["cache"] == "miss" and s.get("executor", {}).get("job_id") and s["executor"].get("node") for s in st))
PY
# the jobs asked for the resources: the stage's over the workflow's
job_of() { python3 -c 'import json,sys; print([s for s in json.load(open(sys.argv[1]))["stages"] if s["id"] == sys.argv[2]][0]["executor"]["job_id"])' "$W/slurm/single/provenance.json" "$1"; }
jc=$(scontrol -o show job "$(job_of cmcf)"); jx=$(scontrol -o show job "$(job_of cell)")
check "  cmcf's job: its own time, memory and sbatch argument" \
	bash -c "grep -q 'TimeLimit=00:07:00' <<<'$jc' && grep -q 'MinMemoryNode=100M' <<<'$jc' && grep -q 'Comment=uf-cmcf' <<<'$jc'"
check "  another stage's job: the workflow's time and argument" \
	bash -c "grep -q 'TimeLimit=00:05:00' <<<'$jx' && grep -q 'Comment=uf-all' <<<'$jx'"
rc=0; "$UF" run fast_cell_res.yaml --executor slurm "${POLL[@]}" --cache "$W/sc" --results "$W/slurm/single" 2>"$W/e1b" || rc=$?
check "  a second run submits nothing" grep -q "cached  equiareal" "$W/e1b"
check "  ... and says so" bash -c "! grep -q 'submission' '$W/e1b'"

# ---- 2. a 3-dataset batch
mkdir -p "$W/meshes"
cp "$W/local/single/Step0/cell_1.obj" "$W/meshes/cell_1.obj"
for s in 2 3; do
	"$UF" run fast_cell.yaml --var seed=$s --cache "$W/lc" --results "$W/local/mk$s" 2>/dev/null
	cp "$W/local/mk$s/Step0/cell_$s.obj" "$W/meshes/cell_$s.obj"
done
cp -r "$W/data" "$W/data-local"
(cd "$W/data-local" && "$UF" batch fast_mesh.yaml --var-from "meshfile=$W/meshes/*.obj" -j 2 --cache "$W/lc" >/dev/null 2>&1)
rc=0; "$UF" batch fast_mesh.yaml --var-from "meshfile=$W/meshes/*.obj" --executor slurm "${POLL[@]}" \
	--slurm-max-jobs 2 --cache "$W/sc" >"$W/o2" 2>"$W/e2" || rc=$?
cat "$W/o2" >&2
check "batch of 3 through Slurm: exit 0" is "$rc" 0
check "  one job array per stage: 7 submissions for 21 tasks" grep -q "slurm: 7 submissions, 21 tasks" "$W/e2"
for c in cell_1 cell_2 cell_3; do
	# shellcheck disable=SC2086
	check "  $c identical to the local batch" same_results "$W/data-local/results/$c" "results/$c" $EX
	# shellcheck disable=SC2086
	check "  $c: provenance hashes identical" same_hashes "$W/data-local/results/$c/provenance.json" "results/$c/provenance.json" $EX
done
check "  batch.csv lists the 3" is "$(csv_field results/batch.csv cell_2 status)" ok
check "  --slurm-max-jobs 2: never more than 2 of its jobs at once (4 CPUs)" \
	test "$(max_overlap results/cell_*/provenance.json)" -le 2

# ---- 3. a job killed, a job scancel'ed, both mid-stage
SLOW=(--set equiareal.max_iter=800)
# wait_running NAME TASK: the job id of array task TASK of job NAME once it runs (empty on timeout)
wait_running() {
	local id="" end=$(($(date +%s) + 60))
	while [ "$(date +%s)" -lt "$end" ]; do
		id=$(squeue -h -r -n "$1" -t RUNNING -o '%i' | grep "_$2\$" || true)
		[ -n "$id" ] && { echo "$id"; return 0; }
		sleep 0.2
	done
	say "  timeout waiting for $1 task $2 to run"
}
"$UF" batch fast_mesh.yaml --var-from "meshfile=$W/meshes/*.obj" --executor slurm "${POLL[@]}" "${SLOW[@]}" \
	--cache "$W/sc" >"$W/o3" 2>"$W/e3" &
ENGINE=$!
j1=$(wait_running uf-equiareal 1)
sleep 0.5
[ -n "$j1" ] && scancel "$j1"
j0=$(wait_running uf-equiareal 0)
sleep 0.5
# the job's own process (its command line names this test's folder and its description)
# (the stage's child has the same command line; it is forked later, so the job's is the lowest)
pids=()
for f in $(grep -lzF "$W/sc/slurm/" /proc/[0-9]*/cmdline 2>/dev/null || true); do
	if tr '\0' ' ' <"$f" 2>/dev/null | grep -q "_job .*desc/equiareal.0.json"; then p=${f#/proc/}; pids+=("${p%/cmdline}"); fi
done
pid=$(printf '%s\n' "${pids[@]:-}" | sort -n | sed -n 1p)
check "found the process of job $j0" test -n "$pid"
[ -n "$pid" ] && kill -KILL "$pid"
rc=0; wait "$ENGINE" || rc=$?
cat "$W/o3" >&2
check "killed + scancel'ed: exit status 10+2" is "$rc" 12
check "  the killed job's dataset failed" is "$(csv_field results/batch.csv cell_1 status)" failed
check "  the scancel'ed job's dataset failed" is "$(csv_field results/batch.csv cell_2 status)" failed
check "  the third finished" is "$(csv_field results/batch.csv cell_3 status)" ok
check "  the failure says the job was cancelled" grep -q "cell_2/equiareal: its job was cancelled" "$W/e3"
check "  its log tail is shown" grep -q "log/equiareal.0.out" "$W/e3"
check "  the cache is consistent" fsck_clean "$W/sc"
rc=0; "$UF" batch fast_mesh.yaml --var-from "meshfile=$W/meshes/*.obj" --executor slurm "${POLL[@]}" "${SLOW[@]}" \
	--cache "$W/sc" >"$W/o3b" 2>"$W/e3b" || rc=$?
check "  the next batch completes them: exit 0" is "$rc" 0
check "  ... running only the two equiareal stages" grep -q "slurm: 1 submission, 2 tasks" "$W/e3b"

# ---- 4. the engine interrupted mid-stage
BY=$(sbatch --parsable -J bystander -o /dev/null --wrap 'sleep 120')
SLOW2=(--set equiareal.max_iter=801)
"$UF" batch fast_mesh.yaml --var-from "meshfile=$W/meshes/*.obj" --executor slurm "${POLL[@]}" "${SLOW2[@]}" \
	--cache "$W/sc" >"$W/o4" 2>"$W/e4" &
ENGINE=$!
wait_running uf-equiareal 0 >/dev/null
sleep 1
kill -INT "$ENGINE"
rc=0; wait "$ENGINE" || rc=$?
check "interrupted engine: exit status 1" is "$rc" 1
check "  it cancelled its jobs by id" grep -q "cancelling 1 job of this run" "$W/e4"
check "  none of its jobs is left" is "$(squeue -h -n uf-equiareal -o %i | wc -l)" 0
check "  the bystander job still runs" is "$(squeue -h -j "$BY" -o %T 2>/dev/null)" RUNNING
scancel "$BY"
check "  the cache is consistent" fsck_clean "$W/sc"
rc=0; "$UF" batch fast_mesh.yaml --var-from "meshfile=$W/meshes/*.obj" --executor slurm "${POLL[@]}" "${SLOW2[@]}" \
	--cache "$W/sc" >"$W/o4b" 2>"$W/e4b" || rc=$?
check "  the next batch completes: exit 0" is "$rc" 0

# ---- 5. two datasets with the same inputs at once: two nodes' worth of jobs finishing the same keys
mkdir -p "$W/twins" && cp "$W/meshes/cell_1.obj" "$W/twins/twin_a.obj" && cp "$W/meshes/cell_1.obj" "$W/twins/twin_b.obj"
rc=0; "$UF" batch fast_mesh.yaml --var-from "meshfile=$W/twins/*.obj" --executor slurm "${POLL[@]}" --set cmcf.max_iter=9 \
	--cache "$W/sc" >"$W/o5" 2>"$W/e5" || rc=$?
check "twins (the same keys, 6 of them new) through Slurm: exit 0" is "$rc" 0
check "  each new key computed once: the other job of it hit" \
	is "$(( $(csv_field results/batch.csv twin_a ran) + $(csv_field results/batch.csv twin_b ran) ))" 6
check "  one valid entry per key: the cache is consistent" fsck_clean "$W/sc"

[ "$FAILS" = 0 ] || { say "$FAILS check(s) failed"; for f in "$W"/e*; do echo "== $f" >&2; tail -30 "$f" >&2; done; exit 1; }
say "all checks passed"
