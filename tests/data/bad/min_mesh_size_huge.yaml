# tests/data/bad/min_mesh_size_huge.yaml: min_mesh_size 2147483647 grew to 9.5 GB over 105 s before "out of memory"; refused at load, with the limit
# expect: 2 "'min_mesh_size' must be at most 20000000, got '2147483647'"
# args: --set sref.min_mesh_size=2147483647
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
  sref:
    run: marching_cubes_mesh_binary
    inputs: {binary: binary.binary}
