# tests/data/bad/owner_provenance.yaml: publishing as provenance.json, which the engine writes
# expect: 2 "results path 'provenance.json'" "is the engine's own"
stages:
  surface:
    run: read_mesh
    params: {meshfile: ../blobby_3cc.off}
  stats:
    run: measure_props_trimesh
    inputs: {mesh: surface.mesh}
    publish: {props: provenance.json}
