# tests/data/bad/off_with_too_few_vertices.yaml: an OFF header promising more vertices than it has
# expect: 1 "FAILED  surface:" "header claims 8 vertices and 2 faces but only 12 bytes follow"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: short.off}
