# tests/data/bad/truncated_ply.yaml: a binary PLY cut short
# expect: 1 "FAILED  surface:" "header claims 4 'vertex' elements but only 24 bytes follow"
# cmd: run
stages:
  surface:
    run: read_mesh
    params: {meshfile: truncated.ply}
