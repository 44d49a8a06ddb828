# tests/data/bad/var_is_a_mapping.yaml: a var whose value is a mapping (a number, a string or a
# list of them is a var; a list such as voxel_size: [z, y, x] is fine, see var_list_in_text.yaml)
# expect: 2 "expected a scalar or a list of scalars for var 'a'"
vars: {a: {b: 1}}
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
