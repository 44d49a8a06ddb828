# tests/data/bad/bad_tag_value.yaml: an !!int that is not an integer
# expect: 2 "is not a valid value for tag"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params: {pad: !!int lots}
