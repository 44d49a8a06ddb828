# workflows/make_bleb_cell_genus0.yaml: makes data/bleb_cell_genus0.obj, a genus-0 example cell
# (no tunnels) for the Steps 1–3 example workflows/genus0_cell.yaml.
#   build/unwrapflow run workflows/make_bleb_cell_genus0.yaml --results /tmp/cell0 --cache /tmp/cell0_cache
#   cp /tmp/cell0/bleb_cell_genus0.obj data/bleb_cell_genus0.obj
name: make_bleb_cell_genus0
description: a genus-0 synthetic bleb cell (data/bleb_cell_genus0.obj)
results: results/make_bleb_cell_genus0
stages:
  cell:
    run: synthetic_cell
    params:
      body_radii: [30, 35, 32]
      n_blebs: 10
      bleb_radius: [5, 11]
      bleb_protrusion: 0.6
      smoothness: 3.0
      n_filopodia: 0
      n_handles: 0
      voxel_size: 0.16
      padding: 10
      seed: 3
    publish: {mesh: bleb_cell_genus0.obj}
