# tests/data/bad/voxelize_pad_huge.yaml: a pad of 1e6 voxels (a grid of 2e6 voxels a side): refused at load, with the limit
# expect: 2 "'pad' must be at most 1000, got '1000000'" "voxelize_pad_huge.yaml:10:19"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pad: 1000000}
