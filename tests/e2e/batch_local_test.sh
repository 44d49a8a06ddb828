#!/usr/bin/env bash
# tests/e2e/batch_local_test.sh UNWRAPFLOW SRC: `unwrapflow batch -j 2` over four synthetic
# cells (tests/data/batch), one broken on purpose (a tunnel: the conformal sphere map needs
# genus 0).  The broken one fails with its error in the table, the exit status says one
# failed, the other three finish and publish the same bytes and hashes as `unwrapflow run`
# of each; never more than two stages at once, and with every stage needing 1G and a 1.5G
# budget, one at a time; a second batch is all hits.  Then the options as getopt_long reads
# them, and --publish-all / --overwrite in each dataset's results folder.
TEST_NAME=batch_local_test
UF=$1 SRC=$2
. "$SRC/tests/e2e/batch_lib.sh"
W=$(mktemp -d "${TMPDIR:-/tmp}/uf-batch-local.XXXXXX")
trap 'rm -rf "$W"' EXIT
cp -r "$SRC/tests/data/batch" "$W/batch"
cd "$W/batch"

rc=0; "$UF" batch fast_cell.yaml cells/*.yaml -j 2 --cache "$W/cache" >"$W/out" 2>"$W/err" || rc=$?
cat "$W/out" >&2
check "exit status 10+1: one dataset failed" is "$rc" 11
T=cells/results/batch.csv
check "batch.csv and batch.json written" test -s $T -a -s cells/results/batch.json
for c in cell_1 cell_2 cell_3; do
	check "$c ok in the table" is "$(csv_field $T $c status)" ok
	check "$c: 7 stages ran" is "$(csv_field $T $c ran)" 7
done
check "cell_4_broken failed in the table" is "$(csv_field $T cell_4_broken status)" failed
check "its error names the stage and says why" \
	grep -q '^conformal: .*inverted' <<<"$(csv_field $T cell_4_broken error)"
check "its Euler number (genus 1) in the table" is "$(csv_field $T cell_4_broken euler_number)" 0
check "the others finished after it failed (their equiareal ran)" \
	is "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["status"])' cells/results/cell_3/provenance.json)" ok
check "the broken dataset's provenance says failed" \
	is "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["status"])' cells/results/cell_4/provenance.json)" failed
check "-j 2: never more than 2 stages at once" test "$(max_overlap cells/results/cell_*/provenance.json)" -le 2
check "-j 2: 2 stages did run at once" is "$(max_overlap cells/results/cell_*/provenance.json)" 2
check "the cache is consistent" fsck_clean "$W/cache"

# the same datasets, one local run each on a cache of its own
for c in cell_1 cell_2 cell_3; do
	"$UF" run cells/$c.yaml --cache "$W/local-cache" --results "$W/local/$c" 2>/dev/null
done
"$UF" run cells/cell_1.yaml --cache "$W/local-cache2" --results "$W/local2/cell_1" 2>/dev/null
EX=$(nondeterministic_files "$W/local/cell_1" "$W/local2/cell_1")
say "files whose bytes vary between two local runs (left out): ${EX:-none}"
for c in cell_1 cell_2 cell_3; do
	# shellcheck disable=SC2086
	check "$c: published files identical to a local run" same_results "$W/local/$c" cells/results/$c $EX
	# shellcheck disable=SC2086
	check "$c: provenance keys and hashes identical to a local run" \
		same_hashes "$W/local/$c/provenance.json" cells/results/$c/provenance.json $EX
done

