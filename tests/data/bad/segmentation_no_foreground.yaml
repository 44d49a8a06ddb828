# tests/data/bad/segmentation_no_foreground.yaml: a segmentation stack with no foreground voxel
# expect: 2 "seg_empty.tif' has no foreground (every voxel is 0)"
# cmd: run
name: segmentation_no_foreground
stages:
  seg:
    run: read_segmentation
    params: {imgfile: seg_empty.tif}
