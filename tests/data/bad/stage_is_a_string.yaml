# tests/data/bad/stage_is_a_string.yaml: a stage given as a string
# expect: 2 "expected a mapping for stage 'surface'"
stages:
  surface: read_mesh
