# tests/core/mesh/fill_holes_ref.py: trimesh's fill_holes on OFF meshes with numpy and the real
# networkx, for mesh_topology_test.  For each OFF file given, prints the number of faces
# added, then the boundary edges left open (sorted pairs, sorted), then "end".
import sys

import networkx as nx
import numpy as np


def boundary(F):
    """Face edges, and the indices of those whose undirected edge occurs once, in trimesh's
    group_rows order (hashable_rows packs column 1 into the high bits)."""
    e = F[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2)
    s = np.sort(e, axis=1)
    key = (s[:, 1] << 32) | s[:, 0]
    order = np.argsort(key, kind="stable")
    k = key[order]
    start = np.concatenate(([True], k[1:] != k[:-1]))
    gid = np.cumsum(start) - 1
    count = np.bincount(gid)
    return e, order[count[gid] == 1]


def fill(path):
    rows = [l.split("#")[0].split() for l in open(path)]
    rows = [r for r in rows if r]
    nv, nf = int(rows[1][0]), int(rows[1][1])
    V = np.array([[float(x) for x in r[:3]] for r in rows[2:2 + nv]])
    F = np.array([[int(x) for x in r[1:4]] for r in rows[2 + nv:2 + nv + nf]], dtype=np.int64)
    edges, single = boundary(F)
    new = []
    if len(F) >= 3 and len(single) >= 3:
        g = nx.from_edgelist([(int(a), int(b), {"index": int(i)}) for (a, b), i in zip(edges[single], single)])
        for hole in nx.cycle_basis(g):
            h = np.array(hole)
            faces = [h] if len(h) == 3 else [h[[0, 1, 2]], h[[2, 3, 0]]] if len(h) == 4 else []
            for f in faces:
                eb = edges[g.get_edge_data(int(f[0]), int(f[1]))["index"]]
                new.append(f if f[0] == eb[1] else f[::-1])
    new = [f for f in new if np.linalg.norm(np.cross(V[f[1]] - V[f[0]], V[f[2]] - V[f[0]])) > 1e-13]
    G = np.vstack([F] + [np.array(new)]) if new else F
    e2, left = boundary(G)
    print(len(new))
    for a, b in sorted(tuple(sorted(map(int, p))) for p in e2[left]):
        print(a, b)
    print("end")


for p in sys.argv[1:]:
    fill(p)
