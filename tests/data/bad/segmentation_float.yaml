# tests/data/bad/segmentation_float.yaml: a float32 stack: a segmentation is uint8 or uint16
# expect: 2 "seg_float.tif' holds float32 samples: a segmentation is uint8 or uint16" "1 stage could not use its input: 'seg'"
# cmd: run
name: segmentation_float
stages:
  seg:
    run: read_segmentation
    params: {imgfile: seg_float.tif}
