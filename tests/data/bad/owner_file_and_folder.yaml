# tests/data/bad/owner_file_and_folder.yaml: one path a file, another needing it as a folder
# expect: 2 "needs 'a.obj' to be a folder"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
    publish: {mesh: [a.obj, a.obj/b.ply]}
