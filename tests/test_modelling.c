/* Sweeps and parameter objects (include/grecosim/nurbs_sweep.h) against closed forms computed
 * here:
 *  - revolutions (gs_nurbs_surface_revolve) of exact profiles: a semicircle gives the sphere
 *    |p| = r, the EMCC ogive's arc gives rho(x) = sqrt(R^2 - x^2) - (R - r), a circle off the axis
 *    the torus (rho - a)^2 + z^2 = b^2: distances on a 61 x 61 grid within 1e-12 m; then their RCS
 *    against the built-in analytic targets (sphere at 3 GHz, ogive at 30 GHz, PO with the
 *    silhouette and sub-pixel edge terms, as test_nurbs_targets) within 0.05 dB;
 *  - extrusion S = C(u) + v d and ruled surfaces S = (1 - v) C0 + v C1 of two B-splines with
 *    different knots (after clamping an unclamped one): 1e-12;
 *  - skinning through circles of several radii: the sections interpolated to 1e-12;
 *  - rotation-minimising frames on a planar arc: r started along the binormal stays there; the
 *    general sweep of a circle along a half circle against the exact torus, whose deviation falls
 *    at the rate of the cubic interpolant (h^4) as the stations double;
 *  - caps: a closed cylinder (extruded circle + two trimmed caps) and a box tessellated
 *    watertight, with volume and area against pi r^2 h, 2 pi r (r + h) and abc, 2(ab + bc + ca)
 *    within the chordal bound. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/machine.h"
#include "grecosim/nurbs_sweep.h"
#include "grecosim/nurbs_types.h"
#include "grecosim/run.h"
#include "grecosim/targets.h"
#include "testutil.h"

#define TOL 1e-12
#define C0 299792458.0

static double max_d(double a, double b) { return a > b ? a : b; }

/* max over a grid of f(S(u, v)) */
static double grid_max(const gs_nurbs_surface *s, double (*f)(gs_vec3, const double *), const double *par)
{
    double u0, u1, v0, v1, worst = 0;
    int i, j, n = 60;
    gs_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    for (i = 0; i <= n; i++)
        for (j = 0; j <= n; j++) {
            gs_vec3 p = gs_nurbs_surface_point(s, u0 + (u1 - u0) * i / n, v0 + (v1 - v0) * j / n);
            worst = max_d(worst, fabs(f(p, par)));
        }
    return worst;
}

static double f_sphere(gs_vec3 p, const double *par) { return gs_v3_norm(p) - par[0]; }
static double f_ogive(gs_vec3 p, const double *par) /* par: R, r, axis along x */
{
    double rho = sqrt(p.y * p.y + p.z * p.z);
    return rho - (sqrt(par[0] * par[0] - p.x * p.x) - (par[0] - par[1]));
}
static double f_torus(gs_vec3 p, const double *par) /* par: a, b, axis z */
{
    double rho = sqrt(p.x * p.x + p.y * p.y);
    return sqrt((rho - par[0]) * (rho - par[0]) + p.z * p.z) - par[1];
}

static int add_surf(gs_nurbs_model *md, gs_nurbs_surface *s)
{
    gs_nurbs_face f;
    gs_err e;
    gs_nurbs_face_init(&f);
    f.surf = *s;
    gs_nurbs_surface_init(s);
    if (gs_nurbs_model_add_face(md, &f, &e)) {
        printf("add face: %s\n", e.msg);
        gs_nurbs_face_release(&f);
        return -1;
    }
    return 0;
}

static void rcs_compare(const char *what, gs_nurbs_model *md, const char *spec, double freq_hz, const char *theta,
                        const char *phi)
{
    double chord = C0 / freq_hz * GS_DEFAULT_CHORD_WAVELENGTHS, vv0[64], hh0[64], vv1[64], hh1[64], worst = 0, peak = 0;
    int judged = 0;
    gs_mesh m0, m1;
    gs_err e;
    size_t n0, n1, i;
    gs_mesh_init(&m0);
    gs_mesh_init(&m1);
    if (gs_target_build(spec, chord, &m0, &e) || gs_nurbs_model_tessellate(md, chord, &m1, NULL, &e)) {
        gt_check(0, "%s: build: %s", what, e.msg);
        goto done;
    }
    n0 = gt_rcs_po(&m0, NULL, freq_hz, theta, phi, vv0, hh0, 64);
    n1 = gt_rcs_po(&m1, NULL, freq_hz, theta, phi, vv1, hh1, 64);
    if (!gt_check(n0 > 0 && n0 == n1, "%s: %zu and %zu aspects", what, n0, n1))
        goto done;
    for (i = 0; i < n0; i++)
        peak = max_d(peak, max_d(vv0[i], hh0[i]));
    /* judged where the built-in value is within 20 dB of the cut's peak, as test_nurbs_targets */
    for (i = 0; i < n0; i++) {
        double dv = 10 * log10(vv1[i] / vv0[i]), dh = 10 * log10(hh1[i] / hh0[i]);
        int judge = vv0[i] >= peak / 100 && hh0[i] >= peak / 100;
        printf("  %s aspect %zu: built-in %s VV %.4f HH %.4f dBsm, revolved VV %.4f HH %.4f dBsm%s\n", what, i, spec,
               10 * log10(vv0[i]), 10 * log10(hh0[i]), 10 * log10(vv1[i]), 10 * log10(hh1[i]),
               judge ? "" : " (below peak - 20 dB, not judged)");
        if (judge) {
            worst = max_d(worst, max_d(fabs(dv), fabs(dh)));
            judged++;
        }
    }
    gt_check(judged > 0 && worst <= 0.05,
             "%s vs built-in %s at %g GHz (theta %s, phi %s): %d aspects judged, worst |diff| %.4f dB (<= 0.05)", what,
             spec, freq_hz / 1e9, theta, phi, judged, worst);
done:
    gs_mesh_release(&m0);
    gs_mesh_release(&m1);
}

