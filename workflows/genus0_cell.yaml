# workflows/genus0_cell.yaml: the seed workflow on a genus-0 cell.
#
# The seed's own cell (workflows/bleb_cell.yaml, data/bleb_cell.obj) has genus 2 and takes the
# genus-0 shrinkwrap branch of Step 1; a cell whose cMCF reference is already genus 0 skips it
# (the seed's `if`, shrinkwrap_genus0_basic's skip_if_genus0) and goes on to the re-extraction
# and Steps 2–4 with cMCF_mesh_S itself.  This file only swaps the mesh:
#     unwrapflow run workflows/genus0_cell.yaml [--var meshfile=cell.obj]
extends: bleb_cell.yaml
name: genus0_cell
description: "u-Unwrap3D Example 1 on a genus-0 cell (the shrinkwrap is skipped)"
vars:
  meshfile: ../data/bleb_cell_genus0.obj
