stages:
  s: {run: read_mesh, params: {meshfile: cell.obj}, publish: {mesh: [a.obj, a.obj/b.ply, provenance.json/x.obj]}}
  debug: {run: read_mesh, params: {meshfile: cell.obj}}
