# tests/data/bad/alias_bomb.yaml: a 561-byte alias bomb in a parameter (9^11 values)
# expect: 2 "yaml aliases expand to more than 1000000 values" "an alias bomb?"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  binary:
    run: voxelize_image_mesh_pts
    inputs: {mesh: surface.mesh}
    params:
      vol_shape:
        - &a [1, 1, 1, 1, 1, 1, 1, 1, 1]
        - &b [*a, *a, *a, *a, *a, *a, *a, *a, *a]
        - &c [*b, *b, *b, *b, *b, *b, *b, *b, *b]
        - &d [*c, *c, *c, *c, *c, *c, *c, *c, *c]
        - &e [*d, *d, *d, *d, *d, *d, *d, *d, *d]
        - &f [*e, *e, *e, *e, *e, *e, *e, *e, *e]
        - &g [*f, *f, *f, *f, *f, *f, *f, *f, *f]
        - &h [*g, *g, *g, *g, *g, *g, *g, *g, *g]
        - &i [*h, *h, *h, *h, *h, *h, *h, *h, *h]
        - &j [*i, *i, *i, *i, *i, *i, *i, *i, *i]
        - &k [*j, *j, *j, *j, *j, *j, *j, *j, *j]
