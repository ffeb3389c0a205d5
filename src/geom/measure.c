/*
 * Geometric measures with error bounds (include/grecosim/measure.h): volume, area, extent,
 * point depth and the gap between two bodies on meshes; volume and area of untrimmed NURBS models
 * by quadrature of the exact surface, and their derivatives with respect to a control point.
 */
#include "grecosim/measure.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- meshes ---------------------------------------------------------------------------- */

static void tri_pts(const gs_mesh *m, size_t f, gs_vec3 *a, gs_vec3 *b, gs_vec3 *c)
{
    *a = m->pos[m->tri[f][0]];
    *b = m->pos[m->tri[f][1]];
    *c = m->pos[m->tri[f][2]];
}

static double raw_area(const gs_mesh *m)
{
    double s = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a, b, c;
        tri_pts(m, f, &a, &b, &c);
        s += 0.5 * gs_v3_norm(gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(c, a)));
    }
    return s;
}

gs_measure gs_mesh_volume(const gs_mesh *m)
{
    gs_measure r;
    double s = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a, b, c;
        tri_pts(m, f, &a, &b, &c);
        s += gs_v3_dot(a, gs_v3_cross(b, c)); /* 6 x the signed tetrahedron (origin, a, b, c) */
    }
    r.value = s / 6.0;
    r.bound = raw_area(m) * m->chord_m;
    return r;
}

/* Largest curvature estimated from the vertex normals: the angle between an edge's end normals
 * over its length, over every triangle edge (0 for a flat-shaded mesh). */
static double kmax_estimate(const gs_mesh *m)
{
    double k = 0;
    size_t f;
    int e;
    if (!m->nrm)
        return 0;
    for (f = 0; f < m->nfaces; f++)
        for (e = 0; e < 3; e++) {
            uint32_t i = m->tri[f][e], j = m->tri[f][(e + 1) % 3];
            double len = gs_v3_norm(gs_v3_sub(m->pos[i], m->pos[j]));
            double c = gs_v3_dot(m->nrm[i], m->nrm[j]);
            if (len <= 0)
                continue;
            c = c > 1 ? 1 : c < -1 ? -1 : c;
            if (acos(c) / len > k)
                k = acos(c) / len;
        }
    return k;
}

gs_measure gs_mesh_area(const gs_mesh *m)
{
    gs_measure r;
    r.value = raw_area(m);
    r.bound = 2.0 * m->chord_m * kmax_estimate(m) * r.value;
    return r;
}

static double comp(gs_vec3 v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

gs_measure gs_mesh_extent(const gs_mesh *m, int axis)
{
    gs_measure r;
    double lo = INFINITY, hi = -INFINITY;
    size_t i;
    for (i = 0; i < m->nverts; i++) {
        double x = comp(m->pos[i], axis);
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
    }
    r.value = m->nverts ? hi - lo : 0;
    r.bound = 2.0 * m->chord_m;
    return r;
}

/* Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5): its
 * distance. */
static double point_tri_dist(gs_vec3 p, gs_vec3 a, gs_vec3 b, gs_vec3 c)
{
    gs_vec3 ab = gs_v3_sub(b, a), ac = gs_v3_sub(c, a), ap = gs_v3_sub(p, a), bp, cp, q;
    double d1 = gs_v3_dot(ab, ap), d2 = gs_v3_dot(ac, ap), d3, d4, d5, d6, va, vb, vc, v, w, den;
    if (d1 <= 0 && d2 <= 0)
        return gs_v3_norm(ap);
    bp = gs_v3_sub(p, b);
    d3 = gs_v3_dot(ab, bp);
    d4 = gs_v3_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3)
        return gs_v3_norm(bp);
    vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        v = d1 / (d1 - d3);
        return gs_v3_norm(gs_v3_sub(p, gs_v3_add(a, gs_v3_scale(ab, v))));
    }
    cp = gs_v3_sub(p, c);
    d5 = gs_v3_dot(ab, cp);
    d6 = gs_v3_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6)
        return gs_v3_norm(cp);
    vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        w = d2 / (d2 - d6);
        return gs_v3_norm(gs_v3_sub(p, gs_v3_add(a, gs_v3_scale(ac, w))));
    }
    va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return gs_v3_norm(gs_v3_sub(p, gs_v3_add(b, gs_v3_scale(gs_v3_sub(c, b), w))));
    }
    den = 1.0 / (va + vb + vc);
    v = vb * den;
    w = vc * den;
    q = gs_v3_add(a, gs_v3_add(gs_v3_scale(ab, v), gs_v3_scale(ac, w)));
    return gs_v3_norm(gs_v3_sub(p, q));
}

