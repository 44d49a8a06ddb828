# workflows/make_segmentation_cell.yaml: makes data/segmentation_cell.tif, the segmented stack
# that workflows/segmentation_cell.yaml (Example 2) starts from.
#   build/unwrapflow run workflows/make_segmentation_cell.yaml --results /tmp/seg_cell --cache /tmp/seg_cell_cache
#   cp /tmp/seg_cell/segmentation_cell.tif data/segmentation_cell.tif
# A genus-0 bleb cell (10-11 µm across, 10 blebs) as a microscope would segment it: sampled every
# 0.5 µm along z and 0.16 µm across (pages z, rows y, columns x, uint8 0/255, ImageJ calibration);
# docs/data.md describes it.
name: make_segmentation_cell
description: the bundled anisotropic segmentation (data/segmentation_cell.tif)
results: results/make_segmentation_cell
stages:
  cell:
    run: synthetic_cell
    params:
      body_radii: [27, 31, 29]
      n_blebs: 10
      bleb_radius: [4, 9]
      bleb_protrusion: 0.6
      smoothness: 3.0
      n_filopodia: 0
      n_handles: 0
      voxel_size: 0.16
      padding: 6
      seed: 3
      stack_voxel_size: [0.5, 0.16, 0.16]
    publish: {stack: segmentation_cell.tif}
