# tests/data/bad/param_bool_as_int.yaml: an integer for a boolean param
# expect: 2 "expected a boolean for 'keep_largest_only', got '3'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off, keep_largest_only: 3}
