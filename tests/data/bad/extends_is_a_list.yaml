# tests/data/bad/extends_is_a_list.yaml: extends as a list
# expect: 2 "expected a file path for 'extends', got a sequence"
extends: [a.yaml]
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