/* Even-odd count of the crossings of the ray p + t d (t > 0) with the triangles (Moller-Trumbore);
 * d is fixed and irrational so that it misses edges and vertices of ordinary models. */
static int mesh_inside(const gs_mesh *m, gs_vec3 p)
{
    const gs_vec3 d = {0.5773502691896258, 0.5773591234567891, 0.5773414141414141};
    size_t f;
    int n = 0;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a, b, c, e1, e2, h, s, q;
        double det, u, v, t;
        tri_pts(m, f, &a, &b, &c);
        e1 = gs_v3_sub(b, a);
        e2 = gs_v3_sub(c, a);
        h = gs_v3_cross(d, e2);
        det = gs_v3_dot(e1, h);
        if (fabs(det) < 1e-300)
            continue;
        s = gs_v3_sub(p, a);
        u = gs_v3_dot(s, h) / det;
        if (u < 0 || u > 1)
            continue;
        q = gs_v3_cross(s, e1);
        v = gs_v3_dot(d, q) / det;
        if (v < 0 || u + v > 1)
            continue;
        t = gs_v3_dot(e2, q) / det;
        if (t > 0)
            n++;
    }
    return n & 1;
}

static double mesh_dist(const gs_mesh *m, gs_vec3 p)
{
    double best = INFINITY;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a, b, c;
        double d;
        tri_pts(m, f, &a, &b, &c);
        d = point_tri_dist(p, a, b, c);
        best = d < best ? d : best;
    }
    return best;
}

gs_measure gs_mesh_point_depth(const gs_mesh *m, gs_vec3 p)
{
    gs_measure r;
    double d = mesh_dist(m, p);
    r.value = mesh_inside(m, p) ? d : -d;
    r.bound = m->chord_m;
    return r;
}

static double longest_edge(const gs_mesh *m)
{
    double l = 0;
    size_t f;
    int e;
    for (f = 0; f < m->nfaces; f++)
        for (e = 0; e < 3; e++) {
            double d = gs_v3_norm(gs_v3_sub(m->pos[m->tri[f][e]], m->pos[m->tri[f][(e + 1) % 3]]));
            l = d > l ? d : l;
        }
    return l;
}

/* Triangle bounding spheres, for pruning the distance search (malloc'd, caller frees). */
static double *tri_spheres(const gs_mesh *m)
{
    double *sp = malloc(m->nfaces * 4 * sizeof *sp);
    size_t f;
    if (!sp)
        return NULL;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a, b, c, o;
        double r;
        tri_pts(m, f, &a, &b, &c);
        o = gs_v3_scale(gs_v3_add(a, gs_v3_add(b, c)), 1.0 / 3);
        r = gs_v3_norm(gs_v3_sub(a, o));
        r = fmax(r, gs_v3_norm(gs_v3_sub(b, o)));
        r = fmax(r, gs_v3_norm(gs_v3_sub(c, o)));
        sp[4 * f] = o.x;
        sp[4 * f + 1] = o.y;
        sp[4 * f + 2] = o.z;
        sp[4 * f + 3] = r;
    }
    return sp;
}

/* mesh_dist, skipping triangles whose bounding sphere is farther than the best so far. */
static double mesh_dist_pruned(const gs_mesh *m, const double *sp, gs_vec3 p)
{
    double best = INFINITY;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a, b, c, o = gs_v3(sp[4 * f], sp[4 * f + 1], sp[4 * f + 2]);
        double d;
        if (gs_v3_norm(gs_v3_sub(p, o)) - sp[4 * f + 3] >= best)
            continue;
        tri_pts(m, f, &a, &b, &c);
        d = point_tri_dist(p, a, b, c);
        best = d < best ? d : best;
    }
    return best;
}

/* One way: the smallest distance of a's vertices to b, or minus the deepest of a's vertices inside
 * b (by b's bounding box first, then the ray test). */
static double gap_one_way(const gs_mesh *a, const gs_mesh *b)
{
    gs_vec3 lo, hi;
    double best = INFINITY, deepest = 0, *sp = tri_spheres(b);
    size_t i;
    gs_mesh_bounds(b, &lo, &hi);
    for (i = 0; i < a->nverts; i++) {
        gs_vec3 p = a->pos[i];
        double d = sp ? mesh_dist_pruned(b, sp, p) : mesh_dist(b, p);
        int in = p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z &&
                 mesh_inside(b, p);
        if (in)
            deepest = d > deepest ? d : deepest;
        else
            best = d < best ? d : best;
    }
    free(sp);
    return deepest > 0 ? -deepest : best;
}

