# tests/data/batch/fast_cell.yaml: a fast workflow for batch and Slurm tests and bench/batch.sh:
# a small synthetic cell (genus 0 unless `handles` says otherwise), a short cMCF, its change
# point, the reference, its Euler number, the conformal and the equiareal sphere, the uv map.
# A few seconds a cell.  A cell with handles (genus > 0) fails at the conformal sphere map,
# which needs genus 0: the broken dataset of the tests.
name: fast_cell
vars:
  seed: 1
  handles: 0
  cell: "cell_${seed}"
results: results/${cell}
stages:
  cell:
    run: synthetic_cell
    params: {body_radii: [12, 14, 13], n_blebs: 4, bleb_radius: [3, 5], smoothness: 2.0,
             n_handles: "${handles}", padding: 4, seed: "${seed}"}
    publish: {mesh: "Step0/${cell}.obj"}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: cell.mesh}
    params: {max_iter: 8, delta: 5.0e-4}
    publish: {iterations: "Step1/MCF_iterations_${cell}.mat"}
  cutoff:
    run: find_all_curvature_cutoff_index
    inputs: {measures: cmcf.measures}
    params: {winsize: 3, min_peak_distance: 2}
  reference:
    run: select_cmcf_reference
    inputs: {mesh: cell.mesh, iterations: cmcf.iterations, measures: cmcf.measures, inds: cutoff.inds}
    publish: {mesh: Step1/cMCF_mesh_S.obj}
  props:
    run: measure_props_trimesh
    inputs: {mesh: reference.mesh}
  conformal:
    run: iterative_tutte_spherical_map
    inputs: {mesh: reference.mesh}
    params: {max_iter: 5}
    publish: {mesh: "Step2/conformal_sphere_${cell}.obj"}
  equiareal:
    run: area_distortion_flow_relax_sphere
    inputs: {mesh: conformal.mesh, mesh_orig: reference.mesh}
    params: {max_iter: 20}
    publish: {mesh: "Step3/equiareal_sphere_${cell}.obj"}
