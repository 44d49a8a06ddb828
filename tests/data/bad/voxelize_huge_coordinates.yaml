# tests/data/bad/voxelize_huge_coordinates.yaml: a mesh with coordinates of 1e300 (it died by SIGSEGV in voxelize): the grid it needs is refused, with the size
# expect: 1 "FAILED  binary:" "coordinates up to 1e+300 on axis 0"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: huge_coordinates.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
