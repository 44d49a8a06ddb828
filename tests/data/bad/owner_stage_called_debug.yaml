# tests/data/bad/owner_stage_called_debug.yaml: a stage whose default paths fall in debug/
# expect: 2 "results path 'debug/mesh.ply'" "its default path"
stages:
  debug:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
