# tests/data/bad/unknown_input_port.yaml: a misspelt input port
# expect: 2 "'voxelize_image_mesh_pts' has no input 'msh'" "did you mean 'mesh'?"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {msh: surface.mesh}
