# tests/data/bad/name_escape.yaml: a name that would put the default results folder outside results/
# expect: 2 "workflow name '../../../elsewhere' is not a plain name" "name_escape.yaml:3:7"
name: ../../../elsewhere
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
