/*
 * Built-in targets as exact NURBS (repr=nurbs, src/geom/targets_nurbs.c).
 *
 * 1. Geometry: every face of every NURBS target sampled on a grid of each knot span; each
 *    point must lie on one of the analytic target's surfaces (implicit equations and extents
 *    written here from REFERENCES sections 3 and 4, not from src/geom) to 1e-12 of the target's
 *    size, with unit(S_u x S_v) equal to that surface's analytic outward normal to 1e-9;
 *    degenerate points (gs_nurbs_surface_normal GS_ERR_RANGE) only at the expected poles, tips
 *    and corners.  Area (and, for closed bodies, volume by the divergence theorem, which also
 *    checks the orientation) by Gauss-Legendre quadrature over the knot spans against closed
 *    forms (the ellipsoid's area against an independent quadrature of its polar
 *    parametrisation).
 * 2. Specs: repr=mesh|nurbs accepted for the eight targets, almond:repr=nurbs and repr=bogus
 *    rejected with a one-line message; the CLI exits 2 on them.
 * 3. RCS: for each target, the analytic mesh (repr=mesh) and the tessellated NURBS model
 *    (repr=nurbs) at the same chord (lambda/300) and the same view request (16 pixels per
 *    wavelength), the default chain (sinc quadrature, silhouette term, model edges), over a cut
 *    of aspects, VV and HH.  Criterion: |dB(nurbs) - dB(mesh)| <= 0.05 dB at every aspect and
 *    polarisation where the analytic value is within 20 dB of the cut's peak (both
 *    polarisations); the others are printed, not judged.
 */
#include "grecosim/run.h"
#include "grecosim/greco.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#define PI 3.14159265358979323846
#define C0 299792458.0
#define POS_TOL 1e-12 /* distance to the analytic surface, relative to the target's size */
#define NRM_TOL 1e-9  /* |n_nurbs - n_analytic| */
#define INT_TOL 1e-10 /* area and volume, relative */
#define SAMPLES 9     /* samples per knot span and direction, ends included */
#define GL_N 20       /* Gauss-Legendre points per knot span */
#define RCS_TOL_DB 0.05
#define RCS_RANGE_DB 20.0
#define RCS_PPW 16.0

/* ------------------------------------------------------------ analytic surfaces */

typedef enum { AS_ELLIPSOID, AS_CYL_SIDE, AS_OGIVE, AS_PLANE } as_kind;
typedef enum { EX_NONE, EX_RECT, EX_DISC, EX_TRIANGLE } ex_kind;

/* One analytic surface of a target.  Ellipsoid: p = semi-axes a, b, c.  Cylinder side: p[0] = r,
 * |z| <= p[1].  Ogive: p[0] = L, p[1] = r (tips at x = +-L/2).  Plane: coordinate axis k = p[0]
 * equal to p[1], outward normal along sign p[2]; the other two coordinates (i, j) = the next
 * two axes in cyclic order, limited by the extent: EX_RECT lo/hi = p[3..6] (i lo, i hi, j lo,
 * j hi); EX_DISC radius p[3]; EX_TRIANGLE i, j >= 0, i + j <= p[3]. */
typedef struct asurf {
    as_kind kind;
    ex_kind ext;
    double p[7];
} asurf;

#define MAX_ASURF 3
#define MAX_SING 3
typedef struct acase {
    const char *spec;
    double size; /* largest dimension, m */
    int nfaces;  /* NURBS faces expected */
    int nsurf;
    asurf s[MAX_ASURF];
    int nsing; /* points where a degenerate normal is allowed */
    gs_vec3 sing[MAX_SING];
    double area, volume; /* reference; volume < 0: open, not checked */
} acase;

static double ogive_R(double L, double r)
{
    return (0.25 * L * L + r * r) / (2 * r);
}

/* Signed residual (distance-like, m) of p from surface s, its extent violation (m, 0 inside) and
 * its analytic outward normal. */