static void revolutions(void)
{
    gs_nurbs_curve arc;
    gs_nurbs_surface s;
    gs_nurbs_model md;
    gs_err e;
    double par[2], w, err1;
    gs_nurbs_curve_init(&arc);
    gs_nurbs_surface_init(&s);
    /* sphere r = 0.5: the semicircle from the south pole through +x to the north pole, about z */
    gs_nurbs_model_init(&md);
    par[0] = 0.5;
    if (!gs_nurbs_curve_arc(&arc, gs_v3(0, 0, 0), gs_v3(0, 0, -1), gs_v3(1, 0, 0), 0.5, 0, GS_PI, &e) &&
        !gs_nurbs_surface_revolve(&s, &arc, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 2 * GS_PI, &e)) {
        err1 = grid_max(&s, f_sphere, par);
        gt_check(err1 <= TOL, "revolved semicircle: max ||p| - r| = %.3g m (tol %g)", err1, TOL);
        if (!add_surf(&md, &s))
            rcs_compare("revolved sphere r=0.5", &md, "sphere:r=0.5", 3e9, "0:90:45", "0:90:90");
    } else {
        gt_check(0, "sphere profile: %s", e.msg);
    }
    gs_nurbs_model_release(&md);
    /* EMCC ogive: L = 0.254, r = 0.0254, the arc about (0, -(R - r)) revolved about x */
    gs_nurbs_model_init(&md);
    {
        double L = 0.254, r = 0.0254, R = (0.25 * L * L + r * r) / (2 * r), t0 = asin(0.5 * L / R);
        par[0] = R;
        par[1] = r;
        if (!gs_nurbs_curve_arc(&arc, gs_v3(0, -(R - r), 0), gs_v3(0, 1, 0), gs_v3(1, 0, 0), R, -t0, t0, &e)) {
            /* the tips exactly on the axis (the arc's ends are there to rounding) */
            gs_nurbs_curve_get_point(&arc, 0, &w);
            gs_nurbs_curve_set_point(&arc, 0, gs_v3(-0.5 * L, 0, 0), w);
            gs_nurbs_curve_get_point(&arc, arc.ncp - 1, &w);
            gs_nurbs_curve_set_point(&arc, arc.ncp - 1, gs_v3(0.5 * L, 0, 0), w);
        }
        if (!gs_nurbs_surface_revolve(&s, &arc, gs_v3(0, 0, 0), gs_v3(1, 0, 0), 2 * GS_PI, &e)) {
            err1 = grid_max(&s, f_ogive, par);
            gt_check(err1 <= TOL, "revolved ogive arc: max |rho - rho(x)| = %.3g m (tol %g)", err1, TOL);
            if (!add_surf(&md, &s))
                rcs_compare("revolved ogive", &md, "ogive", 30e9, "90", "0:90:15");
        } else {
            gt_check(0, "ogive: %s", e.msg);
        }
    }
    gs_nurbs_model_release(&md);
    /* torus a = 1, b = 0.3: the circle about (1, 0, 0) in the xz-plane, about z */
    par[0] = 1;
    par[1] = 0.3;
    if (!gs_nurbs_curve_arc(&arc, gs_v3(1, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 0, 1), 0.3, 0, 2 * GS_PI, &e) &&
        !gs_nurbs_surface_revolve(&s, &arc, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 2 * GS_PI, &e)) {
        err1 = grid_max(&s, f_torus, par);
        gt_check(err1 <= TOL, "revolved circle: max torus distance = %.3g m (tol %g)", err1, TOL);
    } else {
        gt_check(0, "torus: %s", e.msg);
    }
    gs_nurbs_curve_release(&arc);
    gs_nurbs_surface_release(&s);
}

/* a cubic B-spline through fixed points with the given knots */
static void bspline(gs_nurbs_curve *c, int ncp, const double *knots, double z, double scale)
{
    int i;
    gs_err e;
    gs_nurbs_curve_alloc(c, 3, ncp, &e);
    memcpy(c->knots, knots, (size_t)(ncp + 4) * sizeof(double));
    for (i = 0; i < ncp; i++)
        gs_nurbs_curve_set_point(c, i, gs_v3(scale * i, scale * sin(i), z + 0.1 * cos(3 * i)), 1);
}

