# tests/data/bad/publish_absolute.yaml: an absolute publish path
# expect: 2 "must be relative to the results folder"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: /tmp/x.obj}
