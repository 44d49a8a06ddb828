# a dataset of the batch tests: fast_cell.yaml with seed 3
extends: ../fast_cell.yaml
vars: {seed: 3}