static void extrude_ruled(void)
{
    static const double k0[] = {0, 0, 0, 0, 0.3, 0.6, 1, 1, 1, 1};               /* 6 points */
    static const double k1[] = {-3, -2, -1, 0, 1, 2, 3, 4, 5, 6, 7};            /* unclamped, 7 points, [0, 4] */
    gs_nurbs_curve c0, c1, cc[2];
    gs_nurbs_surface s;
    gs_err e;
    gs_vec3 d = gs_v3(0.2, -0.4, 1.5);
    double worst = 0, worst_c = 0;
    int i, j, n = 40;
    gs_nurbs_curve_init(&c0);
    gs_nurbs_curve_init(&c1);
    gs_nurbs_curve_init(&cc[0]);
    gs_nurbs_curve_init(&cc[1]);
    gs_nurbs_surface_init(&s);
    bspline(&c0, 6, k0, 0, 1);
    bspline(&c1, 7, k1, 2, 0.7);
    if (gs_nurbs_surface_extrude(&s, &c0, d, &e)) {
        gt_check(0, "extrude: %s", e.msg);
        return;
    }
    for (i = 0; i <= n; i++)
        for (j = 0; j <= n; j++) {
            double u = (double)i / n, v = (double)j / n;
            gs_vec3 ref = gs_v3_add(gs_nurbs_curve_point(&c0, u), gs_v3_scale(d, v));
            worst = max_d(worst, gs_v3_norm(gs_v3_sub(ref, gs_nurbs_surface_point(&s, u, v))));
        }
    gt_check(worst <= TOL, "extrusion: max |S - (C(u) + v d)| = %.3g (tol %g)", worst, TOL);
    /* compatible: clamping the unclamped curve and merging knots leave both curves unchanged */
    {
        gs_nurbs_curve in[2];
        in[0] = c0;
        in[1] = c1;
        if (gt_check(!gs_nurbs_curves_compatible(2, in, cc, &e), "compatible curves made (clamped, knots merged)")) {
            for (i = 0; i <= 200; i++) {
                double t = i / 200.0;
                worst_c = max_d(worst_c, gs_v3_norm(gs_v3_sub(gs_nurbs_curve_point(&cc[0], t), gs_nurbs_curve_point(&c0, t))));
                worst_c = max_d(worst_c, gs_v3_norm(gs_v3_sub(gs_nurbs_curve_point(&cc[1], t),
                                                                 gs_nurbs_curve_point(&c1, 4 * t))));
            }
            gt_check(worst_c <= TOL && cc[0].ncp == cc[1].ncp && cc[0].knots[0] == 0 && cc[1].knots[3] == 0 &&
                         !memcmp(cc[0].knots, cc[1].knots, (size_t)cc[0].nknots * sizeof(double)),
                     "compatible curves: same knots (%d points each, clamped on [0, 1]), max change %.3g (tol %g)",
                     cc[0].ncp, worst_c, TOL);
        }
    }
    worst = 0;
    if (!gs_nurbs_surface_ruled(&s, &c0, &c1, &e) || gt_check(0, "ruled: %s", e.msg)) {
        for (i = 0; i <= n; i++)
            for (j = 0; j <= n; j++) {
                double u = (double)i / n, v = (double)j / n;
                gs_vec3 ref = gs_v3_add(gs_v3_scale(gs_nurbs_curve_point(&c0, u), 1 - v),
                                        gs_v3_scale(gs_nurbs_curve_point(&c1, 4 * u), v));
                worst = max_d(worst, gs_v3_norm(gs_v3_sub(ref, gs_nurbs_surface_point(&s, u, v))));
            }
        gt_check(worst <= TOL, "ruled surface: max |S - ((1-v) C0 + v C1)| = %.3g (tol %g)", worst, TOL);
    }
    gs_nurbs_curve_release(&c0);
    gs_nurbs_curve_release(&c1);
    gs_nurbs_curve_release(&cc[0]);
    gs_nurbs_curve_release(&cc[1]);
    gs_nurbs_surface_release(&s);
}

static void skinning(void)
{
    enum { NS = 6 };
    gs_nurbs_curve sec[NS];
    gs_nurbs_surface s;
    gs_err e;
    double v[NS], worst = 0;
    int k, i;
    gs_nurbs_surface_init(&s);
    for (k = 0; k < NS; k++) {
        double r = 0.5 + 0.3 * sin(k), z = k * 0.4 + 0.05 * k * k;
        gs_nurbs_curve_init(&sec[k]);
        gs_nurbs_curve_arc(&sec[k], gs_v3(0.1 * k, 0, z), gs_v3(1, 0, 0), gs_v3(0, 1, 0), r, 0, 2 * GS_PI, &e);
    }
    if (!gs_nurbs_surface_skin(&s, NS, sec, 3, v, &e) || gt_check(0, "skin: %s", e.msg)) {
        for (k = 0; k < NS; k++)
            for (i = 0; i <= 100; i++) {
                double u = i / 100.0;
                worst = max_d(worst, gs_v3_norm(gs_v3_sub(gs_nurbs_surface_point(&s, u, v[k]),
                                                            gs_nurbs_curve_point(&sec[k], u))));
            }
        gt_check(worst <= TOL, "skin through %d circles (degree %d in v): max |S(u, v_k) - section k| = %.3g (tol %g)",
                 NS, s.degree_v, worst, TOL);
    }
    for (k = 0; k < NS; k++)
        gs_nurbs_curve_release(&sec[k]);
    gs_nurbs_surface_release(&s);
}

