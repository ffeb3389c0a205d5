/*
 * The parametric surface interface (src/geom/surface.c): analytic derivatives up to third
 * order against central differences of the point (and of the lower derivatives), points on
 * the implicit equation of each shape, principal curvatures against the closed forms (sphere
 * 1/r, cylinder 1/r and 0, torus 1/r and cos v/(R + r cos v), ellipsoid at its vertices), the
 * NURBS view against nurbs.h, the curvature bounds, and spec parsing errors.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/surface.h"
#include "testutil.h"

/* Largest error of the derivative table against central differences of the next lower order. */
static double fd_error(const gs_surface *s, double u, double v)
{
    gs_vec3 d0[GS_NURBS_SDIM][GS_NURBS_SDIM], dp[GS_NURBS_SDIM][GS_NURBS_SDIM], dm[GS_NURBS_SDIM][GS_NURBS_SDIM];
    const double h = 1e-5;
    double worst = 0, scale = 1;
    int k, l;
    gs_surface_derivs(s, u, v, 3, d0);
    for (k = 0; k < GS_NURBS_SDIM; k++)
        for (l = 0; k + l < GS_NURBS_SDIM; l++)
            scale = fmax(scale, gs_v3_norm(d0[k][l]));
    /* d/du of (k, l) must be (k+1, l) */
    gs_surface_derivs(s, u + h, v, 3, dp);
    gs_surface_derivs(s, u - h, v, 3, dm);
    for (k = 0; k < 3; k++)
        for (l = 0; k + l < 3; l++) {
            gs_vec3 fd = gs_v3_scale(gs_v3_sub(dp[k][l], dm[k][l]), 0.5 / h);
            worst = fmax(worst, gs_v3_norm(gs_v3_sub(fd, d0[k + 1][l])) / scale);
        }
    gs_surface_derivs(s, u, v + h, 3, dp);
    gs_surface_derivs(s, u, v - h, 3, dm);
    for (k = 0; k < 3; k++)
        for (l = 0; k + l < 3; l++) {
            gs_vec3 fd = gs_v3_scale(gs_v3_sub(dp[k][l], dm[k][l]), 0.5 / h);
            worst = fmax(worst, gs_v3_norm(gs_v3_sub(fd, d0[k][l + 1])) / scale);
        }
    return worst;
}

