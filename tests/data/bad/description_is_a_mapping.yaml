# tests/data/bad/description_is_a_mapping.yaml: a description given as a mapping
# expect: 2 "expected a string for 'description', got a mapping"
description: {a: 1}
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
