/*
 * Antenna patterns from the feed's view (src/antenna) against an independent PO surface integral
 * by Gauss quadrature over the analytic surface (tests/antenna_ref.h), the thesis's validation
 * cases (6.5):
 *  - the symmetric paraboloid (D = 30 lambda, f/D = 0.4, cos^2 feed);
 *  - the offset paraboloid (D = 30 lambda, f = 18 lambda, h = 20 lambda, aimed at its centre),
 *    with its cross-polar peak;
 *  - a flat circular reflector (D = 10 lambda) with a short dipole 1.25 lambda in front of it (the
 *    image doubles the boresight field; nearer, the disc would span more than the 85 deg a
 *    perspective view may);
 *  - the spherical reflector (R = 40 lambda, D = 30 lambda, cos^6) with the feed at the paraxial
 *    focus (R/2) and at the best focus (found here by maximising the quadrature's boresight gain).
 * Compared: every point of the main beam above -3 dB, and every sidelobe peak of the reference
 * down to 35 dB below the peak, within 0.5 dB; the cross-polar peak within 1 dB.
 */
#include "grecosim/antenna.h"
#include "antenna_ref.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NPT 481

typedef struct cut {
    double t[NPT], co_ref[NPT], co_pix[NPT], cx_ref[NPT], cx_pix[NPT]; /* dB */
} cut;

static gs_machine mach;

static double dbv(double g) { return g > 0 ? 10 * log10(g) : -300; }

/* Compare one cut: the main beam pointwise above -3 dB, and the reference's sidelobe peaks above
 * -35 dB against the nearest local maximum of the pixel pattern (within 3 samples). */
static void compare(const char *name, const cut *c, double peak_ref)
{
    double worst_main = 0, worst_sl = 0;
    int i, nsl = 0, bad_sl = 0;
    for (i = 0; i < NPT; i++)
        if (c->co_ref[i] >= peak_ref - 3)
            worst_main = fmax(worst_main, fabs(c->co_pix[i] - c->co_ref[i]));
    for (i = 1; i + 1 < NPT; i++) {
        int j, best = -1;
        if (!(c->co_ref[i] > c->co_ref[i - 1] && c->co_ref[i] >= c->co_ref[i + 1]) || c->co_ref[i] < peak_ref - 35 ||
            c->co_ref[i] >= peak_ref - 3)
            continue;
        for (j = i - 3; j <= i + 3; j++)
            if (j > 0 && j + 1 < NPT && c->co_pix[j] > c->co_pix[j - 1] && c->co_pix[j] >= c->co_pix[j + 1] &&
                (best < 0 || abs(j - i) < abs(best - i)))
                best = j;
        nsl++;
        if (best < 0) {
            bad_sl++;
            printf("  %s: sidelobe at %.2f deg (%.2f dB) has no counterpart\n", name, c->t[i], c->co_ref[i] - peak_ref);
            continue;
        }
        worst_sl = fmax(worst_sl, fabs(c->co_pix[best] - c->co_ref[i]));
    }
    gt_check(worst_main <= 0.5, "%s: main beam above -3 dB within %.3f dB of the quadrature (tol 0.5)", name, worst_main);
    gt_check(nsl > 0 && bad_sl == 0 && worst_sl <= 0.5,
             "%s: %d sidelobe peaks down to -35 dB, worst %.3f dB from the quadrature (tol 0.5)", name, nsl, worst_sl);
}

