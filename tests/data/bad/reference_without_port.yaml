# tests/data/bad/reference_without_port.yaml: a reference without its port
# expect: 2 "expected 'stage.port' for input 'mesh', got 'surface'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface}
