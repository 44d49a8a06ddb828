# tests/data/bad/set_without_dot.yaml: --set without STAGE.PARAM
# expect: 2 "expected STAGE.PARAM=VALUE" "in override '--set nodot=1'"
# args: --set nodot=1
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
