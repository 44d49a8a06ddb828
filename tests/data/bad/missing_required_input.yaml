# tests/data/bad/missing_required_input.yaml: a stage whose required input is not wired
# expect: 2 "stage 'binary' needs input 'mesh' (a mesh), which is not connected"
stages:
  binary:
    run: voxelize_image_mesh_pts
