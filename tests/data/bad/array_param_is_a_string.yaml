# tests/data/bad/array_param_is_a_string.yaml: a string for an array param
# expect: 2 "expected a list or null for 'vol_shape', got 'big'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {vol_shape: big}