/* Run one case: the reflector spec for src/antenna, the same surface for the reference, a feed. */
static void run_case(const char *name, const char *spec, const ref_refl *rs, const char *fspec, const ref_feed *rf,
                     gs_vec3 at, gs_vec3 aim, double tmax, int check_xpol, double *gpix_out)
{
    const double lambda = 1, freq = GS_C0 / lambda, k = 2 * GS_PI / lambda;
    gs_reflector r;
    gs_mesh mesh;
    gs_feed feed;
    gs_antenna ant;
    gs_ant_setup set;
    gs_err err;
    ref_pts rp;
    static cut cuts[2];
    static gs_vec3 dirs[2 * NPT];
    static double complex E[3 * 2 * NPT];
    double peak = -300, xref = -300, xpix = -300, pkpix = -300;
    int pl, i;

    gs_mesh_init(&mesh);
    memset(&set, 0, sizeof set);
    set.m = &mach;
    set.render = gs_render_fast;
    set.freq_hz = freq;
    set.ppw = 6;
    if (gs_reflector_parse(spec, &r, &err) || gs_reflector_build(&r, lambda / 100, &mesh, &err) ||
        gs_feed_parse(fspec, &feed, &err) || gs_feed_place(&feed, at, aim, freq, &err) ||
        gs_antenna_prepare(&ant, &set, &mesh, NULL, &feed, &err)) {
        gt_check(0, "%s: %s", name, err.msg);
        return;
    }
    for (pl = 0; pl < 2; pl++)
        for (i = 0; i < NPT; i++) {
            double t = -tmax + 2 * tmax * i / (NPT - 1), p = pl ? 90 : 0;
            double tr = fabs(t) * GS_PI / 180, pr = (t < 0 ? p + 180 : p) * GS_PI / 180;
            cuts[pl].t[i] = t;
            dirs[pl * NPT + i] = gs_radar_dir(tr, pr);
        }
    if (gs_antenna_field(&ant, dirs, 2 * NPT, 1, 1, GS_ANT_C, 2, E, &err)) {
        gt_check(0, "%s: %s", name, err.msg);
        return;
    }
    if (ref_pts_build(rs, rf, k, (int)ceil(3 * rs->a) + 16, (int)ceil(8 * GS_PI * rs->a) + 32, &rp)) {
        gt_check(0, "%s: out of memory", name);
        return;
    }
    for (pl = 0; pl < 2; pl++)
        for (i = 0; i < NPT; i++) {
            double t = cuts[pl].t[i], p = pl ? 90 : 0, gco, gcx;
            double tr = fabs(t) * GS_PI / 180, pr = (t < 0 ? p + 180 : p) * GS_PI / 180;
            double complex Er[3], co, cx;
            gs_vec3 d = dirs[pl * NPT + i];
            ref_field(&rp, rf, k, rv(d.x, d.y, d.z), 1, Er);
            ref_ludwig(Er, tr, pr, &gco, &gcx);
            cuts[pl].co_ref[i] = dbv(gco);
            cuts[pl].cx_ref[i] = dbv(gcx);
            gs_ant_ludwig3(E + 3 * (pl * NPT + i), tr, pr, &co, &cx);
            cuts[pl].co_pix[i] = dbv(2 * GS_PI * creal(co * conj(co)) / GS_ETA0);
            cuts[pl].cx_pix[i] = dbv(2 * GS_PI * creal(cx * conj(cx)) / GS_ETA0);
            peak = fmax(peak, cuts[pl].co_ref[i]);
            pkpix = fmax(pkpix, cuts[pl].co_pix[i]);
            xref = fmax(xref, cuts[pl].cx_ref[i]);
            xpix = fmax(xpix, cuts[pl].cx_pix[i]);
        }
    printf("%s: peak %.3f dBi (quadrature %.3f dBi, %zu points; feed's view %dx%d, %zu pixels)\n", name, pkpix, peak,
           rp.n, ant.view.width, ant.view.height, ant.px.n);
    for (pl = 0; pl < 2; pl++) {
        char nm[128];
        snprintf(nm, sizeof nm, "%s, phi %d", name, pl ? 90 : 0);
        compare(nm, &cuts[pl], peak);
    }
    if (check_xpol)
        gt_check(fabs((xpix - pkpix) - (xref - peak)) <= 1.0,
                 "%s: cross-polar peak %.2f dB below the co-polar peak, quadrature %.2f dB (tol 1 dB)", name,
                 xpix - pkpix, xref - peak);
    if (gpix_out)
        *gpix_out = pkpix;
    ref_pts_free(&rp);
    gs_antenna_release(&ant);
    gs_feed_release(&feed);
    gs_mesh_release(&mesh);
}

/* The quadrature's boresight gain of the sphere cap fed from (0, 0, zf). */
static double sphere_boresight(const ref_refl *rs, double n, double zf)
{
    ref_feed rf;
    ref_pts rp;
    double complex E[3];
    double gco, gcx, k = 2 * REF_PI;
    rf.dipole = 0;
    rf.n = n;
    ref_feed_frame(&rf, rv(0, 0, zf), rv(0, 0, 0));
    if (ref_pts_build(rs, &rf, k, 60, 420, &rp))
        return 0;
    ref_field(&rp, &rf, k, rv(0, 0, 1), 1, E);
    ref_ludwig(E, 0, 0, &gco, &gcx);
    ref_pts_free(&rp);
    return gco;
}

