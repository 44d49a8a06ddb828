# tests/data/bad/missing_required_param.yaml: a required param left out
# expect: 2 "missing required parameter 'meshfile' of 'read_mesh'"
stages:
  surface:
    run: read_mesh
