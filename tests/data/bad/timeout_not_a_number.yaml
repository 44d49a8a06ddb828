# tests/data/bad/timeout_not_a_number.yaml: a timeout in words
# expect: 2 "expected a number of seconds for 'timeout'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    timeout: soon
