# tests/data/bad/unsupported_tag.yaml: a tag the loader does not know
# expect: 2 "unsupported tag"
stages:
  surface:
    run: read_mesh
    params: {meshfile: !!binary aGVsbG8=}
