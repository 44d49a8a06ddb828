# tests/data/bad/var_list_in_text.yaml: a list var ([z, y, x]) inside a string
# expect: 2 "var 'voxel_size' is a list: use it as a whole value" "var_list_in_text.yaml:6:14"
name: var_list_in_text
vars:
  voxel_size: [0.5, 0.16, 0.16]
results: out/${voxel_size}
stages:
  seg:
    run: read_segmentation
    params: {imgfile: seg_labels.tif, voxel_size: "${voxel_size}"}
