/*
 * Built-in targets (REFERENCES sections 3 and 4): spec parsing and the analytic generators.
 * The key repr=nurbs (every target but almond) builds the exact NURBS model instead
 * (src/geom/targets_nurbs.c) and tessellates it with gs_nurbs_model_tessellate at the same chord.
 *
 * Every curved target is tessellated to a chordal error bound with exact vertex normals:
 *  - sphere, ellipsoid: a geodesic (subdivided icosahedron) unit sphere, scaled by the
 *    semi-axes.  For an inscribed unit-sphere triangle the error is 1 - (distance from the
 *    centre to the triangle), computed exactly; scaling by diag(a,b,c) multiplies the radial
 *    error by at most max(a,b,c), so the frequency is the smallest whose unit error is at most
 *    chord / max(a,b,c).
 *  - almond, ogive: "section bodies" along x, cross-sections the ellipses (A s(x) cos psi,
 *    B s(x) sin psi) with a concave profile s.  Rings of vertices at chosen x, each with n
 *    vertices at psi = 2 pi j / n, n halving toward the ends.  For a point p of a triangle
 *    between rings (vertices at x_i, psi_i, weights l_i), map the section ellipse at p's own x
 *    to the unit circle: p goes to q = sum l_i (s(x_i)/s(x)) u(psi_i), and
 *        1 - |q| <= (1 - cos(dpsi/2)) + (1 - sum l_i s(x_i)/s(x))      (s concave),
 *    so the distance from p to that ellipse, in its plane, is at most
 *        max(A,B) s_max (1 - cos(dpsi/2))  +  max(A,B) (s(x) - linear interpolation of s);
 *    half the chord goes to each term.  The in-plane distance bounds the true distance from
 *    above.  Ends: a smooth pole (almond nose) is one vertex; a singular tip (almond aft,
 *    ogive) gets one vertex per triangle whose normal is the limit along that triangle's mid
 *    psi.  The almond's two EMCC halves differ by 5e-6 d at x = 0: that ring is their mean
 *    (positions and normals) and its offset is taken off the chord budget.
 *  - cylinder: rim polygons of N sides (error r (1 - cos(pi/N))), flat caps exact.
 *  - disc: rim polygon as the cylinder's.
 * In addition every smooth surface is refined until the normals of neighbouring vertices turn by
 * at most TGT_MAX_TURN_RAD, so that gs_mesh_find_edges (30 deg) finds no false creases.
 */
#include "grecosim/targets.h"

#include "grecosim/nurbs_model.h"
#include "targets_spec.h"
#include "weld.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TGT_MAX_TRIS 20000000.0                 /* refuse builds larger than this */
#define TGT_CREASE_RAD (30.0 * GS_PI / 180.0)   /* crease angle for gs_mesh_find_edges */
#define TGT_MAX_TURN_RAD (15.0 * GS_PI / 180.0) /* normal turn between neighbouring vertices */
#define TGT_SAFETY 0.98                         /* fraction of the chord the bounds may use */
#define TGT_MAX_RINGS 1000000
#define TGT_MIN_RING 8                          /* fewest vertices on a section-body ring */
#define TGT_MAX_CYL_ROWS 1000.0                 /* most bands along a cylinder's side */

/* ---------------------------------------------------------------- target table ---- */

static const gs_target_param p_sphere[] = {{"r", "1", "radius, m"}, {NULL, NULL, NULL}};
static const gs_target_param p_plate[] = {
    {"a", "1", "side along x, m"}, {"b", "1", "side along y, m"}, {NULL, NULL, NULL}};
static const gs_target_param p_disc[] = {{"r", "0.5", "radius, m"}, {NULL, NULL, NULL}};
static const gs_target_param p_cylinder[] = {
    {"r", "0.5", "radius, m"}, {"l", "1", "length along z, m"}, {NULL, NULL, NULL}};
static const gs_target_param p_ellipsoid[] = {{"a", "1", "semi-axis along x, m"},
                                              {"b", "0.5", "semi-axis along y, m"},
                                              {"c", "0.25", "semi-axis along z, m"},
                                              {NULL, NULL, NULL}};
static const gs_target_param p_dihedral[] = {
    {"a", "1.5", "length of the shared edge (on the z axis), m"},
    {"b", "1.5", "width of each face away from the edge, m"},
    {"angle", "90", "opening angle between the faces (0 < angle < 180), degrees"},
    {NULL, NULL, NULL}};
static const gs_target_param p_trihedral[] = {
    {"a", "1", "edge length on each axis, m"},
    {"shape", "triangular", "face shape: triangular (right triangles, legs a) or square (a x a)"},
    {NULL, NULL, NULL}};
static const gs_target_param p_almond[] = {
    {"d", "0.252374", "length scale d (EMCC: 9.936 in), m"}, {NULL, NULL, NULL}};
static const gs_target_param p_ogive[] = {{"length", "0.254", "tip-to-tip length along x, m"},
                                          {"radius", "0.0254", "maximum radius (at x = 0), m"},
                                          {NULL, NULL, NULL}};

static const gs_target_info target_table[] = {
    {"sphere", "sphere of radius r centred at the origin", p_sphere},
    {"plate", "flat rectangular plate a (along x) by b (along y), centred, normal +z", p_plate},
    {"disc", "flat circular disc of radius r in the xy-plane, centred, normal +z", p_disc},
    {"cylinder", "closed circular cylinder of radius r and length l, axis z, centred, flat end caps",
     p_cylinder},
    {"ellipsoid", "ellipsoid with semi-axes a, b, c along x, y, z, centred", p_ellipsoid},
    {"dihedral",
     "dihedral: a x b faces in y=0 (0<=x<=b) and x=0 (0<=y<=b) sharing the edge on the z axis "
     "(|z|<=a/2), normals into x,y>=0; angle turns the second face to (cos, sin of angle) about z",
     p_dihedral},
    {"trihedral",
     "corner reflector: faces in the planes x=0, y=0, z=0 with x,y,z>=0, normals into the octant",
     p_trihedral},
    {"almond",
     "EMCC NASA almond: length d along x, nose at x=-0.416667 d, tip at x=+0.583333 d, "
     "width 0.386667 d along y, thickness 0.128889 d along z",
     p_almond},
    {"ogive",
     "EMCC ogive: axis x, tips at x=+-length/2, circular-arc profile, maximum radius at x=0 "
     "(default 10 in by 1 in)",
     p_ogive},
    {NULL, NULL, NULL}};

const gs_target_info *gs_targets_list(void) { return target_table; }

/* Allowed values of a non-numeric parameter ("a|b"), NULL for numeric ones. */
static const char *param_choices(const char *target, const char *key)
{
    if (strcmp(target, "trihedral") == 0 && strcmp(key, "shape") == 0)
        return "triangular|square";
    return NULL;
}

/* ------------------------------------------------------------------ helpers ---- */

/* Angle between two vectors, radians (0 if either is zero). */
static double angle_between(gs_vec3 a, gs_vec3 b)
{
    return atan2(gs_v3_norm(gs_v3_cross(a, b)), gs_v3_dot(a, b));
}

/*
 * PURPOSE  Append triangle (a, b, c) wound CCW about its vertex normals.
 * METHOD   Swaps b and c if the winding normal disagrees with the mean vertex normal (flat
 *          meshes keep the given order); a zero-area triangle is dropped.
 */
