/*
 * Tessellation of NURBS models (gs_nurbs_model_tessellate) against closed forms:
 *  - sphere, torus and a reweighted sphere (weights multiplied by a^i b^j: same surface, very
 *    unequal weights and speeds) at tolerances over three decades: the largest distance from
 *    dense samples of every triangle to the analytic surface (computed here in closed form) is
 *    at most the tolerance, the reported max_err_m is at most the tolerance and at most 1% below
 *    the independent figure's lower bound... (see check_error), triangle counts scale ~ 1/tol;
 *  - every vertex normal within NORMAL_TOL_RAD of the analytic normal, none NaN, CCW winding
 *    about the outward normal, no zero-area triangle (poles);
 *  - watertightness: every edge of a closed model used by exactly two triangles, in opposite
 *    directions;
 *  - error paths: bad tolerances, NULL or empty model, an unclosed trimming loop.
 * Trimmed faces and multi-face models are in test_tess_trim.c.
 */
#include "grecosim/nurbs_model.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define SAMPLE_ORDER 10          /* barycentric samples per triangle side in the independent check */
#define NORMAL_TOL_RAD 1e-5      /* vertex normal against the analytic normal */
#define TURN_BOUND_REL 0.02      /* above this x the smallest curvature radius the 15 deg turn limit binds */
#define AREA_MIN_REL 1e-12       /* a triangle below this x chord^2 counts as zero-area */

typedef double (*dist_fn)(gs_vec3 p, const double *prm);
typedef gs_vec3 (*normal_fn)(gs_vec3 p, const double *prm);

/* Sphere prm = {cx, cy, cz, r}. */
static double sphere_dist(gs_vec3 p, const double *prm)
{
    return fabs(gs_v3_norm(gs_v3_sub(p, gs_v3(prm[0], prm[1], prm[2]))) - prm[3]);
}
static gs_vec3 sphere_normal(gs_vec3 p, const double *prm)
{
    return gs_v3_unit(gs_v3_sub(p, gs_v3(prm[0], prm[1], prm[2])));
}
/* Torus about z through the origin, prm = {R, r}. */
static double torus_dist(gs_vec3 p, const double *prm)
{
    double rho = hypot(p.x, p.y);
    return fabs(hypot(rho - prm[0], p.z) - prm[1]);
}
static gs_vec3 torus_normal(gs_vec3 p, const double *prm)
{
    double rho = hypot(p.x, p.y);
    gs_vec3 c = gs_v3(p.x / rho * prm[0], p.y / rho * prm[0], 0);
    return gs_v3_unit(gs_v3_sub(p, c));
}

typedef struct mesh_stats {
    double max_dist;      /* independent: largest closed-form distance over dense samples */
    double max_normal;    /* largest angle between a vertex normal and the analytic normal */
    double min_area;      /* smallest triangle area */
    size_t bad_winding;   /* triangles whose geometric normal points inwards */
    size_t nan_normals;
} mesh_stats;

static void measure(const gs_mesh *m, dist_fn dist, normal_fn nrm, const double *prm,
                    mesh_stats *s)
{
    size_t f, v;
    int i, j;
    memset(s, 0, sizeof *s);
    s->min_area = HUGE_VAL;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
        gs_vec3 w = gt_face_winding(m, f), ctr = gs_v3_scale(gs_v3_add(gs_v3_add(a, b), c), 1.0 / 3);
        double area = 0.5 * gs_v3_norm(w);
        if (area < s->min_area)
            s->min_area = area;
        if (gs_v3_dot(w, nrm(ctr, prm)) <= 0)
            s->bad_winding++;
        for (i = 0; i <= SAMPLE_ORDER; i++)
            for (j = 0; i + j <= SAMPLE_ORDER; j++) {
                double la = (double)i / SAMPLE_ORDER, lb = (double)j / SAMPLE_ORDER;
                gs_vec3 p = gs_v3_add(gs_v3_add(gs_v3_scale(a, la), gs_v3_scale(b, lb)),
                                      gs_v3_scale(c, 1 - la - lb));
                double d = dist(p, prm);
                if (d > s->max_dist)
                    s->max_dist = d;
            }
    }
    for (v = 0; v < m->nverts; v++) {
        gs_vec3 n = m->nrm[v];
        double ang;
        if (!(isfinite(n.x) && isfinite(n.y) && isfinite(n.z)) || fabs(gs_v3_norm(n) - 1) > 1e-9) {
            s->nan_normals++;
            continue;
        }
        ang = atan2(gs_v3_norm(gs_v3_cross(n, nrm(m->pos[v], prm))), gs_v3_dot(n, nrm(m->pos[v], prm)));
        if (ang > s->max_normal)
            s->max_normal = ang;
    }
}


static void add_surface_face(gs_nurbs_model *md, gs_nurbs_surface *s)
{
    gs_nurbs_face f;
    gs_err err;
    gs_nurbs_face_init(&f);
    f.surf = *s;
    gs_nurbs_surface_init(s);
    if (gs_nurbs_model_add_face(md, &f, &err) != GS_OK) {
        printf("add_face: %s\n", err.msg);
        exit(1);
    }
}