static void asurf_eval(const asurf *s, gs_vec3 p, double *res, double *out, gs_vec3 *n)
{
    double c[3] = {p.x, p.y, p.z};
    *out = 0;
    *res = INFINITY;
    *n = gs_v3(0, 0, 0);
    switch (s->kind) {
    case AS_ELLIPSOID: {
        double a = s->p[0], b = s->p[1], cc = s->p[2], m = a < b ? (a < cc ? a : cc) : (b < cc ? b : cc);
        double q = sqrt(p.x * p.x / (a * a) + p.y * p.y / (b * b) + p.z * p.z / (cc * cc));
        *res = (q - 1) * m;
        *n = gs_v3_unit(gs_v3(p.x / (a * a), p.y / (b * b), p.z / (cc * cc)));
        return;
    }
    case AS_CYL_SIDE: {
        double rho = hypot(p.x, p.y);
        *res = rho - s->p[0];
        *out = fabs(p.z) > s->p[1] ? fabs(p.z) - s->p[1] : 0;
        *n = gs_v3(p.x / rho, p.y / rho, 0);
        return;
    }
    case AS_OGIVE: {
        double L = s->p[0], r = s->p[1], R = ogive_R(L, r), rho = hypot(p.y, p.z);
        double q = R * R - p.x * p.x, rho_x = (q > 0 ? sqrt(q) : 0) - (R - r), drho = -p.x / sqrt(q);
        *res = rho - rho_x;
        *out = fabs(p.x) > 0.5 * L ? fabs(p.x) - 0.5 * L : 0;
        *n = rho > 0 ? gs_v3_unit(gs_v3(-drho, p.y / rho, p.z / rho)) : gs_v3(p.x > 0 ? 1 : -1, 0, 0);
        return;
    }
    case AS_PLANE: {
        int k = (int)s->p[0], i = (k + 1) % 3, j = (k + 2) % 3;
        double e = 0, nn[3] = {0, 0, 0};
        *res = c[k] - s->p[1];
        nn[k] = s->p[2];
        *n = gs_v3(nn[0], nn[1], nn[2]);
        if (s->ext == EX_RECT) {
            double lo[2] = {s->p[3], s->p[5]}, hi[2] = {s->p[4], s->p[6]}, x[2] = {c[i], c[j]};
            int d;
            for (d = 0; d < 2; d++) {
                if (x[d] < lo[d] && lo[d] - x[d] > e)
                    e = lo[d] - x[d];
                if (x[d] > hi[d] && x[d] - hi[d] > e)
                    e = x[d] - hi[d];
            }
        } else if (s->ext == EX_DISC) {
            double rr = hypot(c[i], c[j]);
            e = rr > s->p[3] ? rr - s->p[3] : 0;
        } else if (s->ext == EX_TRIANGLE) {
            if (-c[i] > e)
                e = -c[i];
            if (-c[j] > e)
                e = -c[j];
            if (c[i] + c[j] - s->p[3] > e)
                e = c[i] + c[j] - s->p[3];
        }
        *out = e;
        return;
    }
    }
}

/* Area of the ellipsoid (a, b, c) by quadrature of its polar parametrisation
 * X = (a sin t cos f, b sin t sin f, c cos t): trapezoid in f (periodic, spectrally accurate),
 * Gauss-Legendre panels in t. */
static void gl_nodes(int n, double *x, double *w);
static double ellipsoid_area_ref(double a, double b, double c)
{
    double x[GL_N], w[GL_N], sum = 0;
    int panels = 16, nf = 256, pi, g, k;
    gl_nodes(GL_N, x, w);
    for (pi = 0; pi < panels; pi++) {
        double t0 = PI * pi / panels, t1 = PI * (pi + 1) / panels;
        for (g = 0; g < GL_N; g++) {
            double t = 0.5 * (t0 + t1) + 0.5 * (t1 - t0) * x[g], st = sin(t), ct = cos(t), ring = 0;
            for (k = 0; k < nf; k++) {
                double f = 2 * PI * k / nf, cf = cos(f), sf = sin(f);
                ring += st * sqrt(b * b * c * c * st * st * cf * cf + a * a * c * c * st * st * sf * sf +
                                  a * a * b * b * ct * ct);
            }
            sum += 0.5 * (t1 - t0) * w[g] * ring * 2 * PI / nf;
        }
    }
    return sum;
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n from the Chebyshev guesses). */
static void gl_nodes(int n, double *x, double *w)
{
    int i, it, k;
    for (i = 0; i < n; i++) {
        double z = cos(PI * (i + 0.75) / (n + 0.5)), p0 = 1, p1 = 0, dp = 0;
        for (it = 0; it < 100; it++) {
            double dz;
            p0 = 1;
            p1 = 0;
            for (k = 1; k <= n; k++) {
                double p2 = p1;
                p1 = p0;
                p0 = ((2 * k - 1) * z * p1 - (k - 1) * p2) / k;
            }
            dp = n * (z * p0 - p1) / (z * z - 1);
            dz = p0 / dp;
            z -= dz;
            if (fabs(dz) < 1e-16)
                break;
        }
        x[i] = z;
        w[i] = 2 / ((1 - z * z) * dp * dp);
    }
}

/* Distinct knots of the domain [knots[p], knots[ncp]]; returns their count. */
static int span_breaks(const double *knots, int p, int ncp, double *out, int cap)
{
    int n = 0, i;
    for (i = p; i <= ncp && n < cap; i++)
        if (n == 0 || knots[i] > out[n - 1])
            out[n++] = knots[i];
    return n;
}

/* ------------------------------------------------------------------ geometry */