static gs_status emit_tri(gs_mesh *m, uint32_t a, uint32_t b, uint32_t c)
{
    gs_vec3 w = gs_v3_cross(gs_v3_sub(m->pos[b], m->pos[a]), gs_v3_sub(m->pos[c], m->pos[a]));
    if (w.x == 0 && w.y == 0 && w.z == 0)
        return GS_OK;
    if (m->nrm) {
        gs_vec3 nm = gs_v3_add(gs_v3_add(m->nrm[a], m->nrm[b]), m->nrm[c]);
        if (gs_v3_dot(w, nm) < 0) {
            uint32_t t = b;
            b = c;
            c = t;
        }
    }
    return gs_mesh_add_face(m, a, b, c, 0);
}

/* Triangle budget check. */
static gs_status check_size(double ntris, const char *spec, double chord, gs_err *err)
{
    if (!(ntris <= TGT_MAX_TRIS))
        return gs_err_set(err, GS_ERR_RANGE,
                          "target '%s': chord %g m needs about %.3g triangles (limit %.0f)", spec, chord,
                          ntris, TGT_MAX_TRIS);
    return GS_OK;
}

/*
 * PURPOSE  Join two rings of vertices around a common axis into a band of triangles.
 * INPUT    ring a: na vertices at parameter j/na (j = 0..na-1) of one turn, starting at ia;
 *          ring b likewise; both rings start at the same angle and run the same way.
 * METHOD   Merge the two sequences of parameters; each step advances the ring whose next
 *          vertex comes first, emitting one triangle.  na + nb triangles.
 */
static gs_status zip_rings(gs_mesh *m, uint32_t ia, size_t na, uint32_t ib, size_t nb)
{
    size_t i = 0, j = 0;
    gs_status st = GS_OK;
    while (!st && (i < na || j < nb)) {
        /* advance b if (j+1)/nb <= (i+1)/na */
        if (j < nb && (i >= na || (j + 1) * na <= (i + 1) * nb)) {
            st = emit_tri(m, ia + (uint32_t)(i % na), ib + (uint32_t)(j % nb), ib + (uint32_t)((j + 1) % nb));
            j++;
        } else {
            st = emit_tri(m, ia + (uint32_t)(i % na), ib + (uint32_t)(j % nb), ia + (uint32_t)((i + 1) % na));
            i++;
        }
    }
    return st;
}

/* Smallest multiple of 4, >= lo, with r (1 - cos(pi/n)) <= chord and 2 pi / n <= turn. */
static double polygon_sides(double r, double chord, double turn, double lo)
{
    double n = lo, x = chord / r;
    double need = x >= 2 ? 3 : GS_PI / acos(1 - x);
    if (GS_PI * 2 / turn > need)
        need = 2 * GS_PI / turn;
    if (need > n)
        n = need;
    n = 4 * ceil(n / 4 - 1e-9);
    return n;
}

/*
 * PURPOSE  Triangulate a flat disc of radius r at height z (normal nz = +-1) bounded by the
 *          polygon of n vertices rim[0..n-1] (already in the mesh, at angles 2 pi j / n).
 * METHOD   Concentric rings of radii r k/K with about n k/K vertices, zipped together, and a
 *          centre vertex; K keeps the triangles' aspect near 2.
 */
static gs_status flat_disc(gs_mesh *m, double r, double z, double nz, size_t n, uint32_t rim)
{
    size_t K = (size_t)ceil((double)n / 12.0), k, j, prev_n = 1;
    uint32_t centre, prev = 0;
    gs_vec3 nrm = gs_v3(0, 0, nz);
    gs_status st;
    if (K < 1)
        K = 1;
    if (K > 64)
        K = 64;
    if ((st = gs_mesh_add_vertex(m, gs_v3(0, 0, z), nrm, &centre)))
        return st;
    prev = centre;
    for (k = 1; k <= K; k++) {
        size_t nk = k == K ? n : (size_t)ceil((double)n * (double)k / (double)K);
        uint32_t first = rim;
        if (nk < 6)
            nk = 6;
        if (k < K) {
            double rk = r * (double)k / (double)K;
            for (j = 0; j < nk; j++) {
                double psi = 2 * GS_PI * (double)j / (double)nk;
                uint32_t idx;
                if ((st = gs_mesh_add_vertex(m, gs_v3(rk * cos(psi), rk * sin(psi), z), nrm, &idx)))
                    return st;
                if (j == 0)
                    first = idx;
            }
        }
        if (prev_n == 1) {
            for (j = 0; j < nk; j++)
                if ((st = emit_tri(m, centre, first + (uint32_t)j, first + (uint32_t)((j + 1) % nk))))
                    return st;
        } else if ((st = zip_rings(m, prev, prev_n, first, nk))) {
            return st;
        }
        prev = first;
        prev_n = nk;
    }
    return GS_OK;
}

/* ---------------------------------------------------------- geodesic sphere ---- */

static const double ico_raw[12][3] = {
    {-1, 1.6180339887498949, 0}, {1, 1.6180339887498949, 0}, {-1, -1.6180339887498949, 0},
    {1, -1.6180339887498949, 0}, {0, -1, 1.6180339887498949}, {0, 1, 1.6180339887498949},
    {0, -1, -1.6180339887498949}, {0, 1, -1.6180339887498949}, {1.6180339887498949, 0, -1},
    {1.6180339887498949, 0, 1}, {-1.6180339887498949, 0, -1}, {-1.6180339887498949, 0, 1}};
static const int ico_face[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};

static gs_vec3 ico_vertex(int i)
{
    return gs_v3_unit(gs_v3(ico_raw[i][0], ico_raw[i][1], ico_raw[i][2]));
}

/*
 * PURPOSE  Unit-sphere point of the frequency-n grid on icosahedron face f with integer
 *          barycentric weights (wa, wb, wc), wa + wb + wc = n.
 * METHOD   Points on an icosahedron edge are computed from the edge's two corners taken in
 *          index order, so that the two faces sharing the edge produce identical bits.
 */
static gs_vec3 ico_point(int f, int wa, int wb, int wc, int n)
{
    int idx[3] = {ico_face[f][0], ico_face[f][1], ico_face[f][2]};
    int w[3] = {wa, wb, wc};
    int nz = (wa > 0) + (wb > 0) + (wc > 0), k;
    gs_vec3 p = gs_v3(0, 0, 0);
    if (nz == 1) {
        for (k = 0; k < 3; k++)
            if (w[k] > 0)
                return ico_vertex(idx[k]);
    }
    if (nz == 2) {
        int a = -1, b = -1;
        for (k = 0; k < 3; k++) {
            if (w[k] > 0) {
                if (a < 0)
                    a = k;
                else
                    b = k;
            }
        }
        if (idx[a] > idx[b]) {
            int t = a;
            a = b;
            b = t;
        }
        p = gs_v3_add(gs_v3_scale(ico_vertex(idx[a]), (double)w[a]), gs_v3_scale(ico_vertex(idx[b]), (double)w[b]));
        return gs_v3_unit(gs_v3_scale(p, 1.0 / n));
    }
    for (k = 0; k < 3; k++)
        p = gs_v3_add(p, gs_v3_scale(ico_vertex(idx[k]), (double)w[k]));
    return gs_v3_unit(gs_v3_scale(p, 1.0 / n));
}

