# tests/data/bad/top_is_a_list.yaml: a list where the workflow's keys should be
# expect: 2 "expected a mapping of workflow keys, got a sequence"
- stages
