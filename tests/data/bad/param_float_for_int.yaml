# tests/data/bad/param_float_for_int.yaml: a fraction for an integer param
# expect: 2 "expected an integer for 'pad', got '2.5'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pad: 2.5}
