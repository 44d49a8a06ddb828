# tests/data/bad/set_unknown_anchor.yaml: an alias in --set that has no anchor
# expect: 2 "unknown anchor" "in override"
# args: --set 'surface.keep_largest_only=*a'
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
