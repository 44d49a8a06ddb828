# tests/data/bad/segmentation_label_absent.yaml: a label the label image does not hold
# expect: 2 "label 2 is not in" "seg_labels.tif' (its largest label is 3): set 'label' to a label the image holds"
# cmd: run
name: segmentation_label_absent
stages:
  seg:
    run: read_segmentation
    params: {imgfile: seg_labels.tif, label: 2}
