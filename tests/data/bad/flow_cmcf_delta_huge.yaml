# tests/data/bad/flow_cmcf_delta_huge.yaml: cMCF with delta 1e300 collapses the mesh at step 1 (area 0: the reference stores NaN positions, and this ran with exit 0); now a failure naming delta
# expect: 1 "FAILED  cmcf:" "the first flow step collapsed the mesh" "'delta' (1e+300) is too large"
# cmd: run
# args: --set cmcf.delta=1e300
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../sphere966.off}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: surface.mesh}
    params: {max_iter: 5}
