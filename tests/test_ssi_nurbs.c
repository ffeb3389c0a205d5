/*
 * Intersection of two NURBS patches (src/geom/ssi.c through surface.h's NURBS view): a bicubic
 * patch z = f(x, y) over [-3, 3]^2 with a central bump and four bumps on its edges, cut by a
 * bilinear patch in the plane z = h: one closed component and four open ones ending on the
 * patch boundary (the structure of Olivencia and Quiroz's example).  The patch's control points
 * sit at the Greville abscissae, so x and y are linear in u and v and the exact curve is the level
 * set f = h; this test evaluates f with its own Cox-de Boor recursion, measures each sample's
 * distance to the level set by its own projection (implicit-curve foot point), and gets the exact
 * lengths by bisection along rays.  Checks: the component structure, every sample within eps
 * for eps over three decades, fewer cubic points than adaptive linear, lengths; then the two
 * patches written to IGES, read back (gs_iges_write / gs_iges_read) and intersected again, in
 * the library and as `grecosim ssi --a FILE.igs#N --b FILE.igs#M`.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/nurbs.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/ssi.h"
#include "testutil.h"

#define NCP 7
#define H_CUT 0.4
static const double knots[NCP + 4] = {0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
static double zc[NCP][NCP]; /* control heights, [i][j] = (u index, v index) */

/* Cox-de Boor: N_{i,p}(t) by the recursive definition (0/0 = 0), right end included. */
static double basis(int i, int p, double t)
{
    double a = 0, b = 0;
    if (p == 0) {
        if (t == knots[NCP + 3] && knots[i] < t && knots[i + 1] == t)
            return 1;
        return knots[i] <= t && t < knots[i + 1] ? 1 : 0;
    }
    if (knots[i + p] > knots[i])
        a = (t - knots[i]) / (knots[i + p] - knots[i]) * basis(i, p - 1, t);
    if (knots[i + p + 1] > knots[i + 1])
        b = (knots[i + p + 1] - t) / (knots[i + p + 1] - knots[i + 1]) * basis(i + 1, p - 1, t);
    return a + b;
}

static double f_xy(double x, double y)
{
    double u = (x + 3) / 6, v = (y + 3) / 6, s = 0, nu[NCP], nv[NCP];
    int i, j;
    for (i = 0; i < NCP; i++) {
        nu[i] = basis(i, 3, u);
        nv[i] = basis(i, 3, v);
    }
    for (i = 0; i < NCP; i++)
        for (j = 0; j < NCP; j++)
            s += nu[i] * nv[j] * zc[i][j];
    return s;
}

/* Distance from q to the exact curve {f(x, y) = h, z = h}. */
static double dist_level(gs_vec3 q)
{
    double px = q.x, py = q.y, d = 1e-6;
    int it;
    for (it = 0; it < 60; it++) {
        double gx = (f_xy(px + d, py) - f_xy(px - d, py)) / (2 * d),
               gy = (f_xy(px, py + d) - f_xy(px, py - d)) / (2 * d);
        double g2 = gx * gx + gy * gy, r = f_xy(px, py) - H_CUT, tx, ty, w;
        px -= r * gx / g2;
        py -= r * gy / g2;
        /* slide along the level curve toward the foot of the normal from q */
        tx = -gy / sqrt(g2);
        ty = gx / sqrt(g2);
        w = (q.x - px) * tx + (q.y - py) * ty;
        px += w * tx;
        py += w * ty;
        if (fabs(r) < 1e-15 && fabs(w) < 1e-15)
            break;
    }
    return sqrt((q.x - px) * (q.x - px) + (q.y - py) * (q.y - py) + (q.z - H_CUT) * (q.z - H_CUT));
}

/* The level set along the ray from (cx, cy) at angle a: the distance where f falls to h. */
static double ray_root(double cx, double cy, double a, double rmax)
{
    double lo = 0, hi = rmax;
    int i;
    for (i = 0; i < 56; i++) {
        double m = 0.5 * (lo + hi);
        if (f_xy(cx + m * cos(a), cy + m * sin(a)) > H_CUT)
            lo = m;
        else
            hi = m;
    }
    return 0.5 * (lo + hi);
}

