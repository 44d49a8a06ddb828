# tests/data/bad/extends_missing.yaml: extending a file that is not there
# expect: 2 "cannot read 'nothere.yaml': No such file or directory"
extends: nothere.yaml
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
