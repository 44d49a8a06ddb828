# tests/data/bad/unclosed_quote.yaml: a quoted string never closed
# expect: 2 "invalid yaml"
stages:
  surface:
    run: read_mesh
    params: {meshfile: "../blobby_3cc.off}
