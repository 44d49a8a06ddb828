# tests/data/bad/reference_wrong_type.yaml: a volume wired to a mesh input
# expect: 2 "input 'mesh' of 'voxelize_image_mesh_pts' takes a mesh, but 'binary.binary' is a volume"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
  again:
    run: voxelize_image_mesh_pts
    inputs: {mesh: binary.binary}