/* Squared distance from the origin to triangle (a, b, c) (Ericson, closest point on triangle). */
static double origin_tri_dist2(gs_vec3 a, gs_vec3 b, gs_vec3 c)
{
    gs_vec3 ab = gs_v3_sub(b, a), ac = gs_v3_sub(c, a), ap = gs_v3_scale(a, -1), q;
    double d1 = gs_v3_dot(ab, ap), d2 = gs_v3_dot(ac, ap), d3, d4, d5, d6, va, vb, vc, v, w, den;
    gs_vec3 bp, cp;
    if (d1 <= 0 && d2 <= 0)
        return gs_v3_dot(a, a);
    bp = gs_v3_scale(b, -1);
    d3 = gs_v3_dot(ab, bp);
    d4 = gs_v3_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return gs_v3_dot(b, b);
    vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        v = d1 / (d1 - d3);
        q = gs_v3_add(a, gs_v3_scale(ab, v));
        return gs_v3_dot(q, q);
    }
    cp = gs_v3_scale(c, -1);
    d5 = gs_v3_dot(ab, cp);
    d6 = gs_v3_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return gs_v3_dot(c, c);
    vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        w = d2 / (d2 - d6);
        q = gs_v3_add(a, gs_v3_scale(ac, w));
        return gs_v3_dot(q, q);
    }
    va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        q = gs_v3_add(b, gs_v3_scale(gs_v3_sub(c, b), w));
        return gs_v3_dot(q, q);
    }
    den = 1.0 / (va + vb + vc);
    v = vb * den;
    w = vc * den;
    q = gs_v3_add(a, gs_v3_add(gs_v3_scale(ab, v), gs_v3_scale(ac, w)));
    return gs_v3_dot(q, q);
}

/* Ellipsoid normal at the image of unit-sphere point u under diag(s). */
static gs_vec3 ell_normal(gs_vec3 u, gs_vec3 s)
{
    return gs_v3_unit(gs_v3(u.x / s.x, u.y / s.y, u.z / s.z));
}

/*
 * PURPOSE  Worst unit-sphere chordal error and worst normal turn along grid edges of the
 *          frequency-n geodesic sphere scaled by diag(s).
 */
static void ico_measure(int n, gs_vec3 s, double *sag, double *turn)
{
    int f, i, j;
    double worst_sag = 0, worst_turn = 0;
    for (f = 0; f < 20; f++) {
        for (i = 0; i < n; i++) {
            for (j = 0; i + j < n; j++) {
                gs_vec3 p00 = ico_point(f, n - i - j, i, j, n), p10 = ico_point(f, n - i - j - 1, i + 1, j, n),
                        p01 = ico_point(f, n - i - j - 1, i, j + 1, n);
                double e = 1 - sqrt(origin_tri_dist2(p00, p10, p01)), t;
                gs_vec3 n00 = ell_normal(p00, s), n10 = ell_normal(p10, s), n01 = ell_normal(p01, s);
                if (e > worst_sag)
                    worst_sag = e;
                t = angle_between(n00, n10);
                worst_turn = t > worst_turn ? t : worst_turn;
                t = angle_between(n00, n01);
                worst_turn = t > worst_turn ? t : worst_turn;
                t = angle_between(n10, n01);
                worst_turn = t > worst_turn ? t : worst_turn;
                if (i + j < n - 1) {
                    gs_vec3 p11 = ico_point(f, n - i - j - 2, i + 1, j + 1, n);
                    e = 1 - sqrt(origin_tri_dist2(p10, p11, p01));
                    if (e > worst_sag)
                        worst_sag = e;
                }
            }
        }
    }
    *sag = worst_sag;
    *turn = worst_turn;
}

/*
 * PURPOSE  Ellipsoid (sphere when a = b = c) with semi-axes s, chordal error <= chord.
 * METHOD   Smallest geodesic frequency n meeting the error and normal-turn bounds (found by
 *          doubling, then bisection), then the grid of every icosahedron face, welded.
 */
static gs_status build_geodesic(gs_vec3 s, double chord, const char *spec, gs_mesh *m, gs_err *err)
{
    double smax = s.x > s.y ? (s.x > s.z ? s.x : s.z) : (s.y > s.z ? s.y : s.z);
    double smin = s.x < s.y ? (s.x < s.z ? s.x : s.z) : (s.y < s.z ? s.y : s.z);
    double target = TGT_SAFETY * chord / smax, sag, turn, est;
    int lo, hi, n, f, i, j;
    gs_weld w = GS_WELD_INIT;
    gs_status st;

    /* estimate: grid spacing ~ 1.25/n rad; error ~ spacing^2/6; turn ~ spacing * smax/smin */
    est = 1.25 / sqrt(6 * (target < 1 ? target : 1));
    if (1.25 * (smax / smin) / TGT_MAX_TURN_RAD > est)
        est = 1.25 * (smax / smin) / TGT_MAX_TURN_RAD;
    if ((st = check_size(20 * 0.5 * est * est, spec, chord, err)))
        return st;
    hi = (int)ceil(est);
    if (hi < 1)
        hi = 1;
    for (;;) {
        ico_measure(hi, s, &sag, &turn);
        if (sag <= target && turn <= TGT_MAX_TURN_RAD)
            break;
        hi *= 2;
        if ((st = check_size(20.0 * hi * hi / 4, spec, chord, err)))
            return st;
    }
    lo = hi / 2; /* lo fails or is 0 */
    if (lo >= 1) {
        ico_measure(lo, s, &sag, &turn);
        if (sag <= target && turn <= TGT_MAX_TURN_RAD)
            lo = 0; /* estimate was high: search the whole range */
    }
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        ico_measure(mid, s, &sag, &turn);
        if (sag <= target && turn <= TGT_MAX_TURN_RAD)
            hi = mid;
        else
            lo = mid;
    }
    n = hi;
    if ((st = check_size(20.0 * n * n, spec, chord, err)))
        return st;
    if ((st = gs_mesh_reserve(m, (size_t)(10 * n * n + 2), (size_t)(20 * n * n), 1)))
        return st;
    if ((st = gs_weld_reserve(&w, m->pos, (size_t)(10 * n * n + 2))))
        return st;
    for (f = 0; !st && f < 20; f++) {
        uint32_t *row = malloc((size_t)(n + 1) * (size_t)(n + 2) / 2 * sizeof *row);
        size_t k = 0;
        if (!row) {
            st = GS_ERR_NOMEM;
            break;
        }
        /* grid index of (i, j): rows by i */
        for (i = 0; !st && i <= n; i++) {
            for (j = 0; !st && i + j <= n; j++) {
                gs_vec3 u = ico_point(f, n - i - j, i, j, n);
                st = gs_weld_vertex(&w, m, gs_v3(s.x * u.x, s.y * u.y, s.z * u.z), ell_normal(u, s), &row[k++]);
            }
        }
        for (i = 0; !st && i < n; i++) {
            size_t r0 = (size_t)i * (size_t)(n + 1) - (size_t)i * (size_t)(i - 1) / 2;
            size_t r1 = r0 + (size_t)(n + 1 - i);
            for (j = 0; !st && i + j < n; j++) {
                st = emit_tri(m, row[r0 + j], row[r1 + j], row[r0 + j + 1]);
                if (!st && i + j < n - 1)
                    st = emit_tri(m, row[r1 + j], row[r1 + j + 1], row[r0 + j + 1]);
            }
        }
        free(row);
    }
    gs_weld_release(&w);
    return st;
}

/* ---------------------------------------------------------- section bodies ---- */

typedef struct body_piece body_piece;
struct body_piece {
    double x0, x1;                                        /* x range, m */
    double A, B;                                          /* section semi-axes per unit s, m */
    double (*s)(const body_piece *bp, double x);          /* concave profile, monotone here */
    gs_vec3 (*normal)(const body_piece *bp, double x, double psi); /* outward unit normal */
    double k[3];                                          /* shape constants */
};