static double ray_length(double cx, double cy, double a0, double a1, double rmax)
{
    const int n = 4000;
    int i;
    double len = 0, r = ray_root(cx, cy, a0, rmax), px = cx + r * cos(a0), py = cy + r * sin(a0);
    for (i = 1; i <= n; i++) {
        double a = a0 + (a1 - a0) * i / n, x, y;
        r = ray_root(cx, cy, a, rmax);
        x = cx + r * cos(a);
        y = cy + r * sin(a);
        len += hypot(x - px, y - py);
        px = x;
        py = y;
    }
    return len;
}

static double interp_dist(const gs_ssi_component *c)
{
    size_t i;
    int j, ns = c->ctrl ? 48 : 4;
    double worst = 0;
    for (i = 0; i + 1 < c->npts; i++) {
        gs_vec3 b0 = c->pts[i], b3 = c->pts[i + 1], b1, b2;
        if (c->ctrl) {
            b1 = c->ctrl[2 * i];
            b2 = c->ctrl[2 * i + 1];
        } else {
            b1 = gs_v3_add(b0, gs_v3_scale(gs_v3_sub(b3, b0), 1.0 / 3));
            b2 = gs_v3_add(b0, gs_v3_scale(gs_v3_sub(b3, b0), 2.0 / 3));
        }
        for (j = 0; j <= ns; j++) {
            double t = (double)j / ns, s = 1 - t;
            gs_vec3 q = gs_v3_add(gs_v3_add(gs_v3_scale(b0, s * s * s), gs_v3_scale(b1, 3 * s * s * t)),
                                  gs_v3_add(gs_v3_scale(b2, 3 * s * t * t), gs_v3_scale(b3, t * t * t)));
            worst = fmax(worst, dist_level(q));
        }
    }
    return worst;
}

/* The bump patch and the cutting patch. */
static int build(gs_nurbs_surface *bump, gs_nurbs_surface *cut)
{
    gs_err err;
    int i, j;
    double g[NCP];
    memset(zc, 0, sizeof zc);
    zc[3][3] = 1.5;
    zc[0][3] = zc[6][3] = zc[3][0] = zc[3][6] = 1.5;
    for (i = 0; i < NCP; i++)
        g[i] = (knots[i + 1] + knots[i + 2] + knots[i + 3]) / 3; /* Greville abscissae */
    if (gs_nurbs_surface_alloc(bump, 3, 3, NCP, NCP, &err) != GS_OK) {
        printf("alloc: %s\n", err.msg);
        return -1;
    }
    for (i = 0; i < NCP + 4; i++) {
        bump->knots_u[i] = knots[i];
        bump->knots_v[i] = knots[i];
    }
    for (j = 0; j < NCP; j++)
        for (i = 0; i < NCP; i++)
            gs_nurbs_surface_set_point(bump, i, j, gs_v3(-3 + 6 * g[i], -3 + 6 * g[j], zc[i][j]), 1.0);
    if (gs_nurbs_surface_bilinear(cut, gs_v3(-3.5, -3.5, H_CUT), gs_v3(3.5, -3.5, H_CUT), gs_v3(-3.5, 3.5, H_CUT),
                                  gs_v3(3.5, 3.5, H_CUT), &err) != GS_OK) {
        printf("bilinear: %s\n", err.msg);
        return -1;
    }
    return 0;
}

/* Intersect sa and sb at each eps with the three methods; check against the exact curve.
 * counts[e][m] gets the points. */
