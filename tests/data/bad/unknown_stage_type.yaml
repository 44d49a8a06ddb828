# tests/data/bad/unknown_stage_type.yaml: a misspelt stage type
# expect: 2 "unknown stage type 'read_msh'" "did you mean 'read_mesh'?"
stages:
  surface:
    run: read_msh
    params: {meshfile: ../blobby_3cc.off}
