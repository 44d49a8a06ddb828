# tests/data/bad/publish_empty_list.yaml: an empty list of publish paths
# expect: 2 "publish list for 'mesh' is empty"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: []}
