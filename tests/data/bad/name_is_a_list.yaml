# tests/data/bad/name_is_a_list.yaml: a name given as a list
# expect: 2 "expected a string for 'name', got a sequence"
name: [a]
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
