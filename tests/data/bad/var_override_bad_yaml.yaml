# tests/data/bad/var_override_bad_yaml.yaml: --var with a value that is not yaml
# expect: 2 "invalid yaml" "in override"
# args: --var 'a={'
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
