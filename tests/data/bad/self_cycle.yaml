# tests/data/bad/self_cycle.yaml: a stage that reads itself
# expect: 2 "cycle: a -> a"
stages:
  a:
    run: get_colors
    inputs: {mesh: a.mesh}
    params: {scalar: H}
