/* stages/stages.h: the ports and run function of every built-in stage, for the table in
 * stages/registry.c.  Each stage file defines <name>_inputs, <name>_outputs, <name>_run. */
#ifndef UF_STAGES_STAGES_H
#define UF_STAGES_STAGES_H

#include "engine/stage.h"

#define UF_DECLARE_STAGE(name)                 \
    extern const uf_port name##_inputs[];      \
    extern const uf_port name##_outputs[];     \
    int name##_run(uf_stage_ctx *sc, uf_error *err)

/* keep sorted */
UF_DECLARE_STAGE(apply_optimized_sphere_rotation_from_weights);
UF_DECLARE_STAGE(area_distortion_flow_relax_sphere);
UF_DECLARE_STAGE(attract_surface_mesh);
UF_DECLARE_STAGE(compute_mean_curvature);
UF_DECLARE_STAGE(compute_mean_curvature_from_binary);
UF_DECLARE_STAGE(conformalized_mean_curvature_flow);
UF_DECLARE_STAGE(curvature_weights);
UF_DECLARE_STAGE(find_all_curvature_cutoff_index);
UF_DECLARE_STAGE(get_colors);
UF_DECLARE_STAGE(incremental_isotropic_remesh);
UF_DECLARE_STAGE(iterative_tutte_spherical_map);
UF_DECLARE_STAGE(marching_cubes_mesh_binary);
UF_DECLARE_STAGE(mean_curvature_binary);
UF_DECLARE_STAGE(measure_parameterization_distortion);
UF_DECLARE_STAGE(measure_props_trimesh);
UF_DECLARE_STAGE(optimize_sphere_rotation_from_weights);
UF_DECLARE_STAGE(read_mesh);
UF_DECLARE_STAGE(remove_nonshrinkwrap_triangles);
UF_DECLARE_STAGE(savemat);
UF_DECLARE_STAGE(select_cmcf_reference);
UF_DECLARE_STAGE(select_genus0_reference);
UF_DECLARE_STAGE(shrinkwrap_genus0_basic);
UF_DECLARE_STAGE(synthetic_cell);
UF_DECLARE_STAGE(transfer_mesh_measurements);
UF_DECLARE_STAGE(uniform_distortion_flow_relax_sphere);
UF_DECLARE_STAGE(uv_map_sphere_surface_parameterization);
UF_DECLARE_STAGE(voxelize_image_mesh_pts);

#endif
