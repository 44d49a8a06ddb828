# tests/data/bad/attract_unused_params_warn.yaml: attract_surface_mesh's arguments that the reference accepts and never reads (the genus0_* family, tightest_genus0_initial, noprogress_prop_mesh) warn at run time when set, on a small run (one epoch)
# expect: 0 "warning attract: 'genus0_alpha_frac' is set to '0.3' but has no effect" "warning attract: 'genus0_alpha_auto' is set to 'true'" "warning attract: 'genus0_offset' is set to '0.2'" "warning attract: 'genus0_tol' is set to '0.01'" "warning attract: 'tightest_genus0_initial' is set to 'false'" "warning attract: 'noprogress_prop_mesh' is set to 'false'"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: cube.off}
  attract:
    run: attract_surface_mesh
    inputs: {mesh_in: surface.mesh, mesh_ref: surface.mesh}
    params: {genus0_alpha_frac: 0.3, genus0_alpha_auto: true, genus0_offset: 0.2, genus0_tol: 0.01,
             tightest_genus0_initial: false, noprogress_prop_mesh: false, total_shrinkwrap_iters: 2, remesh_iters: 2,
             min_size: 1000, voxelize_padsize: 5, extra_pad: 5, GVF_iterations: 2}
