# tests/data/bad/shrinkwrap_unused_params_warn.yaml: arguments the reference accepts and never reads (tightest_genus0_initial, noprogress_prop_mesh), set to other than their defaults: a one-line warning each, at run time, also when a genus-0 input skips the shrinkwrap
# expect: 0 "warning shrinkwrap: 'tightest_genus0_initial' is set to 'false' but has no effect" "warning shrinkwrap: 'noprogress_prop_mesh' is set to 'false' but has no effect"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../sphere966.off}
  shrinkwrap:
    run: shrinkwrap_genus0_basic
    inputs: {mesh: surface.mesh}
    params: {tightest_genus0_initial: false, noprogress_prop_mesh: false}
