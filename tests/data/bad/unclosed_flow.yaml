# tests/data/bad/unclosed_flow.yaml: a flow mapping never closed
# expect: 2 "invalid yaml"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off
