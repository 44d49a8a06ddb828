# tests/data/bad/param_infinite.yaml: an infinite number where a finite one is needed
# expect: 2 "expected a finite number for 'delta', got '.inf'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: surface.mesh}
    params: {delta: .inf}
