# tests/data/bad/stage_id_with_dot.yaml: a stage id with a dot (references use the dot)
# expect: 2 "invalid stage id 'a.b'"
stages:
  a.b:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
