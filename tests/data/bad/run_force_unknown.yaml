# tests/data/bad/run_force_unknown.yaml: --force of a stage that does not exist
# expect: 2 "unknown stage id 'nope' for --force"
# cmd: run
# args: --force nope
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
