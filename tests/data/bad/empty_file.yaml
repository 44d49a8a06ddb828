# tests/data/bad/empty_file.yaml: a workflow with nothing in it (but these comments)
# expect: 2 "expected a mapping of workflow keys, got null"