gs_measure gs_mesh_gap(const gs_mesh *a, const gs_mesh *b)
{
    gs_measure r;
    double ab = gap_one_way(a, b), ba = gap_one_way(b, a), la = longest_edge(a), lb = longest_edge(b);
    r.value = ab < ba ? ab : ba;
    r.bound = a->chord_m + b->chord_m + (la > lb ? la : lb);
    return r;
}

/* ---- NURBS: quadrature of the exact surface ------------------------------------------------ */

#define GL_MAX 32

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guesses). */
static void gauss_legendre(int n, double *x, double *w)
{
    int i, it, k;
    for (i = 0; i < n; i++) {
        double z = cos(GS_PI * (i + 0.75) / (n + 0.5)), p0 = 1, p1 = 0, dp = 0;
        for (it = 0; it < 100; it++) {
            double zprev = z;
            p0 = 1;
            p1 = 0;
            for (k = 1; k <= n; k++) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p2) / k;
            }
            dp = n * (z * p0 - p1) / (z * z - 1);
            z = zprev - p0 / dp;
            if (fabs(z - zprev) < 1e-16)
                break;
        }
        p0 = 1;
        p1 = 0;
        for (k = 1; k <= n; k++) {
            double p2 = p1;
            p1 = p0;
            p0 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p2) / k;
        }
        dp = n * (z * p0 - p1) / (z * z - 1);
        x[i] = z;
        w[i] = 2.0 / ((1 - z * z) * dp * dp);
    }
}

/* What one quadrature point contributes. */
typedef struct quad_ctx {
    const gs_nurbs_surface *s;
    double sign;       /* -1 for a reversed face */
    int ci, cj;        /* control point for the derivative, or -1 */
    double vol, area;  /* accumulated */
    double dvol[3], darea[3];
} quad_ctx;

/* Rational basis R_ij and its partials at (u, v) for control point (ci, cj); 0 where not
 * supported. */
static void rational_basis(const gs_nurbs_surface *s, int ci, int cj, double u, double v, double *R, double *Ru,
                           double *Rv)
{
    int p = s->degree_u, q = s->degree_v;
    int su = gs_nurbs_find_span(p, s->ncp_u, s->knots_u, u), sv = gs_nurbs_find_span(q, s->ncp_v, s->knots_v, v);
    double Nu[2 * (GS_NURBS_MAX_DEGREE + 1)], Nv[2 * (GS_NURBS_MAX_DEGREE + 1)];
    double W = 0, Wu = 0, Wv = 0, Ni = 0, Nid = 0, Mj = 0, Mjd = 0, wij;
    int a, b;
    *R = *Ru = *Rv = 0;
    if (ci < su - p || ci > su || cj < sv - q || cj > sv)
        return;
    gs_nurbs_ders_basis_funs(su, u, p, 1, s->knots_u, Nu);
    gs_nurbs_ders_basis_funs(sv, v, q, 1, s->knots_v, Nv);
    for (b = 0; b <= q; b++)
        for (a = 0; a <= p; a++) {
            double w = s->cpw[4 * ((su - p + a) + (size_t)(sv - q + b) * s->ncp_u) + 3];
            W += Nu[a] * Nv[b] * w;
            Wu += Nu[p + 1 + a] * Nv[b] * w;
            Wv += Nu[a] * Nv[q + 1 + b] * w;
        }
    Ni = Nu[ci - (su - p)];
    Nid = Nu[p + 1 + ci - (su - p)];
    Mj = Nv[cj - (sv - q)];
    Mjd = Nv[q + 1 + cj - (sv - q)];
    wij = s->cpw[4 * (ci + (size_t)cj * s->ncp_u) + 3];
    *R = Ni * Mj * wij / W;
    *Ru = wij * (Nid * Mj * W - Ni * Mj * Wu) / (W * W);
    *Rv = wij * (Ni * Mjd * W - Ni * Mj * Wv) / (W * W);
}

