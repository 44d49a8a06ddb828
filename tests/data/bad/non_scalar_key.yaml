# tests/data/bad/non_scalar_key.yaml: a sequence as a key
# expect: 2 "expected a scalar key"
stages:
  ? [a, b]
  : {run: read_mesh}
