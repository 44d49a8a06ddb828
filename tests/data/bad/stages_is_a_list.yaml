# tests/data/bad/stages_is_a_list.yaml: stages as a list
# expect: 2 "expected a mapping of stages, got a sequence"
stages:
  - surface
