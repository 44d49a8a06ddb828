# tests/data/bad/owner_debug_folder.yaml: publishing into debug/, which the engine keeps
# expect: 2 "is the engine's own: it writes 'debug/' there"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: debug/surface.obj}
