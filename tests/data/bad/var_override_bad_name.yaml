# tests/data/bad/var_override_bad_name.yaml: --var with a name that is not one
# expect: 2 "expected NAME=VALUE" "in override '--var 1x=2'"
# args: --var 1x=2
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
