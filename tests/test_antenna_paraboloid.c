/*
 * Paraboloids fed from the focus by balanced cos^n feeds (REFERENCES section 8), through the
 * accelerator's perspective feed's view (src/antenna):
 *  - the pixel area sum r^2 dOmega / |n . r_hat| against the exact area of the paraboloid,
 *    (8 pi f^2 / 3) ((1 + (D / 4f)^2)^{3/2} - 1);
 *  - spillover efficiency against its closed form 1 - cos^{n+1}(theta_0);
 *  - boresight directivity against eps_ap (pi D / lambda)^2 with eps_ap from the aperture-
 *    efficiency integral cot^2(theta_0/2) |int_0^theta_0 sqrt(G_f) tan(theta'/2) dtheta'|^2,
 *    computed here by Simpson's rule.
 * D = 30 and 60 lambda, f/D = 0.3, 0.4, 0.5, n = 2, 4, 6, 8; and the deep dishes f/D = 0.25 and 0.2
 * (rim at 90 and 102.7 deg from the axis: the feed's view is a cube map, src/antenna/antenna.c),
 * where the forward-hemisphere feed's integrals stop at 90 deg.
 */
#include "grecosim/antenna.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* eps_ap by Simpson's rule (2000 intervals). */
static double eps_ap_integral(double n, double theta0)
{
    const int N = 2000;
    double sum = 0, h = fmin(theta0, 0.5 * GS_PI) / N, c; /* G_f = 0 beyond 90 deg */
    int i;
    for (i = 0; i <= N; i++) {
        double t = i * h, g = 2 * (n + 1) * pow(cos(t), n);
        sum += (i == 0 || i == N ? 1 : i % 2 ? 4 : 2) * sqrt(g) * tan(0.5 * t);
    }
    sum *= h / 3;
    c = 1 / tan(0.5 * theta0);
    return c * c * sum * sum;
}

int main(void)
{
    const double lambda = 1.0, freq = GS_C0 / lambda, Ds[] = {30, 60};
    const double fds[] = {0.3, 0.4, 0.5, 0.25, 0.2};
    const double ns[] = {2, 4, 6, 8};
    gs_machine m;
    int a, b, di;
    double worst_d = 0, worst_s = 0, worst_area = 0;

    gs_machine_default(&m);
    for (di = 0; di < 2; di++)
    for (a = 0; a < 5; a++) {
        const double D = Ds[di] * lambda;
        const double f = fds[a] * D, theta0 = 2 * atan(D / (4 * f));
        const double area_exact = 8 * GS_PI * f * f / 3 * (pow(1 + (D / (4 * f)) * (D / (4 * f)), 1.5) - 1);
        char spec[128];
        gs_reflector r;
        gs_mesh mesh;
        gs_err err;
        snprintf(spec, sizeof spec, "paraboloid:d=%g,f=%g", D, f);
        gs_mesh_init(&mesh);
        if (gs_reflector_parse(spec, &r, &err) || gs_reflector_build(&r, lambda / 100, &mesh, &err)) {
            gt_check(0, "%s: %s", spec, err.msg);
            continue;
        }
        for (b = 0; b < 4; b++) {
            char fspec[64];
            gs_feed feed;
            gs_antenna ant;
            gs_ant_setup set;
            gs_vec3 dir = gs_v3(0, 0, 1);
            double complex e[3];
            double dmeas, dref, es_ref;
            snprintf(fspec, sizeof fspec, "cos:n=%g", ns[b]);
            memset(&set, 0, sizeof set);
            set.m = &m;
            set.render = gs_render_fast;
            set.freq_hz = freq;
            set.ppw = 6;
            if (gs_feed_parse(fspec, &feed, &err) || gs_feed_place(&feed, r.focus_m, gs_v3(0, 0, -1), freq, &err) ||
                gs_antenna_prepare(&ant, &set, &mesh, NULL, &feed, &err) ||
                gs_antenna_field(&ant, &dir, 1, 1, 1, GS_ANT_C, 2, e, &err)) {
                gt_check(0, "%s %s: %s", spec, fspec, err.msg);
                continue;
            }
            dmeas = 10 * log10(gs_ant_gain(e));
            dref = 10 * log10(eps_ap_integral(ns[b], theta0) * (GS_PI * D / lambda) * (GS_PI * D / lambda));
            es_ref = 1 - pow(fmax(0.0, cos(theta0)), ns[b] + 1);
            if (b == 0) {
                gt_check(fabs(ant.area_m2 / area_exact - 1) < 0.003,
                         "D %g f/D %.2f: pixel area sum %.3f m^2, exact paraboloid %.3f m^2: %+.3f%% (tol 0.3%%; view "
                         "%dx%d, %d view%s, %zu pixels)",
                         D, fds[a], ant.area_m2, area_exact, 100 * (ant.area_m2 / area_exact - 1), ant.view.width,
                         ant.view.height, ant.nviews, ant.nviews > 1 ? "s of a cube map" : "", ant.px.n);
                worst_area = fmax(worst_area, fabs(ant.area_m2 / area_exact - 1));
            }
            gt_check(fabs(ant.eps_s - es_ref) < 0.01, "D %g f/D %.2f n %g: spillover eff %.4f, closed form %.4f (tol 0.01)",
                     D, fds[a], ns[b], ant.eps_s, es_ref);
            gt_check(fabs(dmeas - dref) < 0.25,
                     "D %g f/D %.2f n %g: directivity %.3f dBi, eps_ap (pi D/lambda)^2 = %.3f dBi (eps_ap %.4f): %+.3f dB "
                     "(tol 0.25)",
                     D, fds[a], ns[b], dmeas, dref, eps_ap_integral(ns[b], theta0), dmeas - dref);
            worst_d = fmax(worst_d, fabs(dmeas - dref));
            worst_s = fmax(worst_s, fabs(ant.eps_s - es_ref));
            gs_antenna_release(&ant);
            gs_feed_release(&feed);
        }
        gs_mesh_release(&mesh);
    }
    printf("worst: directivity %.3f dB, spillover %.4f, area %.3f%%\n", worst_d, worst_s, 100 * worst_area);
    return gt_finish("test_antenna_paraboloid");
}
