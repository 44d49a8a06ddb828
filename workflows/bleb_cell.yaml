# workflows/bleb_cell.yaml: u-Unwrap3D's "Example 1: Cell with blebs" as a workflow.
#
# Each stage is one call of the seed notebook, with the seed's parameters; outputs are
# published under the seed's folder and file names.  Run it on another cell with
#     unwrapflow run workflows/bleb_cell.yaml --var meshfile=path/to/cell.obj
# (output names follow the mesh's base name, as the seed's `basefname`).
name: bleb_cell
description: "u-Unwrap3D Example 1: cell with blebs"
vars:
  meshfile: ../data/bleb_cell.obj
  basefname: "${meshfile:stem}"
  voxel_size: 0.160                  # µm per voxel
results: example_results/${basefname}

stages:
  # ---- 0. Read in the surface mesh -----------------------------------------------------
  surface:
    run: read_mesh
    params: {meshfile: "${meshfile}", keep_largest_only: true}

  binary:                            # "we don't have the binary, therefore we voxelize the mesh"
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pad: 25, dilate_ksize: 2, erode_ksize: 2, vol_shape: null}
    publish: {binary_image: Step0_input_surface_S/mesh_S_binary.tif}

  curvature:                         # measure the surface curvature from the binary
    run: compute_mean_curvature_from_binary
    inputs: {mesh: surface.mesh, binary: binary.binary}
    params: {smooth_gradient: 3, eps: 1.0e-12, invert_H: false, return_H_img: false}

  curvature_colors:
    run: get_colors
    inputs: {mesh: curvature.mesh}
    params: {scalar: H, colormap: Spectral_r, vmin: -1, vmax: 1, scale: "${voxel_size}"}
    publish: {mesh: Step0_input_surface_S/input_mesh_S.obj}

  curvature_stats:
    run: savemat
    inputs: {a: curvature.surf_H, b: curvature_colors.colors}
    params: {names: [voxel_size], values: ["${voxel_size}"], rename: ["colors=surf_H_colors"]}
    publish: {record: Step0_input_surface_S/curvature_stats.mat}

  # ---- 1. run cMCF to get reference shape ----------------------------------------------
  cmcf:                              # a slower flow than the standard workflow, to catch the transition
    run: conformalized_mean_curvature_flow
    inputs: {mesh: curvature_colors.mesh}
    params: {max_iter: 50, rescale_output: true, delta: 1.0e-4, conformalize: true,
             robust_L: false, mollify_factor: 1.0e-5, solver: pardiso}
    publish: {iterations: "Step1_cMCF_reference/MCF_iterations_${basefname}.mat"}

  cutoff:                            # the change point of the Gaussian curvature curve
    run: find_all_curvature_cutoff_index
    inputs: {measures: cmcf.measures}
    params: {avg_fnc: nanmean, absval: true, winsize: 15, min_peak_height: 1.0e-7, min_peak_distance: 5}

  cmcf_reference:                    # cMCF_mesh_S = Usteps[..., inds[0]] (or 0), with S's colours
    run: select_cmcf_reference
    inputs: {mesh: curvature_colors.mesh, iterations: cmcf.iterations, measures: cmcf.measures, inds: cutoff.inds}
    publish:
      mesh: Step1_cMCF_reference/cMCF_mesh_S.obj
      measures: "Step1_cMCF_reference/MCF_convergence_measures_${basefname}.mat"
      plot: "Step1_cMCF_reference/MCF_iterations_${basefname}.png"   # the seed's file is a .png (see docs/COMPATIBILITY.md)
