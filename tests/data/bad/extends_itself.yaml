# tests/data/bad/extends_itself.yaml: a file that extends itself
# expect: 2 "extends cycle"
extends: extends_itself.yaml
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
