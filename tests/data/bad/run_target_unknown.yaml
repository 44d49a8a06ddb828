# tests/data/bad/run_target_unknown.yaml: --target of a stage that does not exist
# expect: 2 "unknown stage id 'nope' for --target"
# cmd: run
# args: --target nope
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
