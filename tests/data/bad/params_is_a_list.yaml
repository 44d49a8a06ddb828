# tests/data/bad/params_is_a_list.yaml: params as a list
# expect: 2 "expected a mapping for 'params', got a sequence"
stages:
  surface:
    run: read_mesh
    params: [../blobby_3cc.off]
