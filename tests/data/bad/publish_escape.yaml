# tests/data/bad/publish_escape.yaml: a publish path that climbs out
# expect: 2 "leaves the results folder"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: a/../../x.obj}
