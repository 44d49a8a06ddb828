# tests/data/bad/param_below_minimum.yaml: a param under its minimum
# expect: 2 "'pad' must be at least 0, got '-1'" "param_below_minimum.yaml:10:19"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pad: -1}
