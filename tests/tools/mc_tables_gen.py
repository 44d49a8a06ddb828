#!/usr/bin/python3
# tests/tools/mc_tables_gen.py: derives the marching cubes case tables (stages/core/isosurface/marching_cubes_tables.c).
#
# Nothing here is copied: the tables are built from the geometry of the cube and the case
# definitions of Lewiner et al. 2003 ("Efficient implementation of Marching Cubes' cases with
# topological guarantees").  For each of the 256 sign configurations and each combination of
# decisions on its ambiguous faces, the iso-contour on the cube's faces is traced into closed
# loops (oriented so that the surface normal points to the positive side), and the loops are
# triangulated:
#   * a loop bounds a disk: k-2 triangles (minimum total diagonal length), or, when k >= 8, a
#     fan of k triangles around the interior vertex 12 (Lewiner's 7.3, 10.2, 12.2, 13.3, 13.4);
#   * no diagonal joins two vertices of one cube face where that can be avoided (the cube on the
#     other side of the face could draw the same one); the tubes of 7.4.2, 10.1.2, 12.1.2 and
#     13.5.2 cannot avoid it, so each tiling lists its face chords, and the kernel splits a
#     chord on a cube's lower face when the cube below already drew it;
#   * where Lewiner's interior test may join two loops into a tube (cases 4, 6, 7, 10, 12, 13.5)
#     the entry holds both tilings, the tube being a strip of k1+k2 triangles (6.1.2 also
#     carries the interior vertex, +2 triangles, as in the paper).
# The interior tests themselves (their kind, reference edge and sign) follow the paper's
# definitions; the reference edges follow the choice of the published tables, written here as
# rules (see interior(), ref_edge_case7 and ref_edge_case13).
#
# Usage: mc_tables_gen.py > stages/core/isosurface/marching_cubes_tables.c
import itertools
import sys

# corner k at (x, y, z); x = volume axis 2 (fastest), y = axis 1, z = axis 0
P = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
# edges 0-3 around z=0, 4-7 around z=1 (edge k starts at corner k), 8-11 vertical
E = [(0, 1), (1, 2), (2, 3), (3, 0), (4, 5), (5, 6), (6, 7), (7, 4), (0, 4), (1, 5), (2, 6), (3, 7)]
# faces (A, B, C, D) in cyclic order; A is the corner whose sign the face test uses
FACES = [(0, 4, 5, 1), (1, 5, 6, 2), (2, 6, 7, 3), (3, 7, 4, 0), (0, 3, 2, 1), (4, 7, 6, 5)]
CENTER = 12


def edge_of(a, b):
    for i, (p, q) in enumerate(E):
        if {p, q} == {a, b}:
            return i
    raise ValueError


def mid(e):
    if e == CENTER:
        return (0.5, 0.5, 0.5)
    a, b = E[e]
    return tuple((P[a][k] + P[b][k]) / 2 for k in range(3))


def sub(u, v): return tuple(u[k] - v[k] for k in range(3))
def cross(u, v): return (u[1]*v[2]-u[2]*v[1], u[2]*v[0]-u[0]*v[2], u[0]*v[1]-u[1]*v[0])
def dot(u, v): return sum(u[k]*v[k] for k in range(3))
def dist(a, b): return dot(sub(mid(a), mid(b)), sub(mid(a), mid(b))) ** 0.5


def on_face(e, f):
    cyc = FACES[f]
    return any({cyc[i], cyc[(i + 1) % 4]} == set(E[e]) for i in range(4))


def face_chord(u, w):
    """Two edge vertices on a common cube face: a chord there could be created by the
    neighbouring cube too, and the edge would then be in four triangles."""
    if CENTER in (u, w):
        return False
    return any(on_face(u, f) and on_face(w, f) for f in range(6))


INF = float("inf")


def chord_penalty(u, w):
    """Chords on a cube face cost 100 on the lower faces (x, y or z = 0) and 1000 on the
    upper ones, so a tube draws them on its upper faces only where nothing else works."""
    if not face_chord(u, w):
        return 0.0
    f = next(f for f in range(6) if on_face(u, f) and on_face(w, f))
    return 1000.0 if max(face_normal(f)) > 0 else 100.0


