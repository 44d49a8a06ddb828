# tests/data/bad/publish_bad_extension.yaml: a mesh published as .stl
# expect: 2 "expected a path ending in '.ply', '.obj' or '.off'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: x.stl}
