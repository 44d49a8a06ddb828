# tests/data/bad/publish_twice.yaml: two stages publishing to one path
# expect: 2 "is already used by stage 'surface'"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: out/s.obj}
  other:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: out/./s.obj}
