/*
 * Blockage (REFERENCES section 8) of a focus-fed paraboloid (D = 30 lambda, f/D = 0.4, cos^2),
 * src/antenna's masks (blockers in the feed's view; blockers seen from the boresight) against the
 * GO aperture integral computed here with the shadows removed (aperture field sqrt(G_f(theta')) /
 * r' on a lambda/10 grid of the aperture plane):
 *  - a central disc of d/D = 0.1 and 0.2 in the focal plane: the boresight gain change within
 *    0.1 dB of the aperture integral's 20 log10 |int_unshadowed E_a| / |int E_a|;
 *  - three and four struts of width lambda from the rim to a ring of radius D/20 at the focal
 *    plane: the first two sidelobes on each side of the cuts in the struts' planes (3 struts at 90,
 *    210, 330 deg: phi = 90 and 30; 4 at 45 .. 315: phi = 45 and 135) within 1 dB of the
 *    aperture integral's with the struts' shadows (a point is shadowed when the ray from the feed
 *    to it, or its reflected ray along +z, passes within w/2 of a strut's axis).
 */
#include "grecosim/antenna.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define NPT 241
#define TMAX 8.0

static const double lam = 1, D = 30, fl = 12, nexp = 2;

/* Distance between segments p0-p1 and q0-q1 (clamped closest points, sampled on the first). */
static double seg_dist(gs_vec3 p0, gs_vec3 p1, gs_vec3 q0, gs_vec3 q1)
{
    gs_vec3 u = gs_v3_sub(p1, p0), v = gs_v3_sub(q1, q0), w = gs_v3_sub(p0, q0);
    double a = gs_v3_dot(u, u), b = gs_v3_dot(u, v), c = gs_v3_dot(v, v), d = gs_v3_dot(u, w), e = gs_v3_dot(v, w);
    double den = a * c - b * b, s, t;
    s = den > 1e-14 ? (b * e - c * d) / den : 0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    t = (b * s + e) / c;
    if (t < 0) {
        t = 0;
        s = -d / a;
    } else if (t > 1) {
        t = 1;
        s = (b - d) / a;
    }
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    return gs_v3_norm(gs_v3_sub(gs_v3_add(p0, gs_v3_scale(u, s)), gs_v3_add(q0, gs_v3_scale(v, t))));
}

typedef struct strut {
    gs_vec3 a, b;
} strut;

/* The aperture integral's far field (scalar, relative) at (t, p), with the mask. */
typedef struct apgrid {
    size_t n;
    double x[100000], y[100000], amp[100000];
} apgrid;
static apgrid g;

static void grid_build(double disc_d, const strut *st, int nst, double w)
{
    const double h = lam / 10, a = 0.5 * D;
    int i, j, m = (int)(D / h);
    g.n = 0;
    for (i = 0; i < m; i++)
        for (j = 0; j < m; j++) {
            double x = -a + (i + 0.5) * h, y = -a + (j + 0.5) * h, r2 = x * x + y * y, z, rp, tp;
            gs_vec3 P, F = gs_v3(0, 0, fl);
            int k, shadow = 0;
            if (r2 > a * a || r2 < 0.25 * disc_d * disc_d)
                continue;
            z = r2 / (4 * fl);
            P = gs_v3(x, y, z);
            for (k = 0; k < nst && !shadow; k++)
                shadow = seg_dist(F, P, st[k].a, st[k].b) < 0.5 * w ||
                         seg_dist(P, gs_v3(x, y, z + 3 * fl), st[k].a, st[k].b) < 0.5 * w;
            if (shadow)
                continue;
            rp = fl + z;
            tp = 2 * atan(sqrt(r2) / (2 * fl));
            g.x[g.n] = x;
            g.y[g.n] = y;
            g.amp[g.n] = sqrt(2 * (nexp + 1) * pow(cos(tp), nexp)) / rp;
            g.n++;
        }
}

static double complex grid_field(double t, double p)
{
    const double k = 2 * GS_PI / lam;
    double complex s = 0;
    size_t q;
    double u = sin(t) * cos(p), v = sin(t) * sin(p);
    for (q = 0; q < g.n; q++)
        s += g.amp[q] * cexp(I * k * (u * g.x[q] + v * g.y[q]));
    return s;
}

