# tests/data/bad/input_file_is_a_folder.yaml: a folder given as an input file
# expect: 2 "not a regular file"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ..}
