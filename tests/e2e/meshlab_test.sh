#!/bin/sh
# tests/e2e/meshlab_test.sh BUILD_DIR SOURCE_DIR: the .ply the example workflows publish beside
# each mesh opens in Debian's MeshLab (meshlabserver, headless under xvfb-run), vertex colours
# and all; docs/data.md says why the .obj alone is not enough there.  Skipped (77) without
# meshlabserver and xvfb-run (apt-get install meshlab xvfb xauth).
set -eu
build=$1 src=$2
command -v meshlabserver >/dev/null 2>&1 && command -v xvfb-run >/dev/null 2>&1 || { echo "no meshlabserver/xvfb-run"; exit 77; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/wf.yaml" <<YAML
name: meshlab
results: res
stages:
  surface: {run: read_mesh, params: {meshfile: $src/data/bleb_cell.obj}}
  H: {run: compute_mean_curvature, inputs: {mesh: surface.mesh}, params: {radius: 5, scalar: H}}
  colors:
    run: get_colors
    inputs: {mesh: H.mesh}
    params: {scalar: H, colormap: Spectral_r, vmin: -1, vmax: 1}
    publish: {mesh: [cell.obj, cell.ply]}
YAML
"$build/unwrapflow" run "$dir/wf.yaml" --cache "$dir/cache" 2> "$dir/run.log" || { cat "$dir/run.log"; exit 1; }
timeout 120 xvfb-run -a meshlabserver -i "$dir/res/cell.ply" -o "$dir/back.ply" -m vc > "$dir/ml.log" 2>&1 || { cat "$dir/ml.log"; exit 1; }
grep -q "loaded has 94292 vn 188588 fn" "$dir/ml.log" || { cat "$dir/ml.log"; exit 1; }
# what MeshLab wrote back has the colours it read
head -c 400 "$dir/back.ply" | grep -q "property uchar red" || { echo "no colours read back"; exit 1; }
echo ok