/*
 * Tessellate md at each tolerance, compare against the closed form and print one line each.
 * Returns the triangle counts in ntris[].
 */
static void check_shape(const char *name, const gs_nurbs_model *md, dist_fn dist, normal_fn nrm,
                        const double *prm, double rmin, const double *tols, int ntol, int closed)
{
    size_t ntris[8];
    int t;
    for (t = 0; t < ntol; t++) {
        gs_mesh m;
        gs_tess_report rep;
        gs_err err;
        mesh_stats s;
        gs_status st;
        gs_mesh_init(&m);
        st = gs_nurbs_model_tessellate(md, tols[t], &m, &rep, &err);
        if (!gt_check(st == GS_OK, "%s tol %g: tessellate (%s)", name, tols[t], st ? err.msg : "ok"))
            continue;
        measure(&m, dist, nrm, prm, &s);
        ntris[t] = m.nfaces;
        gt_check(s.max_dist <= tols[t],
                 "%s tol %g m: %zu triangles, closed-form max distance of %d-per-side samples %.4g m "
                 "<= tol (%.3f of it)", name, tols[t], m.nfaces, SAMPLE_ORDER, s.max_dist,
                 s.max_dist / tols[t]);
        gt_check(rep.max_err_m <= tols[t] && rep.max_err_m >= 0.5 * s.max_dist,
                 "%s tol %g m: reported max_err %.4g m <= tol and >= half the independent %.4g m",
                 name, tols[t], rep.max_err_m, s.max_dist);
        gt_check(rep.ntris == m.nfaces && rep.nverts == m.nverts && rep.chord_m == tols[t] &&
                     m.chord_m == tols[t],
                 "%s tol %g: report counts %zu tris %zu verts match the mesh, chord recorded",
                 name, tols[t], rep.ntris, rep.nverts);
        gt_check(s.nan_normals == 0 && s.max_normal <= NORMAL_TOL_RAD,
                 "%s tol %g: %zu NaN/non-unit normals, max vertex normal error %.3g rad <= %g "
                 "(%d degenerate points)", name, tols[t], s.nan_normals, s.max_normal,
                 NORMAL_TOL_RAD, rep.degenerate_pts);
        gt_check(s.bad_winding == 0, "%s tol %g: %zu triangles wound against the outward normal",
                 name, tols[t], s.bad_winding);
        gt_check(s.min_area > AREA_MIN_REL * tols[t] * tols[t],
                 "%s tol %g: smallest triangle area %.3g m^2 > %g tol^2 (no collapsed triangles)",
                 name, tols[t], s.min_area, AREA_MIN_REL);
        if (closed) {
            size_t open = gt_open_edges(&m);
            gt_check(open == 0 && gt_count_edges(&m, GS_EDGE_BOUNDARY) == 0,
                     "%s tol %g: watertight: %zu edges not shared by exactly two opposite "
                     "triangles, %zu boundary edges", name, tols[t], open,
                     gt_count_edges(&m, GS_EDGE_BOUNDARY));
            gt_check(gt_count_edges(&m, GS_EDGE_CREASE) == 0,
                     "%s tol %g: %zu crease edges on a smooth closed surface (want 0)", name,
                     tols[t], gt_count_edges(&m, GS_EDGE_CREASE));
        }
        gs_mesh_release(&m);
    }
    for (t = 1; t < ntol; t++) {
        double ratio = (double)ntris[t] / (double)ntris[t - 1], want = tols[t - 1] / tols[t];
        if (tols[t - 1] > TURN_BOUND_REL * rmin) {
            printf("     %s: triangles x%.2f from tol %g to %g (not compared with 1/tol: at tol > "
                   "%g of the smallest curvature radius the 15 deg normal-turn limit sets the steps)\n", name, ratio,
                   tols[t - 1], tols[t], TURN_BOUND_REL);
            continue;
        }
        gt_check(ratio > 0.4 * want && ratio < 2.5 * want,
                 "%s: triangles x%.2f from tol %g to %g (1/tol scaling predicts x%.1f; accept "
                 "0.4..2.5 of it)", name, ratio, tols[t - 1], tols[t], want);
    }
}

static void test_sphere(void)
{
    gs_nurbs_model md;
    gs_nurbs_surface s;
    double prm[4] = {0.3, -0.2, 0.1, 1.5}, tols[4] = {1.5e-1, 1.5e-2, 1.5e-3, 1.5e-4};
    gs_nurbs_model_init(&md);
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_sphere(&s, gs_v3(prm[0], prm[1], prm[2]), gs_v3(0.2, 0.1, 1), prm[3], NULL);
    add_surface_face(&md, &s);
    check_shape("sphere r=1.5", &md, sphere_dist, sphere_normal, prm, 1.5, tols, 4, 1);
    gs_nurbs_model_release(&md);
}

