# tests/data/bad/duplicate_param.yaml: the same param twice
# expect: 2 "duplicate key 'meshfile'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off, meshfile: x.obj}
