# tests/data/bad/plot_tetrahedron.yaml: a tetrahedron as the input mesh: the cMCF convergence curve is constant up to round-off and the plot's tick loop never advanced (a hang growing without bound); now a plot
# expect: 0 "ran     cmcf_reference (select_cmcf_reference)"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: tetrahedron.off}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: surface.mesh}
    params: {max_iter: 10}
  cutoff:
    run: find_all_curvature_cutoff_index
    inputs: {measures: cmcf.measures}
  cmcf_reference:
    run: select_cmcf_reference
    inputs: {mesh: surface.mesh, iterations: cmcf.iterations, measures: cmcf.measures, inds: cutoff.inds}
    publish: {plot: convergence.png}
