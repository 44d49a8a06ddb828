/* stages/registry.c: the one sorted table of stages.
 *
 * A stage is listed here only when it is finished: every parameter in its schema works.
 * tests/stages/registry_test.c checks the table is sorted and unique, that every stage has
 * schemas/<name>.json, tests/stages/<name>_test.c and a CMake entry, and that every schema
 * has a stage. */
#include "engine/registry.h"

#include <string.h>

#include "stages/glue/artifact.h"
#include "stages/stages.h"

extern const uf_schema_src uf_embedded_schemas[];
extern const size_t uf_embedded_schemas_count;

static const uf_stage kStages[] = {
    /* {name, version, summary, inputs, outputs, run} — keep sorted by name */
    {"apply_optimized_sphere_rotation_from_weights", 1, "rotate a sphere by the optimised matrix and the quarter turn about z (apply_optimized_sphere_rotation_from_weights)", apply_optimized_sphere_rotation_from_weights_inputs, apply_optimized_sphere_rotation_from_weights_outputs, apply_optimized_sphere_rotation_from_weights_run},
    {"area_distortion_flow_relax_sphere", 1, "equiareal sphere: relax the area distortion of a sphere against S_ref, picked at the first rise of the mean distortion", area_distortion_flow_relax_sphere_inputs, area_distortion_flow_relax_sphere_outputs, area_distortion_flow_relax_sphere_run},
    {"attract_surface_mesh", 1, "pull a surface onto a reference surface with the shrinkwrap's active contour (a punch-out round's second half)", attract_surface_mesh_inputs, attract_surface_mesh_outputs, attract_surface_mesh_run},
    {"compute_mean_curvature", 1, "mean curvature at mesh vertices by quadric fitting on k-rings (libigl principal_curvature)", compute_mean_curvature_inputs, compute_mean_curvature_outputs, compute_mean_curvature_run},
    {"compute_mean_curvature_from_binary", 1, "mean curvature at mesh vertices from the signed distance of a binary", compute_mean_curvature_from_binary_inputs, compute_mean_curvature_from_binary_outputs, compute_mean_curvature_from_binary_run},
    {"conformalized_mean_curvature_flow", 1, "conformalized mean curvature flow of a surface, every iteration and the convergence measures", conformalized_mean_curvature_flow_inputs, conformalized_mean_curvature_flow_outputs, conformalized_mean_curvature_flow_run},
    {"curvature_weights", 1, "the seed's Step 4 weights: 0.5*[H_Sref > c] + 0.5*[H_S > c] per vertex, and the signed weights", curvature_weights_inputs, curvature_weights_outputs, curvature_weights_run},
    {"find_all_curvature_cutoff_index", 1, "change points of the flow's Gaussian-curvature curve (peaks of |curve - moving average|)", find_all_curvature_cutoff_index_inputs, find_all_curvature_cutoff_index_outputs, find_all_curvature_cutoff_index_run},
    {"get_colors", 1, "colour a mesh by a vertex scalar through a matplotlib colormap (get_colors)", get_colors_inputs, get_colors_outputs, get_colors_run},
    {"incremental_isotropic_remesh", 1, "isotropic remeshing of a surface with CGAL (Botsch-Kobbelt split, collapse, flip, relax, project)", incremental_isotropic_remesh_inputs, incremental_isotropic_remesh_outputs, incremental_isotropic_remesh_run},
    {"iterative_tutte_spherical_map", 1, "conformal sphere of a genus-0 mesh: radial projection, then Tutte smoothing with the robust mass until no face is inverted", iterative_tutte_spherical_map_inputs, iterative_tutte_spherical_map_outputs, iterative_tutte_spherical_map_run},
    {"marching_cubes_mesh_binary", 1, "surface of a binary volume: presmooth, marching cubes, clean-up, components, CGAL or ACVD remesh, minimum size by subdivision", marching_cubes_mesh_binary_inputs, marching_cubes_mesh_binary_outputs, marching_cubes_mesh_binary_run},
    {"mean_curvature_binary", 1, "mean curvature volume, normals and signed distance of a binary", mean_curvature_binary_inputs, mean_curvature_binary_outputs, mean_curvature_binary_run},
    {"measure_parameterization_distortion", 1, "quasi-conformal error, area distortion, MIPS and angle distortion between a surface and its map", measure_parameterization_distortion_inputs, measure_parameterization_distortion_outputs, measure_parameterization_distortion_run},
    {"measure_props_trimesh", 1, "convex, volume, watertight, orientability, euler_number and genus of a mesh", measure_props_trimesh_inputs, measure_props_trimesh_outputs, measure_props_trimesh_run},
    {"optimize_sphere_rotation_from_weights", 1, "weighted principal axes of a sphere parameterisation: the reference's det -1 rotation and extra_rotate_bool", optimize_sphere_rotation_from_weights_inputs, optimize_sphere_rotation_from_weights_outputs, optimize_sphere_rotation_from_weights_run},
    {"read_mesh", 1, "read a surface mesh (OBJ, OFF, PLY), optionally only its largest component", read_mesh_inputs, read_mesh_outputs, read_mesh_run},
    {"remove_nonshrinkwrap_triangles", 1, "punch the non-converged parts (poor, large, far from the reference, not convex) out of a shrinkwrap and fan-stitch the holes", remove_nonshrinkwrap_triangles_inputs, remove_nonshrinkwrap_triangles_outputs, remove_nonshrinkwrap_triangles_run},
    {"savemat", 1, "gather fields of records and named numbers into one record (scipy.io.savemat glue)", savemat_inputs, savemat_outputs, savemat_run},
    {"select_cmcf_reference", 1, "pick the cMCF reference iteration, its mesh, the measures with ind/inds and the convergence plot", select_cmcf_reference_inputs, select_cmcf_reference_outputs, select_cmcf_reference_run},
    {"select_genus0_reference", 1, "pick the closest genus-0 shrinkwrap iterate and remesh it isotropically (the seed's argmin)", select_genus0_reference_inputs, select_genus0_reference_outputs, select_genus0_reference_run},
    {"shrinkwrap_genus0_basic", 1, "genus-0 shrinkwrap of a surface with handles: alpha-wrap start, attraction field, active contour", shrinkwrap_genus0_basic_inputs, shrinkwrap_genus0_basic_outputs, shrinkwrap_genus0_basic_run},
    {"synthetic_cell", 1, "a synthetic blebbing cell (ellipsoid, blebs, filopodia, tunnels) as a 0/1 volume and its surface", synthetic_cell_inputs, synthetic_cell_outputs, synthetic_cell_run},
    {"transfer_mesh_measurements", 1, "vertex scalars and labels of a source surface onto a target mesh through closest points and barycentric interpolation", transfer_mesh_measurements_inputs, transfer_mesh_measurements_outputs, transfer_mesh_measurements_run},
    {"uniform_distortion_flow_relax_sphere", 1, "relax a sphere towards uniform triangle areas (the 2025 alternative to the area-distortion flow)", uniform_distortion_flow_relax_sphere_inputs, uniform_distortion_flow_relax_sphere_outputs, uniform_distortion_flow_relax_sphere_run},
    {"uv_map_sphere_surface_parameterization", 1, "equirectangular uv map of a surface through its sphere: closest-point match, barycentric pull-back, aspect-ratio optimised width", uv_map_sphere_surface_parameterization_inputs, uv_map_sphere_surface_parameterization_outputs, uv_map_sphere_surface_parameterization_run},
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
    out->load = NULL;
}