static void run_all(const gs_surface *sa, const gs_surface *sb, const char *label, const double *eps_list, size_t neps,
                    double exact, size_t counts[][3])
{
    size_t e;
    gs_err err;
    for (e = 0; e < neps; e++) {
        double eps = eps_list[e];
        size_t npts[3] = {0, 0, 0}, closed_pts[3] = {0, 0, 0};
        int m;
        for (m = 0; m < 3; m++) {
            gs_ssi_opts o;
            gs_ssi_result r;
            size_t c;
            int closed = 0, boundary_ends = 0, within = 1, rebuilds = 0;
            double worst = 0, len = 0, tol;
            memset(&o, 0, sizeof o);
            o.eps_m = eps;
            o.method = (gs_ssi_method)m;
            if (!gt_check(gs_ssi(sa, sb, &o, &r, &err) == GS_OK, "%s eps %g %s: gs_ssi", label, eps,
                          gs_ssi_method_name(o.method))) {
                printf("  %s\n", err.msg);
                continue;
            }
            for (c = 0; c < r.ncomp; c++) {
                const gs_ssi_component *k = &r.comp[c];
                worst = fmax(worst, interp_dist(k));
                len += k->length_m;
                closed += k->closed;
                boundary_ends += (k->end0 == GS_SSI_END_BOUNDARY) + (k->end1 == GS_SSI_END_BOUNDARY);
                npts[m] += gs_ssi_component_points(k);
                if (k->closed)
                    closed_pts[m] = gs_ssi_component_points(k);
                within &= k->within_eps;
                rebuilds += k->refinements;
            }
            counts[e][m] = npts[m];
            gt_check(r.ncomp == 5 && closed == 1 && boundary_ends == 8,
                     "%s eps %g %s: %zu components, %d closed, %d boundary ends (expected 5, 1, 8)", label, eps,
                     gs_ssi_method_name(o.method), r.ncomp, closed, boundary_ends);
            gt_check(worst <= eps && within,
                     "%s eps %g %s: %zu points (closed %zu), distance from the level set %.3g <= %g (rebuilds %d)",
                     label, eps, gs_ssi_method_name(o.method), npts[m], closed_pts[m], worst, eps, rebuilds);
            /* chords of sagitta e on curvature k are short by k e / 3 relatively: tol for k <= 3 / m */
            tol = exact * eps + 1e-6;
            gt_check(fabs(len - exact) <= tol, "%s eps %g %s: length %.7f, exact %.7f, |diff| %.2g <= %.2g", label, eps,
                     gs_ssi_method_name(o.method), len, exact, fabs(len - exact), tol);
            gs_ssi_result_release(&r);
        }
        gt_check((double)npts[2] * (eps >= 1e-2 ? 2.0 : 3.0) <= (double)npts[1],
                 "%s eps %g: cubic %zu points, adaptive linear %zu (ratio %.1f), linear %zu", label, eps, npts[2],
                 npts[1], npts[2] ? (double)npts[1] / (double)npts[2] : 0.0, npts[0]);
    }
}

