# tests/data/bad/face_index_out_of_range.yaml: an OBJ face naming a vertex that is not there
# expect: 1 "FAILED  surface:" "bad_index.obj:4: face vertex index 99 is out of range (3 vertices)"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: bad_index.obj}
