# workflows/make_bleb_cell.yaml: makes data/bleb_cell.obj, the bundled example cell.
#   build/unwrapflow run workflows/make_bleb_cell.yaml --results /tmp/bleb_cell --cache /tmp/bleb_cell_cache
#   cp /tmp/bleb_cell/bleb_cell.obj data/bleb_cell.obj
# A genus-2 cell (two tunnels, Euler number -2, as the seed's cell), 16-19 µm across at
# 0.16 µm voxels, with 12 blebs; docs/data.md describes it.
name: make_bleb_cell
description: the bundled synthetic bleb cell (data/bleb_cell.obj)
results: results/make_bleb_cell
stages:
  cell:
    run: synthetic_cell
    params:
      body_radii: [50, 58, 54]
      n_blebs: 12
      bleb_radius: [8, 18]
      bleb_protrusion: 0.6
      smoothness: 4.0
      n_filopodia: 0
      n_handles: 2
      voxel_size: 0.16
      padding: 10
      seed: 1
    publish: {mesh: bleb_cell.obj, binary: bleb_cell_binary.tif}
