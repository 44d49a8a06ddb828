# tests/data/bad/segmentation_not_a_stack.yaml: a single 2-D image given as the segmentation stack
# expect: 2 "seg_single_page.tif' is a single 2-D image, not a 3-D stack: give a multi-page TIFF"
# cmd: run
name: segmentation_not_a_stack
stages:
  seg:
    run: read_segmentation
    params: {imgfile: seg_single_page.tif}
