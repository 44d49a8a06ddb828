# tests/data/bad/name_hidden.yaml: a name that would hide the results folder
# expect: 2 "is not a plain name"
name: .hidden
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
