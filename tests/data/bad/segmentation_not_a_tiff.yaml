# tests/data/bad/segmentation_not_a_tiff.yaml: a file that is not a TIFF given as the segmentation
# expect: 2 "empty.obj' is not a TIFF file libtiff can read"
# cmd: run
name: segmentation_not_a_tiff
stages:
  seg:
    run: read_segmentation
    params: {imgfile: empty.obj}