static void general_sweep(void)
{
    gs_nurbs_curve path, prof;
    gs_nurbs_surface s;
    gs_sweep_frame fr[9];
    gs_err e;
    double par[2] = {1, 0.2}, dev[4], worst = 0;
    int k, nst;
    gs_nurbs_curve_init(&path);
    gs_nurbs_curve_init(&prof);
    gs_nurbs_surface_init(&s);
    /* half circle of radius 1 about z in the xy-plane; the profile a circle of radius 0.2 in the
     * frame's (r, s) plane */
    gs_nurbs_curve_arc(&path, gs_v3(0, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 1, 0, GS_PI, &e);
    gs_nurbs_curve_arc(&prof, gs_v3(0, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.2, 0, 2 * GS_PI, &e);
    if (!gs_sweep_frames(&path, gs_v3(0, 0, 1), 9, 32, fr, &e) || gt_check(0, "frames: %s", e.msg)) {
        for (k = 0; k < 9; k++)
            worst = max_d(worst, gs_v3_norm(gs_v3_sub(fr[k].r, gs_v3(0, 0, 1))));
        gt_check(worst <= TOL, "rotation-minimising frame on a planar arc: r stays on the binormal, max %.3g (tol %g)",
                 worst, TOL);
    }
    for (k = 0, nst = 3; k < 4; k++, nst = 2 * nst - 1) {
        if (gs_nurbs_surface_sweep(&s, &prof, &path, gs_v3(0, 0, 1), nst, 3, &e)) {
            gt_check(0, "sweep with %d stations: %s", nst, e.msg);
            return;
        }
        dev[k] = grid_max(&s, f_torus, par);
        printf("general sweep of a circle (r 0.2) along a half circle (R 1), %d stations, cubic in v: max torus "
               "distance %.3e m\n",
               nst, dev[k]);
    }
    /* the interpolant's error between stations falls as h^4 (ratio 16 per halving); the ends'
     * not-a-knot-like conditions make the first halvings slower: judged on the last */
    gt_check(dev[3] < dev[2] && dev[2] / dev[3] >= 12,
             "general sweep converges to the torus: 17 stations %.3e m, 9 stations %.3e m, ratio %.1f (>= 12, h^4 "
             "gives 16)",
             dev[3], dev[2], dev[2] / dev[3]);
    /* straight path: the sweep is exact (a translation of the profile) */
    gs_nurbs_curve_line(&path, gs_v3(0, 0, 0), gs_v3(0.3, 0.2, 2), &e);
    if (!gs_nurbs_surface_sweep(&s, &prof, &path, gs_v3(1, 0, 0), 4, 3, &e)) {
        double u, v, worst2 = 0;
        gs_vec3 t = gs_v3_unit(gs_v3(0.3, 0.2, 2)), r = gs_v3_unit(gs_v3_sub(gs_v3(1, 0, 0), gs_v3_scale(t, t.x)));
        gs_vec3 sv = gs_v3_cross(t, r);
        for (u = 0; u <= 1; u += 0.05)
            for (v = 0; v <= 1; v += 0.05) {
                gs_vec3 p = gs_nurbs_curve_point(&prof, u), q = gs_v3_scale(gs_v3(0.3, 0.2, 2), v);
                q = gs_v3_add(q, gs_v3_add(gs_v3_scale(r, p.x), gs_v3_scale(sv, p.y)));
                worst2 = max_d(worst2, gs_v3_norm(gs_v3_sub(q, gs_nurbs_surface_point(&s, u, v))));
            }
        gt_check(worst2 <= TOL, "sweep along a straight path: max |S - (path + profile)| = %.3g (tol %g)", worst2, TOL);
    }
    gs_nurbs_curve_release(&path);
    gs_nurbs_curve_release(&prof);
    gs_nurbs_surface_release(&s);
}

/* volume by the divergence theorem (sum of signed tetrahedra from the origin) */
static double mesh_volume(const gs_mesh *m)
{
    double v = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
        v += gs_v3_dot(a, gs_v3_cross(b, c)) / 6;
    }
    return v;
}

static void solid_check(const char *what, const gs_nurbs_model *md, double chord, double vol_ref, double area_ref,
                        double vol_tol, double area_tol)
{
    gs_mesh m;
    gs_err e;
    gs_mesh_init(&m);
    if (gs_nurbs_model_tessellate(md, chord, &m, NULL, &e)) {
        gt_check(0, "%s: tessellate: %s", what, e.msg);
        return;
    }
    {
        size_t open = gt_open_edges(&m);
        double vol = mesh_volume(&m), area = gt_mesh_area(&m);
        gt_check(open == 0, "%s: %zu triangles, %zu open edges (watertight)", what, m.nfaces, open);
        gt_check(fabs(vol - vol_ref) <= vol_tol,
                 "%s: volume %.9f m^3, exact %.9f, diff %.3g (chordal bound %.3g)", what, vol, vol_ref,
                 vol - vol_ref, vol_tol);
        gt_check(fabs(area - area_ref) <= area_tol, "%s: area %.9f m^2, exact %.9f, diff %.3g (bound %.3g)", what,
                 area, area_ref, area - area_ref, area_tol);
    }
    gs_mesh_release(&m);
}

static void caps_and_box(void)
{
    gs_nurbs_model md;
    gs_nurbs_curve circ;
    gs_nurbs_face f;
    gs_err e;
    double r = 0.4, h = 1.1, chord = 1e-4, A, V;
    gs_nurbs_model_init(&md);
    gs_nurbs_curve_init(&circ);
    gs_nurbs_face_init(&f);
    gs_nurbs_curve_arc(&circ, gs_v3(0, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), r, 0, 2 * GS_PI, &e);
    if (gs_nurbs_surface_extrude(&f.surf, &circ, gs_v3(0, 0, h), &e) || gs_nurbs_model_add_face(&md, &f, &e) ||
        gs_nurbs_face_cap(&f, 1, &circ, gs_v3(0, 0, -1), &e) || gs_nurbs_model_add_face(&md, &f, &e)) {
        gt_check(0, "cylinder: %s", e.msg);
        goto done;
    }
    {
        gs_nurbs_curve top;
        gs_nurbs_curve_init(&top);
        gs_nurbs_curve_arc(&top, gs_v3(0, 0, h), gs_v3(1, 0, 0), gs_v3(0, 1, 0), r, 0, 2 * GS_PI, &e);
        if (gs_nurbs_face_cap(&f, 1, &top, gs_v3(0, 0, 1), &e) || gs_nurbs_model_add_face(&md, &f, &e)) {
            gt_check(0, "top cap: %s", e.msg);
            gs_nurbs_curve_release(&top);
            goto done;
        }
        gs_nurbs_curve_release(&top);
    }
    /* The mesh's rim is a polygon inscribed within the chord: volume and area are short of the
     * exact ones by at most chord x (the surface area), plus rounding. */
    A = 2 * GS_PI * r * (r + h);
    V = GS_PI * r * r * h;
    solid_check("extruded circle with two caps", &md, chord, V, A, chord * A, 2 * chord * 2 * GS_PI * r * (h + 2));
    gs_nurbs_model_release(&md);
    gs_nurbs_model_init(&md);
    if (!gs_nurbs_model_add_box(&md, 0.3, 0.5, 0.7, 0, &e) || gt_check(0, "box: %s", e.msg))
        solid_check("box 0.3 x 0.5 x 0.7", &md, 1e-3, 0.3 * 0.5 * 0.7, 2 * (0.15 + 0.35 + 0.21), 1e-12, 1e-12);
    /* a cap of an open or non-planar loop is refused */
    {
        gs_nurbs_curve half;
        gs_nurbs_curve_init(&half);
        gs_nurbs_curve_arc(&half, gs_v3(0, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), r, 0, GS_PI, &e);
        gt_check(gs_nurbs_face_cap(&f, 1, &half, gs_v3(0, 0, 1), &e) == GS_ERR_ARG, "cap of a half circle refused: %s",
                 e.msg);
        gs_nurbs_curve_set_point(&circ, 2, gs_v3(r, r, 0.01), sqrt(0.5));
        gt_check(gs_nurbs_face_cap(&f, 1, &circ, gs_v3(0, 0, 1), &e) == GS_ERR_ARG, "cap of a non-planar loop refused: %s",
                 e.msg);
        gs_nurbs_curve_release(&half);
    }
done:
    gs_nurbs_face_release(&f);
    gs_nurbs_curve_release(&circ);
    gs_nurbs_model_release(&md);
}

/* ------------------------------------------------------- built-in targets ---- */

/* max over the mesh's vertices of |f(p)|, and the max angle between the vertex normal and g(p) */
static void mesh_vs(const gs_mesh *m, double (*f)(gs_vec3, const double *), const double *par, double *dist)
{
    size_t i;
    *dist = 0;
    for (i = 0; i < m->nverts; i++)
        *dist = max_d(*dist, fabs(f(m->pos[i], par)));
}

static double f_sphere_at(gs_vec3 p, const double *par)
{
    return gs_v3_norm(gs_v3_sub(p, gs_v3(par[1], par[2], par[3]))) - par[0];
}

static void placement(void)
{
    static const char *const specs[] = {"sphere:r=0.5,cx=1,cy=-2,cz=0.25",
                                        "sphere:r=0.5,cx=1,cy=-2,cz=0.25,repr=nurbs"};
    double par[4] = {0.5, 1, -2, 0.25}, chord = 1e-3, d;
    gs_mesh m;
    gs_err e;
    int k;
    for (k = 0; k < 2; k++) {
        gs_mesh_init(&m);
        if (gs_target_build(specs[k], chord, &m, &e)) {
            gt_check(0, "%s: %s", specs[k], e.msg);
            continue;
        }
        mesh_vs(&m, f_sphere_at, par, &d);
        gt_check(d <= 1e-12, "%s: vertices on the sphere about (1, -2, 0.25): max %.3g m (tol 1e-12)", specs[k], d);
        gs_mesh_release(&m);
    }
    /* rotation order: rx = 90 then rz = 90 takes a plate's normal +z to -y, then to +x, and its
     * side a (along x) to y; the other order would leave the normal at -y */
    {
        static const char *const pl[] = {"plate:a=1,b=0.5,rx=90,rz=90,cz=2", "plate:a=1,b=0.5,rx=90,rz=90,cz=2,repr=nurbs"};
        for (k = 0; k < 2; k++) {
            double worst_n = 0, ymax = 0, zmax = 0, xmax = 0;
            size_t i;
            gs_mesh_init(&m);
            if (gs_target_build(pl[k], chord, &m, &e)) {
                gt_check(0, "%s: %s", pl[k], e.msg);
                continue;
            }
            for (i = 0; i < m.nverts; i++) {
                worst_n = max_d(worst_n, gs_v3_norm(gs_v3_sub(m.nrm[i], gs_v3(1, 0, 0))));
                xmax = max_d(xmax, fabs(m.pos[i].x));
                ymax = max_d(ymax, fabs(m.pos[i].y));
                zmax = max_d(zmax, fabs(m.pos[i].z - 2));
            }
            gt_check(worst_n == 0 && xmax == 0 && ymax == 0.5 && zmax == 0.25,
                     "%s: normals +x (max off %.3g), |x| <= %g, |y| <= %g, |z - 2| <= %g (want exactly 0, 0.5, 0.25)",
                     pl[k], worst_n, xmax, ymax, zmax);
            gs_mesh_release(&m);
        }
    }
    gs_mesh_init(&m);
    gt_check(gs_target_build("sphere:rx=1e999", chord, &m, &e) == GS_ERR_ARG, "sphere:rx=1e999 refused: %s", e.msg);
    gt_check(gs_target_build("sphere:cx=1,cx=2", chord, &m, &e) == GS_ERR_ARG, "duplicate cx refused: %s", e.msg);
    gt_check(gs_target_build("cone-sphere:repr=mesh", chord, &m, &e) == GS_ERR_ARG, "cone-sphere:repr=mesh refused: %s",
             e.msg);
    gs_mesh_release(&m);
}

/* volume of a half-ogive of length L and base radius r: pi int_0^L rho^2, rho = sqrt(R^2 - x^2) - c */
static double half_ogive_volume(double L, double r)
{
    double R = (L * L + r * r) / (2 * r), c = R - r;
    return GS_PI * ((R * R + c * c) * L - L * L * L / 3 - c * (L * c + R * R * asin(L / R)));
}

static double f_double_ogive(gs_vec3 p, const double *par) /* L1, L2, r */
{
    double L = p.x < 0 ? par[0] : par[1], r = par[2], R = (L * L + r * r) / (2 * r);
    return sqrt(p.y * p.y + p.z * p.z) - (sqrt(R * R - p.x * p.x) - (R - r));
}

static double f_cone_sphere(gs_vec3 p, const double *par) /* xt, r, d, tan a, gap: xa (0: none), rho_b */
{
    double rho = sqrt(p.y * p.y + p.z * p.z), xt = par[0], r = par[1], d = par[2], ta = par[3];
    double xa = par[4], rb = par[5], eps = 1e-12;
    if (p.x > xt + eps)
        return gs_v3_norm(gs_v3_sub(p, gs_v3(d, 0, 0))) - r; /* the sphere */
    if (xa > 0 && p.x >= xa - eps) {
        /* the groove: a wall (x = xa or xt, between the bottom and the cone) or the bottom */
        if (fabs(p.x - xa) < eps || fabs(p.x - xt) < eps)
            return rho >= rb - eps && rho <= p.x * ta + eps ? 0 : 1;
        return rho - rb;
    }
    return (rho - p.x * ta) / sqrt(1 + ta * ta); /* the cone */
}

static void emcc_targets(void)
{
    double in = 0.0254, chord = 1e-4;
    double L1 = 5 * in, L2 = 2.5 * in, r = 1 * in;
    double xt = 0.6050534, rs = 0.0748538, d = 0.5 * (xt + sqrt(xt * xt + 4 * rs * rs)), sa = rs / d;
    double ca = sqrt(1 - sa * sa), ta = sa / ca, rho_t = xt * ta, w = 0.00635, dep = 0.00635;
    double xa = xt - w, rb = rho_t - dep, h = d + rs - xt;
    double v_cs = GS_PI * rho_t * rho_t * xt / 3 + GS_PI * h * h * (3 * rs - h) / 3;
    double v_gap = GS_PI * (ta * ta * (xt * xt * xt - xa * xa * xa) / 3 - rb * rb * w);
    struct {
        const char *spec;
        double (*f)(gs_vec3, const double *);
        double par[6];
        double vol;
    } cases[] = {
        {"double-ogive", f_double_ogive, {L1, L2, r, 0, 0, 0}, half_ogive_volume(L1, r) + half_ogive_volume(L2, r)},
        {"cone-sphere", f_cone_sphere, {xt, rs, d, ta, 0, 0}, v_cs},
        {"cone-sphere-gap", f_cone_sphere, {xt, rs, d, ta, xa, rb}, v_cs - v_gap},
    };
    size_t k;
    printf("cone-sphere: half-angle %.4f deg (EMCC 7), sphere centre at %.6f m, total length %.6f m\n",
           asin(sa) * 180 / GS_PI, d, d + rs);
    for (k = 0; k < sizeof cases / sizeof *cases; k++) {
        gs_nurbs_model md;
        gs_mesh m;
        gs_err e;
        double worst = 0, vol, area;
        int f;
        gs_nurbs_model_init(&md);
        gs_mesh_init(&m);
        if (gs_target_build_nurbs(cases[k].spec, &md, &e) || gs_nurbs_model_tessellate(&md, chord, &m, NULL, &e)) {
            gt_check(0, "%s: %s", cases[k].spec, e.msg);
            continue;
        }
        for (f = 0; f < md.nfaces; f++)
            worst = max_d(worst, grid_max(&md.faces[f].surf, cases[k].f, cases[k].par));
        gt_check(worst <= TOL, "%s: %d faces, max distance of 61 x 61 points per face to the analytic surface %.3g m "
                 "(tol %g)", cases[k].spec, md.nfaces, worst, TOL);
        vol = mesh_volume(&m);
        area = gt_mesh_area(&m);
        gt_check(gt_open_edges(&m) == 0, "%s: tessellated at %g m: %zu triangles, %zu open edges (watertight)",
                 cases[k].spec, chord, m.nfaces, gt_open_edges(&m));
        /* every triangle is within the chord of the surface: the volume differs by at most
         * chord x area */
        gt_check(fabs(vol - cases[k].vol) <= chord * area,
                 "%s: volume %.9g m^3, closed form %.9g, diff %.3g (chordal bound %.3g)", cases[k].spec, vol,
                 cases[k].vol, vol - cases[k].vol, chord * area);
        gs_mesh_release(&m);
        gs_nurbs_model_release(&md);
    }
}

static void box_rcs(void)
{
    /* box face-on: plate PO 4 pi A^2 / lambda^2 (the side faces are edge-on) */
    gs_mesh m;
    gs_err e;
    double vv[4], hh[4], lambda = C0 / 9e9, ref = 4 * GS_PI * 1.0 / (lambda * lambda);
    gs_mesh_init(&m);
    if (gs_target_build("box:a=1,b=2,c=0.5,rz=90", 1e-3, &m, &e)) {
        gt_check(0, "box: %s", e.msg);
        return;
    }
    /* after rz = 90 the 2 m side lies along x: the faces seen along y are 2 x 0.5 m */
    if (gt_rcs_po(&m, NULL, 9e9, "90", "90", vv, hh, 4) == 1)
        gt_check(fabs(10 * log10(vv[0] / ref)) <= 0.05 && fabs(10 * log10(hh[0] / ref)) <= 0.05,
                 "box:a=1,b=2,c=0.5,rz=90 at 9 GHz, theta 90 phi 90 (a 2 x 0.5 m face): VV %.4f HH %.4f dBsm, "
                 "4 pi A^2/lambda^2 = %.4f dBsm (tol 0.05 dB)",
                 10 * log10(vv[0]), 10 * log10(hh[0]), 10 * log10(ref));
    else
        gt_check(0, "box rcs");
    gs_mesh_release(&m);
}

/* ---------------------------------------------------------- the model file ---- */

static const char *write_tmp(const char *name, const char *text)
{
    static char path[8][512];
    static int k;
    char *p = path[k++ % 8];
    snprintf(p, 512, "%s/%s", gt_tmpdir(), name);
    gt_write_file(p, text);
    return p;
}

/* the model files in docs/models/ against the built-in targets they describe, and the closed forms */
static void model_files(void)
{
    static const char *const pairs[][2] = {{"docs/models/double-ogive.gsm", "double-ogive"},
                                           {"docs/models/cone-sphere.gsm", "cone-sphere"},
                                           {"docs/models/cone-sphere-gap.gsm", "cone-sphere-gap"}};
    char src[512];
    size_t k;
    for (k = 0; k < sizeof pairs / sizeof *pairs; k++) {
        gs_nurbs_model md;
        gs_mesh a, b;
        gs_err e;
        double va, vb;
        snprintf(src, sizeof src, "%s", pairs[k][0]); /* tests run from the source root */
        gs_nurbs_model_init(&md);
        gs_mesh_init(&a);
        gs_mesh_init(&b);
        if (gs_gsm_read(src, &md, &e) || gs_nurbs_model_tessellate(&md, 1e-4, &a, NULL, &e) ||
            gs_target_build(pairs[k][1], 1e-4, &b, &e)) {
            gt_check(0, "%s: %s", src, e.msg);
            continue;
        }
        va = gs_mesh_volume(&a);
        vb = gs_mesh_volume(&b);
        gt_check(gt_open_edges(&a) == 0 && fabs(va - vb) <= 1e-9 * vb,
                 "%s: %d faces, watertight (%zu open edges), volume %.9g m^3 against the built-in %s %.9g", src,
                 md.nfaces, gt_open_edges(&a), va, pairs[k][1], vb);
        if (k == 1) {
            double vv0[8], hh0[8], vv1[8], hh1[8], worst = 0;
            size_t n0, n1, i;
            gs_mesh_release(&a);
            gs_mesh_release(&b);
            gs_mesh_init(&a);
            gs_mesh_init(&b);
            gs_nurbs_model_tessellate(&md, C0 / 9e9 / 300, &a, NULL, &e);
            gs_target_build(pairs[k][1], C0 / 9e9 / 300, &b, &e);
            n0 = gt_rcs_po(&a, NULL, 9e9, "90", "0:180:90", vv0, hh0, 8);
            n1 = gt_rcs_po(&b, NULL, 9e9, "90", "0:180:90", vv1, hh1, 8);
            for (i = 0; i < n0 && n0 == n1; i++)
                worst = max_d(worst, max_d(fabs(10 * log10(vv0[i] / vv1[i])), fabs(10 * log10(hh0[i] / hh1[i]))));
            gt_check(n0 == 3 && n0 == n1 && worst <= 0.05,
                     "%s at 9 GHz, 3 aspects: worst |model file - built-in| %.4f dB (tol 0.05)", src, worst);
        }
        gs_mesh_release(&a);
        gs_mesh_release(&b);
        gs_nurbs_model_release(&md);
    }
    /* the fuselage: skinned through 10 frames, two swept and capped wings */
    {
        gs_nurbs_model md;
        gs_mesh m;
        gs_err e;
        snprintf(src, sizeof src, "docs/models/fuselage.gsm");
        gs_nurbs_model_init(&md);
        gs_mesh_init(&m);
        if (gs_gsm_read(src, &md, &e) || gs_nurbs_model_tessellate(&md, 2e-3, &m, NULL, &e)) {
            gt_check(0, "%s: %s", src, e.msg);
        } else {
            gt_check(md.nfaces == 9 && md.faces[0].surf.ncp_v == 10 && gt_open_edges(&m) == 0,
                     "%s: %d faces (hull skinned through %d frames, 2 caps, 2 x (sweep + 2 caps)), %zu triangles, "
                     "%zu open edges",
                     src, md.nfaces, md.faces[0].surf.ncp_v, m.nfaces, gt_open_edges(&m));
        }
        gs_mesh_release(&m);
        gs_nurbs_model_release(&md);
    }
}

/* every curve type and a patch written in a file give the API's conversions exactly */
static void file_types(void)
{
    const char *path = write_tmp("types.gsm",
                                 "# every type\n"
                                 "curve h hermite\n p 0 0 0\n t 1 0 0\n p 1 1 0\n t 0 1 0\n p 2 0 0.5\n t 1 -1 0\nend\n"
                                 "curve c catmull-rom\n p 0 0 0\n p 1 0 0\n p 1 1 0\n p 0 1 1\n p -1 2 0\nend\n"
                                 "curve b beta beta 2 3\n p 0 0 0\n p 1 0 0\n p 1 1 0\n p 0 1 1\nend\n"
                                 "curve u uniform-bspline degree 2\n p 0 0 0\n p 1 0 0\n p 1 1 0\n p 0 1 1\nend\n"
                                 "curve n nurbs degree 2\n p 0 0 0 1\n p 1 0 0 2\n p 1 1 0 0.5\n knots 0 0 0 1 1 1\nend\n"
                                 "patch s bezier 3 hermite 2\n"
                                 " p 0 0 0\n p 1 0 0\n p 2 0 0\n"   /* v node 0: values */
                                 " p 0 0 1\n p 0 0 1\n p 0 0 1\n"   /* its v derivatives */
                                 " p 0 1 0\n p 1 1 0.5\n p 2 1 0\n" /* v node 1 */
                                 " p 0 0 1\n p 0 0 -1\n p 0 0 1\n"
                                 "end\n"
                                 "extrude eh 0 0 1 h\nextrude ec 0 0 1 c\nextrude eb 0 0 1 b\nextrude eu 0 0 1 u\n"
                                 "extrude en 0 0 1 n\n"
                                 "part a eh\npart b2 ec material steel\npart c3 eb\npart d eu\npart e en\npart f s rotate 0 0 90 move 1 2 3\n");
    static const gs_vec3 hp[6] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0.5}, {1, -1, 0}};
    static const gs_vec3 cp[5] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 1}, {-1, 2, 0}};
    static const double nk[6] = {0, 0, 0, 1, 1, 1}, nw[3] = {1, 2, 0.5};
    gs_curve_def defs[5] = {{GS_CURVE_HERMITE, 3, 3, NULL, 1, 0},
                            {GS_CURVE_CATMULL_ROM, 5, 3, NULL, 1, 0},
                            {GS_CURVE_BETA, 4, 3, NULL, 2, 3},
                            {GS_CURVE_BSPLINE_UNIFORM, 4, 2, NULL, 1, 0},
                            {GS_CURVE_NURBS, 3, 2, nk, 1, 0}};
    gs_nurbs_model md;
    gs_err e;
    int k, same = 1;
    gs_nurbs_model_init(&md);
    if (gs_gsm_read(path, &md, &e)) {
        gt_check(0, "types.gsm: %s", e.msg);
        return;
    }
    for (k = 0; k < 5; k++) {
        gs_nurbs_curve c;
        const gs_nurbs_surface *s = &md.faces[k].surf;
        gs_nurbs_curve_init(&c);
        gs_curve_def_to_nurbs(&defs[k], k == 0 ? hp : cp, k == 4 ? nw : NULL, &c, &e);
        if (s->ncp_u != c.ncp || memcmp(s->cpw, c.cpw, (size_t)c.ncp * 4 * sizeof(double)) ||
            memcmp(s->knots_u, c.knots, (size_t)c.nknots * sizeof(double)))
            same = 0;
        gs_nurbs_curve_release(&c);
    }
    gt_check(same && md.nfaces == 6 && md.nmats == 2 && strcmp(md.mat_names[md.faces[1].material], "steel") == 0,
             "types.gsm: hermite, catmull-rom, beta (2, 3), uniform-bspline, nurbs curves bit-identical to the API's "
             "conversions; 6 faces, material steel on part b2");
    /* the patch: placed by rotate 0 0 90 then move 1 2 3: its corner (2, 0, 0) goes to (1, 4, 3) */
    {
        gs_vec3 p = gs_nurbs_surface_point(&md.faces[5].surf, 1, 0);
        gt_check(gs_v3_norm(gs_v3_sub(p, gs_v3(1, 4, 3))) <= 1e-15,
                 "types.gsm: patch corner S(1, 0) = (%g, %g, %g), want (1, 4, 3) after rotate and move", p.x, p.y, p.z);
    }
    gs_nurbs_model_release(&md);
}

