# tests/data/bad/publish_is_a_list.yaml: publish as a list
# expect: 2 "expected a mapping for 'publish', got a sequence"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: [x.obj]
