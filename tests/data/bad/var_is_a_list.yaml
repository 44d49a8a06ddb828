# tests/data/bad/var_is_a_list.yaml: a var whose value is a list
# expect: 2 "expected a scalar for var 'a'"
vars: {a: [1]}
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