typedef struct body {
    body_piece piece[2];
    int npieces;
    int tip[2]; /* ends at piece[0].x0 and piece[last].x1: 1 singular tip, 0 smooth pole */
} body;

/* Almond front (x < 0): s = sqrt(1 - (x/L)^2), k[0] = L. */
static double almond_front_s(const body_piece *bp, double x)
{
    double u = x / bp->k[0], v = 1 - u * u;
    return v > 0 ? sqrt(v) : 0;
}
static gs_vec3 almond_front_n(const body_piece *bp, double x, double psi)
{
    /* s * (-A B s', B cos psi, A sin psi) with s s' = -x / L^2: regular at the nose */
    double L = bp->k[0], s = almond_front_s(bp, x);
    return gs_v3_unit(gs_v3(bp->A * bp->B * x / (L * L), bp->B * s * cos(psi), bp->A * s * sin(psi)));
}
/* Almond aft (x > 0): s = sqrt(1 - (x/C)^2) - 0.96, k[0] = C. */
static double almond_aft_s(const body_piece *bp, double x)
{
    double u = x / bp->k[0], v = 1 - u * u, s = (v > 0 ? sqrt(v) : 0) - 0.96;
    return s > 0 ? s : 0;
}
static gs_vec3 almond_aft_n(const body_piece *bp, double x, double psi)
{
    double C = bp->k[0], u = x / C, ds = -(u / C) / sqrt(1 - u * u);
    return gs_v3_unit(gs_v3(-bp->A * bp->B * ds, bp->B * cos(psi), bp->A * sin(psi)));
}
/* Ogive: s = sqrt(R^2 - x^2) - (R - r), k[0] = R, k[1] = R - r. */
static double ogive_s(const body_piece *bp, double x)
{
    double v = bp->k[0] * bp->k[0] - x * x, s = (v > 0 ? sqrt(v) : 0) - bp->k[1];
    return s > 0 ? s : 0;
}
static gs_vec3 ogive_n(const body_piece *bp, double x, double psi)
{
    double ds = -x / sqrt(bp->k[0] * bp->k[0] - x * x);
    return gs_v3_unit(gs_v3(-ds, cos(psi), sin(psi)));
}

/*
 * Largest gap s(x) - (linear interpolation from (xa, sa) to (xb, sb)) over [xa, xb].
 * The gap is concave (s concave), so golden-section search finds its maximum.
 */
