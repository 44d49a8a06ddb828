# workflows/bleb_cell.yaml: u-Unwrap3D's "Example 1: Cell with blebs" as a workflow.
#
# Each stage is one call of the seed notebook, with the seed's parameters; outputs are
# published under the seed's folder and file names (every one of the seed's files, and only
# the outputs listed here: the rest stays in the cache, see `unwrapflow show` and
# `run --publish-all`).  Beyond the seed's files: a .ply beside each mesh people look at
# (Debian's MeshLab 2020.09 opens PLY, not OBJ: docs/data.md), the SVG of each plot, PNG
# previews of the TIFF images, and the tutorial's Step 7.  Run it on another cell with
#     unwrapflow run workflows/bleb_cell.yaml --var meshfile=path/to/cell.obj
# (output names follow the mesh's base name, as the seed's `basefname`).
#
# Colours are display data and stay out of the geometry path: cMCF, the shrinkwrap, the
# sphere maps and the topographic flow take uncoloured meshes, and set_vertex_colors stages
# join their outputs to get_colors' colours where the coloured mesh is published.  So a
# change of colour scale (--var voxel_size=..., vmin, vmax, colormap) reruns only the colour
# and export stages (docs/workflow-format.md, "Display data").
name: bleb_cell
description: "u-Unwrap3D Example 1: cell with blebs"
vars:
  meshfile: ../data/bleb_cell.obj
  basefname: "${meshfile:stem}"
  voxel_size: 0.160                  # µm per voxel of the mesh: one number, or [z, y, x]
                                     # (the stages below take its finest axis, ${voxel_size:min})
results: example_results/${basefname}

