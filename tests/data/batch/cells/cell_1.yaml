# a dataset of the batch tests: fast_cell.yaml with seed 1
extends: ../fast_cell.yaml
vars: {seed: 1}