int main(void)
{
    gs_surface s;
    gs_err err;
    double k1, k2, worst;
    int i;
    const char *specs[] = {"sphere:r=1.5,cx=0.2,cy=-1,cz=3", "ellipsoid:a=3,b=2,c=1,cx=1",
                           "cylinder:r=0.7,cx=1,cy=2,cz=3,ax=1,ay=2,az=2", "torus:R=2,r=0.6,ax=0,ay=1,az=1",
                           "plane:nx=1,ny=-2,nz=2,d=3"};
    for (i = 0; i < 5; i++) {
        double w = 0, imp = 0;
        int j;
        gt_check(gs_surface_parse(specs[i], &s, &err) == GS_OK, "parse %s", specs[i]);
        if (s.kind == GS_SURF_CYLINDER || s.kind == GS_SURF_PLANE)
            gs_surface_set_domain(&s, -2, 2, -2, 2);
        for (j = 0; j < 20; j++) {
            double u = 0.3 + 0.29 * j, v = (s.kind == GS_SURF_ELLIPSOID ? -1.2 + 0.12 * j : -1.5 + 0.17 * j);
            gs_vec3 p = gs_surface_point(&s, u, v), r;
            w = fmax(w, fd_error(&s, u, v));
            /* implicit equations, written here from the spec values */
            switch (i) {
            case 0:
                imp = fmax(imp, fabs(gs_v3_norm(gs_v3_sub(p, gs_v3(0.2, -1, 3))) - 1.5));
                break;
            case 1:
                r = gs_v3_sub(p, gs_v3(1, 0, 0));
                imp = fmax(imp, fabs(r.x * r.x / 9 + r.y * r.y / 4 + r.z * r.z - 1));
                break;
            case 2: {
                gs_vec3 ax = gs_v3_unit(gs_v3(1, 2, 2));
                r = gs_v3_sub(p, gs_v3(1, 2, 3));
                imp = fmax(imp, fabs(gs_v3_norm(gs_v3_sub(r, gs_v3_scale(ax, gs_v3_dot(r, ax)))) - 0.7));
                break;
            }
            case 3: {
                gs_vec3 ax = gs_v3_unit(gs_v3(0, 1, 1));
                double h = gs_v3_dot(p, ax), rho = gs_v3_norm(gs_v3_sub(p, gs_v3_scale(ax, h)));
                imp = fmax(imp, fabs(hypot(rho - 2, h) - 0.6));
                break;
            }
            case 4:
                imp = fmax(imp, fabs((p.x - 2 * p.y + 2 * p.z) / 3 - 1));
                break;
            }
        }
        gt_check(w < 1e-8, "%s: derivatives to third order vs central differences, worst relative %.2g", specs[i], w);
        gt_check(imp < 1e-12, "%s: points on the implicit surface, worst %.2g", specs[i], imp);
    }

    /* principal curvatures */
    gs_surface_sphere(&s, gs_v3(0, 0, 0), 2, &err);
    gs_surface_curvatures(&s, 0.4, 0.3, &k1, &k2, &err);
    gt_check(fabs(k1 - 0.5) < 1e-12 && fabs(k2 - 0.5) < 1e-12 && s.kmax == 0.5, "sphere r=2: k %.12g %.12g, bound %g",
             k1, k2, s.kmax);
    gs_surface_cylinder(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 0.5, &err);
    gs_surface_curvatures(&s, 1.0, 0.3, &k1, &k2, &err);
    gt_check(fabs(k1 - 2) < 1e-12 && fabs(k2) < 1e-12, "cylinder r=0.5: k %.12g %.12g (2, 0)", k1, k2);
    gs_surface_torus(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 2, 0.5, &err);
    worst = 0;
    for (i = 0; i < 12; i++) {
        double v = 0.5 * i, kb = cos(v) / (2 + 0.5 * cos(v)), ka = 2, hi, lo;
        gs_surface_curvatures(&s, 0.7, v, &k1, &k2, &err);
        hi = fmax(ka, kb);
        lo = fmin(ka, kb);
        worst = fmax(worst, fmax(fabs(k1 - hi), fabs(k2 - lo)));
    }
    gt_check(worst < 1e-12 && fabs(s.kmax - 2) < 1e-15,
             "torus R=2 r=0.5: k vs 1/r and cos v/(R + r cos v), worst %.2g; bound %g", worst, s.kmax);
    gs_surface_ellipsoid(&s, gs_v3(0, 0, 0), 3, 2, 1, &err);
    gs_surface_curvatures(&s, 0, 0, &k1, &k2, &err); /* vertex (3, 0, 0): 3/2^2 and 3/1^2 */
    gt_check(fabs(k1 - 3) < 1e-12 && fabs(k2 - 0.75) < 1e-12 && fabs(s.kmax - 3) < 1e-15,
             "ellipsoid 3,2,1 at (3,0,0): k %.12g %.12g (3, 0.75), bound %g", k1, k2, s.kmax);
    gs_surface_set_pole_axis(&s, gs_v3(1, 0, 0));
    gt_check(fabs(s.ez.x) == 1 && s.rc == 3, "ellipsoid pole moved to x: ez (%g,%g,%g), rc %g", s.ez.x, s.ez.y, s.ez.z,
             s.rc);
    {
        double imp = 0;
        for (i = 0; i < 10; i++) {
            gs_vec3 p = gs_surface_point(&s, 0.6 * i, -1.2 + 0.25 * i);
            imp = fmax(imp, fabs(p.x * p.x / 9 + p.y * p.y / 4 + p.z * p.z - 1));
        }
        gt_check(imp < 1e-12 && fd_error(&s, 0.3, 0.2) < 1e-8, "re-poled ellipsoid: same surface (%.2g)", imp);
    }

    /* NURBS view: same as nurbs.h, and the sampled curvature bound of an exact NURBS sphere */
    {
        gs_nurbs_surface ns;
        gs_vec3 a[GS_NURBS_SDIM][GS_NURBS_SDIM], b[GS_NURBS_SDIM][GS_NURBS_SDIM];
        gs_nurbs_surface_init(&ns);
        gs_nurbs_surface_sphere(&ns, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 2, &err);
        gt_check(gs_surface_nurbs(&s, &ns, &err) == GS_OK, "NURBS view of a sphere");
        gs_surface_derivs(&s, 0.3, 0.4, 3, a);
        gs_nurbs_surface_derivs(&ns, 0.3, 0.4, 3, b, &err);
        gt_check(memcmp(a, b, sizeof a) == 0, "NURBS view: derivatives identical to gs_nurbs_surface_derivs");
        gt_check(fabs(s.kmax - 0.5 * GS_SURFACE_KMAX_MARGIN) < 1e-9, "NURBS sphere r=2: sampled bound %.9g (0.5 x %g)",
                 s.kmax, GS_SURFACE_KMAX_MARGIN);
        gs_nurbs_surface_release(&ns);
    }

    /* bad specs */
    {
        const char *bad[] = {"sphere",        "sphere:r=0", "sphere:r=1,q=2",    "cylinder:r=1,ax=0,ay=0,az=0",
                             "torus:R=1,r=2", "plane:d=1",  "ellipsoid:a=1,b=2", "cone:r=1",
                             "sphere:r=abc",  "sphere:r"};
        for (i = 0; i < (int)(sizeof bad / sizeof *bad); i++) {
            gs_status st = gs_surface_parse(bad[i], &s, &err);
            gt_check(st == GS_ERR_ARG && strchr(err.msg, '\n') == NULL, "bad spec '%s': %s", bad[i],
                     st ? err.msg : "accepted");
        }
    }
    return gt_finish("test_ssi_surface");
}
