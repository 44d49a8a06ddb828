# tests/data/bad/cycle.yaml: two stages that read each other
# expect: 2 "cycle: a -> b -> a"
stages:
  a:
    run: get_colors
    inputs: {mesh: b.mesh}
    params: {scalar: H}
  b:
    run: get_colors
    inputs: {mesh: a.mesh}
    params: {scalar: H}
