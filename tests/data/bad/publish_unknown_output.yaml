# tests/data/bad/publish_unknown_output.yaml: publishing an output the stage does not have
# expect: 2 "'read_mesh' has no output 'msh'" "did you mean 'mesh'?"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {msh: x.obj}