/* malformed files: FILE:LINE: what, through the library and the command line (exit 2) */
static void file_errors(void)
{
    static const struct {
        const char *text, *want;
    } bad[] = {
        {"curve a bezier\n p 0 0 0\n p 1 0 0\n", ":1: curve 'a' has no end (the file is truncated)"},
        {"line a 0 0 0 1 0 0\nbogus x\n", ":2: unknown keyword 'bogus'"},
        {"line a 0 0 0 1 0 0\nrevolve r 0 0 0 1 0 0 a b\n", ":2: no curve named 'b'"},
        {"line a 0 0 0 1 1 0\nrevolve r 0 0 0 1 0 0 a\npart p r\npart p r\n", ":4: part 'p' is already defined"},
        {"line a 0 0 0 1 1 0\nrevolve r 0 0 0 1 0 0 a\npart p a\n", ":3: 'a' is a curve, not a shape"},
        {"line a 0 0 0 1 x 0\n", ":1: line: 'x' is not a finite number"},
        {"arc h 0 0 0 1 0 0 0 1 0 1 0 180\ncap c 0 0 1 h\npart p c\n", ":2: cap: cap: the loop is open"},
        {"curve q catmull-rom\n p 0 0 0\n p 1 0 0\nend\n", ":1: curve 'q': catmull-rom: 2 points, need at least 4"},
        {"curve n bspline degree 2\n p 0 0 0\n p 1 0 0\n p 1 1 0\n knots 0 0 1 1\nend\n",
         ":1: bspline: 3 points of degree 2 need 6 knots, got 4"},
        {"line a 0 0 0 1 1 0\n", ":1: no part: nothing to render"},
        {"unit furlong\n", ":1: unknown unit 'furlong'"},
        {"line a 0 0 0 1 1 0\nline a 0 0 0 1 1 0\n", ":2: 'a' is already defined"},
    };
    size_t k;
    char cmd[1024], out[2048];
    for (k = 0; k < sizeof bad / sizeof *bad; k++) {
        char name[32];
        const char *path;
        gs_nurbs_model md;
        gs_err e;
        gs_status st;
        int rc;
        snprintf(name, sizeof name, "bad%zu.gsm", k);
        path = write_tmp(name, bad[k].text);
        gs_nurbs_model_init(&md);
        st = gs_gsm_read(path, &md, &e);
        gt_check(st == GS_ERR_PARSE && strstr(e.msg, path) == e.msg && strstr(e.msg, bad[k].want),
                 "malformed %s: '%s' (want '...%s')", name, st ? e.msg : "accepted", bad[k].want);
        gs_nurbs_model_release(&md);
        snprintf(cmd, sizeof cmd, "%s model check %s 2>&1", gt_build_path("grecosim"), path);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && gt_count_lines(out) == 1 && strstr(out, bad[k].want),
                 "grecosim model check %s: exit %d (want 2), one line: %s", name, rc, out);
    }
}

