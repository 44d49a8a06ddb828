# tests/data/bad/stage_id_with_space.yaml: a stage id with a space
# expect: 2 "invalid stage id 'my surface'"
stages:
  "my surface":
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