static void quad_point(quad_ctx *c, double u, double v, double wt)
{
    gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM], S, Su, Sv, n;
    double len;
    int k;
    gs_nurbs_surface_derivs(c->s, u, v, 1, skl, NULL);
    S = skl[0][0];
    Su = skl[1][0];
    Sv = skl[0][1];
    n = gs_v3_cross(Su, Sv);
    len = gs_v3_norm(n);
    c->vol += wt * c->sign * gs_v3_dot(S, n) / 3.0;
    c->area += wt * len;
    if (c->ci < 0)
        return;
    {
        double R, Ru, Rv;
        rational_basis(c->s, c->ci, c->cj, u, v, &R, &Ru, &Rv);
        if (R == 0 && Ru == 0 && Rv == 0)
            return;
        for (k = 0; k < 3; k++) {
            gs_vec3 e = gs_v3(k == 0, k == 1, k == 2);
            gs_vec3 dSu = gs_v3_scale(e, Ru), dSv = gs_v3_scale(e, Rv);
            gs_vec3 dn = gs_v3_add(gs_v3_cross(dSu, Sv), gs_v3_cross(Su, dSv));
            c->dvol[k] += wt * c->sign * (R * gs_v3_dot(e, n) + gs_v3_dot(S, dn)) / 3.0;
            if (len > 0)
                c->darea[k] += wt * gs_v3_dot(n, dn) / len;
        }
    }
}

/* Gauss rule of ng points on every non-empty span pair of face f's domain. */
static void quad_face(quad_ctx *c, int ng)
{
    const gs_nurbs_surface *s = c->s;
    double gx[GL_MAX], gw[GL_MAX];
    int i, j, a, b;
    gauss_legendre(ng, gx, gw);
    for (i = s->degree_u; i < s->ncp_u; i++) {
        double u0 = s->knots_u[i], u1 = s->knots_u[i + 1];
        if (!(u1 > u0))
            continue;
        for (j = s->degree_v; j < s->ncp_v; j++) {
            double v0 = s->knots_v[j], v1 = s->knots_v[j + 1];
            if (!(v1 > v0))
                continue;
            for (a = 0; a < ng; a++)
                for (b = 0; b < ng; b++) {
                    double u = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * gx[a];
                    double v = 0.5 * (v0 + v1) + 0.5 * (v1 - v0) * gx[b];
                    quad_point(c, u, v, 0.25 * (u1 - u0) * (v1 - v0) * gw[a] * gw[b]);
                }
        }
    }
}

static void quad_init(quad_ctx *c, const gs_nurbs_face *f, int ci, int cj)
{
    memset(c, 0, sizeof *c);
    c->s = &f->surf;
    c->sign = f->reversed ? -1.0 : 1.0;
    c->ci = ci;
    c->cj = cj;
}

gs_status gs_nurbs_model_volume_area(const gs_nurbs_model *md, gs_measure *vol, gs_measure *area, gs_err *err)
{
    double v1 = 0, v2 = 0, a1 = 0, a2 = 0;
    int f;
    for (f = 0; f < md->nfaces; f++) {
        quad_ctx c1, c2;
        if (md->faces[f].nloops)
            return gs_err_set(err, GS_ERR_ARG, "measure: face %d is trimmed (measure its tessellation)", f);
        quad_init(&c1, &md->faces[f], -1, -1);
        quad_init(&c2, &md->faces[f], -1, -1);
        quad_face(&c1, GS_MEASURE_GAUSS);
        quad_face(&c2, 2 * GS_MEASURE_GAUSS);
        v1 += c1.vol;
        v2 += c2.vol;
        a1 += c1.area;
        a2 += c2.area;
    }
    if (vol) {
        vol->value = v2;
        vol->bound = fabs(v2 - v1);
    }
    if (area) {
        area->value = a2;
        area->bound = fabs(a2 - a1);
    }
    return GS_OK;
}

gs_status gs_nurbs_face_volume_area_grad(const gs_nurbs_face *f, int i, int j, double dvol[3], double darea[3],
                                         gs_err *err)
{
    quad_ctx c;
    int k;
    if (f->nloops)
        return gs_err_set(err, GS_ERR_ARG, "measure: the face is trimmed");
    if (i < 0 || i >= f->surf.ncp_u || j < 0 || j >= f->surf.ncp_v)
        return gs_err_set(err, GS_ERR_ARG, "measure: control point (%d, %d) outside the %d x %d net", i, j,
                          f->surf.ncp_u, f->surf.ncp_v);
    quad_init(&c, f, i, j);
    quad_face(&c, 2 * GS_MEASURE_GAUSS);
    for (k = 0; k < 3; k++) {
        dvol[k] = c.dvol[k];
        darea[k] = c.darea[k];
    }
    return GS_OK;
}
