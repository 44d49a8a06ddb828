# tests/data/bad/no_run.yaml: a stage without run
# expect: 2 "stage 'surface' has no 'run'"
stages:
  surface:
    params: {meshfile: ../blobby_3cc.off}
