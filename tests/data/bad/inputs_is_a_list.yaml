# tests/data/bad/inputs_is_a_list.yaml: inputs as a list
# expect: 2 "expected a mapping for 'inputs', got a sequence"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: [surface.mesh]
