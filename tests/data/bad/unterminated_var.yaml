# tests/data/bad/unterminated_var.yaml: a ${ never closed
# expect: 2 "unterminated '${'"
vars: {meshfile: ../blobby_3cc.off}
stages:
  surface:
    run: read_mesh
    params: {meshfile: "${meshfile"}
