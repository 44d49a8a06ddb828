# tests/data/bad/param_string_for_int.yaml: a quoted number for an integer param
# expect: 2 "expected an integer for 'pad', got the string '25'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pad: "25"}
