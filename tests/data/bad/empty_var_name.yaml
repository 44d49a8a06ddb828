# tests/data/bad/empty_var_name.yaml: an empty ${}
# expect: 2 "empty var name"
stages:
  surface:
    run: read_mesh
    params: {meshfile: "x${}.off"}
