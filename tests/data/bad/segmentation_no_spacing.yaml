# tests/data/bad/segmentation_no_spacing.yaml: a plain multi-page TIFF that does not say its voxel size, and no voxel_size given
# expect: 2 "seg_no_spacing.tif' does not say its voxel size along z,y,x" "give voxel_size: [z, y, x] in um"
# cmd: run
name: segmentation_no_spacing
stages:
  seg:
    run: read_segmentation
    params: {imgfile: seg_no_spacing.tif}
