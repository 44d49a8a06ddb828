# tests/data/bad/unknown_stage_key.yaml: a misspelt key in a stage
# expect: 2 "unknown key 'parms' in stage 'surface'" "did you mean 'params'?"
stages:
  surface:
    run: read_mesh
    parms: {meshfile: ../blobby_3cc.off}
