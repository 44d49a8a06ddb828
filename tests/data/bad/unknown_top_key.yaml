# tests/data/bad/unknown_top_key.yaml: a misspelt top-level key
# expect: 2 "unknown top-level key 'stage'" "did you mean 'stages'?"
stage:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
