# tests/data/bad/two_documents.yaml: two yaml documents in one file
# expect: 2 "expected a single yaml document"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
---
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
