# tests/data/bad/owner_batch_folder.yaml: a path that needs batch.csv to be a folder
# expect: 2 "is the engine's own: it writes 'batch.csv' there"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: batch.csv/surface.obj}
