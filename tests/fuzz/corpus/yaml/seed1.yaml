name: cell
extends: base.yaml
vars:
  pad: 25
  stem: "${meshfile:stem}"
results: out/${stem}
stages:
  s:
    params: {keep_largest_only: false}
  vox:
    run: voxelize_image_mesh_pts
    inputs: {mesh: s.mesh}
    params: {pad: "${pad}"}
    publish: {binary: "${stem}/b.tif"}
  c:
    run: conformalized_mean_curvature_flow
    inputs: {mesh: s.mesh}
    params: {max_iter: 3, delta: 1.0e-4, shape: [1, 2], sigma: null}
    timeout: 10