int main(void)
{
    static const double eps_list[] = {1e-2, 1e-3, 1e-4, 1e-5};
    size_t counts[4][3], counts2[4][3];
    gs_nurbs_surface bump, cut;
    gs_surface sa, sb;
    gs_err err;
    double closed_len, arc_len, exact;
    gs_nurbs_surface_init(&bump);
    gs_nurbs_surface_init(&cut);
    if (build(&bump, &cut))
        return 1;
    /* the construction's exact shape: f linear-precision check at a few points */
    {
        double worst = 0;
        int i;
        for (i = 0; i < 25; i++) {
            double u = (i % 5) / 4.0 * 0.999, v = (i / 5) / 4.0 * 0.999;
            gs_vec3 p = gs_nurbs_surface_point(&bump, u, v);
            worst = fmax(worst, fabs(p.x - (-3 + 6 * u)) + fabs(p.y - (-3 + 6 * v)) + fabs(p.z - f_xy(p.x, p.y)));
        }
        gt_check(worst < 1e-12, "bump patch: x = -3 + 6u, y = -3 + 6v, z = f(x, y) (own Cox-de Boor), worst %.2g",
                 worst);
    }
    closed_len = ray_length(0, 0, 0, 2 * GS_PI, 3);
    arc_len = ray_length(-3, 0, -GS_PI / 2, GS_PI / 2, 3);
    exact = closed_len + 4 * arc_len;
    printf("exact lengths (bisection along rays): closed %.7f m, each open arc %.7f m, total %.7f m\n", closed_len,
           arc_len, exact);
    if (gs_surface_nurbs(&sa, &bump, &err) != GS_OK || gs_surface_nurbs(&sb, &cut, &err) != GS_OK) {
        printf("surface: %s\n", err.msg);
        return 1;
    }
    printf("curvature bounds (sampled): bump %.4f 1/m, cut %.4f 1/m\n", sa.kmax, sb.kmax);
    run_all(&sa, &sb, "in memory", eps_list, 4, exact, counts);

    /* the same patches written to IGES and read back: the same curves, also through the CLI */
    {
        gs_nurbs_model md, back;
        gs_nurbs_face f;
        char path[1024], cmd[4096], out[1 << 14];
        int i, de_bump = 0, de_cut = 0, rc, ok = 1;
        gs_nurbs_model_init(&md);
        gs_nurbs_model_init(&back);
        snprintf(path, sizeof path, "%s/patches.igs", gt_tmpdir());
        for (i = 0; i < 2; i++) {
            gs_nurbs_face_init(&f);
            ok &= gs_nurbs_surface_copy(&f.surf, i ? &cut : &bump, &err) == GS_OK;
            ok &= gs_nurbs_model_add_face(&md, &f, &err) == GS_OK;
        }
        ok &= gs_iges_write(path, &md, &err) == GS_OK;
        if (!gt_check(ok, "two patches written to %s", path) ||
            !gt_check(gs_iges_read(path, &back, NULL, NULL, NULL, &err) == GS_OK && back.nfaces == 2,
                      "read back: %d faces (%s)", back.nfaces, back.nfaces == 2 ? "ok" : err.msg)) {
            gs_nurbs_model_release(&md);
            gs_nurbs_model_release(&back);
            return gt_finish("test_ssi_nurbs");
        }
        de_bump = back.faces[0].surf_de;
        de_cut = back.faces[1].surf_de;
        printf("read back: bump patch surface DE %d, cutting patch surface DE %d\n", de_bump, de_cut);
        gt_check(gs_surface_nurbs(&sa, &back.faces[0].surf, &err) == GS_OK &&
                     gs_surface_nurbs(&sb, &back.faces[1].surf, &err) == GS_OK,
                 "surfaces of the read-back faces");
        run_all(&sa, &sb, "IGES", eps_list + 1, 1, exact, counts2);
        gt_check(counts2[0][0] == counts[1][0] && counts2[0][1] == counts[1][1] && counts2[0][2] == counts[1][2],
                 "IGES eps 1e-3: the same point counts as in memory (%zu %zu %zu vs %zu %zu %zu)", counts2[0][0],
                 counts2[0][1], counts2[0][2], counts[1][0], counts[1][1], counts[1][2]);
        snprintf(cmd, sizeof cmd, "%s ssi --a '%s#%d' --b '%s#%d' --eps 1e-3", gt_build_path("grecosim"), path, de_bump,
                 path, de_cut);
        rc = gt_run(cmd, out, sizeof out);
        printf("%s", out);
        gt_check(rc == 0 && strstr(out, "5 components, 0 tangential points") && strstr(out, ": closed, ") &&
                     !strstr(out, "EXCEEDS"),
                 "grecosim ssi --a FILE.igs#%d --b FILE.igs#%d: exit %d, 5 components, within eps", de_bump, de_cut,
                 rc);
        snprintf(cmd, sizeof cmd, "%s ssi --a '%s#999' --b '%s#%d' --eps 1e-3", gt_build_path("grecosim"), path, path,
                 de_cut);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strstr(out, "no surface entity with DE 999"), "FILE.igs#999: exit %d, %.*s", rc,
                 (int)strcspn(out, "\n"), out);
        gs_nurbs_model_release(&md);
        gs_nurbs_model_release(&back);
    }
    gs_nurbs_surface_release(&bump);
    gs_nurbs_surface_release(&cut);
    gt_cleanup_tmpdir();
    return gt_finish("test_ssi_nurbs");
}
