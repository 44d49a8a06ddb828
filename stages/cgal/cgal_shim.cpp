/* stages/cgal/cgal_shim.cpp: the only C++ translation unit — CGAL 5.5 behind extern "C".
 *
 * Each entry point converts plain arrays to a CGAL::Surface_mesh (or a point/triangle
 * vector), runs one CGAL algorithm inside a try block, and converts the result back with
 * the read-back rule of cgal_shim.h.  Every exception stops at the boundary (guard()):
 * CGAL::Failure_exception (precondition/assertion on degenerate input) → UF_ENUMERIC,
 * std::bad_alloc → UF_ENOMEM, anything else → UF_EINTERNAL.  CGAL's preconditions stay
 * enabled (no NDEBUG); its internal assertions and warnings are compiled out for speed and
 * because library code never prints (g++'s CGAL error handler prints nothing when the
 * behaviour is THROW_EXCEPTION, the default).
 */
#define CGAL_NO_ASSERTIONS 1
#define CGAL_NO_WARNINGS 1

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Edge_length_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Midpoint_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/version.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <new>
#include <utility>
#include <vector>

extern "C" {
#include "stages/cgal/cgal_shim.h"
}

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point;
typedef K::Triangle_3 Triangle;
typedef CGAL::Surface_mesh<Point> Mesh;
typedef Mesh::Vertex_index VI;
typedef Mesh::Face_index FI;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

/* Runs f() and turns any exception into a uf_error; `what` names the operation. */
template <class Fn>
int guard(const char *what, uf_error *err, Fn f) {
    try {
        return f();
    } catch (const CGAL::Failure_exception &e) {
        return UF_ERR(err, UF_ENUMERIC, NULL, "cgal failed in %s on degenerate input: '%s' does not hold%s%s", what,
                      e.expression().c_str(), e.message().empty() ? "" : ": ", e.message().c_str());
    } catch (const std::bad_alloc &) {
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory in cgal %s", what);
    } catch (const std::exception &e) {
        return UF_ERR(err, UF_ENUMERIC, NULL, "cgal failed in %s: %s", what, e.what());
    } catch (...) {
        return UF_ERR(err, UF_EINTERNAL, NULL, "unknown exception in cgal %s", what);
    }
}

/* Coordinates beyond this crash CGAL's exact fallbacks (SIGFPE in the multiprecision code on
 * squared lengths near the double range), so they are refused up front. */
const double kMaxCoord = 1e100;

int check_points(const double *P, int n, const char *what, uf_error *err) {
    for (long long i = 0; i < 3LL * n; i++)
        if (!(std::fabs(P[i]) <= kMaxCoord))
            return UF_ERR(err, UF_EINVAL, NULL, "%s %lld has coordinate '%g' (non-finite or beyond 1e100)", what, i / 3,
                          P[i]);
    return 0;
}

int check_arrays(const double *V, int nv, const int32_t *F, int nf, uf_error *err) {
    if (nv < 0 || nf < 0 || (nv && !V) || (nf && !F))
        return UF_ERR(err, UF_EINVAL, NULL, "invalid mesh arrays (%d vertices, %d faces)", nv, nf);
    if (check_points(V, nv, "vertex", err)) return err->code;
    for (long long i = 0; i < 3LL * nf; i++)
        if (F[i] < 0 || F[i] >= nv)
            return UF_ERR(err, UF_EINVAL, NULL, "face %lld has vertex index %d out of range [0, %d)", i / 3, (int)F[i], nv);
    return 0;
}

/* Referenced vertices in ascending order, then the faces in order; a face that would make
 * the surface non-manifold or inconsistently oriented is UF_EINVAL. */