rc=0; "$UF" batch fast_cell.yaml cells/*.yaml -j 2 --cache "$W/cache" >"$W/out2" 2>"$W/err2" || rc=$?
check "second batch: the same exit status" is "$rc" 11
check "second batch: nothing ran" is "$(csv_field $T cell_2 ran)/$(csv_field $T cell_2 cached)" 0/7

# SIGINT mid-stage: running stages are cancelled, nothing half-written stays, the next batch
# resumes (on a terminal, with the live line of datasets done / running / failed / left)
SLOW=(--set equiareal.max_iter=2000 --set equiareal.run_to_max_iter=true) # seconds per stage even on a quiet machine: the SIGINT below lands mid-stage
"$UF" batch fast_cell.yaml cells/*.yaml -j 2 "${SLOW[@]}" --cache "$W/cache" >"$W/out5" 2>"$W/err5" &
ENGINE=$!
sleep 2.5 # the hits are decided in moments; the equiareal stages take seconds each
kill -INT "$ENGINE"
rc=0; wait "$ENGINE" || rc=$?
check "SIGINT: exit status 1" is "$rc" 1
check "  says cancelled" grep -q "cancelled (SIGINT)" "$W/err5"
check "  a dataset's provenance says cancelled" grep -q '"status": "cancelled"' cells/results/cell_1/provenance.json cells/results/cell_2/provenance.json cells/results/cell_3/provenance.json
check "  the cache is consistent" fsck_clean "$W/cache"
rc=0; script -qfec "'$UF' batch fast_cell.yaml cells/cell_1.yaml cells/cell_2.yaml cells/cell_3.yaml cells/cell_4_broken.yaml -j 2 ${SLOW[*]} --cache '$W/cache'" /dev/null >"$W/tty" 2>&1 || rc=$?
K=$(grep -c "skipped cell_./equiareal: cancelled" "$W/err5" || true)
check "  the running stages were cancelled, not failed" test "$K" -ge 1 -a "$(grep -c 'FAILED  cell_[123]' "$W/err5" || true)" = 0
FIN=$(grep -c "ran     cell_./equiareal" "$W/err5" || true)
check "  the next batch resumes: only the equiareal stages that did not finish run" \
	is "$(( $(csv_field $T cell_1 ran) + $(csv_field $T cell_2 ran) + $(csv_field $T cell_3 ran) ))" "$((3 - FIN))"
check "  ... and all three finish" is "$(csv_field $T cell_1 status)$(csv_field $T cell_2 status)$(csv_field $T cell_3 status)" okokok
check "  on a terminal: the live line" grep -q "datasets: [0-9]* done, [0-9]* running, [0-9]* failed, [0-9]* left; ETA" "$W/tty"
check "  not on a terminal: no live line" bash -c "! grep -q 'ETA' '$W/err'"

# two datasets with the same inputs: their stages' keys coincide and run once
printf 'extends: ../fast_cell.yaml\nvars: {seed: 7}\n' >cells/seven_a.yaml
printf 'extends: ../fast_cell.yaml\nvars: {seed: 7}\nresults: results/seven_b\n' >cells/seven_b.yaml
rc=0; "$UF" batch fast_cell.yaml cells/seven_a.yaml cells/seven_b.yaml -j 2 --cache "$W/cache" >"$W/out6" 2>&1 || rc=$?
check "same keys in two datasets: ok" is "$rc" 0
check "  each stage ran once" is "$(( $(csv_field $T seven_a ran) + $(csv_field $T seven_b ran) ))" 7
check "  both published" test -s cells/results/cell_7/Step0/cell_7.obj -a -s cells/results/seven_b/Step0/cell_7.obj

# memory: every stage needs 1G, the budget is 1.5G: one stage at a time despite -j 2
mkdir -p mem
for s in 5 6; do printf 'extends: ../fast_cell.yaml\nvars: {seed: %s}\nresources: {mem: 1G}\n' $s >mem/m$s.yaml; done
rc=0; "$UF" batch fast_cell.yaml mem/m5.yaml mem/m6.yaml -j 2 --mem-limit 1500M --cache "$W/cache" >"$W/out3" 2>&1 || rc=$?
check "memory batch ok" is "$rc" 0
check "1G stages in a 1.5G budget: one at a time" is "$(max_overlap mem/results/*/provenance.json)" 1

# bad input: a dataset that does not extend the base, a var pattern that matches nothing
printf 'name: other\nstages: {c: {run: synthetic_cell}}\n' >other.yaml
rc=0; "$UF" batch fast_cell.yaml other.yaml --cache "$W/cache" 2>"$W/err4" || rc=$?
check "a dataset that does not extend the base: usage error" is "$rc" 2
check "  ... saying so" grep -q "does not extend" "$W/err4"
rc=0; "$UF" batch fast_mesh.yaml --var-from 'meshfile=nothing/*.obj' --cache "$W/cache" 2>"$W/err5" || rc=$?
check "--var-from matching nothing: usage error" is "$rc" 2
check "  ... saying so" grep -q "no file matches" "$W/err5"

printf 'extends: ../fast_cell.yaml\nresources: {mem: lots}\n' >mem/bad.yaml
rc=0; "$UF" batch fast_cell.yaml mem/bad.yaml --cache "$W/cache" 2>"$W/err7" || rc=$?
check "resources with a bad memory size: usage error" is "$rc" 2
check "  saying where and what to write" grep -q "bad.yaml:2:.*cannot read memory 'lots'" "$W/err7"

# the options as getopt_long reads them (as for run: engine/cli_opts.h), and --publish-all and
# --overwrite in each dataset's results folder (two datasets the cache above already holds)
mkdir -p pub
for s in 1 2; do printf 'extends: ../fast_cell.yaml\nvars: {seed: %s}\n' $s >pub/p$s.yaml; done
rc=0; "$UF" batch fast_cell.yaml --slurm 2 --cache "$W/cache" 2>"$W/err8" || rc=$?
check "an ambiguous prefix: usage error" is "$rc" 2
check "  naming what it could be" grep -q "option '--slurm' is ambiguous: --slurm-arg, --slurm-max-jobs, --slurm-poll" "$W/err8"
rc=0; "$UF" batch fast_cell.yaml --sumary x --cache "$W/cache" 2>"$W/err8" || rc=$?
check "an unknown option: usage error" is "$rc" 2
check "  with the closest" grep -q "unknown option '--sumary'" "$W/err8"
check "  ... as 'did you mean'" grep -q "did you mean '--summary'?" "$W/err8"
rc=0; "$UF" batch fast_cell.yaml pub/p1.yaml --publish-all=yes --cache "$W/cache" 2>"$W/err8" || rc=$?
check "a value given to a flag: usage error saying so" is "$rc/$(grep -c "option '--publish-all' takes no value" "$W/err8")" 2/1
rc=0; "$UF" batch fast_cell.yaml pub/p1.yaml --dry-run --cache "$W/cache" 2>"$W/err8" || rc=$?
check "--dry-run: refused, not ignored" is "$rc/$(grep -c "option '--dry-run' is not supported with batch" "$W/err8")" 2/1
rc=0; "$UF" run pub/p1.yaml --exe=local --var-from x --cache "$W/cache" 2>"$W/err8" || rc=$?
check "run --exe=local (a prefix): batch-only options are unknown there" \
	is "$rc/$(grep -c "unknown option '--var-from'" "$W/err8")" 2/1