static void check_geometry(const acase *tc)
{
    gs_nurbs_model md;
    gs_err err;
    double area = 0, vol = 0, worst_res = 0, worst_nrm = 0, worst_out = 0, xg[GL_N], wg[GL_N];
    int f, degenerate = 0, bad_degenerate = 0, unmatched = 0, samples = 0, used[MAX_ASURF] = {0}, once = 1;
    gs_nurbs_model_init(&md);
    gl_nodes(GL_N, xg, wg);
    if (gs_target_build_nurbs(tc->spec, &md, &err)) {
        gt_check(0, "nurbs %s: built (%s)", tc->spec, err.msg);
        return;
    }
    gt_check(md.nfaces == tc->nfaces, "nurbs %s: %d faces (want %d)", tc->spec, md.nfaces, tc->nfaces);
    gt_check(gs_nurbs_model_check(&md, &err) == GS_OK, "nurbs %s: model check %s", tc->spec,
             gs_nurbs_model_check(&md, &err) == GS_OK ? "ok" : err.msg);
    for (f = 0; f < md.nfaces; f++) {
        const gs_nurbs_face *fc = &md.faces[f];
        const gs_nurbs_surface *s = &fc->surf;
        double bu[32], bv[32];
        int nbu = span_breaks(s->knots_u, s->degree_u, s->ncp_u, bu, 32);
        int nbv = span_breaks(s->knots_v, s->degree_v, s->ncp_v, bv, 32), iu, iv, a, b, k, mine = 0;
        double best_mid = INFINITY;
        /* the analytic surface this face is on: the one nearest its parameter mid-point */
        for (k = 0; k < tc->nsurf; k++) {
            double res, out;
            gs_vec3 an;
            asurf_eval(&tc->s[k], gs_nurbs_surface_point(s, 0.5 * (bu[0] + bu[nbu - 1]), 0.5 * (bv[0] + bv[nbv - 1])),
                       &res, &out, &an);
            if (fabs(res) + out < best_mid) {
                best_mid = fabs(res) + out;
                mine = k;
            }
        }
        used[mine]++;
        gt_check(fc->nloops == 0 && fc->reversed == 0 && fc->material == 0,
                 "nurbs %s face %d: untrimmed, not reversed, material 0 (loops %d, reversed %d, material %d)", tc->spec,
                 f, fc->nloops, fc->reversed, fc->material);
        /* samples */
        for (iu = 0; iu + 1 < nbu; iu++)
            for (iv = 0; iv + 1 < nbv; iv++)
                for (a = 0; a < SAMPLES; a++)
                    for (b = 0; b < SAMPLES; b++) {
                        double u = bu[iu] + (bu[iu + 1] - bu[iu]) * a / (SAMPLES - 1);
                        double v = bv[iv] + (bv[iv + 1] - bv[iv]) * b / (SAMPLES - 1);
                        gs_vec3 p = gs_nurbs_surface_point(s, u, v), nn, best_n = gs_v3(0, 0, 0);
                        double best, best_res, best_out;
                        int st = gs_nurbs_surface_normal(s, u, v, &nn, NULL) != GS_OK;
                        asurf_eval(&tc->s[mine], p, &best_res, &best_out, &best_n);
                        best_res = fabs(best_res);
                        best = best_res + best_out;
                        samples++;
                        if (best_res > worst_res)
                            worst_res = best_res;
                        if (best_out > worst_out)
                            worst_out = best_out;
                        if (best > POS_TOL * tc->size)
                            unmatched++;
                        if (st) {
                            int ok = 0;
                            degenerate++;
                            for (k = 0; k < tc->nsing; k++)
                                if (gs_v3_norm(gs_v3_sub(p, tc->sing[k])) <= POS_TOL * tc->size)
                                    ok = 1;
                            bad_degenerate += !ok;
                        } else {
                            double e = gs_v3_norm(gs_v3_sub(nn, best_n));
                            if (e > worst_nrm)
                                worst_nrm = e;
                        }
                    }
        /* area and flux of p through the face (volume = flux / 3 over a closed body) */
        for (iu = 0; iu + 1 < nbu; iu++)
            for (iv = 0; iv + 1 < nbv; iv++)
                for (a = 0; a < GL_N; a++)
                    for (b = 0; b < GL_N; b++) {
                        double hu = 0.5 * (bu[iu + 1] - bu[iu]), hv = 0.5 * (bv[iv + 1] - bv[iv]);
                        double u = bu[iu] + hu * (1 + xg[a]), v = bv[iv] + hv * (1 + xg[b]);
                        gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM], cr;
                        gs_nurbs_surface_derivs(s, u, v, 1, skl, NULL);
                        cr = gs_v3_cross(skl[1][0], skl[0][1]);
                        area += hu * hv * wg[a] * wg[b] * gs_v3_norm(cr);
                        vol += hu * hv * wg[a] * wg[b] * gs_v3_dot(skl[0][0], cr) / 3.0;
                    }
    }
    for (f = 0; f < tc->nsurf; f++)
        once &= used[f] == 1;
    gt_check(once, "nurbs %s: each of the %d analytic surfaces carries exactly one face", tc->spec, tc->nsurf);
    gt_check(unmatched == 0,
             "nurbs %s: %d samples on the analytic surface: worst distance %.2e m, outside extent %.2e m "
             "(limit %.1e m), %d off",
             tc->spec, samples, worst_res, worst_out, POS_TOL * tc->size, unmatched);
    gt_check(worst_nrm <= NRM_TOL, "nurbs %s: normals vs analytic outward normals: worst |dn| %.2e (<= %.0e)", tc->spec,
             worst_nrm, NRM_TOL);
    gt_check(bad_degenerate == 0, "nurbs %s: %d degenerate samples, %d away from the poles/tips/corners", tc->spec,
             degenerate, bad_degenerate);
    gt_check(fabs(area - tc->area) <= INT_TOL * tc->area, "nurbs %s: area %.15g m^2 vs %.15g, rel err %.1e (<= %.0e)",
             tc->spec, area, tc->area, fabs(area - tc->area) / tc->area, INT_TOL);
    if (tc->volume > 0)
        gt_check(fabs(vol - tc->volume) <= INT_TOL * tc->volume,
                 "nurbs %s: volume (flux of p / 3, outward) %.15g m^3 vs %.15g, rel err %.1e (<= %.0e)", tc->spec, vol,
                 tc->volume, fabs(vol - tc->volume) / tc->volume, INT_TOL);
    gs_nurbs_model_release(&md);
}

