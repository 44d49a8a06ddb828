# tests/data/bad/unknown_var_modifier.yaml: a modifier that does not exist
# expect: 2 "unknown var modifier ':ext'"
vars: {meshfile: ../blobby_3cc.off}
stages:
  surface:
    run: read_mesh
    params: {meshfile: "${meshfile:ext}"}
