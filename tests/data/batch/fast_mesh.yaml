# tests/data/batch/fast_mesh.yaml: the stages of fast_cell.yaml on a mesh file (the var
# `meshfile`, one dataset per file with `unwrapflow batch fast_mesh.yaml --var-from
# meshfile='cells/*.obj'`): a short cMCF, its change point, the reference, its Euler number,
# the conformal and the equiareal sphere.  Results are named after the mesh.
name: fast_mesh
vars:
  meshfile: cell.obj
  cell: "${meshfile:stem}"
results: results/${cell}
stages:
  surface:
    run: read_mesh
    params: {meshfile: "${meshfile}"}
  cmcf:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: surface.mesh}
    params: {max_iter: 8, delta: 5.0e-4}
    publish: {iterations: "Step1/MCF_iterations_${cell}.mat"}
  cutoff:
    run: find_all_curvature_cutoff_index
    inputs: {measures: cmcf.measures}
    params: {winsize: 3, min_peak_distance: 2}
  reference:
    run: select_cmcf_reference
    inputs: {mesh: surface.mesh, iterations: cmcf.iterations, measures: cmcf.measures, inds: cutoff.inds}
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