static void geometry_tests(void)
{
    static acase cases[12];
    int n = 0, i;
    double L, r, R, h, a, b, c;
    memset(cases, 0, sizeof cases);

    /* sphere r = 0.7 */
    r = 0.7;
    cases[n] = (acase){"sphere:r=0.7",
                       1.4,
                       1,
                       1,
                       {{AS_ELLIPSOID, EX_NONE, {r, r, r}}},
                       2,
                       {{0, 0, r}, {0, 0, -r}},
                       4 * PI * r * r,
                       4.0 / 3.0 * PI * r * r * r};
    n++;
    /* sphere default r = 1 */
    cases[n] = (acase){"sphere",      2, 1, 1, {{AS_ELLIPSOID, EX_NONE, {1, 1, 1}}}, 2, {{0, 0, 1}, {0, 0, -1}}, 4 * PI,
                       4.0 / 3.0 * PI};
    n++;
    /* ellipsoid default 1, 0.5, 0.25 and 0.3, 0.9, 0.6 */
    a = 1, b = 0.5, c = 0.25;
    cases[n] = (acase){"ellipsoid",
                       2,
                       1,
                       1,
                       {{AS_ELLIPSOID, EX_NONE, {a, b, c}}},
                       2,
                       {{0, 0, c}, {0, 0, -c}},
                       ellipsoid_area_ref(a, b, c),
                       4.0 / 3.0 * PI * a * b * c};
    n++;
    a = 0.3, b = 0.9, c = 0.6;
    cases[n] = (acase){"ellipsoid:a=0.3,b=0.9,c=0.6",
                       1.8,
                       1,
                       1,
                       {{AS_ELLIPSOID, EX_NONE, {a, b, c}}},
                       2,
                       {{0, 0, c}, {0, 0, -c}},
                       ellipsoid_area_ref(a, b, c),
                       4.0 / 3.0 * PI * a * b * c};
    n++;
    /* cylinder r = 0.3, l = 1.2: side and caps at z = +-0.6 */
    r = 0.3, h = 0.6;
    cases[n] = (acase){
        "cylinder:r=0.3,l=1.2",
        1.2,
        3,
        3,
        {{AS_CYL_SIDE, EX_NONE, {r, h}}, {AS_PLANE, EX_DISC, {2, h, 1, r}}, {AS_PLANE, EX_DISC, {2, -h, -1, r}}},
        2,
        {{0, 0, h}, {0, 0, -h}},
        2 * PI * r * 2 * h + 2 * PI * r * r,
        PI * r * r * 2 * h};
    n++;
    /* plate a = 1.2 (x), b = 0.4 (y) */
    cases[n] = (acase){"plate:a=1.2,b=0.4", 1.2,       1, 1, {{AS_PLANE, EX_RECT, {2, 0, 1, -0.6, 0.6, -0.2, 0.2}}}, 0,
                       {{0, 0, 0}},         1.2 * 0.4, -1};
    n++;
    /* disc r = 0.35 */
    r = 0.35;
    cases[n] = (acase){"disc:r=0.35", 0.7, 1, 1, {{AS_PLANE, EX_DISC, {2, 0, 1, r}}}, 1, {{0, 0, 0}}, PI * r * r, -1};
    n++;
    /* dihedral a = 0.8 (edge on z), b = 0.5: y = 0 (x in [0, b], z in [-a/2, a/2]) normal +y, x = 0 normal +x.
     * plane y (k = 1): i = z, j = x; plane x (k = 0): i = y, j = z */
    a = 0.8, b = 0.5;
    cases[n] =
        (acase){"dihedral:a=0.8,b=0.5",
                0.8,
                2,
                2,
                {{AS_PLANE, EX_RECT, {1, 0, 1, -0.4, 0.4, 0, b}}, {AS_PLANE, EX_RECT, {0, 0, 1, 0, b, -0.4, 0.4}}},
                0,
                {{0, 0, 0}},
                2 * a * b,
                -1};
    n++;
    /* trihedral a = 0.9: triangular (legs a) and square faces; planes z (i = x, j = y), x (i = y, j = z),
     * y (i = z, j = x), normals into the octant */
    a = 0.9;
    cases[n] = (acase){"trihedral:a=0.9",
                       0.9,
                       3,
                       3,
                       {{AS_PLANE, EX_TRIANGLE, {2, 0, 1, a}},
                        {AS_PLANE, EX_TRIANGLE, {0, 0, 1, a}},
                        {AS_PLANE, EX_TRIANGLE, {1, 0, 1, a}}},
                       1,
                       {{0, 0, 0}},
                       1.5 * a * a,
                       -1};
    n++;
    cases[n] = (acase){"trihedral:a=0.9,shape=square",
                       0.9,
                       3,
                       3,
                       {{AS_PLANE, EX_RECT, {2, 0, 1, 0, a, 0, a}},
                        {AS_PLANE, EX_RECT, {0, 0, 1, 0, a, 0, a}},
                        {AS_PLANE, EX_RECT, {1, 0, 1, 0, a, 0, a}}},
                       0,
                       {{0, 0, 0}},
                       3 * a * a,
                       -1};
    n++;
    /* ogive: the EMCC default (10 in by 1 in) and a fat one (R close to L/2) */
    for (i = 0; i < 2; i++) {
        double hh, area, vol;
        L = i == 0 ? 0.254 : 1.0;
        r = i == 0 ? 0.0254 : 0.45;
        R = ogive_R(L, r);
        hh = 0.5 * L;
        area = 2 * PI * (R * L - 2 * R * (R - r) * asin(hh / R));
        vol = PI * ((2 * R * R * hh - 2 * hh * hh * hh / 3) - 2 * (R - r) * (hh * (R - r) + R * R * asin(hh / R)) +
                    (R - r) * (R - r) * L);
        cases[n] = (acase){i == 0 ? "ogive" : "ogive:length=1,radius=0.45",
                           L,
                           1,
                           1,
                           {{AS_OGIVE, EX_NONE, {L, r}}},
                           2,
                           {{-hh, 0, 0}, {hh, 0, 0}},
                           area,
                           vol};
        n++;
    }
    for (i = 0; i < n; i++)
        check_geometry(&cases[i]);
}