/* The first two sidelobes (dB from the cut's peak) on each side of a cut, out[4]. */
static int two_sidelobes(const double *gdb, double out[4])
{
    int c = NPT / 2, side, found = 0;
    double pk = gdb[c];
    for (side = -1; side <= 1; side += 2) {
        int j = c, n = 0;
        while (n < 2) {
            /* down to the next minimum, up to the next maximum */
            while (j + 2 * side >= 0 && j + 2 * side < NPT && gdb[j + side] <= gdb[j])
                j += side;
            while (j + 2 * side >= 0 && j + 2 * side < NPT && gdb[j + side] >= gdb[j])
                j += side;
            if (j + 2 * side < 0 || j + 2 * side >= NPT)
                break;
            out[(side > 0 ? 2 : 0) + n] = gdb[j] - pk;
            n++;
            found++;
        }
    }
    return found;
}

static gs_machine mach;

/* The pixel method's boresight gain (blocked and unblocked) and the two cuts (dB). */
static int pixel_run(const gs_mesh *refl, const gs_mesh *blk, const double phis[2], double *gb, double *gu,
                     double cuts[2][NPT])
{
    gs_feed feed;
    gs_antenna ant;
    gs_ant_setup set;
    gs_err err;
    static gs_vec3 dirs[2 * NPT + 1];
    static double complex E[3 * (2 * NPT + 1)];
    int pl, i;
    memset(&set, 0, sizeof set);
    set.m = &mach;
    set.render = gs_render_fast;
    set.freq_hz = GS_C0 / lam;
    set.ppw = 8;
    if (gs_feed_parse("cos:n=2", &feed, &err) || gs_feed_place(&feed, gs_v3(0, 0, fl), gs_v3(0, 0, -1), set.freq_hz, &err) ||
        gs_antenna_prepare(&ant, &set, refl, blk, &feed, &err)) {
        gt_check(0, "prepare: %s", err.msg);
        return -1;
    }
    for (pl = 0; pl < 2; pl++)
        for (i = 0; i < NPT; i++) {
            double t = -TMAX + 2 * TMAX * i / (NPT - 1), p = phis[pl];
            dirs[pl * NPT + i] = gs_radar_dir(fabs(t) * GS_PI / 180, (t < 0 ? p + 180 : p) * GS_PI / 180);
        }
    dirs[2 * NPT] = gs_v3(0, 0, 1);
    gs_antenna_field(&ant, dirs, 2 * NPT + 1, 1, 1, GS_ANT_C, 2, E, &err);
    *gb = gs_ant_gain(E + 3 * 2 * NPT);
    for (pl = 0; pl < 2; pl++)
        for (i = 0; i < NPT; i++)
            cuts[pl][i] = 10 * log10(gs_ant_gain(E + 3 * (pl * NPT + i)));
    gs_antenna_field(&ant, &dirs[2 * NPT], 1, 0, 1, GS_ANT_C, 1, E, &err);
    *gu = gs_ant_gain(E);
    gs_antenna_release(&ant);
    gs_feed_release(&feed);
    return 0;
}

