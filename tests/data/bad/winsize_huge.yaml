# tests/data/bad/winsize_huge.yaml: a moving window of 1e9 samples (it allocated 7.8 GB): refused at load, with the limit
# expect: 2 "'winsize' must be at most 1000000, got '1000000000'" "winsize_huge.yaml:13:23"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: surface.mesh}
  cutoff:
    run: find_all_curvature_cutoff_index
    inputs: {measures: cmcf.measures}
    params: {winsize: 1000000000}