/* ---------------------------------------------------------------------- specs */

#define BUILD_LIMIT_S 10 /* a spec build (chord 1 cm) that takes longer has hung */

/* Build spec at chord_m in a child process (so that a build that hangs cannot stop the test):
 * 0 built (the child prints the triangle count), 1 failed (it prints why), 2 not finished within
 * BUILD_LIMIT_S (killed). */
static int build_limited(const char *spec, double chord_m)
{
    pid_t pid;
    int status = 0;
    double waited = 0;
    fflush(stdout);
    pid = fork();
    if (pid == 0) {
        gs_mesh m;
        gs_err e;
        gs_status st;
        gs_mesh_init(&m);
        st = gs_target_build(spec, chord_m, &m, &e);
        if (st == GS_OK && m.nfaces > 0 && m.chord_m == chord_m)
            printf("     %s: %zu triangles, chord %g m\n", spec, m.nfaces, m.chord_m);
        else
            printf("     %s: %s\n", spec, st ? e.msg : "empty mesh or chord not recorded");
        fflush(stdout);
        _exit(st == GS_OK && m.nfaces > 0 && m.chord_m == chord_m ? 0 : 1);
    }
    if (pid < 0)
        return 1;
    while (waitpid(pid, &status, WNOHANG) == 0) {
        if (waited >= BUILD_LIMIT_S) {
            kill(pid, SIGKILL);
            waitpid(pid, &status, 0);
            return 2;
        }
        struct timespec ts = {0, 20000000};
        nanosleep(&ts, NULL);
        waited += 0.02;
    }
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}

