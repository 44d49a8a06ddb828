# workflows/genus0_cell.yaml: the seed's Steps 0–3 on a genus-0 cell.
#
# The seed's own cell (workflows/bleb_cell.yaml, data/bleb_cell.obj) has genus 2 and needs the
# genus-0 shrinkwrap before it can be mapped to a sphere; for a cell whose cMCF reference is
# already genus 0 the seed skips the shrinkwrap and goes on as below.  This file extends the
# seed workflow (Steps 0 and 1 come from it) and adds the rest of Step 1 and Steps 2–3:
#     unwrapflow run workflows/genus0_cell.yaml [--var meshfile=cell.obj]
extends: bleb_cell.yaml
name: genus0_cell
description: "u-Unwrap3D Example 1, Steps 0-3, on a genus-0 cell"
vars:
  meshfile: ../data/bleb_cell_genus0.obj

stages:
  # ---- 1 (continued). The genus-0 reference S_ref, re-extracted as the seed does ----------
  sref_binary:                       # voxelize the reference with mesh_S_binary's shape
    run: voxelize_image_mesh_pts
    inputs: {mesh: cmcf_reference.mesh, like: binary.binary}
    params: {dilate_ksize: 3, erode_ksize: 1}

  sref:                              # marching cubes + CGAL isotropic remesh
    run: marching_cubes_mesh_binary
    inputs: {binary: sref_binary.binary}
    params: {presmooth: 1.0, contourlevel: 0.5, remesh: true, remesh_method: CGAL,
             remesh_samples: 0.25, predecimate: false, min_mesh_size: 10000}

  sref_props:                        # the seed prints these: genus 0 is required from here on
    run: measure_props_trimesh
    inputs: {mesh: sref.mesh}
    params: {main_component: true, clean: true}

  sref_curvature:                    # transfer surf_H from cMCF_mesh_S onto S_ref
    run: transfer_mesh_measurements
    inputs: {source: cmcf_reference.mesh, target: sref.mesh}
    params: {scalars: [H]}

  sref_colors:
    run: get_colors
    inputs: {mesh: sref_curvature.mesh}
    params: {scalar: H, colormap: Spectral_r, vmin: -1, vmax: 1, scale: "${voxel_size}"}
    publish: {mesh: Step1_cMCF_reference/unwrap_cMCF_Sref_mesh.obj}

  sref_stats:
    run: savemat
    inputs: {a: curvature.surf_H, b: sref_curvature.target_scalars}
    params: {rename: ["H=surf_H_remapped"]}
    publish: {record: Step1_cMCF_reference/curvature_stats_genus0_Sref.mat}

  # ---- 2. Conformal spherical parameterization ------------------------------------------
  conformal:
    run: iterative_tutte_spherical_map
    inputs: {mesh: sref_colors.mesh}
    params: {deltaL: 5.0e-3, min_iter: 5, max_iter: 25, mollify_factor: 1.0e-5, scale: 1.0}
    publish: {mesh: "Step2_conformal_sphere/conformal_sphere_param_Sref_${basefname}.obj"}

  # ---- 3. Equiareal spherical parameterization ------------------------------------------
  equiareal:
    run: area_distortion_flow_relax_sphere
    inputs: {mesh: conformal.mesh, mesh_orig: sref_colors.mesh}
    params: {max_iter: 500, delta: 0.1, stepsize: 1, debugviz: false}
    publish:
      mesh: "Step3_equiareal_sphere/equiareal_sphere_param_Sref_${basefname}.obj"
      plot: "Step3_equiareal_sphere/area-distortion_relax_iterations_${basefname}.svg"

  # ---- 4. UV map ----------------------------------------------------------------------------
  sref_H:                            # H_Sref = compute_mean_curvature(S_ref, radius=5)
    run: compute_mean_curvature
    inputs: {mesh: sref_colors.mesh}
    params: {radius: 5, scalar: H_mean}

  weights:                           # 0.5·[H_Sref > c] + 0.5·[H_S > c], c = curvature_cutoff_voxels
    run: curvature_weights
    inputs: {mesh: sref_H.mesh}
    params: {curvature_cutoff_voxels: 0.01, H_Sref: H_mean, H_S: H}

  rotation:                          # weighted eigendecomposition for the optimal rotation
    run: optimize_sphere_rotation_from_weights
    inputs: {sphere_mesh: equiareal.mesh, weights: weights.weights}
    params: {weights: weights, signed_weights_to_orient: weights_proj}

  rotated:
    run: apply_optimized_sphere_rotation_from_weights
    inputs: {sphere_mesh: equiareal.mesh, rotation: rotation.rotation}
    params: {additional_rotation_angle_degrees: 0}

  uv:                                # uv map, and the curvature colours of S_ref mapped onto it
    run: uv_map_sphere_surface_parameterization
    inputs: {sphere_mesh: rotated.mesh, surface_mesh: sref_colors.mesh}
    params: {uv_grid_size: 256, optimize_aspect_ratio: true, aspect_ratio_method: length_ratio,
             length_ratio_avg_fn: nanmedian, h_opt: null, surface_measurements_scalars: [rgb]}
    publish: {image: [Step4_uv_map/uv_H_color.tif, Step4_uv_map/uv_H_color.png]}

  uv_params:
    run: savemat
    inputs: {a: uv.match, b: rotation.rotation, c: weights.weights}
    publish: {record: Step4_uv_map/uv_mapping_params.mat}
