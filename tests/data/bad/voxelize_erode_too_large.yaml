# tests/data/bad/voxelize_erode_too_large.yaml: an erosion wider than the solid (erode_ksize 12 on a 20-voxel cube) empties it; the message blamed dilate_ksize and pitch, now erode_ksize
# expect: 1 "FAILED  binary: erode_ksize 12 erodes the solid away" "lower erode_ksize"
# cmd: run
# args: --set binary.erode_ksize=12
stages:
  surface:
    run: read_mesh
    params: {meshfile: cube.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