def face_normal(f):
    c = [sum(P[k][i] for k in FACES[f]) / 4 for i in range(3)]
    return tuple(2 * c[i] - 1 if c[i] in (0.0, 1.0) else 0 for i in range(3))


def rotations():
    """The 24 rotations of the cube as corner permutations."""
    out = set()
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1, -1), repeat=3):
            m = [[0] * 3 for _ in range(3)]
            for i in range(3):
                m[i][perm[i]] = signs[i]
            det = (m[0][0]*(m[1][1]*m[2][2]-m[1][2]*m[2][1]) - m[0][1]*(m[1][0]*m[2][2]-m[1][2]*m[2][0])
                   + m[0][2]*(m[1][0]*m[2][1]-m[1][1]*m[2][0]))
            if det != 1:
                continue
            img = []
            for p in P:
                c = [2 * x - 1 for x in p]
                r = [sum(m[i][j] * c[j] for j in range(3)) for i in range(3)]
                img.append(P.index(tuple((x + 1) // 2 for x in r)))
            out.add(tuple(img))
    assert len(out) == 24
    return sorted(out)


ROT = rotations()


def orbit(corners):
    return {frozenset(r[c] for c in corners) for r in ROT}


# The paper's cases that carry an interior test, by a representative set of "minority" corners
# (for 10, 12, 13 the positive corners; their complements are rotations of them).
CASE4, CASE6, CASE7 = orbit({0, 6}), orbit({0, 1, 6}), orbit({1, 3, 4})
CASE10, CASE12, CASE13 = orbit({0, 2, 4, 6}), orbit({1, 2, 3, 4}), orbit({0, 2, 5, 7})


def ambiguous_faces(pos):
    out = []
    for f, (a, b, c, d) in enumerate(FACES):
        if (a in pos) == (c in pos) and (b in pos) == (d in pos) and (a in pos) != (b in pos):
            out.append(f)
    return out


def segments(pos, f, pos_joined):
    """Oriented contour segments (from_edge, to_edge) on face f."""
    cyc = FACES[f]
    cut = [edge_of(cyc[i], cyc[(i + 1) % 4]) for i in range(4) if (cyc[i] in pos) != (cyc[(i + 1) % 4] in pos)]
    if not cut:
        return []
    if len(cut) == 2:
        pairs = [tuple(cut)]
    else:
        # each segment cuts off one corner: the two of the sign that is not joined
        lone = [c for c in cyc if (c in pos) != pos_joined]
        pairs = []
        for c in lone:
            pairs.append(tuple(e for e in cut if c in E[e]))
    n = face_normal(f)
    out = []
    for e1, e2 in pairs:
        t = sub(mid(e2), mid(e1))
        p = E[e1][0] if E[e1][0] in pos else E[e1][1]
        g = cross(n, t)
        out.append((e1, e2) if dot(g, sub(P[p], mid(e1))) > 0 else (e2, e1))
    return out


def loops(pos, joined):
    nxt = {}
    for f in range(6):
        for e1, e2 in segments(pos, f, joined.get(f, False)):
            assert e1 not in nxt
            nxt[e1] = e2
    out, seen = [], set()
    for e in sorted(nxt):
        if e in seen:
            continue
        lp, x = [], e
        while x not in seen:
            seen.add(x)
            lp.append(x)
            x = nxt[x]
        assert x == e
        out.append(lp)
    return out


def disk(lp):
    k = len(lp)
    if k >= 8:
        return [(CENTER, lp[i], lp[(i + 1) % k]) for i in range(k)]
    # minimum total diagonal length triangulation of the polygon (dynamic programming), with
    # no diagonal between two vertices of one cube face
    def diag(i, m):
        if m - i == 1 or (i == 0 and m == k - 1):
            return 0.0
        return INF if face_chord(lp[i], lp[m]) else dist(lp[i], lp[m])
    best = {}
    for i in range(k - 1):
        best[(i, i + 1)] = (0.0, [])
    for gap in range(2, k):
        for i in range(k - gap):
            j = i + gap
            cands = []
            for m in range(i + 1, j):
                c = best[(i, m)][0] + best[(m, j)][0] + diag(i, m) + diag(m, j)
                cands.append((round(c, 9), m))
            c, m = min(cands)
            best[(i, j)] = (c, best[(i, m)][1] + best[(m, j)][1] + [(lp[i], lp[m], lp[j])])
    assert best[(0, k - 1)][0] < INF, lp
    return best[(0, k - 1)][1]


def tube(a, b, center=False):
    """Strip between loops a and b, both oriented as the annulus' boundary: a closed lattice
    path over rungs (a_i, b_j), each rung once, none a face chord, of least total length."""
    b = b[::-1]
    m, n = len(a), len(b)
    best = None
    for i0 in range(m):
        for j0 in range(n):
            A = a[i0:] + a[:i0] + [a[i0]]
            B = b[j0:] + b[:j0] + [b[j0]]
            def rung(i, j):
                # a chord on a cube face only where no strip avoids it (7.4.2, 13.5.2): see
                # check_chords for why the neighbour never draws the same chord
                return dist(A[i], B[j]) + chord_penalty(A[i], B[j])
            for first_a in (True, False):
                for r in range(1, (m if first_a else n)):
                    # an initial run of r steps along one loop, then a step along the other;
                    # afterwards the path may not enter the last column (row) at or before
                    # row (column) r: this keeps every rung distinct around the closed strip
                    run = [(k, 0) if first_a else (0, k) for k in range(r + 1)]
                    turn = (r, 1) if first_a else (1, r)
                    cost = {}
                    c0 = sum(rung(*x) for x in run) + rung(*turn)
                    cost[turn] = (c0, None)
                    for i in range(turn[0], m + 1):
                        for j in range(turn[1], n + 1):
                            if (i, j) == turn:
                                continue
                            if first_a and j == n and i <= r:
                                continue
                            if not first_a and i == m and j <= r:
                                continue
                            opts = [(cost[x][0], x) for x in ((i - 1, j), (i, j - 1)) if x in cost]
                            if opts:
                                c, prev = min(opts)
                                cost[(i, j)] = (c + (0 if (i, j) == (m, n) else rung(i, j)), prev)
                    c = cost.get((m, n), (INF, None))[0]
                    if c < INF and (best is None or round(c, 9) < best[0]):
                        path, x = [], (m, n)
                        while x is not None:
                            path.append(x)
                            x = cost[x][1]
                        path = run + path[::-1]
                        tris = []
                        for (i, j), (i2, j2) in zip(path, path[1:]):
                            tris.append((A[i], A[i2], B[j]) if i2 > i else (A[i], B[j2], B[j]))
                        best = (round(c, 9), tris)
    assert best is not None, (a, b[::-1])
    tris = best[1]
    if center:  # split the first triangle by the interior vertex
        p, q, r = tris[0]
        tris[0:1] = [(p, q, CENTER), (q, r, CENTER), (r, p, CENTER)]
    return tris


def ref_edge_case7(pos, neg):
    # the isolated majority corner k (all three neighbours in the minority): edge k
    minority = pos if len(pos) < 4 else neg
    k = next(c for c in range(8) if c not in minority and all(n in minority for n in range(8) if edge_in(c, n)))
    return k


def edge_in(a, b):
    return any({a, b} == {p, q} for p, q in E)


def ref_edge_case13(p):
    # the isolated positive corner p: the z-face edge starting at p (top) or ending at p (bottom)
    return p if p >= 4 else (p + 3) % 4


def interior(pos, joined, faces):
    """(kind, s, edge, tube_when_R, loops_to_join) or None.  kind 1: slice along z; 2: edge."""
    neg = set(range(8)) - pos
    fs = frozenset(pos)
    minority_pos = len(pos) < 4
    mino = pos if minority_pos else neg
    s = 1 if minority_pos else -1
    mj = {f: (joined[f] if minority_pos else not joined[f]) for f in faces}  # minority joined
    lps = loops(pos, joined)
    if fs in CASE4 or frozenset(neg) in CASE4:
        return (1, s, 0, False, lps)
    if fs in CASE6 or frozenset(neg) in CASE6:
        if mj[faces[0]]:
            return None
        f = faces[0]
        iso = next(c for c in FACES[f] if c in mino and not any(edge_in(c, d) for d in mino))
        # the published tables' choice: the vertical edge at the corner on a side face, the
        # z-face edge ending at it on a top or bottom face
        e = (iso % 4) + 8 if f < 4 else (iso + 3) % 4 + (iso // 4) * 4
        return (2, s, e, False, lps)
    if fs in CASE7 or frozenset(neg) in CASE7:
        if not all(mj.values()):
            return None
        return (2, s, ref_edge_case7(pos, neg), True, lps)
    if fs in CASE10:
        if any(joined.values()):
            return None
        return (1, 1, 0, False, lps)
    if fs in CASE12:
        if any(joined.values()):
            return None
        common = set.intersection(*[{edge_of(FACES[f][i], FACES[f][(i + 1) % 4]) for i in range(4)} for f in faces])
        return (2, 1, common.pop(), False, lps)
    if fs in CASE13:
        # three faces around a negative corner joined, the three around the opposite positive not
        for p in pos:
            pf = [f for f in faces if p in FACES[f]]
            if all(not joined[f] for f in pf) and all(joined[f] for f in faces if f not in pf):
                lp = [l for l in lps if all(p in E[e] for e in l)]
                big = max(lps, key=len)
                return (2, 1, ref_edge_case13(p), False, [lp[0], big])
        return None
    return None


def tiling(pos, joined, faces, tube_on):
    lps = loops(pos, joined)
    it = interior(pos, joined, faces)
    tris = []
    if tube_on:
        a, b = it[4]
        rest = [l for l in lps if l != a and l != b]
        assert len(rest) == len(lps) - 2
        tris += tube(a, b, center=(frozenset(pos) in CASE6 or frozenset(set(range(8)) - pos) in CASE6))
        lps = rest
    for lp in lps:
        tris += disk(lp)
    directed = {(t[i], t[(i + 1) % 3]) for t in tris for i in range(3)}
    for lp in loops(pos, joined):  # the tiling's boundary runs along the oriented loops
        assert all((lp[i], lp[(i + 1) % len(lp)]) in directed for i in range(len(lp)))
    return tris


def check_manifold(tris):
    from collections import Counter
    d = Counter()
    for t in tris:
        for i in range(3):
            d[(t[i], t[(i + 1) % 3])] += 1
    assert all(v == 1 for v in d.values()), tris
    u = Counter()
    for (p, q), v in d.items():
        u[frozenset((p, q))] += v
    assert all(v <= 2 for v in u.values()), tris


def chords(tris):
    """Interior edges of a tiling that lie on a cube face: (face, edge pair)."""
    from collections import Counter
    u = Counter(frozenset((t[i], t[(i + 1) % 3])) for t in tris for i in range(3))
    out = []
    for pq, v in u.items():
        p, q = tuple(pq)
        if v == 2 and face_chord(p, q):
            f = next(f for f in range(6) if on_face(p, f) and on_face(q, f))
            out.append((f, pq))
    return out


def face_key(pos, f, joined_f, pq):
    """A chord on face f in the frame of the face's plane: axis, the signs of its corners
    (by their in-plane position), the face decision, and the chord's edges."""
    n = face_normal(f)
    ax = [abs(c) for c in n].index(1)
    def flat(c):
        return tuple(P[c][k] for k in range(3) if k != ax)
    signs = tuple(sorted((flat(c), c in pos) for c in FACES[f]))
    edges = frozenset(frozenset(flat(c) for c in E[e]) for e in pq)
    return (ax, signs, joined_f if f in ambiguous_faces(pos) else None, edges), n[ax] > 0


def main():
    configs, entries, tilings, tri_data, chord_data = [], [], [], [], []
    tiling_index = {}

    upper, lower = set(), set()

    def add_tiling(tris, pos=None, joined=None):
        check_manifold(tris)
        for f, pq in chords(tris):
            key, up = face_key(pos, f, joined.get(f, False), pq)
            (upper if up else lower).add(key)
        key = tuple(tris)
        if key not in tiling_index:
            tiling_index[key] = len(tilings)
            ch = sorted((min(pq), max(pq), 0 if max(face_normal(f)) > 0 else 1) for f, pq in chords(tris))
            tilings.append((len(tri_data), len(tris), len(chord_data), len(ch)))
            tri_data.extend(tris)
            chord_data.extend(ch)
        return tiling_index[key]

    for idx in range(256):
        pos = {k for k in range(8) if idx >> k & 1}
        faces = ambiguous_faces(pos)
        # Lewiner's choice when a face corner is exactly at the level: the minority sign is
        # joined (the positives at 4-4)
        tie_pos = 1 if len(pos) <= 4 else 0
        configs.append((len(faces), faces, len(entries), tie_pos))
        for pat in range(1 << len(faces)):
            joined = {f: bool(pat >> i & 1) for i, f in enumerate(faces)}
            it = interior(pos, joined, faces)
            t0 = add_tiling(tiling(pos, joined, faces, False), pos, joined)
            if it is None:
                entries.append((0, 0, 0, t0, t0))
                continue
            kind, s, e, tube_when_r, _ = it
            t1 = add_tiling(tiling(pos, joined, faces, True), pos, joined)
            # [R false, R true]
            entries.append((kind, s, e) + ((t0, t1) if tube_when_r else (t1, t0)))

    # a face chord drawn by the cube below a face and by the cube above it would put that
    # edge in four triangles
    shared = upper & lower
    sys.stderr.write("face chords: %d on upper faces, %d on lower faces, %d shared\n" % (len(upper), len(lower), len(shared)))
    w = sys.stdout.write
    w("/* stages/core/isosurface/marching_cubes_tables.c: the case tables of the marching cubes kernel.\n"
      " *\n * GENERATED by tests/tools/mc_tables_gen.py (do not edit; tests/core/isosurface/marching_cubes_test.c\n"
      " * checks that this file equals the generator's output).  See that script for the derivation\n"
      " * and stages/core/isosurface/marching_cubes.h for the layout. */\n")
    w('#include "stages/core/isosurface/marching_cubes.h"\n\n')
    w("const geo_mc_config geo_mc_configs[256] = {\n")
    for idx, (nf, faces, first, tie_pos) in enumerate(configs):
        fl = ", ".join(str(f) for f in faces + [0] * (6 - len(faces)))
        w("    {%d, {%s}, %d, %d}, /* %3d */\n" % (nf, fl, tie_pos, first, idx))
    w("};\n\n")
    w("const geo_mc_entry geo_mc_entries[%d] = {\n" % len(entries))
    for i in range(0, len(entries), 4):
        w("   " + "".join(" {%d, %d, %d, {%d, %d}}," % en for en in entries[i:i + 4]) + "\n")
    w("};\n\n")
    w("const geo_mc_tiling geo_mc_tilings[%d] = {\n" % len(tilings))
    for i in range(0, len(tilings), 8):
        w("   " + "".join(" {%d, %d, %d, %d}," % t for t in tilings[i:i + 8]) + "\n")
    w("};\n\n")
    w("const unsigned char geo_mc_triangles[%d][3] = {\n" % len(tri_data))
    for i in range(0, len(tri_data), 8):
        w("   " + "".join(" {%d, %d, %d}," % t for t in tri_data[i:i + 8]) + "\n")
    w("};\n\n")
    w("const unsigned char geo_mc_chords[%d][3] = {\n" % len(chord_data))
    for i in range(0, len(chord_data), 8):
        w("   " + "".join(" {%d, %d, %d}," % t for t in chord_data[i:i + 8]) + "\n")
    w("};\n\n")
    w("const int geo_mc_n_entries = %d;\nconst int geo_mc_n_tilings = %d;\n" % (len(entries), len(tilings)))


if __name__ == "__main__":
    main()
