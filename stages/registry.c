/* stages/registry.c: the one sorted table of stages.
 *
 * A stage is listed here only when it is finished: every parameter in its schema works.
 * tests/stages/registry_test.c checks the table is sorted and unique, that every stage has
 * schemas/<name>.json, tests/stages/<name>_test.c and a CMake entry, and that every schema
 * has a stage. */
#include "engine/registry.h"

#include <string.h>

#include "stages/core/artifact.h"
#include "stages/stages.h"

extern const uf_schema_src uf_embedded_schemas[];
extern const size_t uf_embedded_schemas_count;

static const uf_stage kStages[] = {
    /* {name, version, summary, inputs, outputs, run} — keep sorted by name */
    {"compute_mean_curvature_from_binary", 1, "mean curvature at mesh vertices from the signed distance of a binary", compute_mean_curvature_from_binary_inputs, compute_mean_curvature_from_binary_outputs, compute_mean_curvature_from_binary_run},
    {"conformalized_mean_curvature_flow", 1, "conformalized mean curvature flow of a surface, every iteration and the convergence measures", conformalized_mean_curvature_flow_inputs, conformalized_mean_curvature_flow_outputs, conformalized_mean_curvature_flow_run},
    {"find_all_curvature_cutoff_index", 1, "change points of the flow's Gaussian-curvature curve (peaks of |curve - moving average|)", find_all_curvature_cutoff_index_inputs, find_all_curvature_cutoff_index_outputs, find_all_curvature_cutoff_index_run},
    {"get_colors", 1, "colour a mesh by a vertex scalar through a matplotlib colormap (get_colors)", get_colors_inputs, get_colors_outputs, get_colors_run},
    {"mean_curvature_binary", 1, "mean curvature volume, normals and signed distance of a binary", mean_curvature_binary_inputs, mean_curvature_binary_outputs, mean_curvature_binary_run},
    {"measure_props_trimesh", 1, "convex, volume, watertight, orientability, euler_number and genus of a mesh", measure_props_trimesh_inputs, measure_props_trimesh_outputs, measure_props_trimesh_run},
    {"read_mesh", 1, "read a surface mesh (OBJ, OFF, PLY), optionally only its largest component", read_mesh_inputs, read_mesh_outputs, read_mesh_run},
    {"savemat", 1, "gather fields of records and named numbers into one record (scipy.io.savemat glue)", savemat_inputs, savemat_outputs, savemat_run},
    {"select_cmcf_reference", 1, "pick the cMCF reference iteration, its mesh, the measures with ind/inds and the convergence plot", select_cmcf_reference_inputs, select_cmcf_reference_outputs, select_cmcf_reference_run},
    {"synthetic_cell", 1, "a synthetic blebbing cell (ellipsoid, blebs, filopodia, tunnels) as a 0/1 volume and its surface", synthetic_cell_inputs, synthetic_cell_outputs, synthetic_cell_run},
    {"voxelize_image_mesh_pts", 1, "rasterise a closed mesh into a solid binary volume", voxelize_image_mesh_pts_inputs, voxelize_image_mesh_pts_outputs, voxelize_image_mesh_pts_run},
    {NULL, 0, NULL, NULL, NULL, NULL},
};

void uf_builtin_registry(uf_registry *out) {
    size_t nf = 0;
    out->stages = kStages;
    out->n_stages = sizeof kStages / sizeof kStages[0] - 1; /* less the sentinel row */
    out->schemas = uf_embedded_schemas;
    out->n_schemas = uf_embedded_schemas_count;
    out->formats = uf_artifact_formats(&nf);
    out->n_formats = nf;
}
