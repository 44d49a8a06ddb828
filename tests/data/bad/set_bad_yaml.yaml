# tests/data/bad/set_bad_yaml.yaml: --set with a value that is not yaml
# expect: 2 "invalid yaml" "in override"
# args: --set 'binary.vol_shape=[1'
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