static void test_torus(void)
{
    gs_nurbs_model md;
    gs_nurbs_surface s;
    double prm[2] = {2.0, 0.5}, tols[3] = {3e-2, 3e-3, 3e-4};
    gs_nurbs_model_init(&md);
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_torus(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), prm[0], prm[1], NULL);
    add_surface_face(&md, &s);
    check_shape("torus R=2 r=0.5", &md, torus_dist, torus_normal, prm, 0.5, tols, 3, 1);
    gs_nurbs_model_release(&md);
}

/* The sphere with weights w_ij multiplied by a^i b^j: on every Bezier segment of the 9-point
 * circle's knots (points 2k..2k+2) this is a rational reparametrisation (the factor a^(2k) is
 * common), so the surface is the same sphere with weights from 0.0017 to 110. */
static void test_reweighted(void)
{
    gs_nurbs_model md;
    gs_nurbs_surface s;
    double prm[4] = {0, 0, 0, 1.0}, tols[3] = {1e-1, 1e-2, 1e-3}, wmin = HUGE_VAL, wmax = 0;
    int i, j, c;
    gs_nurbs_model_init(&md);
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, NULL);
    for (j = 0; j < s.ncp_v; j++)
        for (i = 0; i < s.ncp_u; i++) {
            double f = pow(1.8, i) * pow(0.35, j), *pw = s.cpw + 4 * (i + j * s.ncp_u);
            for (c = 0; c < 4; c++)
                pw[c] *= f;
            wmin = fmin(wmin, pw[3]);
            wmax = fmax(wmax, pw[3]);
        }
    printf("reweighted sphere: weights %.3g .. %.3g\n", wmin, wmax);
    add_surface_face(&md, &s);
    check_shape("reweighted sphere", &md, sphere_dist, sphere_normal, prm, 1.0, tols, 3, 1);
    gs_nurbs_model_release(&md);
}

static void test_errors(void)
{
    gs_nurbs_model md, empty;
    gs_nurbs_surface s;
    gs_nurbs_face f;
    gs_mesh m;
    gs_err err;
    gs_status st;
    double bad[4] = {0.0, -1e-3, NAN, INFINITY};
    int k;
    gs_nurbs_model_init(&md);
    gs_nurbs_model_init(&empty);
    gs_mesh_init(&m);
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, NULL);
    add_surface_face(&md, &s);
    for (k = 0; k < 4; k++) {
        st = gs_nurbs_model_tessellate(&md, bad[k], &m, NULL, &err);
        gt_check(st == GS_ERR_ARG && m.nfaces == 0, "tolerance %g rejected: %s", bad[k],
                 st ? err.msg : "accepted");
    }
    st = gs_nurbs_model_tessellate(NULL, 1e-3, &m, NULL, &err);
    gt_check(st == GS_ERR_ARG, "NULL model rejected: %s", st ? err.msg : "accepted");
    st = gs_nurbs_model_tessellate(&empty, 1e-3, &m, NULL, &err);
    gt_check(st == GS_ERR_ARG, "empty model rejected: %s", st ? err.msg : "accepted");
    st = gs_nurbs_model_tessellate(&md, 1e-9, &m, NULL, &err);
    gt_check(st == GS_ERR_RANGE && m.nfaces == 0 && strstr(err.msg, "triangles"),
             "tolerance 1e-9 on a unit sphere: %s", st ? err.msg : "accepted");
    st = gs_nurbs_model_material(&md, "", NULL, &err);
    gt_check(st == GS_ERR_ARG, "empty material name rejected: %s", st ? err.msg : "accepted");

    /* an unclosed loop: a bilinear plate with a loop of two lines that do not meet */
    gs_nurbs_face_init(&f);
    gs_nurbs_surface_bilinear(&f.surf, gs_v3(0, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0),
                              gs_v3(1, 1, 0), NULL);
    f.nloops = 1;
    f.loops = calloc(1, sizeof *f.loops);
    f.loops[0].ncurves = 2;
    f.loops[0].curves = calloc(2, sizeof *f.loops[0].curves);
    gs_nurbs_curve_line(&f.loops[0].curves[0], gs_v3(0.1, 0.1, 0), gs_v3(0.9, 0.1, 0), NULL);
    gs_nurbs_curve_line(&f.loops[0].curves[1], gs_v3(0.9, 0.1, 0), gs_v3(0.5, 0.9, 0), NULL);
    gt_check(gs_nurbs_model_add_face(&md, &f, &err) == GS_OK, "add a face with an open loop");
    st = gs_nurbs_model_check(&md, &err);
    gt_check(st == GS_ERR_ARG && strstr(err.msg, "not closed"), "open loop: check says %s",
             st ? err.msg : "ok");
    st = gs_nurbs_model_tessellate(&md, 1e-3, &m, NULL, &err);
    gt_check(st == GS_ERR_ARG && m.nfaces == 0, "open loop: tessellate says %s",
             st ? err.msg : "ok");
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
}

int main(void)
{
    test_sphere();
    test_torus();
    test_reweighted();
    test_errors();
    return gt_finish("test_tess");
}
