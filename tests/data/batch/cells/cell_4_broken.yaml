# the broken dataset of the batch tests: a cell with a tunnel (genus 1), which the conformal
# sphere map (genus 0 only) refuses
extends: ../fast_cell.yaml
vars: {seed: 4, handles: 1}
