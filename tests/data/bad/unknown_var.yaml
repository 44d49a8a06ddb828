# tests/data/bad/unknown_var.yaml: a misspelt var
# expect: 2 "unknown var 'mesfile'" "did you mean 'meshfile'?"
vars: {meshfile: ../blobby_3cc.off}
stages:
  surface:
    run: read_mesh
    params: {meshfile: "${mesfile}"}
