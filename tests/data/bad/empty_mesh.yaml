# tests/data/bad/empty_mesh.yaml: an OBJ with nothing in it
# expect: 1 "FAILED  surface: mesh file" "empty.obj' is empty"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: empty.obj}
