# tests/data/bad/name_through_var.yaml: a var that makes the name a path
# expect: 2 "workflow name 'a/b' is not a plain name"
vars: {n: a/b}
name: ${n}
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