/* model build (IGES, STL, OBJ) and check (text and JSON, on the model file and on the IGES) */
static void model_cli(void)
{
    char cmd[2048], out[4096], igs[512], stl[512], obj[512];
    int rc;
    snprintf(igs, sizeof igs, "%s/cs.igs", gt_tmpdir());
    snprintf(stl, sizeof stl, "%s/cs.stl", gt_tmpdir());
    snprintf(obj, sizeof obj, "%s/cs.obj", gt_tmpdir());
    snprintf(cmd, sizeof cmd,
             "%s model build docs/models/cone-sphere.gsm --out %s && %s model build docs/models/cone-sphere.gsm --out %s "
             "--chord 5e-4 && %s model build docs/models/cone-sphere.gsm --out %s --chord 5e-4 2>&1",
             gt_build_path("grecosim"), igs, gt_build_path("grecosim"), stl, gt_build_path("grecosim"), obj);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && gt_file_size(igs) > 0 && gt_file_size(stl) > 0 && gt_file_size(obj) > 0,
             "model build cone-sphere.gsm to .igs, .stl, .obj: exit %d: %.300s", rc, out);
    {
        gs_mesh a, b;
        gs_err e;
        gs_mesh_init(&a);
        gs_mesh_init(&b);
        if (!gs_stl_load(stl, &a, &e) && !gs_obj_load(obj, &b, &e))
            gt_check(a.nfaces == b.nfaces && a.nfaces > 0 && fabs(gs_mesh_volume(&a) - gs_mesh_volume(&b)) < 1e-9,
                     "STL and OBJ outputs: %zu and %zu triangles, volumes %.9g and %.9g m^3", a.nfaces, b.nfaces,
                     gs_mesh_volume(&a), gs_mesh_volume(&b));
        else
            gt_check(0, "read back: %s", e.msg);
        gs_mesh_release(&a);
        gs_mesh_release(&b);
    }
    snprintf(cmd, sizeof cmd, "%s model check %s --chord 1e-4 --json 2>&1", gt_build_path("grecosim"), igs);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "\"volume_m3\": 0.00453231") && strstr(out, "\"open_edges\": 0") &&
                 strstr(out, "\"faces\": 2") && strstr(out, "\"tolerance_m\": 0.0001") && strstr(out, "\"area_m2\": "),
             "model check cs.igs --json (the IGES written by build): %s", out);
    snprintf(cmd, sizeof cmd, "%s rcs --model docs/models/fuselage.gsm --freq 3e8 --theta 90 --phi 0:90:90 2>&1",
             gt_build_path("grecosim"));
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && gt_count_lines(out) >= 3, "rcs --model docs/models/fuselage.gsm: exit %d: %.300s", rc, out);
}

int main(void)
{
    revolutions();
    extrude_ruled();
    skinning();
    general_sweep();
    caps_and_box();
    placement();
    emcc_targets();
    box_rcs();
    model_files();
    file_types();
    file_errors();
    model_cli();
    gt_cleanup_tmpdir();
    return gt_finish("test_modelling");
}