static double profile_gap(const body_piece *bp, double xa, double sa, double xb, double sb)
{
    const double g = 0.6180339887498949;
    double a = xa, b = xb, c, d, fc, fd, best;
#define GAP(x) (bp->s(bp, (x)) - (sa + (sb - sa) * ((x) - xa) / (xb - xa)))
    int it;
    best = GAP(xa);
    fc = GAP(xb);
    best = fc > best ? fc : best;
    if (!(xb > xa))
        return best;
    c = b - g * (b - a);
    d = a + g * (b - a);
    fc = GAP(c);
    fd = GAP(d);
    for (it = 0; it < 80; it++) {
        if (fc > fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = GAP(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = GAP(d);
        }
    }
    best = fc > best ? fc : best;
    best = fd > best ? fd : best;
#undef GAP
    return best;
}

#define TURN_SAMPLES 32
/* Largest normal turn between x = xa and x = xb at the same psi. */
static double meridian_turn(const body_piece *bp, double xa, double xb)
{
    double worst = 0;
    int j;
    for (j = 0; j < TURN_SAMPLES; j++) {
        double psi = 2 * GS_PI * j / TURN_SAMPLES;
        double t = angle_between(bp->normal(bp, xa, psi), bp->normal(bp, xb, psi));
        worst = t > worst ? t : worst;
    }
    return worst;
}

typedef struct ring_list {
    double *x;      /* ring positions, m */
    double *sused;  /* profile value the ring's vertices use */
    double *shi;    /* largest profile value of the pieces meeting there (for the bound) */
    int *piece;     /* piece of the strip from this ring to the next */
    size_t *n;      /* vertices on the ring (1 for the end points) */
    size_t count, cap;
} ring_list;

static gs_status ring_push(ring_list *r, double x, int piece)
{
    if (r->count >= TGT_MAX_RINGS)
        return GS_ERR_RANGE;
    if (r->count == r->cap) {
        size_t nc = r->cap ? 2 * r->cap : 64;
        double *x2 = realloc(r->x, nc * sizeof *x2);
        if (!x2)
            return GS_ERR_NOMEM;
        r->x = x2;
        {
            int *p2 = realloc(r->piece, nc * sizeof *p2);
            if (!p2)
                return GS_ERR_NOMEM;
            r->piece = p2;
        }
        r->cap = nc;
    }
    r->x[r->count] = x;
    r->piece[r->count] = piece;
    r->count++;
    return GS_OK;
}

static void ring_free(ring_list *r)
{
    free(r->x);
    free(r->sused);
    free(r->shi);
    free(r->piece);
    free(r->n);
    memset(r, 0, sizeof *r);
}

/* Profile value used at x within piece p: 0 at the body's two ends. */
static double used_s(const body *b, int p, double x, int at_start_end, int at_finish_end)
{
    if (at_start_end || at_finish_end)
        return 0;
    return b->piece[p].s(&b->piece[p], x);
}

/* 1 if the strip [xa, xb] of piece p meets the profile budget and the turn limit. */
static int strip_ok(const body *b, int p, double xa, double sa, double xb, double sb, double budget)
{
    const body_piece *bp = &b->piece[p];
    double ab = bp->A > bp->B ? bp->A : bp->B;
    if (ab * profile_gap(bp, xa, sa, xb, sb) > budget)
        return 0;
    return meridian_turn(bp, xa, xb) <= TGT_MAX_TURN_RAD;
}

/*
 * PURPOSE  Choose ring positions along piece p, greedily taking the longest strips that meet
 *          the profile budget and the turn limit; the last two strips are evened out.
 */
static gs_status place_rings(const body *b, int p, double budget, ring_list *r)
{
    const body_piece *bp = &b->piece[p];
    int first = p == 0, last = p == b->npieces - 1;
    double xa = bp->x0, sa = used_s(b, p, xa, first, 0);
    size_t start = r->count;
    gs_status st;
    if ((st = ring_push(r, xa, p)))
        return st;
    for (;;) {
        double xend = bp->x1, send = used_s(b, p, xend, 0, last), lo, hi;
        int it;
        if (strip_ok(b, p, xa, sa, xend, send, budget)) {
            break;
        }
        lo = xa;
        hi = xend;
        for (it = 0; it < 60; it++) {
            double mid = 0.5 * (lo + hi);
            if (strip_ok(b, p, xa, sa, mid, used_s(b, p, mid, 0, 0), budget))
                lo = mid;
            else
                hi = mid;
        }
        if (!(lo > xa))
            lo = xa + (xend - xa) * 1e-9; /* no progress in floating point: force a step */
        if ((st = ring_push(r, lo, p)))
            return st;
        xa = lo;
        sa = used_s(b, p, xa, 0, 0);
    }
    /* even out a short last strip with its predecessor */
    if (r->count - start >= 2) {
        double x2 = r->x[r->count - 2], x1 = r->x[r->count - 1], xe = bp->x1;
        if (xe - x1 < 0.5 * (x1 - x2)) {
            double mid = 0.5 * (x2 + xe);
            double s2 = used_s(b, p, x2, first && r->count - 2 == start, 0), sm = used_s(b, p, mid, 0, 0);
            if (strip_ok(b, p, x2, s2, mid, sm, budget) &&
                strip_ok(b, p, mid, sm, xe, used_s(b, p, xe, 0, last), budget))
                r->x[r->count - 1] = mid;
        }
    }
    return GS_OK;
}

/* Position and normal of ring vertex (ring k, angle psi); joints average the two pieces. */
static void ring_vertex(const body *b, const ring_list *r, size_t k, double psi, gs_vec3 *pos, gs_vec3 *nrm)
{
    int p = r->piece[k];
    const body_piece *bp = &b->piece[p];
    double x = r->x[k], s = r->sused[k];
    double Y = bp->A * s, Z = bp->B * s;
    gs_vec3 n = bp->normal(bp, x, psi);
    if (k > 0 && r->piece[k - 1] != p) {
        const body_piece *bq = &b->piece[r->piece[k - 1]];
        double sq = bq->s(bq, x);
        Y = 0.5 * (Y + bq->A * sq);
        Z = 0.5 * (Z + bq->B * sq);
        n = gs_v3_unit(gs_v3_add(n, bq->normal(bq, x, psi)));
    }
    *pos = gs_v3(x, Y * cos(psi), Z * sin(psi));
    *nrm = n;
}

/* Worst normal turn between consecutive vertices of ring k with n vertices. */
static double ring_turn(const body *b, const ring_list *r, size_t k, size_t n)
{
    double worst = 0;
    gs_vec3 p, n0, prev;
    size_t j;
    ring_vertex(b, r, k, 0, &p, &n0);
    prev = n0;
    for (j = 1; j <= n; j++) {
        gs_vec3 nj;
        double t;
        ring_vertex(b, r, k, 2 * GS_PI * (double)(j % n) / (double)n, &p, &nj);
        t = angle_between(prev, nj);
        worst = t > worst ? t : worst;
        prev = nj;
    }
    return worst;
}

/* Worst turn between tip normals at consecutive mid-angles of an n-vertex ring. */
static double tip_turn(const body_piece *bp, double x, size_t n)
{
    double worst = 0;
    size_t j;
    for (j = 0; j < n; j++) {
        double t = angle_between(bp->normal(bp, x, 2 * GS_PI * (j + 0.5) / (double)n),
                                 bp->normal(bp, x, 2 * GS_PI * (j + 1.5) / (double)n));
        worst = t > worst ? t : worst;
    }
    return worst;
}

/* 1 if ring k meets its limits with n vertices. */
static int ring_count_ok(const body *b, const ring_list *r, size_t k, size_t n, double budget)
{
    double smax = r->shi[k], ab = 0;
    size_t K = r->count - 1;
    int p;
    if (r->shi[k - 1] > smax)
        smax = r->shi[k - 1];
    if (r->shi[k + 1] > smax)
        smax = r->shi[k + 1];
    for (p = 0; p < b->npieces; p++) {
        if (p == r->piece[k] || p == r->piece[k - 1]) {
            double m = b->piece[p].A > b->piece[p].B ? b->piece[p].A : b->piece[p].B;
            ab = m > ab ? m : ab;
        }
    }
    if (ab * smax * (1 - cos(GS_PI / (double)n)) > budget)
        return 0;
    if (ring_turn(b, r, k, n) > TGT_MAX_TURN_RAD)
        return 0;
    if (k == 1 && b->tip[0] && tip_turn(&b->piece[0], r->x[0], n) > TGT_MAX_TURN_RAD)
        return 0;
    if (k + 1 == K && b->tip[1] &&
        tip_turn(&b->piece[b->npieces - 1], r->x[K], n) > TGT_MAX_TURN_RAD)
        return 0;
    return 1;
}

/*
 * PURPOSE  Tessellate a section body to chordal error <= chord (in-plane bound, see the file
 *          comment).
 * METHOD   1. rings along x per piece (profile budget = half the chord less the joint offset);
 *          2. a count per ring from the section budget and the turn limit, chosen from the family
 *             n0 / 2^q (n0 in {8, 12} * 2^p) so that neighbouring rings differ by a factor of at
 *             most 2; 3. vertices, bands between rings, fans at poles, per-triangle tip vertices.
 */
static gs_status build_body(const body *b, double chord, const char *spec, gs_mesh *m, gs_err *err)
{
    ring_list r;
    double offset = 0, budget, ntris = 0;
    size_t K, k, n0, reqmax = TGT_MIN_RING;
    size_t *first = NULL;
    int p;
    gs_status st = GS_OK;

    memset(&r, 0, sizeof r);
    /* offset of the averaged joint rings from each piece */
    for (p = 1; p < b->npieces; p++) {
        const body_piece *a = &b->piece[p - 1], *c = &b->piece[p];
        double x = c->x0, sa = a->s(a, x), sc = c->s(c, x);
        double dy = fabs(a->A * sa - c->A * sc), dz = fabs(a->B * sa - c->B * sc);
        double d = 0.5 * (dy > dz ? dy : dz);
        offset = d > offset ? d : offset;
    }
    budget = TGT_SAFETY * chord - offset;
    if (budget < 0.5 * TGT_SAFETY * chord)
        budget = 0.5 * TGT_SAFETY * chord;
    budget *= 0.5; /* half for the profile, half for the sections */

    for (p = 0; p < b->npieces && !st; p++)
        st = place_rings(b, p, budget, &r);
    if (!st)
        st = ring_push(&r, b->piece[b->npieces - 1].x1, b->npieces - 1);
    if (st == GS_ERR_RANGE)
        return gs_err_set(err, GS_ERR_RANGE, "target '%s': chord %g m needs more than %d rings", spec, chord,
                          TGT_MAX_RINGS);
    if (st)
        goto done;
    if (r.count < 3) {
        /* ends only: split the single strip */
        double xm = 0.5 * (r.x[0] + r.x[1]);
        if ((st = ring_push(&r, r.x[1], r.piece[1])))
            goto done;
        r.x[1] = xm;
    }
    K = r.count - 1;
    r.sused = malloc(r.count * sizeof *r.sused);
    r.shi = malloc(r.count * sizeof *r.shi);
    r.n = malloc(r.count * sizeof *r.n);
    first = malloc(r.count * sizeof *first);
    if (!r.sused || !r.shi || !r.n || !first) {
        st = GS_ERR_NOMEM;
        goto done;
    }
    for (k = 0; k <= K; k++) {
        const body_piece *bp = &b->piece[r.piece[k]];
        double s = bp->s(bp, r.x[k]);
        r.shi[k] = s;
        if (k > 0 && r.piece[k - 1] != r.piece[k]) {
            const body_piece *bq = &b->piece[r.piece[k - 1]];
            double sq = bq->s(bq, r.x[k]);
            r.shi[k] = sq > s ? sq : s;
        }
        r.sused[k] = (k == 0 || k == K) ? 0 : s;
        r.n[k] = 1;
    }
    /* per-ring requirement (multiples of 4, doubling then bisection) */
    for (k = 1; k < K; k++) {
        size_t lo = 0, hi = TGT_MIN_RING;
        while (!ring_count_ok(b, &r, k, hi, budget)) {
            lo = hi;
            hi *= 2;
            if (hi > (size_t)TGT_MAX_TRIS) {
                st = check_size((double)hi * (double)K, spec, chord, err);
                goto done;
            }
        }
        while (hi - lo > 4) {
            size_t mid = (lo + hi) / 2;
            mid -= mid % 4;
            if (mid <= lo)
                mid = lo + 4;
            if (ring_count_ok(b, &r, k, mid, budget))
                hi = mid;
            else
                lo = mid;
        }
        r.n[k] = hi;
        if (hi > reqmax)
            reqmax = hi;
    }
    /* the family: n0 = 8 * 2^p or 12 * 2^p, the smallest >= every requirement */
    {
        size_t a8 = 8, a12 = 12;
        while (a8 < reqmax)
            a8 *= 2;
        while (a12 < reqmax)
            a12 *= 2;
        n0 = a8 < a12 ? a8 : a12;
    }
    for (k = 1; k < K; k++) {
        size_t n = n0;
        while (n % 2 == 0 && n / 2 >= TGT_MIN_RING && n / 2 >= r.n[k] && (n / 2) % 4 == 0 &&
               ring_count_ok(b, &r, k, n / 2, budget))
            n /= 2;
        r.n[k] = n;
    }
    /* neighbouring rings within a factor of 2 */
    for (;;) {
        int changed = 0;
        for (k = 1; k + 1 < K; k++) {
            if (r.n[k + 1] < r.n[k] / 2) {
                r.n[k + 1] = r.n[k] / 2;
                changed = 1;
            }
            if (r.n[k] < r.n[k + 1] / 2) {
                r.n[k] = r.n[k + 1] / 2;
                changed = 1;
            }
        }
        if (!changed)
            break;
    }
    for (k = 1; k < K; k++)
        ntris += 2.0 * (double)r.n[k];
    if ((st = check_size(ntris, spec, chord, err)))
        goto done;

    /* vertices */
    {
        size_t nv = 0;
        for (k = 1; k < K; k++)
            nv += r.n[k];
        nv += (b->tip[0] ? r.n[1] : 1) + (b->tip[1] ? r.n[K - 1] : 1);
        if ((st = gs_mesh_reserve(m, nv, (size_t)ntris + 8, 1)))
            goto done;
    }
    for (k = 0; k <= K && !st; k++) {
        size_t j;
        if (k == 0 || k == K) {
            int end = k == 0 ? 0 : 1;
            const body_piece *bp = &b->piece[end ? b->npieces - 1 : 0];
            uint32_t idx;
            if (b->tip[end]) {
                first[k] = UINT32_MAX; /* made per triangle */
                continue;
            }
            st = gs_mesh_add_vertex(m, gs_v3(r.x[k], 0, 0), bp->normal(bp, r.x[k], 0), &idx);
            first[k] = idx;
            continue;
        }
        for (j = 0; j < r.n[k] && !st; j++) {
            gs_vec3 pos, nrm;
            uint32_t idx;
            ring_vertex(b, &r, k, 2 * GS_PI * (double)j / (double)r.n[k], &pos, &nrm);
            st = gs_mesh_add_vertex(m, pos, nrm, &idx);
            if (j == 0)
                first[k] = idx;
        }
    }
    /* bands: fans at the two ends, zipped bands between interior rings */
    for (k = 0; k < K && !st; k++) {
        int end;
        for (end = 0; end < 2 && !st; end++) {
            size_t ring = end ? K - 1 : 1, e = end ? K : 0, n, j;
            const body_piece *bp = &b->piece[end ? b->npieces - 1 : 0];
            if ((end == 0 && k != 0) || (end == 1 && k + 1 != K))
                continue;
            n = r.n[ring];
            for (j = 0; j < n && !st; j++) {
                uint32_t apex = first[e];
                if (b->tip[end]) /* each tip triangle: its own apex, normal the limit along its psi */
                    st = gs_mesh_add_vertex(m, gs_v3(r.x[e], 0, 0),
                                    bp->normal(bp, r.x[e], 2 * GS_PI * ((double)j + 0.5) / (double)n), &apex);
                if (!st)
                    st = emit_tri(m, apex, first[ring] + (uint32_t)j, first[ring] + (uint32_t)((j + 1) % n));
            }
        }
        if (!st && k > 0 && k + 1 < K)
            st = zip_rings(m, first[k], r.n[k], first[k + 1], r.n[k + 1]);
    }
done:
    free(first);
    ring_free(&r);
    return st;
}

/* ------------------------------------------------------------ the targets ---- */

typedef gs_status (*target_builder)(const double *v, const char *const *txt, double chord, const char *spec,
                                    gs_mesh *m, gs_err *err);

static gs_status t_sphere(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                          gs_err *err)
{
    (void)txt;
    return build_geodesic(gs_v3(v[0], v[0], v[0]), chord, spec, m, err);
}

static gs_status t_ellipsoid(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                             gs_err *err)
{
    (void)txt;
    return build_geodesic(gs_v3(v[0], v[1], v[2]), chord, spec, m, err);
}

/* Quad (a, b, c, d) in order around it, all with normal n. */
static gs_status flat_quad(gs_mesh *m, gs_vec3 a, gs_vec3 b, gs_vec3 c, gs_vec3 d, gs_vec3 n)
{
    uint32_t i[4];
    gs_status st;
    if ((st = gs_mesh_add_vertex(m, a, n, &i[0])) || (st = gs_mesh_add_vertex(m, b, n, &i[1])) ||
        (st = gs_mesh_add_vertex(m, c, n, &i[2])) || (st = gs_mesh_add_vertex(m, d, n, &i[3])))
        return st;
    if ((st = emit_tri(m, i[0], i[1], i[2])))
        return st;
    return emit_tri(m, i[0], i[2], i[3]);
}

static gs_status flat_tri(gs_mesh *m, gs_vec3 a, gs_vec3 b, gs_vec3 c, gs_vec3 n)
{
    uint32_t i[3];
    gs_status st;
    if ((st = gs_mesh_add_vertex(m, a, n, &i[0])) || (st = gs_mesh_add_vertex(m, b, n, &i[1])) ||
        (st = gs_mesh_add_vertex(m, c, n, &i[2])))
        return st;
    return emit_tri(m, i[0], i[1], i[2]);
}

static gs_status t_plate(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                         gs_err *err)
{
    double a = 0.5 * v[0], b = 0.5 * v[1];
    (void)txt, (void)chord, (void)spec, (void)err;
    if (gs_mesh_reserve(m, 4, 2, 1))
        return GS_ERR_NOMEM;
    return flat_quad(m, gs_v3(-a, -b, 0), gs_v3(a, -b, 0), gs_v3(a, b, 0), gs_v3(-a, b, 0), gs_v3(0, 0, 1));
}

/* A ring of n vertices of radius r at height z with the given normal (NULL: radial). */
static gs_status circle_ring(gs_mesh *m, double r, double z, size_t n, const gs_vec3 *nrm, uint32_t *first)
{
    size_t j;
    gs_status st = GS_OK;
    for (j = 0; j < n && !st; j++) {
        double psi = 2 * GS_PI * (double)j / (double)n, c = cos(psi), s = sin(psi);
        uint32_t idx;
        st = gs_mesh_add_vertex(m, gs_v3(r * c, r * s, z), nrm ? *nrm : gs_v3(c, s, 0), &idx);
        if (j == 0)
            *first = idx;
    }
    return st;
}

static gs_status t_disc(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                        gs_err *err)
{
    double r = v[0];
    double n = polygon_sides(r, TGT_SAFETY * chord, 2 * GS_PI, 8);
    gs_vec3 up = gs_v3(0, 0, 1);
    uint32_t rim;
    gs_status st;
    (void)txt;
    if ((st = check_size(n * 4, spec, chord, err)))
        return st;
    if ((st = circle_ring(m, r, 0, (size_t)n, &up, &rim)))
        return st;
    return flat_disc(m, r, 0, 1, (size_t)n, rim);
}

static gs_status t_cylinder(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                            gs_err *err)
{
    double r = v[0], l = v[1];
    double nd = polygon_sides(r, TGT_SAFETY * chord, TGT_MAX_TURN_RAD, 8), step, rows_d;
    size_t N, rows, k;
    uint32_t prev = 0, cur = 0, top, bot;
    gs_vec3 up = gs_v3(0, 0, 1), down = gs_v3(0, 0, -1);
    gs_status st;
    (void)txt;
    step = 2 * GS_PI * r / nd;
    rows_d = ceil(l / (2 * step)); /* side triangles about 2:1; the side is exact in z anyway */
    if (rows_d < 1)
        rows_d = 1;
    if (rows_d > TGT_MAX_CYL_ROWS)
        rows_d = TGT_MAX_CYL_ROWS;
    if ((st = check_size(nd * (2 * rows_d + 8), spec, chord, err)))
        return st;
    N = (size_t)nd;
    rows = (size_t)rows_d;
    for (k = 0; k <= rows; k++) {
        double z = k == rows ? 0.5 * l : -0.5 * l + l * (double)k / (double)rows;
        if ((st = circle_ring(m, r, z, N, NULL, &cur)))
            return st;
        if (k > 0 && (st = zip_rings(m, prev, N, cur, N)))
            return st;
        prev = cur;
    }
    /* caps: rims with their own vertices (normals +-z) at the side's exact positions */
    if ((st = circle_ring(m, r, 0.5 * l, N, &up, &top)) || (st = flat_disc(m, r, 0.5 * l, 1, N, top)))
        return st;
    if ((st = circle_ring(m, r, -0.5 * l, N, &down, &bot)) || (st = flat_disc(m, r, -0.5 * l, -1, N, bot)))
        return st;
    return GS_OK;
}

void gs_dihedral_dir(double angle_deg, double *c, double *s)
{
    if (angle_deg == 90) { /* exactly, as before the key existed */
        *c = 0;
        *s = 1;
        return;
    }
    *c = cos(angle_deg * GS_PI / 180.0);
    *s = sin(angle_deg * GS_PI / 180.0);
}

static gs_status t_dihedral(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                            gs_err *err)
{
    double a = v[0], b = v[1], h = 0.5 * a, c, s;
    gs_status st;
    (void)txt, (void)chord;
    if (!(v[2] < 180))
        return gs_err_set(err, GS_ERR_ARG, "target '%s': angle must be below 180 degrees, got %g", spec, v[2]);
    gs_dihedral_dir(v[2], &c, &s);
    if ((st = flat_quad(m, gs_v3(0, 0, -h), gs_v3(b, 0, -h), gs_v3(b, 0, h), gs_v3(0, 0, h), gs_v3(0, 1, 0))))
        return st;
    return flat_quad(m, gs_v3(0, 0, -h), gs_v3(b * c, b * s, -h), gs_v3(b * c, b * s, h), gs_v3(0, 0, h),
                     gs_v3(s, -c, 0));
}

static gs_status t_trihedral(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                             gs_err *err)
{
    double a = v[0];
    gs_vec3 o = gs_v3(0, 0, 0), X = gs_v3(a, 0, 0), Y = gs_v3(0, a, 0), Z = gs_v3(0, 0, a);
    gs_status st;
    (void)chord, (void)spec, (void)err;
    if (strcmp(txt[1], "square") == 0) {
        if ((st = flat_quad(m, o, X, gs_v3(a, a, 0), Y, gs_v3(0, 0, 1))) ||
            (st = flat_quad(m, o, Y, gs_v3(0, a, a), Z, gs_v3(1, 0, 0))))
            return st;
        return flat_quad(m, o, Z, gs_v3(a, 0, a), X, gs_v3(0, 1, 0));
    }
    if ((st = flat_tri(m, o, X, Y, gs_v3(0, 0, 1))) || (st = flat_tri(m, o, Y, Z, gs_v3(1, 0, 0))))
        return st;
    return flat_tri(m, o, Z, X, gs_v3(0, 1, 0));
}

/* EMCC almond (REFERENCES section 4), scaled by d. */
static gs_status t_almond(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                          gs_err *err)
{
    double d = v[0];
    body b;
    (void)txt;
    memset(&b, 0, sizeof b);
    b.npieces = 2;
    b.tip[0] = 0; /* the nose is a smooth pole of the front half-ellipsoid */
    b.tip[1] = 1;
    b.piece[0].x0 = -0.416667 * d;
    b.piece[0].x1 = 0;
    b.piece[0].A = 0.193333 * d;
    b.piece[0].B = 0.064444 * d;
    b.piece[0].s = almond_front_s;
    b.piece[0].normal = almond_front_n;
    b.piece[0].k[0] = 0.416667 * d;
    b.piece[1].x0 = 0;
    b.piece[1].x1 = 0.583333 * d;
    b.piece[1].A = 4.83345 * d;
    b.piece[1].B = 1.61115 * d;
    b.piece[1].s = almond_aft_s;
    b.piece[1].normal = almond_aft_n;
    b.piece[1].k[0] = 2.08335 * d;
    return build_body(&b, chord, spec, m, err);
}

/* EMCC ogive (REFERENCES section 4): circular arcs through the tips, scaled by length/radius. */
static gs_status t_ogive(const double *v, const char *const *txt, double chord, const char *spec, gs_mesh *m,
                         gs_err *err)
{
    double L = v[0], r = v[1], R = (0.25 * L * L + r * r) / (2 * r);
    body b;
    int p;
    (void)txt;
    if (!(r < 0.5 * L))
        return gs_err_set(err, GS_ERR_ARG,
                          "target '%s': radius must be less than length/2 (an arc through both tips), got %g m for "
                          "length %g m",
                          spec, r, L);
    memset(&b, 0, sizeof b);
    b.npieces = 2;
    b.tip[0] = b.tip[1] = 1;
    for (p = 0; p < 2; p++) {
        b.piece[p].x0 = p == 0 ? -0.5 * L : 0;
        b.piece[p].x1 = p == 0 ? 0 : 0.5 * L;
        b.piece[p].A = b.piece[p].B = 1;
        b.piece[p].s = ogive_s;
        b.piece[p].normal = ogive_n;
        b.piece[p].k[0] = R;
        b.piece[p].k[1] = R - r;
    }
    return build_body(&b, chord, spec, m, err);
}

static const target_builder builders[] = {t_sphere,   t_plate,    t_disc,      t_cylinder, t_ellipsoid,
                                          t_dihedral, t_trihedral, t_almond,   t_ogive};

/* ---------------------------------------------------------------- spec parser ---- */

static char *trim(char *s)
{
    char *e;
    while (*s == ' ' || *s == '\t')
        s++;
    e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t'))
        *--e = '\0';
    return s;
}

/* "r, l" list of a target's keys into buf. */
static void key_list(const gs_target_info *t, char *buf, size_t cap)
{
    const gs_target_param *p;
    size_t n = 0;
    buf[0] = '\0';
    for (p = t->params; p->key; p++) {
        int w = snprintf(buf + n, cap - n, "%s%s", n ? ", " : "", p->key);
        if (w < 0 || (size_t)w >= cap - n)
            break;
        n += (size_t)w;
    }
}

gs_status gs_target_spec_parse(const char *spec, gs_target_spec *ps, gs_err *err)
{
    char *buf = ps->buf, *name, *rest, keys[128];
    const char **txt = ps->txt;
    double *val = ps->val;
    const char *repr = NULL;
    const gs_target_info *t = NULL;
    size_t ti, np = 0, i;

    ps->spec = spec;
    ps->target = NULL;
    ps->index = -1;
    ps->repr_nurbs = 0;

    if (!spec)
        return gs_err_set(err, GS_ERR_ARG, "target: no spec given");
    if (strlen(spec) >= sizeof ps->buf)
        return gs_err_set(err, GS_ERR_ARG, "target '%.40s...': spec longer than %d characters", spec,
                          TGT_SPEC_MAX - 1);
    memcpy(buf, spec, strlen(spec) + 1);
    rest = strchr(buf, ':');
    if (rest)
        *rest++ = '\0';
    name = trim(buf);
    for (ti = 0; target_table[ti].name; ti++) {
        if (strcmp(target_table[ti].name, name) == 0) {
            t = &target_table[ti];
            break;
        }
    }
    if (!t) {
        char known[256];
        size_t n = 0;
        known[0] = '\0';
        for (i = 0; target_table[i].name; i++) {
            int w = snprintf(known + n, sizeof known - n, "%s%s", i ? ", " : "", target_table[i].name);
            if (w > 0 && (size_t)w < sizeof known - n)
                n += (size_t)w;
        }
        return gs_err_set(err, GS_ERR_ARG, "target '%s': unknown target (known: %s)", spec, known);
    }
    while (t->params[np].key)
        np++;
    for (i = 0; i < np; i++)
        txt[i] = NULL;
    key_list(t, keys, sizeof keys);
    if (rest) {
        char *item = rest;
        if (*trim(rest) == '\0')
            return gs_err_set(err, GS_ERR_ARG, "target '%s': expected key=value after ':' (keys: %s)", spec, keys);
        while (item) {
            char *next = strchr(item, ','), *eq, *key, *value;
            if (next)
                *next++ = '\0';
            eq = strchr(item, '=');
            if (!eq)
                return gs_err_set(err, GS_ERR_ARG, "target '%s': expected key=value, got '%s' (keys: %s)", spec,
                                  trim(item), keys);
            *eq = '\0';
            key = trim(item);
            value = trim(eq + 1);
            /* BEGIN repr (mesh|nurbs): every target but almond has an exact NURBS form */
            if (strcmp(key, "repr") == 0) {
                if (repr)
                    return gs_err_set(err, GS_ERR_ARG, "target '%s': duplicate key 'repr'", spec);
                if (strcmp(value, "mesh") != 0 && strcmp(value, "nurbs") != 0)
                    return gs_err_set(err, GS_ERR_ARG, "target '%s': repr must be one of mesh|nurbs, got '%s'", spec,
                                      value);
                if (strcmp(value, "nurbs") == 0 && !gs_target_has_nurbs(t->name))
                    return gs_err_set(err, GS_ERR_ARG,
                                      "target '%s': %s has no NURBS form (repr=nurbs: " GS_TARGETS_NURBS_LIST ")", spec,
                                      t->name);
                repr = value;
                ps->repr_nurbs = strcmp(value, "nurbs") == 0;
                item = next;
                continue;
            }
            /* END repr */
            for (i = 0; i < np; i++)
                if (strcmp(t->params[i].key, key) == 0)
                    break;
            if (i == np)
                return gs_err_set(err, GS_ERR_ARG, "target '%s': unknown key '%s' (keys: %s)", spec, key, keys);
            if (txt[i])
                return gs_err_set(err, GS_ERR_ARG, "target '%s': duplicate key '%s'", spec, key);
            txt[i] = value;
            item = next;
        }
    }
    for (i = 0; i < np; i++) {
        const gs_target_param *p = &t->params[i];
        const char *choices = param_choices(t->name, p->key);
        if (!txt[i])
            txt[i] = p->def;
        val[i] = 0;
        if (choices) {
            const char *c = choices;
            size_t len = strlen(txt[i]);
            int found = 0;
            while (*c) {
                size_t w = strcspn(c, "|");
                if (w == len && strncmp(c, txt[i], len) == 0)
                    found = 1;
                c += w;
                if (*c == '|')
                    c++;
            }
            if (!found || len == 0)
                return gs_err_set(err, GS_ERR_ARG, "target '%s': %s must be one of %s, got '%s'", spec, p->key,
                                  choices, txt[i]);
            continue;
        }
        if (gs_parse_double(txt[i], &val[i])) {
            char *end;
            double x;
            errno = 0;
            x = strtod(txt[i], &end);
            if (*txt[i] && end != txt[i] && *end == '\0' && !isfinite(x))
                return gs_err_set(err, GS_ERR_ARG, "target '%s': %s must be finite, got '%s'", spec, p->key, txt[i]);
            return gs_err_set(err, GS_ERR_ARG, "target '%s': %s must be a number (%s), got '%s'", spec, p->key,
                              p->help, txt[i]);
        }
        if (!(val[i] > 0))
            return gs_err_set(err, GS_ERR_ARG, "target '%s': %s must be positive (%s), got '%s'", spec, p->key,
                              p->help, txt[i]);
    }
    ps->target = t;
    ps->index = (int)ti;
    return GS_OK;
}

gs_status gs_target_build(const char *spec, double chord_m, gs_mesh *m, gs_err *err)
{
    gs_target_spec ps;
    gs_mesh out;
    gs_status st;

    if ((st = gs_target_spec_parse(spec, &ps, err)))
        return st;
    if (!(chord_m > 0) || !isfinite(chord_m))
        return gs_err_set(err, GS_ERR_ARG, "target '%s': chord must be a positive finite length in metres, got %g",
                          spec, chord_m);
    if (m->nverts || m->nfaces)
        return gs_err_set(err, GS_ERR_ARG, "target '%s': the mesh to build into is not empty", spec);

    gs_mesh_init(&out);
    if ((st = gs_mesh_reserve(&out, 0, 0, 1)) == GS_OK) {
        gs_err local;
        local.msg[0] = '\0';
        if (ps.repr_nurbs) { /* BEGIN repr=nurbs: the exact NURBS model, tessellated at the same chord */
            gs_nurbs_model md;
            gs_mesh tess;
            gs_err terr;
            gs_nurbs_model_init(&md);
            gs_mesh_init(&tess);
            st = gs_target_build_nurbs(spec, &md, &local);
            if (!st && (st = gs_nurbs_model_tessellate(&md, chord_m, &tess, NULL, &terr)))
                gs_err_set(&local, st, "target '%s': %s", spec, terr.msg);
            gs_nurbs_model_release(&md);
            if (!st) {
                gs_mesh_release(&out);
                out = tess;
            } else {
                gs_mesh_release(&tess);
            }
        } else { /* END repr=nurbs */
            st = builders[ps.index](ps.val, ps.txt, chord_m, spec, &out, &local);
        }
        if (st) {
            if (!local.msg[0])
                gs_err_set(&local, st, "target '%s': %s", spec,
                           st == GS_ERR_NOMEM ? "out of memory" : "could not be built");
            gs_err_set(err, st, "%s", local.msg);
        }
    } else {
        gs_err_set(err, st, "target '%s': out of memory", spec);
    }
    if (!st) {
        out.chord_m = chord_m;
        if ((st = gs_mesh_find_edges(&out, TGT_CREASE_RAD)))
            gs_err_set(err, st, "target '%s': out of memory", spec);
    }
    if (st) {
        gs_mesh_release(&out);
        return st;
    }
    gs_mesh_release(m);
    *m = out;
    return GS_OK;
}
