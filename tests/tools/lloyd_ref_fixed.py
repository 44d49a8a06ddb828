# tests/tools/lloyd_ref_fixed.py: lloyd_ref.py with sphere_lloyd_relax_mesh's centroid taken per axis (the fix unwrapflow makes)
import sys, numpy as np, igl
import unwrap3D.Mesh.meshtools as meshtools
orig = meshtools.sphere_lloyd_relax_mesh
def fixed(v, f, n_iter=10, omega=1):
    s = meshtools.create_mesh(v, f)
    for _ in range(n_iter):
        b = igl.barycenter(s.vertices, s.faces); adj = s.vertex_faces
        p = b[adj]; p[adj == -1] = np.nan
        new = s.vertices + omega * (np.nanmean(p, axis=1) - s.vertices)
        a = igl.doublearea(new, s.faces) / 2.
        g = np.nansum(a[:, None] * igl.barycenter(new, s.faces), axis=0) / np.nansum(a)
        new = new - g; new = new / (np.linalg.norm(new, axis=-1)[:, None] + 1e-20)
        s.vertices = new.copy()
    return s
meshtools.sphere_lloyd_relax_mesh = fixed
sys.argv = ['x', '40']
exec(open(__file__.replace('_fixed', '')).read().replace("/tmp/sig_ref/lloyd_ref.npz", "/tmp/sig_ref/lloyd_ref_fixed.npz"))
