name: ../../../elsewhere
stages:
  s: {run: read_mesh, params: {meshfile: cell.obj}}
