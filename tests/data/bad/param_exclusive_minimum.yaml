# tests/data/bad/param_exclusive_minimum.yaml: a param at its exclusive minimum
# expect: 2 "'pitch' must be greater than 0, got '0'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pitch: 0}
