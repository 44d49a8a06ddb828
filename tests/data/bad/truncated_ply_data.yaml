# tests/data/bad/truncated_ply_data.yaml: a binary PLY whose face list ends inside its data: the message names the file
# expect: 1 "truncated_data.ply' is truncated at byte 227"
# cmd: run
name: truncated_ply_data
stages:
  surface:
    run: read_mesh
    params: {meshfile: truncated_data.ply}
