# tests/data/bad/unknown_option.yaml: an option validate does not take
# expect: 2 "unknown option '--frobnicate'"
# args: --frobnicate
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