int main(void)
{
    gs_reflector r;
    gs_mesh refl;
    gs_err err;
    int c;
    gs_machine_default(&mach);
    gs_mesh_init(&refl);
    if (gs_reflector_parse("paraboloid:d=30,f=12", &r, &err) || gs_reflector_build(&r, lam / 100, &refl, &err)) {
        gt_check(0, "%s", err.msg);
        return gt_finish("test_antenna_blockage");
    }
    /* central discs */
    for (c = 0; c < 2; c++) {
        const double dd = (c ? 0.2 : 0.1) * D;
        char spec[96];
        gs_nurbs_model md;
        gs_mesh blk;
        double gb, gu, ref0, ref1, cuts[2][NPT];
        const double phis[2] = {0, 90};
        gs_nurbs_model_init(&md);
        gs_mesh_init(&blk);
        snprintf(spec, sizeof spec, "disc:d=%g,at=0,0,%g", dd, fl);
        if (gs_blocker_add(spec, &md, &err) || gs_nurbs_model_tessellate(&md, lam / 100, &blk, NULL, &err) ||
            pixel_run(&refl, &blk, phis, &gb, &gu, cuts)) {
            gt_check(0, "%s: %s", spec, err.msg);
            continue;
        }
        grid_build(0, NULL, 0, 0);
        ref0 = cabs(grid_field(0, 0));
        grid_build(dd, NULL, 0, 0);
        ref1 = cabs(grid_field(0, 0));
        gt_check(fabs(10 * log10(gb / gu) - 20 * log10(ref1 / ref0)) < 0.1,
                 "disc d/D %.1f: boresight gain change %.3f dB, aperture integral with the shadow removed %.3f dB "
                 "(uniform aperture (1-(d/D)^2)^2: %.3f dB; tol 0.1)",
                 dd / D, 10 * log10(gb / gu), 20 * log10(ref1 / ref0), 20 * log10(1 - (dd / D) * (dd / D)));
        gs_nurbs_model_release(&md);
        gs_mesh_release(&blk);
    }
    /* struts */
    for (c = 3; c <= 4; c++) {
        const double w = 1.0, a = 0.5 * D, rs = D / 20;
        strut st[4];
        gs_nurbs_model md;
        gs_mesh blk;
        double gb, gu, cuts[2][NPT], none[2][NPT], refc[2][NPT];
        const double phis[2] = {c == 3 ? 90 : 45, c == 3 ? 30 : 135};
        int i, pl;
        gs_nurbs_model_init(&md);
        gs_mesh_init(&blk);
        for (i = 0; i < c; i++) {
            double psi = (c == 3 ? 90 + 120 * i : 45 + 90 * i) * GS_PI / 180;
            char spec[160];
            st[i].a = gs_v3(a * cos(psi), a * sin(psi), a * a / (4 * fl));
            st[i].b = gs_v3(rs * cos(psi), rs * sin(psi), fl);
            snprintf(spec, sizeof spec, "from=%.17g,%.17g,%.17g,to=%.17g,%.17g,%.17g,w=%g", st[i].a.x, st[i].a.y,
                     st[i].a.z, st[i].b.x, st[i].b.y, st[i].b.z, w);
            if (gs_strut_add(spec, &md, &err))
                gt_check(0, "%s: %s", spec, err.msg);
        }
        if (gs_nurbs_model_tessellate(&md, lam / 100, &blk, NULL, &err) || pixel_run(&refl, &blk, phis, &gb, &gu, cuts) ||
            pixel_run(&refl, NULL, phis, &gb, &gu, none)) {
            gt_check(0, "struts: %s", err.msg);
            continue;
        }
        grid_build(0, st, c, w);
        for (pl = 0; pl < 2; pl++)
            for (i = 0; i < NPT; i++) {
                double t = -TMAX + 2 * TMAX * i / (NPT - 1), p = phis[pl];
                double complex f = grid_field(fabs(t) * GS_PI / 180, (t < 0 ? p + 180 : p) * GS_PI / 180);
                refc[pl][i] = 20 * log10(cabs(f));
            }
        for (pl = 0; pl < 2; pl++) {
            double sp[4], sr[4], s0[4], worst = 0;
            int k, np = two_sidelobes(cuts[pl], sp), nr = two_sidelobes(refc[pl], sr);
            two_sidelobes(none[pl], s0);
            for (k = 0; k < 4; k++)
                worst = fmax(worst, fabs(sp[k] - sr[k]));
            printf("  (sidelobes found: %d pixel, %d aperture)\n", np, nr);
            gt_check(np == 4 && nr == 4 && worst <= 1.0,
                     "%d struts, phi %g: first two sidelobes (left, right) %.2f %.2f | %.2f %.2f dB, aperture integral "
                     "%.2f %.2f | %.2f %.2f dB, without struts %.2f %.2f | %.2f %.2f dB: worst %.2f dB (tol 1)",
                     c, phis[pl], sp[1], sp[0], sp[2], sp[3], sr[1], sr[0], sr[2], sr[3], s0[1], s0[0], s0[2], s0[3],
                     worst);
        }
        gs_nurbs_model_release(&md);
        gs_mesh_release(&blk);
    }
    gs_mesh_release(&refl);
    return gt_finish("test_antenna_blockage");
}
