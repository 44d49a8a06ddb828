# tests/data/bad/reference_to_unknown_port.yaml: a reference to a misspelt output
# expect: 2 "'read_mesh' has no output 'msh'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.msh}
