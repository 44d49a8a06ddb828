# tests/data/bad/flow_uniform_stepsize_huge.yaml: uniform_distortion_flow_relax_sphere with stepsize 1e300 breaks down at its first update and returned the input sphere unchanged with exit 0; now a failure naming stepsize and delta
# expect: 1 "FAILED  uniform: the flow broke down at its first update" "'stepsize' (1e+300) is too large"
# cmd: run
# args: --set uniform.stepsize=1e300
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../sphere966.off}
  conformal:
    run: iterative_tutte_spherical_map
    inputs: {mesh: surface.mesh}
  uniform:
    run: uniform_distortion_flow_relax_sphere
    inputs: {mesh: conformal.mesh}
    params: {max_iter: 20}
