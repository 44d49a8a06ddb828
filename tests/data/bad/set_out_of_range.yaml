# tests/data/bad/set_out_of_range.yaml: --set below a minimum
# expect: 2 "pad" "in override '--set binary.pad=-3'"
# args: --set binary.pad=-3
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