rc=0; "$UF" run pub/p1.yaml --ex slurm --cache "$W/cache" 2>"$W/err8" || rc=$?
check "run --ex: ambiguous between --explain and --executor" \
	is "$rc/$(grep -c "option '--ex' is ambiguous: --explain, --executor" "$W/err8")" 2/1
rc=0; "$UF" batch --cache="$W/cache" -j2 --mem 4G --publish-all -- fast_cell.yaml pub/p1.yaml pub/p2.yaml \
	>"$W/out8" 2>"$W/err8" || rc=$?
check "--cache=DIR -j2 --mem (a prefix) --publish-all -- operands: ok" is "$rc" 0
for c in cell_1 cell_2; do
	check "  $c: the unlisted outputs in its own debug/ (cutoff's inds)" test -s pub/results/$c/debug/cutoff/inds.mat
	check "  $c: the listed ones where the workflow says" test -s pub/results/$c/Step0/$c.obj
done
check "  all hits" is "$(csv_field pub/results/batch.csv p1 ran)$(csv_field pub/results/batch.csv p2 ran)" 00
ORIG=$(sha256sum <pub/results/cell_1/Step0/cell_1.obj)
echo "# edited by hand" >>pub/results/cell_1/Step0/cell_1.obj
EDIT=$(sha256sum <pub/results/cell_1/Step0/cell_1.obj)
rc=0; "$UF" batch fast_cell.yaml pub/p1.yaml pub/p2.yaml --cache "$W/cache" >"$W/out9" 2>"$W/err9" || rc=$?
check "a file edited by hand, this run's result for it the same: ok" is "$rc" 0
check "  the edited file is kept" is "$(sha256sum <pub/results/cell_1/Step0/cell_1.obj)" "$EDIT"
check "  and said so, with the dataset" grep -q "^note: p1: kept 'Step0/cell_1.obj'" "$W/err9"
rc=0; "$UF" batch fast_cell.yaml pub/p1.yaml pub/p2.yaml --set cell.smoothness=2.5 --target cell --cache "$W/cache" \
	>"$W/out9" 2>"$W/err9" || rc=$?
check "... with new contents for it: that dataset fails (10+1)" is "$rc" 11
check "  the edited file is kept" is "$(sha256sum <pub/results/cell_1/Step0/cell_1.obj)" "$EDIT"
check "  the table says why" grep -q "changed by hand.*--overwrite" <<<"$(csv_field pub/results/batch.csv p1 error)"
check "  the other dataset is ok" is "$(csv_field pub/results/batch.csv p2 status)" ok
rc=0; "$UF" batch fast_cell.yaml pub/p1.yaml pub/p2.yaml --overwrite --cache "$W/cache" >"$W/out9" 2>"$W/err9" || rc=$?
check "--overwrite: ok" is "$rc" 0
check "  the file is published again" is "$(sha256sum <pub/results/cell_1/Step0/cell_1.obj)" "$ORIG"
BK=$(find pub/results/cell_1/replaced -path '*/Step0/cell_1.obj' 2>/dev/null | head -1)
check "  the edited one moved to the dataset's replaced/TIME/" is "$([ -n "$BK" ] && sha256sum <"$BK")" "$EDIT"
check "  the cache is consistent" fsck_clean "$W/cache"

# one workflow, several datasets (--var-from): each results folder keeps its own record of what
# was published there, so a second batch finds no "hand edit" in the others' files
mkdir -p vf && for s in 1 2; do cp cells/results/cell_$s/Step0/cell_$s.obj vf/m$s.obj; done
rc=0; "$UF" batch fast_mesh.yaml --var-from 'meshfile=vf/*.obj' -j 2 --cache "$W/cache" >"$W/out10" 2>"$W/err10" || rc=$?
check "--var-from, two datasets: ok" is "$rc" 0
rc=0; "$UF" batch fast_mesh.yaml --var-from 'meshfile=vf/*.obj' -j 2 --set equiareal.max_iter=21 --cache "$W/cache" >"$W/out10" 2>"$W/err10" || rc=$?
check "  again with a change: ok, no file taken for a hand edit" is "$rc/$(grep -c 'changed by hand' "$W/out10" "$W/err10" | awk -F: '{s+=$2} END {print s}')" 0/0

[ "$FAILS" = 0 ] || { say "$FAILS check(s) failed"; tail -40 "$W/err" >&2; exit 1; }
say "all checks passed"
