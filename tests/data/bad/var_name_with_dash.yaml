# tests/data/bad/var_name_with_dash.yaml: a var name with a dash
# expect: 2 "invalid var name 'a-b'"
vars: {a-b: 1}
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
