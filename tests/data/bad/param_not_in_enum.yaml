# tests/data/bad/param_not_in_enum.yaml: a value outside a param's choices
# expect: 2 "expected one of 'pardiso', 'scipy', 'cholmod', 'cholmod-pcg' for 'solver', got 'foo'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: surface.mesh}
    params: {solver: foo}
