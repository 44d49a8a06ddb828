# tests/data/bad/set_unknown_param.yaml: --set of a misspelt param
# expect: 2 "in override '--set surface.keep_largest=true'" "has no parameter 'keep_largest'"
# args: --set surface.keep_largest=true
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
