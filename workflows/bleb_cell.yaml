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
