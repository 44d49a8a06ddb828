# tests/data/bad/vars_is_a_list.yaml: vars as a list
# expect: 2 "expected a mapping for 'vars', got a sequence"
vars: [a]
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
