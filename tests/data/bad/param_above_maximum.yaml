# tests/data/bad/param_above_maximum.yaml: a param over its maximum
# expect: 2 "'dilate_ksize' must be at most 64, got '65'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {dilate_ksize: 65}
