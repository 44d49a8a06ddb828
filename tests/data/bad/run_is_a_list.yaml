# tests/data/bad/run_is_a_list.yaml: run given as a list
# expect: 2 "expected a string for 'run', got a sequence"
stages:
  surface:
    run: [read_mesh]
    params: {meshfile: ../blobby_3cc.off}
