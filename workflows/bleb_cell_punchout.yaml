# workflows/bleb_cell_punchout.yaml: the seed workflow with one punch-out refinement round
# (the seed's n_punchout_refinements = 1, which crashes in u-Unwrap3D; see docs/COMPATIBILITY.md).
#
# A round punches the non-converged parts out of the last shrinkwrap iterate and pulls the
# patched surface onto cMCF_mesh_S again; its iterates are appended to the shrinkwrap's, and
# the genus-0 reference is picked over all of them.  For a second round, copy the two stages
# with mesh_in: attract_1.mesh and history: attract_1.iterations, and point genus0_reference
# at the last round.
#     unwrapflow run workflows/bleb_cell_punchout.yaml
extends: bleb_cell.yaml
name: bleb_cell_punchout
description: "u-Unwrap3D Example 1 with one punch-out refinement round"
results: example_results/${basefname}_punchout

stages:
  punchout_1:                        # 1. detect the non-converged triangles, cut, fan-stitch
    run: remove_nonshrinkwrap_triangles
    inputs: {mesh_in: shrinkwrap.mesh, mesh_ref: cmcf_reference.mesh}
    params: {q_thresh: 0.1, max_dist_cutoff: 1.25, sigma_dist_cutoff: 2, sigma_area_cutoff: 2,
             nearest_k: 1, dilate_voxels: 3, erode_voxels: 1, minsize: 10}

  attract_1:                         # 2. re-propagate onto the reference
    run: attract_surface_mesh
    inputs: {mesh_in: punchout_1.mesh, mesh_ref: cmcf_reference.mesh, history: shrinkwrap.iterations}
    params: {use_GVF: true, GVF_mu: 0.01, GVF_iterations: 15, voxelize_padsize: 50,
             voxelize_dilate_ksize: 2, voxelize_erode_ksize: 2, extra_pad: 25,
             total_shrinkwrap_iters: 100, decay_rate: 1.0, remesh_iters: 10, conformalize: false,
             min_size: 80000, upsample: 1, min_lr: 0.24, deltaL: 5.0e-4, alpha: 0.1, beta: 0.5,
             solver: pardiso, curvature_weighting: false, debugviz: true}
    publish: {mesh: "Step1_cMCF_reference/shrinkwrap_final-iter_${basefname}_cMCF-Sref.obj"}

  shrinkwrap:                        # the round rewrites the final-iter file (as the seed)
    publish:
      mesh: "Step1_cMCF_reference/shrinkwrap_${basefname}_cMCF-Sref.obj"

  genus0_reference:
    inputs: {iterations: attract_1.iterations}
