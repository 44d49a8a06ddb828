# tests/data/bad/unknown_anchor.yaml: an alias of an anchor never defined
# expect: 2 "unknown anchor 'nope'"
stages:
  surface:
    run: read_mesh
    params: *nope
