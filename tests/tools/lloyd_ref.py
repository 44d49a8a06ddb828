# tests/tools/lloyd_ref.py: the reference's area flow with Lloyd on blobby_vox (numbers in area_distortion_flow_relax_sphere_test.c)
# run in shared/tools/u-unwrap3d-reference's environment (source setup_env.sh): /usr/bin/python3 lloyd_ref.py 40
import sys, json, time, numpy as np, scipy.io as spio, trimesh
import unwrap3D.Mesh.meshtools as meshtools
o = '/work/shared/reference/oracle/blobby_vox/'
t = spio.loadmat(o + 'step2_tutte.mat'); c = spio.loadmat(o + 'step1_cMCF.mat')
F = t['faces'].astype(np.int64)
sph = trimesh.Trimesh(t['sphere_vertices'], F, process=False)
ref = trimesh.Trimesh(c['cMCF_vertices'], F, process=False)
mi = int(sys.argv[1]) if len(sys.argv) > 1 else 40
t0 = time.time()
v, f, d = meshtools.area_distortion_flow_relax_sphere(sph, ref, max_iter=mi, delta=0.1, stepsize=1, debugviz=False,
                                                     lloyd_relax_bool=True, lloyd_every_iter=5, lloyd_relax_iters=10, lloyd_omega=1.)
curve = np.hstack([np.mean(m) for m in d])
rise = np.nonzero(np.diff(curve) > 0)[0]
pick = int(rise[0]) if len(rise) else -1
np.savez('/tmp/sig_ref/lloyd_ref.npz', curve=curve, pick=pick, V=np.asarray(v[pick]))
print(json.dumps(dict(seconds=time.time() - t0, pick=pick, curve=curve[:pick + 2].tolist())))
