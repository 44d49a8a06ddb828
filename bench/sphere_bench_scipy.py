# bench/sphere_bench_scipy.py: the reference's linear solves of Steps 2 and 3 (scipy spsolve,
# SuperLU with COLAMD, what u-Unwrap3D calls without pardiso) on blobby_vox's S_ref and on it
# midpoint-subdivided three times (129,602 vertices), to compare with bench/sphere_bench.c on
# the large mesh, for which the oracle has no timing.  Run with Debian's /usr/bin/python3:
#   /usr/bin/python3 bench/sphere_bench_scipy.py SHARED_DIR
# Prints seconds per spsolve of (M + deltaL (D - A)) U = M U (Tutte) and (m - delta L) v = m x
# (relaxation, cotangent L), each the best of 3.  Figures, not pass/fail.
import sys, time
import numpy as np, scipy.io as sio, scipy.sparse as sp, scipy.sparse.linalg as spla

def subdivide(V, F):
    E = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    U, inv = np.unique(E, axis=0, return_inverse=True)
    inv = inv.reshape(3, -1).T + len(V)
    V2 = np.vstack([V, 0.5 * (V[U[:, 0]] + V[U[:, 1]])])
    a, b, c = F.T; ab, bc, ca = inv.T
    F2 = np.vstack([np.stack([a, ab, ca], 1), np.stack([b, bc, ab], 1), np.stack([c, ca, bc], 1), np.stack([ab, bc, ca], 1)])
    return V2, F2

def cot_mass(V, F):
    L = sp.csr_matrix((len(V), len(V)))
    rows, cols, vals = [], [], []
    l2 = [np.sum((V[F[:, (k + 1) % 3]] - V[F[:, (k + 2) % 3]]) ** 2, 1) for k in range(3)]
    A2 = np.linalg.norm(np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]]), axis=1)
    for k in range(3):
        C = (l2[(k + 1) % 3] + l2[(k + 2) % 3] - l2[k]) / (4 * A2)
        i, j = F[:, (k + 1) % 3], F[:, (k + 2) % 3]
        rows += [i, j, i, j]; cols += [j, i, i, j]; vals += [C, C, -C, -C]
    L = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(len(V), len(V)))
    m = np.zeros(len(V))
    for k in range(3): np.add.at(m, F[:, k], A2 / 6)
    return L, sp.diags(m)

def best(f, n=3):
    t = []
    for _ in range(n):
        t0 = time.perf_counter(); f(); t.append(time.perf_counter() - t0)
    return min(t)

d = sio.loadmat(sys.argv[1] + '/reference/oracle/blobby_vox/step1_cMCF.mat')
V, F = d['cMCF_vertices'].astype(float), d['faces'].astype(np.int64)
for level in range(4):
    if level in (0, 3):
        U = V - V.mean(0); U /= np.linalg.norm(U, axis=1)[:, None]
        A = sp.csc_matrix((np.ones(6 * len(F)), (np.concatenate([F[:, 0], F[:, 1], F[:, 2], F[:, 1], F[:, 2], F[:, 0]]),
                                                np.concatenate([F[:, 1], F[:, 2], F[:, 0], F[:, 0], F[:, 1], F[:, 2]]))))
        A.data[:] = 1; A.sum_duplicates(); A.data[:] = 1
        Lu = A - sp.diags(np.asarray(A.sum(1)).ravel())
        L, M = cot_mass(U, F)
        St = (M - 5e-3 * Lu).tocsc(); Sr = (M - 0.1 * L).tocsc(); b = M @ U
        print('%7d vertices: tutte spsolve %.4f s, relax spsolve %.4f s' % (len(V), best(lambda: spla.spsolve(St, b)), best(lambda: spla.spsolve(Sr, b))))
    if level < 3: V, F = subdivide(V, F)
