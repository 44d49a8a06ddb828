# tests/data/bad/owner_default_path.yaml: a publish path equal to another output's default path
# expect: 2 "results path 'binary/binary.tif' has two owners" "its default path" "its publish entry"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
  binary_image:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    publish: {binary_image: binary/binary.tif}
