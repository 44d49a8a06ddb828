# tests/data/bad/unknown_param.yaml: a misspelt param
# expect: 2 "'read_mesh' has no parameter 'keep_largest'" "its parameters are 'meshfile', 'keep_largest_only'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off, keep_largest: true}