int load_mesh(const double *V, int nv, const int32_t *F, int nf, Mesh &m, uf_error *err) {
    int rc = check_arrays(V, nv, F, nf, err);
    if (rc) return rc;
    std::vector<int> map((size_t)nv, -1);
    for (long long i = 0; i < 3LL * nf; i++) map[(size_t)F[i]] = 0;
    m.reserve((Mesh::size_type)nv, (Mesh::size_type)(3 * (size_t)nf / 2 + 3), (Mesh::size_type)nf);
    int k = 0;
    for (int i = 0; i < nv; i++)
        if (map[(size_t)i] == 0) {
            m.add_vertex(Point(V[3 * i], V[3 * i + 1], V[3 * i + 2]));
            map[(size_t)i] = k++;
        }
    for (int f = 0; f < nf; f++) {
        VI a((Mesh::size_type)map[(size_t)F[3 * f]]), b((Mesh::size_type)map[(size_t)F[3 * f + 1]]),
            c((Mesh::size_type)map[(size_t)F[3 * f + 2]]);
        if (a == b || b == c || a == c)
            return UF_ERR(err, UF_EINVAL, NULL, "face %d repeats a vertex", f);
        if (m.add_face(a, b, c) == Mesh::null_face())
            return UF_ERR(err, UF_EINVAL, NULL,
                          "face %d (%d, %d, %d) makes the mesh non-manifold or inconsistently oriented", f,
                          (int)F[3 * f], (int)F[3 * f + 1], (int)F[3 * f + 2]);
    }
    return 0;
}

/* The read-back rule of cgal_shim.h: faces in container order, corners from halfedge(f)
 * along next(), vertices numbered at first appearance. */
int unload_mesh(const Mesh &m, double **Vo, int *nvo, int32_t **Fo, int *nfo, uf_error *err) {
    size_t nf = m.number_of_faces();
    if (nf > 0x3fffffff) return UF_ERR(err, UF_ENOMEM, NULL, "cgal output of %zu faces is too large", nf);
    std::vector<int> map(m.num_vertices(), -1);
    int32_t *F = (int32_t *)std::malloc((nf ? nf : 1) * 3 * sizeof *F);
    double *V = (double *)std::malloc((nf ? 3 * nf : 1) * 3 * sizeof *V); /* ≤ 3 nf vertices */
    if (!F || !V) {
        std::free(F);
        std::free(V);
        return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for a mesh of %zu faces", nf);
    }
    int nv = 0, k = 0;
    for (FI f : m.faces()) {
        Mesh::Halfedge_index h = m.halfedge(f);
        for (int j = 0; j < 3; j++, h = m.next(h)) {
            VI v = m.target(h);
            int &id = map[(size_t)v];
            if (id < 0) {
                const Point &p = m.point(v);
                V[3 * nv] = p.x();
                V[3 * nv + 1] = p.y();
                V[3 * nv + 2] = p.z();
                id = nv++;
            }
            F[3 * k + j] = id;
        }
        k++;
    }
    *Vo = V;
    *Fo = F;
    *nvo = nv;
    *nfo = k;
    return 0;
}

void clear_out(double **Vo, int *nvo, int32_t **Fo, int *nfo) {
    *Vo = NULL;
    *Fo = NULL;
    *nvo = *nfo = 0;
}

/* Stops edge_collapse once the mesh has at most `target` faces. */
struct Face_count_stop {
    const Mesh *m;
    size_t target;
    template <typename FT, typename Profile>
    bool operator()(const FT &, const Profile &, std::size_t, std::size_t) const {
        return m->number_of_faces() <= target;
    }
};

typedef std::vector<Triangle>::const_iterator Tri_it;
typedef CGAL::AABB_triangle_primitive<K, Tri_it> Primitive;
typedef CGAL::AABB_traits<K, Primitive> Traits;
typedef CGAL::AABB_tree<Traits> Tree;

} // namespace

struct geo_cgal_aabb {
    std::vector<Triangle> tris;
    std::vector<int32_t> ids; /* input face index of tris[i] */
    Tree tree;
};

