# tests/data/bad/reference_to_unknown_stage.yaml: a reference to a misspelt stage
# expect: 2 "unknown stage 'surfce'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surfce.mesh}