stages:
  # ---- 0. Read in the surface mesh -----------------------------------------------------
  surface:
    run: read_mesh
    params: {meshfile: "${meshfile}", keep_largest_only: true}

  binary:                            # "we don't have the binary, therefore we voxelize the mesh"
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pad: 25, dilate_ksize: 2, erode_ksize: 2, vol_shape: null, voxel_size: "${voxel_size:min}"}
    publish: {binary_image: Step0_input_surface_S/mesh_S_binary.tif}

  curvature:                         # measure the surface curvature from the binary
    run: compute_mean_curvature_from_binary
    inputs: {mesh: surface.mesh, binary: binary.binary}
    params: {smooth_gradient: 3, eps: 1.0e-12, invert_H: false, return_H_img: false}

  curvature_colors:
    run: get_colors
    inputs: {mesh: curvature.mesh}
    params: {scalar: H, colormap: Spectral_r, vmin: -1, vmax: 1, scale: "${voxel_size:min}"}
    publish: {mesh: [Step0_input_surface_S/input_mesh_S.obj, Step0_input_surface_S/input_mesh_S.ply]}

  curvature_stats:
    run: savemat
    inputs: {a: curvature.surf_H, b: curvature_colors.colors}
    params: {names: [voxel_size], values: ["${voxel_size:min}"], rename: ["colors=surf_H_colors"]}
    publish: {record: Step0_input_surface_S/curvature_stats.mat}

  # ---- 1. run cMCF to get reference shape ----------------------------------------------
  cmcf:                              # a slower flow than the standard workflow, to catch the transition
    run: conformalized_mean_curvature_flow
    inputs: {mesh: curvature.mesh}     # geometry stages take uncoloured meshes (see the note at the top)
    params: {max_iter: 50, rescale_output: true, delta: 1.0e-4, conformalize: true,
             robust_L: false, mollify_factor: 1.0e-5, solver: pardiso}
    publish: {iterations: "Step1_cMCF_reference/MCF_iterations_${basefname}.mat"}

  cutoff:                            # the change point of the Gaussian curvature curve
    run: find_all_curvature_cutoff_index
    inputs: {measures: cmcf.measures}
    params: {avg_fnc: nanmean, absval: true, winsize: 15, min_peak_height: 1.0e-7, min_peak_distance: 5}

  cmcf_reference:                    # cMCF_mesh_S = Usteps[..., inds[0]] (or 0)
    run: select_cmcf_reference
    inputs: {mesh: curvature.mesh, iterations: cmcf.iterations, measures: cmcf.measures, inds: cutoff.inds}
    publish:
      measures: "Step1_cMCF_reference/MCF_convergence_measures_${basefname}.mat"
      plot: "Step1_cMCF_reference/MCF_iterations_${basefname}.png"   # the seed's file is a .png (see docs/COMPATIBILITY.md)

  cmcf_reference_colors:             # cMCF_mesh_S = mesh_S.copy(): with S's colours
    run: set_vertex_colors
    inputs: {mesh: cmcf_reference.mesh, colors: curvature_colors.colors}
    publish: {mesh: [Step1_cMCF_reference/cMCF_mesh_S.obj, Step1_cMCF_reference/cMCF_mesh_S.ply]}

  # ---- 1 (continued). Genus-0 shrinkwrap, when cMCF_mesh_S is not genus 0 ----------------
  shrinkwrap:                        # skipped (only `iterations` written) when the Euler number is 2
    run: shrinkwrap_genus0_basic
    inputs: {mesh: cmcf_reference.mesh}
    params: {use_GVF: true, GVF_mu: 0.01, GVF_iterations: 15, voxelize_padsize: 50,
             voxelize_dilate_ksize: 3, voxelize_erode_ksize: 2, extra_pad: 25,
             genus0_alpha_frac: 0.15, genus0_alpha_auto: true, genus0_tol: 1.0e-3,
             total_shrinkwrap_iters: 100, decay_rate: 0.75, remesh_iters: 10, conformalize: false,
             min_size: 40.0e+3, upsample: 1, min_lr: 0.24, make_manifold: false, watertight_fraction: 0.1,
             deltaL: 5.0e-4, alpha: 0.1, beta: 0.5,
             solver: pardiso, curvature_weighting: false, debugviz: true}
    publish:
      mesh: ["Step1_cMCF_reference/shrinkwrap_${basefname}_cMCF-Sref.obj",
             "Step1_cMCF_reference/shrinkwrap_final-iter_${basefname}_cMCF-Sref.obj"]
      watertight_in: "Step1_cMCF_reference/input_Sref_to_shrinkwrapping_${basefname}.obj"
      genus0: "Step1_cMCF_reference/initial_genus0_shrinkwrap_Sref_${basefname}.obj"

  # n_punchout_refinements = 0 in the seed.  A round is two stages; for n rounds, repeat them
  # with the previous round's attract.mesh / attract.iterations as mesh_in / history:
  #   punchout_1:  {run: remove_nonshrinkwrap_triangles, inputs: {mesh_in: shrinkwrap.mesh,
  #                 mesh_ref: cmcf_reference.mesh}, params: {q_thresh: 0.1, max_dist_cutoff: 1.25,
  #                 sigma_dist_cutoff: 2, sigma_area_cutoff: 2, nearest_k: 1, dilate_voxels: 3,
  #                 erode_voxels: 1, minsize: 10}}
  #   attract_1:   {run: attract_surface_mesh, inputs: {mesh_in: punchout_1.mesh,
  #                 mesh_ref: cmcf_reference.mesh, history: shrinkwrap.iterations},
  #                 params: {use_GVF: true, GVF_mu: 0.01, GVF_iterations: 15, voxelize_padsize: 50,
  #                 voxelize_dilate_ksize: 2, voxelize_erode_ksize: 2, extra_pad: 25,
  #                 total_shrinkwrap_iters: 100, decay_rate: 1.0, remesh_iters: 10,
  #                 min_size: 80000, min_lr: 0.24, alpha: 0.1, beta: 0.5},
  #                 publish: {mesh: "Step1_cMCF_reference/shrinkwrap_final-iter_${basefname}_cMCF-Sref.obj"}}
  # and give the last round's iterations to genus0_reference below.
  genus0_reference:                  # argmin chamfer (genus 0 checked), isotropic remesh
    run: select_genus0_reference
    inputs: {iterations: shrinkwrap.iterations}
    params: {remesh: true, n_iters: 5}
    publish: {mesh: ["Step1_cMCF_reference/final_shrinkwrap_${basefname}_cMCF_Sref.obj",
                     "Step1_cMCF_reference/final_shrinkwrap_${basefname}_cMCF_Sref.ply"]}

  # ---- The genus-0 reference S_ref, re-extracted as the seed does ---------------------------
  sref_binary:                       # voxelize the reference with mesh_S_binary's shape
    run: voxelize_image_mesh_pts
    inputs: {mesh: genus0_reference.mesh, like: binary.binary}
    params: {dilate_ksize: 3, erode_ksize: 1}

  sref:                              # marching cubes + CGAL isotropic remesh
    run: marching_cubes_mesh_binary
    inputs: {binary: sref_binary.binary}
    params: {presmooth: 1.0, contourlevel: 0.5, remesh: true, remesh_method: CGAL,
             remesh_samples: 0.25, predecimate: false, min_mesh_size: 10000}

  sref_props:                        # the seed prints these: genus 0 is required from here on
    run: measure_props_trimesh
    inputs: {mesh: sref.mesh}
    params: {main_component: true, clean: true, voxel_size: "${voxel_size:min}"}

  input_to_sref:                     # how far the input surface S lies from S_ref (the report's panel)
    run: transfer_mesh_measurements
    inputs: {source: sref.mesh, target: surface.mesh}
    params: {scalars: []}

  sref_curvature:                    # transfer surf_H from cMCF_mesh_S onto S_ref
    run: transfer_mesh_measurements
    inputs: {source: cmcf_reference.mesh, target: sref.mesh}
    params: {scalars: [H]}

  sref_colors:
    run: get_colors
    inputs: {mesh: sref_curvature.mesh}
    params: {scalar: H, colormap: Spectral_r, vmin: -1, vmax: 1, scale: "${voxel_size:min}"}
    publish: {mesh: [Step1_cMCF_reference/unwrap_cMCF_Sref_mesh.obj, Step1_cMCF_reference/unwrap_cMCF_Sref_mesh.ply]}

  sref_stats:
    run: savemat
    inputs: {a: curvature.surf_H, b: sref_curvature.target_scalars}
    params: {rename: ["H=surf_H_remapped"]}
    publish: {record: Step1_cMCF_reference/curvature_stats_genus0_Sref.mat}

  # ---- 2. Conformal spherical parameterization ------------------------------------------
  conformal:
    run: iterative_tutte_spherical_map
    inputs: {mesh: sref_curvature.mesh}
    params: {deltaL: 5.0e-3, min_iter: 5, max_iter: 25, mollify_factor: 1.0e-5, scale: 1.0}

  conformal_colors:                  # conformal_sphere_mesh = cMCF_Sref_remesh.copy(): S_ref's colours
    run: set_vertex_colors
    inputs: {mesh: conformal.mesh, colors: sref_colors.colors}
    publish: {mesh: ["Step2_conformal_sphere/conformal_sphere_param_Sref_${basefname}.obj", "Step2_conformal_sphere/conformal_sphere_param_Sref_${basefname}.ply"]}

  # ---- 3. Equiareal spherical parameterization ------------------------------------------
  equiareal:
    run: area_distortion_flow_relax_sphere
    inputs: {mesh: conformal.mesh, mesh_orig: sref_curvature.mesh}
    params: {max_iter: 500, delta: 0.1, stepsize: 1, debugviz: false}
    publish:
      plot: ["Step3_equiareal_sphere/area-distortion_relax_iterations_${basefname}.png",   # the seed's file is a .png
             "Step3_equiareal_sphere/area-distortion_relax_iterations_${basefname}.svg"]   # and the same plot as vectors

  equiareal_colors:                  # the equiareal sphere, with S_ref's colours
    run: set_vertex_colors
    inputs: {mesh: equiareal.mesh, colors: sref_colors.colors}
    publish: {mesh: ["Step3_equiareal_sphere/equiareal_sphere_param_Sref_${basefname}.obj", "Step3_equiareal_sphere/equiareal_sphere_param_Sref_${basefname}.ply"]}

  # ---- 4. UV map ----------------------------------------------------------------------------
  sref_H:                            # H_Sref = compute_mean_curvature(S_ref, radius=5)
    run: compute_mean_curvature
    inputs: {mesh: sref_curvature.mesh}
    params: {radius: 5, scalar: H_mean, voxel_size: "${voxel_size:min}"}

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
    run: uv_map_sphere_surface_parameterization      # (reruns on a colour change: uv_map stays the same bytes)
    inputs: {sphere_mesh: rotated.mesh, surface_mesh: sref_colors.mesh}
    params: {uv_grid_size: 256, optimize_aspect_ratio: true, aspect_ratio_method: length_ratio,
             length_ratio_avg_fn: nanmedian, h_opt: null, surface_measurements_scalars: [rgb],
             voxel_size: "${voxel_size:min}"}
    publish: {image: [Step4_uv_map/uv_H_color.tif, Step4_uv_map/uv_H_color.png]}

  uv_params:
    run: savemat
    inputs: {a: uv.match, b: rotation.rotation, c: weights.weights}
    publish: {record: Step4_uv_map/uv_mapping_params.mat}

  # ---- 5. Build Topography space ----------------------------------------------------------
  topography:                        # S_uv grown outward along the EDT field, inward along the harmonic one
    run: build_topography_space_from_Suv
    inputs: {Sref_uv: uv.uv_map, Sref_binary: sref_binary.binary, outer_surf_pts: surface.mesh}
    params: {pad_size: 50, alpha_step: null, outer_n_dists: null, outer_pad_dist: 10,
             outer_method: forward_euler, outer_smooth_win_factor: 16, inner_n_dists: 25,
             inner_sdf_method: harmonic, inner_harmonic_ds: 4.0, inner_method: active_contours}

  topography_mat:                    # spio.savemat(topographic_volume_space.mat, {topographic_map, uv_map, N_inside, N_outside, alpha_step})
    run: savemat
    inputs: {va: topography.space, vb: uv.uv_map, a: topography.record}
    params: {rename: ["va=topographic_map", "vb=uv_map"]}
    publish: {record: Step5_topography_space/topographic_volume_space.mat}

  # ---- 6. Extract topographic surface ------------------------------------------------------
  topo_binary:                       # map the cell binary (mesh_S_binary) into topography space
    run: topographic_binary
    inputs: {space: topography.space, binary: binary.binary_image}
    publish:
      binary_image: Step6_topography_mesh/topography_binary.tif
      image: Step6_topography_mesh/topographic_binary_mid_cross_sections.png

  topo_mc:                           # mesh it, keep the largest component (an open sheet: no closing)
    run: marching_cubes_mesh_binary
    inputs: {binary: topo_binary.binary}
    params: {presmooth: 1.0, contourlevel: 0.5, keep_largest_only: true, remesh: true,
             remesh_method: CGAL, remesh_samples: 0.5, predecimate: false, min_mesh_size: 10000,
             upsamplemethod: inplane, close_at_border: false}

  topo_mesh:                         # if np.sign(topographic_mesh.volume) < 0: faces reversed
    run: orient_topographic_mesh
    inputs: {mesh: topo_mc.mesh}

  topo_xyz:                          # the (d, u, v) vertices mapped back to (x, y, z)
    run: uv_depth_pts3D_to_xyz_pts3D
    inputs: {uv_pts3D: topo_mesh.mesh, uv_depth_params: topography.space}

  topo_H_volume:                     # mean_curvature_binary(mesh_S_binary.transpose(2,1,0), smooth=3, mask=False)
    run: mean_curvature_binary
    inputs: {binary: binary.binary}
    params: {smooth: 3, mask: false}

  topo_H:                            # the curvature at the mapped vertices
    run: map_intensity_interp3
    inputs: {query: topo_xyz.mesh, I_ref: topo_H_volume.H}
    params: {points: [x, y, z], method: linear, cast_uint8: false, scalar: H}

  topo_colors:                       # coloured on [-1, 1] 1/um
    run: get_colors
    inputs: {mesh: topo_H.mesh}
    params: {scalar: H, colormap: Spectral_r, vmin: -1, vmax: 1, scale: "${voxel_size:min}"}
    publish: {mesh: ["Step6_topography_mesh/curvature_topographic_mesh_${basefname}.obj",
                     "Step6_topography_mesh/curvature_topographic_mesh_${basefname}.ply"]}

  # ---- 7. Topographic cMCF to flatten (the tutorial's Step 7) ------------------------------
  topo_flat:
    run: conformalized_mean_curvature_flow_topography
    inputs: {mesh: topo_H.mesh}
    params: {max_iter: 10, delta: 1.0e+4, conformalize: true, robust_L: true, mollify_factor: 1.0e-5}
    publish:
      iterations: "Step7_topographic_cMCF/Topo_cMCF_iterations_${basefname}.mat"
      measures: "Step7_topographic_cMCF/Topo_cMCF_convergence_measures_${basefname}.mat"

  topo_flat_colors:                  # the flattened mesh, with the topographic mesh's colours
    run: set_vertex_colors
    inputs: {mesh: topo_flat.mesh, colors: topo_colors.colors}
    publish: {mesh: ["Step7_topographic_cMCF/topo_cMCF_flow/curvature_final_${basefname}.obj", "Step7_topographic_cMCF/topo_cMCF_flow/curvature_final_${basefname}.ply"]}

  topo_flat_image:                   # the flattened mesh's colours on the (u, v) grid
    run: sample_flattened_topography
    inputs: {mesh: topo_flat_colors.mesh, space: topography.space}
    publish: {image: [Step7_topographic_cMCF/remapped_curvature_color.tif, Step7_topographic_cMCF/remapped_curvature_color.png]}
