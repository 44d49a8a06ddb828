# tests/data/bad/set_unknown_stage.yaml: --set on a misspelt stage
# expect: 2 "unknown stage 'surfce'" "did you mean 'surface'?"
# args: --set surfce.keep_largest_only=true
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
