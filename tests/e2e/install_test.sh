#!/bin/sh
# tests/e2e/install_test.sh BUILD_DIR: `cmake --install` into a fresh prefix gives a program
# that finds its stage module and its examples (share/unwrapflow: workflows, the data they
# read, the docs), validates an installed example and runs a workflow on the installed data.
set -eu
build=$1
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
share="$prefix/share/unwrapflow"
for f in bin/unwrapflow lib/unwrapflow/libunwrapflow_stages.so share/unwrapflow/README.md \
         share/unwrapflow/workflows/bleb_cell.yaml share/unwrapflow/workflows/genus0_cell.yaml \
         share/unwrapflow/data/bleb_cell.obj share/unwrapflow/docs/workflow-format.md share/unwrapflow/docs/provenance.md; do
    [ -e "$prefix/$f" ] || { echo "not installed: $f"; exit 1; }
done
real=$(cd "$share" && pwd -P)
"$prefix/bin/unwrapflow" --version > "$prefix/version.txt"
grep -q "example workflows, data and docs: $real" "$prefix/version.txt" || { cat "$prefix/version.txt"; exit 1; }
n=$("$build/unwrapflow" validate "$(dirname "$0")/../../workflows/bleb_cell.yaml" | sed -n "s/.*: ok (\([0-9]*\) stages)/\1/p")   # as in the source tree
"$prefix/bin/unwrapflow" validate "$share/workflows/bleb_cell.yaml" | grep -q ": ok ($n stages)"
# a name that is not a file: the error says where the examples are and how to run one
cd "$prefix"
if "$prefix/bin/unwrapflow" run bleb_cell.yaml 2> err.txt; then echo "ran a missing workflow"; exit 1; fi
grep -q "is an example workflow, installed in $real/workflows/" err.txt || { cat err.txt; exit 1; }
# the installed program runs a stage (its module found in lib/unwrapflow) on the installed data
cat > "$prefix/wf.yaml" <<YAML
name: installed
results: res
stages:
  surface: {run: read_mesh, params: {meshfile: $share/data/bleb_cell.obj}, publish: {mesh: cell.ply}}
YAML
"$prefix/bin/unwrapflow" run "$prefix/wf.yaml" 2> run.txt || { cat run.txt; exit 1; }
[ -s "$prefix/res/cell.ply" ] || { echo "no cell.ply"; exit 1; }
echo "ok"
