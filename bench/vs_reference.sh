#!/usr/bin/env bash
# bench/vs_reference.sh [--build DIR] [bench/vs_reference.py options] MESH...
#   u-Unwrap3D and unwrapflow on the same meshes, back to back, with the ratios per step (cMCF,
#   area-distortion flow) and the load average (bench/vs_reference.py says what runs).  Needs
#   the reference tool (shared/tools/u-unwrap3d-reference, or UF_REFERENCE_TOOL) and the two bare
#   mirrors its README names, in U3D_MIRROR and TRIMESH_MIRROR.  Figures, not pass/fail.
#   Example:  bench/vs_reference.sh --repeat 2 data/bleb_cell_genus0.obj data/bleb_cell.obj
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build
if [ "${1:-}" = "--build" ]; then build=$2; shift 2; fi
ref=${UF_REFERENCE_TOOL:-$root/../shared/tools/u-unwrap3d-reference}
[ -f "$ref/run_oracle.py" ] || { echo "vs_reference.sh: no reference tool at $ref (set UF_REFERENCE_TOOL)" >&2; exit 2; }
: "${U3D_MIRROR:?set U3D_MIRROR to a bare mirror of DanuserLab/u-unwrap3D (see $ref/README.md)}"
: "${TRIMESH_MIRROR:?set TRIMESH_MIRROR to a bare mirror of mikedh/trimesh (see $ref/README.md)}"
cmake --build "$build" --target vs_reference_bench >/dev/null
# shellcheck disable=SC1091
source "$ref/setup_env.sh"
exec /usr/bin/python3 "$root/bench/vs_reference.py" --ref "$ref" --bench "$build/vs_reference_bench" "$@"
