# tests/data/bad/timeout_negative.yaml: a negative timeout
# expect: 2 "'timeout' must be at least 0"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    timeout: -1
