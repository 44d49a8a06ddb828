# tests/data/bad/missing_input_file.yaml: an input file that is not there
# expect: 2 "nothere.obj' for 'meshfile' not found"
stages:
  surface:
    run: read_mesh
    params: {meshfile: nothere.obj}
