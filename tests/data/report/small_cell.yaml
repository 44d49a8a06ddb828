# tests/data/report/small_cell.yaml: a small genus-0 cell through Steps 1-4 of the seed
# (cMCF and its change points, the conformal and equiareal spheres, their distortion, the uv
# map) and one stage that fails, for the report, crate and export tests
# (tests/e2e/report_browser_test.c).  Runs in about a second.
name: small_cell
description: a small synthetic genus-0 cell through the seed's Steps 1-4, and a broken input
metadata:
  license: CC-BY-4.0
  version: "1"
  url: https://example.org/small_cell
  keywords: [test, u-Unwrap3D]
  authors: [{name: Ada Lovelace, orcid: 0000-0002-1825-0097, affiliation: Analytical Engines}]
  agent: {name: Grace Hopper, email: grace@example.org}
  date_created: 2026-12-01
  publisher: {name: Hedy Lamarr}
vars:
  relax_iters: 40
results: results/small_cell
stages:
  surface:
    run: synthetic_cell
    params: {body_radii: [14, 16, 15], n_blebs: 6, bleb_radius: [3, 5], seed: 3}
  H:
    run: compute_mean_curvature
    inputs: {mesh: surface.mesh}
    params: {radius: 3, scalar: H}
  colors:
    run: get_colors
    inputs: {mesh: H.mesh}
    params: {scalar: H, colormap: Spectral_r}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: colors.mesh}
    params: {max_iter: 15, delta: 5.0e-4}
  cutoff:
    run: find_all_curvature_cutoff_index
    inputs: {measures: cmcf.measures}
    params: {winsize: 5, min_peak_distance: 2}
  reference:
    run: select_cmcf_reference
    inputs: {mesh: colors.mesh, iterations: cmcf.iterations, measures: cmcf.measures, inds: cutoff.inds}
  props:
    run: measure_props_trimesh
    inputs: {mesh: reference.mesh}
  to_reference:                        # the input surface's distance to the reference
    run: transfer_mesh_measurements
    inputs: {source: reference.mesh, target: surface.mesh}
    params: {scalars: []}
  conformal:
    run: iterative_tutte_spherical_map
    inputs: {mesh: colors.mesh}
  equiareal:
    run: area_distortion_flow_relax_sphere
    inputs: {mesh: conformal.mesh, mesh_orig: colors.mesh}
    params: {max_iter: "${relax_iters}"}
  distortion:
    run: measure_parameterization_distortion
    inputs: {mesh: colors.mesh, param: equiareal.mesh}
  uv:
    run: uv_map_sphere_surface_parameterization
    inputs: {sphere_mesh: equiareal.mesh, surface_mesh: colors.mesh}
    params: {uv_grid_size: 96, surface_measurements_scalars: [rgb]}
    publish: {image: [Step4_uv_map/uv_H_color.png, Step4_uv_map/uv_H_color.tif]}
  broken:                              # fails: the file is not a mesh
    run: read_mesh
    params: {meshfile: not_a_mesh.obj}
  broken_props:                        # skipped: its input failed
    run: measure_props_trimesh
    inputs: {mesh: broken.mesh}