extern "C" {

const char *geo_cgal_version(void) { return CGAL_VERSION_STR; }

int geo_cgal_isotropic_remesh(const double *V, int nv, const int32_t *F, int nf, double L, int n_iters,
                              double **Vo, int *nvo, int32_t **Fo, int *nfo, uf_error *err) {
    clear_out(Vo, nvo, Fo, nfo);
    if (!(L > 0) || !std::isfinite(L))
        return UF_ERR(err, UF_EINVAL, NULL, "target edge length '%g' must be positive and finite", L);
    if (n_iters < 0) return UF_ERR(err, UF_EINVAL, NULL, "number of iterations '%d' must be >= 0", n_iters);
    return guard("isotropic remeshing", err, [&]() -> int {
        Mesh m;
        int rc = load_mesh(V, nv, F, nf, m, err);
        if (rc) return rc;
        /* a closed mesh of edge L has about A/(0.433 L²) faces: refuse what would not fit (a
         * tiny L would otherwise split for ever) */
        double area = 0;
        for (FI f : m.faces()) area += PMP::face_area(f, m);
        if (area / (0.433 * L * L) > 0x3fffffff / 4)
            return UF_ERR(err, UF_EINVAL, NULL,
                          "target edge length '%g' is too small for a surface of area %g (about %.3g faces)", L, area,
                          area / (0.433 * L * L));
        if (m.number_of_faces() > 0)
            PMP::isotropic_remeshing(m.faces(), L, m, CGAL::parameters::number_of_iterations((unsigned)n_iters));
        return unload_mesh(m, Vo, nvo, Fo, nfo, err);
    });
}

int geo_cgal_alpha_wrap_points(const double *P, int n, double alpha, double offset, double **Vo, int *nvo,
                               int32_t **Fo, int *nfo, uf_error *err) {
    clear_out(Vo, nvo, Fo, nfo);
    if (!(alpha > 0) || !std::isfinite(alpha) || !(offset > 0) || !std::isfinite(offset))
        return UF_ERR(err, UF_EINVAL, NULL, "alpha '%g' and offset '%g' must be positive and finite", alpha, offset);
    if (n <= 0 || !P) return UF_ERR(err, UF_EINVAL, NULL, "alpha wrap needs at least one point (got %d)", n);
    if (check_points(P, n, "point", err)) return err->code;
    return guard("alpha wrap", err, [&]() -> int {
        std::vector<Point> pts;
        pts.reserve((size_t)n);
        for (int i = 0; i < n; i++) pts.emplace_back(P[3 * i], P[3 * i + 1], P[3 * i + 2]);
        Mesh wrap;
        CGAL::alpha_wrap_3(pts, alpha, offset, wrap);
        return unload_mesh(wrap, Vo, nvo, Fo, nfo, err);
    });
}

int geo_cgal_simplify_edge_collapse(const double *V, int nv, const int32_t *F, int nf, int target_faces,
                                    double **Vo, int *nvo, int32_t **Fo, int *nfo, uf_error *err) {
    clear_out(Vo, nvo, Fo, nfo);
    if (target_faces < 0) return UF_ERR(err, UF_EINVAL, NULL, "target face count '%d' must be >= 0", target_faces);
    return guard("edge-collapse simplification", err, [&]() -> int {
        Mesh m;
        int rc = load_mesh(V, nv, F, nf, m, err);
        if (rc) return rc;
        if ((int)m.number_of_faces() > target_faces) {
            Face_count_stop stop{&m, (size_t)target_faces};
            SMS::edge_collapse(m, stop,
                               CGAL::parameters::get_cost(SMS::Edge_length_cost<Mesh>())
                                   .get_placement(SMS::Midpoint_placement<Mesh>()));
        }
        return unload_mesh(m, Vo, nvo, Fo, nfo, err);
    });
}

int geo_cgal_connected_components(const double *V, int nv, const int32_t *F, int nf, int32_t *labels,
                                  int *n_components, uf_error *err) {
    *n_components = 0;
    return guard("connected components", err, [&]() -> int {
        Mesh m;
        int rc = load_mesh(V, nv, F, nf, m, err);
        if (rc) return rc;
        Mesh::Property_map<FI, std::size_t> cc = m.add_property_map<FI, std::size_t>("f:cc", 0).first;
        std::size_t n = PMP::connected_components(m, cc);
        /* faces were added in input order, so face index f is input face f */
        for (FI f : m.faces()) labels[(size_t)f] = (int32_t)cc[f];
        *n_components = (int)n;
        return 0;
    });
}

int geo_cgal_self_intersections(const double *V, int nv, const int32_t *F, int nf, int *intersects,
                                int32_t **pairs, int *n_pairs, uf_error *err) {
    *intersects = 0;
    if (pairs) *pairs = NULL;
    if (n_pairs) *n_pairs = 0;
    return guard("self-intersection test", err, [&]() -> int {
        Mesh m;
        int rc = load_mesh(V, nv, F, nf, m, err);
        if (rc) return rc;
        for (FI f : m.faces()) {
            Mesh::Halfedge_index h = m.halfedge(f);
            if (CGAL::collinear(m.point(m.source(h)), m.point(m.target(h)), m.point(m.target(m.next(h)))))
                return UF_ERR(err, UF_EINVAL, NULL, "face %d is degenerate (zero area)", (int)(size_t)f);
        }
        if (!pairs) {
            *intersects = PMP::does_self_intersect(m) ? 1 : 0;
            return 0;
        }
        std::vector<std::pair<FI, FI>> out;
        PMP::self_intersections(m, std::back_inserter(out));
        std::vector<std::pair<int32_t, int32_t>> p;
        for (auto &q : out) {
            int32_t a = (int32_t)(size_t)q.first, b = (int32_t)(size_t)q.second;
            p.emplace_back(std::min(a, b), std::max(a, b));
        }
        std::sort(p.begin(), p.end());
        int32_t *buf = (int32_t *)std::malloc((p.size() ? p.size() : 1) * 2 * sizeof *buf);
        if (!buf) return UF_ERR(err, UF_ENOMEM, NULL, "out of memory for %zu face pairs", p.size());
        for (size_t i = 0; i < p.size(); i++) {
            buf[2 * i] = p[i].first;
            buf[2 * i + 1] = p[i].second;
        }
        *pairs = buf;
        *n_pairs = (int)p.size();
        *intersects = p.empty() ? 0 : 1;
        return 0;
    });
}

geo_cgal_aabb *geo_cgal_aabb_new(const double *V, int nv, const int32_t *F, int nf, uf_error *err) {
    if (check_arrays(V, nv, F, nf, err)) return NULL;
    geo_cgal_aabb *t = NULL;
    int rc = guard("aabb tree", err, [&]() -> int {
        t = new geo_cgal_aabb();
        t->tris.reserve((size_t)nf);
        t->ids.reserve((size_t)nf);
        for (int f = 0; f < nf; f++) {
            const double *a = V + 3 * F[3 * f], *b = V + 3 * F[3 * f + 1], *c = V + 3 * F[3 * f + 2];
            Point pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pc(c[0], c[1], c[2]);
            if (CGAL::collinear(pa, pb, pc)) continue;
            t->tris.emplace_back(pa, pb, pc);
            t->ids.push_back(f);
        }
        if (t->tris.empty()) return UF_ERR(err, UF_EINVAL, NULL, "no non-degenerate triangle among %d faces", nf);
        t->tree.insert(t->tris.begin(), t->tris.end());
        t->tree.build();
        t->tree.accelerate_distance_queries();
        return 0;
    });
    if (rc) {
        delete t;
        return NULL;
    }
    return t;
}

void geo_cgal_aabb_free(geo_cgal_aabb *t) { delete t; }

int geo_cgal_aabb_closest(const geo_cgal_aabb *t, const double *Q, int nq, double *closest, int32_t *face,
                          double *sqdist, uf_error *err) {
    if (!t) return UF_ERR(err, UF_EINVAL, NULL, "no aabb tree");
    if (check_points(Q, nq, "query point", err)) return err->code;
    return guard("closest-point query", err, [&]() -> int {
        for (int i = 0; i < nq; i++) {
            Point q(Q[3 * i], Q[3 * i + 1], Q[3 * i + 2]);
            Tree::Point_and_primitive_id pp = t->tree.closest_point_and_primitive(q);
            if (closest) {
                closest[3 * i] = pp.first.x();
                closest[3 * i + 1] = pp.first.y();
                closest[3 * i + 2] = pp.first.z();
            }
            if (face) face[i] = t->ids[(size_t)(pp.second - t->tris.begin())];
            if (sqdist) sqdist[i] = CGAL::squared_distance(q, pp.first);
        }
        return 0;
    });
}

} // extern "C"
