# tests/data/bad/results_is_a_list.yaml: results given as a list
# expect: 2 "expected a string for 'results', got a sequence"
results: [a]
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