static void spec_tests(void)
{
    static const char *const good[] = {"sphere:repr=nurbs",    "plate:repr=nurbs",     "disc:r=0.2,repr=nurbs",
                                       "cylinder:repr=nurbs",  "ellipsoid:repr=nurbs", "dihedral:repr=nurbs",
                                       "trihedral:repr=nurbs", "ogive:repr=nurbs",     "sphere:repr=mesh",
                                       "almond:repr=mesh"};
    static const struct {
        const char *spec, *want;
    } bad[] = {{"almond:repr=nurbs", "target 'almond:repr=nurbs': almond has no NURBS form"},
               {"sphere:repr=bogus", "target 'sphere:repr=bogus': repr must be one of mesh|nurbs, got 'bogus'"},
               {"sphere:repr=nurbs,repr=mesh", "duplicate key 'repr'"},
               {"ogive:radius=0.2,repr=nurbs", "radius must be less than length/2"}};
    size_t i;
    char out[4096];
    int rc;
    for (i = 0; i < sizeof good / sizeof *good; i++) {
        int r = build_limited(good[i], 0.01);
        gt_check(r == 0, "spec %s builds at chord 0.01 m%s", good[i],
                 r == 2 ? ": did not finish within 10 s (killed)"
                 : r    ? ": failed"
                        : "");
    }
    for (i = 0; i < sizeof bad / sizeof *bad; i++) {
        gs_mesh m;
        gs_nurbs_model md;
        gs_err e;
        gs_status st;
        gs_mesh_init(&m);
        st = gs_target_build(bad[i].spec, 0.01, &m, &e);
        gt_check(st == GS_ERR_ARG && strstr(e.msg, bad[i].want) && !strchr(e.msg, '\n'),
                 "spec %s rejected: \"%s\" (want \"%s\")", bad[i].spec, st ? e.msg : "(built)", bad[i].want);
        gs_mesh_release(&m);
        gs_nurbs_model_init(&md);
        st = gs_target_build_nurbs(bad[i].spec, &md, &e);
        gt_check(st == GS_ERR_ARG && md.nfaces == 0, "gs_target_build_nurbs %s rejected: \"%s\"", bad[i].spec,
                 st ? e.msg : "(built)");
        gs_nurbs_model_release(&md);
    }
    {
        gs_nurbs_model md;
        gs_err e;
        gs_status st;
        gs_nurbs_model_init(&md);
        st = gs_target_build_nurbs("almond", &md, &e);
        gt_check(st == GS_ERR_ARG &&
                     strstr(e.msg, "sphere, plate, disc, cylinder, ellipsoid, dihedral, trihedral, ogive"),
                 "gs_target_build_nurbs almond (no repr key) rejected, listing the NURBS targets: \"%s\"",
                 st ? e.msg : "(built)");
        gs_nurbs_model_release(&md);
    }
    /* the CLI */
    {
        char cmd[512];
        snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=1,repr=nurbs --freq 3e9 --theta 90 --phi 0 2>&1",
                 gt_build_path("grecosim"));
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 0, "grecosim rcs --target sphere:r=1,repr=nurbs: exit %d, output: %.200s", rc, out);
        snprintf(cmd, sizeof cmd, "%s rcs --target almond:repr=nurbs --freq 3e9 --theta 90 --phi 0 2>&1",
                 gt_build_path("grecosim"));
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strchr(out, '\n') == out + strlen(out) - 1 && strstr(out, "no NURBS form"),
                 "grecosim rcs --target almond:repr=nurbs: exit %d (want 2), one line: %s", rc, out);
        snprintf(cmd, sizeof cmd, "%s rcs --target sphere:repr=bogus --freq 3e9 --theta 90 --phi 0 2>&1",
                 gt_build_path("grecosim"));
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strchr(out, '\n') == out + strlen(out) - 1 && strstr(out, "repr must be one of"),
                 "grecosim rcs --target sphere:repr=bogus: exit %d (want 2), one line: %s", rc, out);
    }
}

/* ------------------------------------------------------------------------ RCS */

typedef struct rcase {
    const char *spec; /* analytic spec; ",repr=nurbs" is appended for the NURBS one */
    double freq_hz;
    const char *theta, *phi; /* sweeps START:STOP:STEP, degrees */
    int info;                /* 1: printed for the record, not judged (see the ogive below) */
} rcase;

/* |S|^2 (m^2) for VV and HH at every aspect of the sweep; returns the row count or 0. */
static size_t rcs_cut(const gs_mesh *m, const gs_machine *mach, const rcase *rc, double *vv, double *hh, size_t cap)
{
    return gt_rcs_po(m, mach, rc->freq_hz, rc->theta, rc->phi, vv, hh, cap);
}

static double db(double x)
{
    return 10 * log10(x > 1e-300 ? x : 1e-300);
}

