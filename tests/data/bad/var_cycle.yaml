# tests/data/bad/var_cycle.yaml: two vars that refer to each other
# expect: 2 "var cycle: a -> b -> a"
vars: {a: "${b}", b: "${a}"}
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
