# tests/data/bad/duplicate_stage.yaml: the same stage id twice
# expect: 2 "duplicate key 'surface'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