static void rcs_tests(void)
{
    /* each line one cut (its own peak): specular flashes, edge-on and edge-dominated aspects */
    static const rcase cases[] = {
        {"sphere:r=0.5", 3e9, "0:90:30", "0:60:60", 0},
        {"ellipsoid:a=0.6,b=0.3,c=0.15", 3e9, "0:90:15", "0:90:45", 0},
        {"cylinder:r=0.25,l=0.6", 4e9, "0:30:5", "0", 0},        /* end cap flash, rim */
        {"cylinder:r=0.25,l=0.6", 4e9, "60:90:5", "0:45:45", 0}, /* broadside, rims at the ends */
        {"plate:a=0.5,b=0.3", 4e9, "0:40:4", "0:45:45", 0},
        {"disc:r=0.25", 4e9, "0:40:4", "0", 0},
        {"dihedral:a=0.5,b=0.4", 4e9, "90", "-10:100:10", 0},
        {"dihedral:a=0.5,b=0.4", 4e9, "30:150:30", "45", 0},
        {"trihedral:a=0.4", 4e9, "30:80:10", "45", 0},
        {"trihedral:a=0.4", 4e9, "0:90:15", "0:90:90", 0}, /* face-on flashes of the faces */
        {"trihedral:a=0.4,shape=square", 4e9, "30:80:10", "20:45:25", 0},
        {"trihedral:a=0.4,shape=square", 4e9, "0:90:15", "0:90:90", 0},
        /* The ogive is judged at 30 GHz (k r = 16 at its widest).  At 10 GHz (k r = 5.3) the
         * silhouette term, an asymptotic form for k R >> 1, is summed over a contour whose
         * radius R falls to zero at the tips, where dl / R diverges logarithmically: its value
         * then depends on how far toward the tips each mesh resolves the contour, and the two
         * representations differ by up to 0.23 dB (both are 0.3-0.5 dB from exact PO there;
         * docs/validation.md).  Those cuts are printed, not judged. */
        {"ogive", 30e9, "90", "0:180:15", 0},
        {"ogive", 30e9, "0:90:15", "90", 0},
        {"ogive", 10e9, "90", "0:180:15", 1},
        {"ogive", 10e9, "0:90:15", "90", 1},
    };
    enum { CAP = 256 };
    gs_machine mach;
    size_t c;
    double worst_all = 0;
    gs_machine_default(&mach);
    for (c = 0; c < sizeof cases / sizeof *cases; c++) {
        const rcase *rc = &cases[c];
        char nspec[160];
        double chord = C0 / rc->freq_hz * GS_DEFAULT_CHORD_WAVELENGTHS;
        double vv0[CAP], hh0[CAP], vv1[CAP], hh1[CAP], peak = 0, worst = 0;
        gs_mesh m0, m1;
        gs_err e;
        size_t n0, n1, i;
        int judged = 0, failed = 0;
        snprintf(nspec, sizeof nspec, "%s%srepr=nurbs", rc->spec, strchr(rc->spec, ':') ? "," : ":");
        gs_mesh_init(&m0);
        gs_mesh_init(&m1);
        if (gs_target_build(rc->spec, chord, &m0, &e) || gs_target_build(nspec, chord, &m1, &e)) {
            gt_check(0, "rcs %s: build (%s)", rc->spec, e.msg);
            gs_mesh_release(&m0);
            gs_mesh_release(&m1);
            continue;
        }
        n0 = rcs_cut(&m0, &mach, rc, vv0, hh0, CAP);
        n1 = rcs_cut(&m1, &mach, rc, vv1, hh1, CAP);
        if (!gt_check(n0 > 0 && n0 == n1, "rcs %s: %zu and %zu aspects", rc->spec, n0, n1))
            goto next;
        for (i = 0; i < n0; i++) {
            if (vv0[i] > peak)
                peak = vv0[i];
            if (hh0[i] > peak)
                peak = hh0[i];
        }
        printf("rcs %s at %g GHz, chord %.3g mm: mesh %zu triangles %zu edges, nurbs %zu triangles %zu edges, "
               "peak %.3f dBsm\n",
               rc->spec, rc->freq_hz / 1e9, chord * 1e3, m0.nfaces, m0.nedges, m1.nfaces, m1.nedges, db(peak));
        {
            /* aspects in the order the rows come: theta-major, then phi */
            gs_sweep th, ph;
            gs_sweep_parse(rc->theta, "--theta", &th, &e);
            gs_sweep_parse(rc->phi, "--phi", &ph, &e);
            for (i = 0; i < n0; i++) {
                int pol;
                size_t it = i / ph.n, ip = i % ph.n;
                double thd = gs_sweep_value(&th, it), phd = gs_sweep_value(&ph, ip);
                for (pol = 0; pol < 2; pol++) {
                    double a = pol ? hh0[i] : vv0[i], b = pol ? hh1[i] : vv1[i], d = db(b) - db(a);
                    int judge = !rc->info && db(a) >= db(peak) - RCS_RANGE_DB;
                    printf("  th %6.1f ph %6.1f %s: mesh %9.4f dBsm nurbs %9.4f dBsm diff %+.4f dB%s\n", thd, phd,
                           pol ? "HH" : "VV", db(a), db(b), d,
                           judge ? (fabs(d) <= RCS_TOL_DB ? "" : "  <-- FAIL")
                           : rc->info ? "  (info, not judged)" : "  (below peak - 20 dB, not judged)");
                    if (judge) {
                        judged++;
                        if (fabs(d) > worst)
                            worst = fabs(d);
                        if (fabs(d) > RCS_TOL_DB)
                            failed++;
                    }
                }
            }
        }
        if (worst > worst_all)
            worst_all = worst;
        if (rc->info)
            printf("info rcs %s at %g GHz: printed for the record, not judged\n", rc->spec, rc->freq_hz / 1e9);
        else
            gt_check(failed == 0,
                 "rcs %s: %d aspect/polarisation pairs within %.0f dB of the peak, worst |diff| %.4f dB (<= %.2f)",
                 rc->spec, judged, RCS_RANGE_DB, worst, RCS_TOL_DB);
    next:
        gs_mesh_release(&m0);
        gs_mesh_release(&m1);
    }
    printf("worst nurbs-vs-mesh RCS difference (judged aspects): %.4f dB\n", worst_all);
}

