# tests/data/bad/segmentation_voxel_size_two.yaml: a voxel size of two numbers (one, or [z, y, x])
# expect: 2 "expected 3 items for 'voxel_size', got 2" "segmentation_voxel_size_two.yaml:7:51"
name: segmentation_voxel_size_two
stages:
  seg:
    run: read_segmentation
    params: {imgfile: seg_labels.tif, voxel_size: [0.5, 0.16]}