int main(void)
{
    ref_refl rs;
    ref_feed rf;
    gs_machine_default(&mach);

    /* symmetric paraboloid */
    memset(&rs, 0, sizeof rs);
    rs.kind = REF_PARABOLOID, rs.f = 12, rs.a = 15, rs.yc = 0;
    rf.dipole = 0, rf.n = 2;
    ref_feed_frame(&rf, rv(0, 0, 12), rv(0, 0, 0));
    run_case("paraboloid D 30, f/D 0.4, cos^2", "paraboloid:d=30,f=12", &rs, "cos:n=2", &rf, gs_v3(0, 0, 12),
             gs_v3(0, 0, -1), 12, 0, NULL);

    /* offset paraboloid, aimed at the reflector's centre (0, h, h^2 / 4f) */
    rs.kind = REF_PARABOLOID, rs.f = 18, rs.a = 15, rs.yc = 20;
    ref_feed_frame(&rf, rv(0, 0, 18), rv(0, 20, 400.0 / 72));
    run_case("offset paraboloid D 30, f 18, h 20, cos^2", "paraboloid:d=30,f=18,offset=20", &rs, "cos:n=2", &rf,
             gs_v3(0, 0, 18), gs_v3(0, 20, 400.0 / 72 - 18), 12, 1, NULL);

    /* flat disc with a short dipole lambda/4 in front */
    rs.kind = REF_FLAT, rs.a = 5, rs.yc = 0;
    rf.dipole = 1;
    ref_feed_frame(&rf, rv(0, 0, 1.25), rv(0, 0, 0));
    run_case("disc D 10 + short dipole at 1.25 lambda", "disc:d=10", &rs, "dipole:l=0.01", &rf, gs_v3(0, 0, 1.25),
             gs_v3(0, 0, -1), 40, 0, NULL);

    /* spherical reflector: paraxial and best focus */
    {
        double lo, hi, g1, g2, x1, x2, zb, gpar = 0, gbest = 0;
        const double gr = 0.6180339887498949;
        int it;
        rs.kind = REF_SPHERE, rs.R = 40, rs.a = 15, rs.yc = 0;
        rf.dipole = 0, rf.n = 6;
        ref_feed_frame(&rf, rv(0, 0, 20), rv(0, 0, 0));
        run_case("sphere R 40, D 30, cos^6 at the paraxial focus", "sphere-cap:d=30,r=40", &rs, "cos:n=6", &rf,
                 gs_v3(0, 0, 20), gs_v3(0, 0, -1), 12, 0, &gpar);
        /* best focus between the marginal focus R - R/(2 cos alpha) and the paraxial one R/2 */
        lo = 40 - 40 / (2 * cos(asin(15.0 / 40))) - 0.5;
        hi = 20.5;
        x1 = hi - gr * (hi - lo);
        x2 = lo + gr * (hi - lo);
        g1 = sphere_boresight(&rs, 6, x1);
        g2 = sphere_boresight(&rs, 6, x2);
        for (it = 0; it < 25; it++) {
            if (g1 > g2) {
                hi = x2, x2 = x1, g2 = g1;
                x1 = hi - gr * (hi - lo);
                g1 = sphere_boresight(&rs, 6, x1);
            } else {
                lo = x1, x1 = x2, g1 = g2;
                x2 = lo + gr * (hi - lo);
                g2 = sphere_boresight(&rs, 6, x2);
            }
        }
        zb = 0.5 * (lo + hi);
        ref_feed_frame(&rf, rv(0, 0, zb), rv(0, 0, 0));
        {
            char nm[96];
            snprintf(nm, sizeof nm, "sphere R 40, D 30, cos^6 at the best focus z = %.3f", zb);
            run_case(nm, "sphere-cap:d=30,r=40", &rs, "cos:n=6", &rf, gs_v3(0, 0, zb), gs_v3(0, 0, -1), 12, 0, &gbest);
        }
        gt_check(gbest > gpar + 0.1, "sphere: best focus (z = %.3f lambda) gains %.2f dB over the paraxial focus (R/2)",
                 zb, gbest - gpar);
    }
    return gt_finish("test_antenna_patterns");
}