/* Exact PO of the EMCC ogive broadside (radar along +y): sigma = 4 pi / lambda^2 |I|^2 with
 * I = int dx int_{-pi/2}^{pi/2} rho(x) cos(psi) exp(2 j k rho(x) cos(psi)) dpsi (the projected lit
 * area with its two-way phase), Gauss-Legendre panels in x and psi. */
static double ogive_broadside_po(double L, double r, double freq_hz)
{
    double x[GL_N], w[GL_N], R = ogive_R(L, r), k = 2 * PI * freq_hz / C0, lam = C0 / freq_hz;
    double complex acc = 0;
    int px, pp, a, b, panels = 24;
    gl_nodes(GL_N, x, w);
    for (px = 0; px < panels; px++)
        for (a = 0; a < GL_N; a++) {
            double x0 = -0.5 * L + L * px / panels, hx = 0.5 * L / panels, xx = x0 + hx * (1 + x[a]);
            double rho = sqrt(R * R - xx * xx) - (R - r);
            double complex in = 0;
            for (pp = 0; pp < panels; pp++)
                for (b = 0; b < GL_N; b++) {
                    double hp = 0.5 * PI / panels, psi = -0.5 * PI + PI * pp / panels + hp * (1 + x[b]);
                    in += hp * w[b] * rho * cos(psi) * cexp(2.0 * I * k * rho * cos(psi));
                }
            acc += hx * w[a] * in;
        }
    return 4 * PI / (lam * lam) * (creal(acc) * creal(acc) + cimag(acc) * cimag(acc));
}

/* For the record (printed, not judged): the ogive broadside against exact PO, with the default
 * chain and without the silhouette term, at two roll angles about its axis (the same physical
 * aspect: th 0 and 45 at ph 90). */
static void ogive_diagnosis(void)
{
    const double f = 10e9, chord = C0 / f * GS_DEFAULT_CHORD_WAVELENGTHS;
    const double ref = ogive_broadside_po(0.254, 0.0254, f);
    const char *spec[2] = {"ogive", "ogive:repr=nurbs"};
    gs_machine mach;
    int i, sil, t;
    gs_machine_default(&mach);
    printf("info ogive broadside exact PO (quadrature): %.4f dBsm\n", db(ref));
    for (i = 0; i < 2; i++) {
        gs_mesh m;
        gs_err e;
        gs_mesh_init(&m);
        if (gs_target_build(spec[i], chord, &m, &e)) {
            printf("info %s: %s\n", spec[i], e.msg);
            continue;
        }
        for (sil = 1; sil >= 0; sil--)
            for (t = 0; t < 2; t++) {
                gs_rcs_job job;
                gs_rcs_row *rows = NULL;
                size_t n = 0;
                gs_rcs_job_init(&job, NULL, NULL);
                job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
                job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
                job.threads = 1;
                job.mesh = &m;
                job.machine = &mach;
                job.theta_deg.start = job.theta_deg.stop = t ? 45 : 0;
                job.phi_deg.start = job.phi_deg.stop = 90;
                job.freq_hz.start = job.freq_hz.stop = f;
                job.theta_deg.n = job.phi_deg.n = job.freq_hz.n = 1;
                job.req.ppw = RCS_PPW;
                job.req.max_res = 4096;
                job.req.margin_px = 2;
                job.terms.po.quad = GS_QUAD_SINC;
                job.terms.silhouette.on = sil;
                job.terms.subpixel_edges.on = 1;
                if (gs_rcs_run(&job, &rows, &n, NULL, &e) == GS_OK && n == 1) {
                    double complex s = rows[0].S.s[GS_POL_VV];
                    double v = creal(s) * creal(s) + cimag(s) * cimag(s);
                    printf("info %-16s th %2d ph 90 silhouette %-3s: %.4f dBsm, %+.4f dB from exact PO\n", spec[i],
                           t ? 45 : 0, sil ? "on" : "off", db(v), db(v) - db(ref));
                }
                free(rows);
            }
        gs_mesh_release(&m);
    }
}

int main(int argc, char **argv)
{
    int only_geom = argc > 1 && strcmp(argv[1], "geometry") == 0;
    geometry_tests();
    if (!only_geom) {
        spec_tests();
        rcs_tests();
        ogive_diagnosis();
    }
    return gt_finish("test_nurbs_targets");
}
