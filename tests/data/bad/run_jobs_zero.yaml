# tests/data/bad/run_jobs_zero.yaml: -j 0
# expect: 2 "-j needs a number of jobs from 1 to 1024"
# cmd: run
# args: -j 0
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
