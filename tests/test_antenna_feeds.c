/*
 * Feeds (src/antenna/feed.c) against closed forms and integrals computed here:
 *  - every kind radiates 1 W: the gain integrated over the sphere (Gauss-Legendre in theta, 720
 *    phis) is 4 pi within 1e-3 (cos^4, cos:n=4,q=2, gaussian, short and half-wave dipoles);
 *  - the short dipole's gain is 1.5 broadside and 0 along its axis; the half-wave dipole's peak is
 *    1.641 (2.15 dBi: 4 / (pi (ln(2 pi gamma) - Ci(2 pi))) = 1.6409);
 *  - a table file sampled here from the balanced cos^4 field (1 x 5 deg grid) gives the paraboloid
 *    the directivity of cos:n=4 within 0.02 dB;
 *  - the Gaussian feed's paraboloid directivity within 0.25 dB of eps_ap (pi D/lambda)^2, eps_ap from
 *    the aperture-efficiency integral of its own gain (normalised here);
 *  - a malformed table is "FILE:LINE: why" (GS_ERR_PARSE), an irregular grid an error naming the point.
 */
#include "grecosim/antenna.h"
#include "antenna_ref.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double sphere_integral(const gs_feed *f)
{
    enum { NT = 400, NP = 720 };
    static double x[NT], w[NT];
    double s = 0;
    int i, j;
    ref_gauss(NT, x, w);
    for (i = 0; i < NT; i++) {
        double t = GS_PI * x[i];
        for (j = 0; j < NP; j++)
            s += w[i] * GS_PI * sin(t) * (2 * GS_PI / NP) * gs_feed_gain(f, gs_radar_dir(t, 2 * GS_PI * j / NP));
    }
    return s;
}

static gs_machine mach;

static double paraboloid_directivity(const char *fspec, gs_err *err, int *ok)
{
    gs_reflector r;
    gs_mesh mesh;
    gs_feed feed;
    gs_antenna ant;
    gs_ant_setup set;
    gs_vec3 z = gs_v3(0, 0, 1);
    double complex e[3];
    double d = 0;
    gs_mesh_init(&mesh);
    memset(&set, 0, sizeof set);
    set.m = &mach;
    set.render = gs_render_fast;
    set.freq_hz = GS_C0;
    set.ppw = 6;
    *ok = !gs_reflector_parse("paraboloid:d=30,f=12", &r, err) && !gs_reflector_build(&r, 0.01, &mesh, err) &&
          !gs_feed_parse(fspec, &feed, err) && !gs_feed_place(&feed, r.focus_m, gs_v3(0, 0, -1), GS_C0, err) &&
          !gs_antenna_prepare(&ant, &set, &mesh, NULL, &feed, err) &&
          !gs_antenna_field(&ant, &z, 1, 1, 1, GS_ANT_C, 1, e, err);
    if (*ok) {
        d = 10 * log10(gs_ant_gain(e));
        gs_antenna_release(&ant);
        gs_feed_release(&feed);
    }
    gs_mesh_release(&mesh);
    return d;
}

int main(void)
{
    static const char *specs[] = {"cos:n=4", "cos:n=4,q=2", "gaussian:taper=10,angle=32", "dipole:l=0.01",
                                  "dipole:l=0.5"};
    gs_err err;
    gs_feed f;
    size_t i;
    int ok;
    char path[1024], bad[1024];
    FILE *fp;

    gs_machine_default(&mach);
    for (i = 0; i < sizeof specs / sizeof *specs; i++) {
        double s;
        if (gs_feed_parse(specs[i], &f, &err) || gs_feed_place(&f, gs_v3(0, 0, 0), gs_v3(0, 0, 1), GS_C0, &err)) {
            gt_check(0, "%s: %s", specs[i], err.msg);
            continue;
        }
        s = sphere_integral(&f);
        gt_check(fabs(s / (4 * GS_PI) - 1) < 1e-3, "%s: gain integrated over the sphere %.6f x 4 pi (tol 1e-3)",
                 specs[i], s / (4 * GS_PI));
        if (i == 3)
            gt_check(fabs(gs_feed_gain(&f, gs_v3(0, 1, 0)) - 1.5) < 1e-4 && gs_feed_gain(&f, gs_v3(1, 0, 0)) < 1e-9,
                     "short dipole along x: gain %.5f broadside (1.5), %.2e along its axis (0)",
                     gs_feed_gain(&f, gs_v3(0, 1, 0)), gs_feed_gain(&f, gs_v3(1, 0, 0)));
        if (i == 4)
            gt_check(fabs(gs_feed_gain(&f, gs_v3(0, 1, 0)) - 1.6409) < 2e-3,
                     "half-wave dipole: peak gain %.4f (1.6409, 2.15 dBi)", gs_feed_gain(&f, gs_v3(0, 1, 0)));
        gs_feed_release(&f);
    }

    /* a table sampled from the balanced cos^4 field (the test's own, antenna_ref.h) */
    snprintf(path, sizeof path, "%s/cos4.txt", gt_tmpdir());
    fp = fopen(path, "w");
    if (fp) {
        ref_feed rf;
        int it, ip;
        rf.dipole = 0, rf.n = 4;
        ref_feed_frame(&rf, rv(0, 0, 0), rv(0, 0, 1));
        fprintf(fp, "# theta_deg phi_deg re_Et im_Et re_Ep im_Ep: balanced cos^4, any scale\n");
        for (it = 0; it <= 180; it++)
            for (ip = 0; ip < 72; ip++) {
                double t = it * GS_PI / 180, p = ip * 5 * GS_PI / 180;
                double complex e[3], et, ep;
                ref_v s = rv(sin(t) * cos(p), sin(t) * sin(p), cos(t));
                ref_feed_e(&rf, s, e);
                et = e[0] * cos(t) * cos(p) + e[1] * cos(t) * sin(p) - e[2] * sin(t);
                ep = -e[0] * sin(p) + e[1] * cos(p);
                fprintf(fp, "%d, %d, %.12g, %.12g, %.12g, %.12g\n", it, ip * 5, 3 * creal(et), 3 * cimag(et),
                        3 * creal(ep), 3 * cimag(ep));
            }
        fclose(fp);
    }
    {
        char spec[1100];
        double dc = paraboloid_directivity("cos:n=4", &err, &ok), dt;
        snprintf(spec, sizeof spec, "table:%s", path);
        dt = paraboloid_directivity(spec, &err, &ok);
        gt_check(ok && fabs(dt - dc) < 0.02, "paraboloid D 30 f/D 0.4: table:cos4 %.4f dBi, cos:n=4 %.4f dBi (tol 0.02)",
                 dt, dc);
    }

    /* the Gaussian feed against its own aperture-efficiency integral */
    {
        const double theta0 = 2 * atan(30.0 / 48), T = 10, A = 32 * GS_PI / 180;
        double norm = 0, sum = 0, h, eps, dref, dg;
        int k;
        for (k = 0; k <= 4000; k++) {
            double t = 0.5 * GS_PI * k / 4000;
            norm += (k == 0 || k == 4000 ? 1 : k % 2 ? 4 : 2) * pow(10, -0.1 * T * (t / A) * (t / A)) * sin(t);
        }
        norm *= 0.5 * GS_PI / 4000 / 3; /* G = 2 p(theta) / norm */
        h = theta0 / 2000;
        for (k = 0; k <= 2000; k++) {
            double t = k * h, g = 2 * pow(10, -0.1 * T * (t / A) * (t / A)) / norm;
            sum += (k == 0 || k == 2000 ? 1 : k % 2 ? 4 : 2) * sqrt(g) * tan(0.5 * t);
        }
        sum *= h / 3;
        eps = sum * sum / pow(tan(0.5 * theta0), 2);
        dref = 10 * log10(eps * pow(GS_PI * 30, 2));
        dg = paraboloid_directivity("gaussian:taper=10,angle=32", &err, &ok);
        gt_check(ok && fabs(dg - dref) < 0.25,
                 "gaussian 10 dB at 32 deg: directivity %.3f dBi, eps_ap (pi D/lambda)^2 %.3f dBi (eps_ap %.4f; tol 0.25)",
                 dg, dref, eps);
    }

    /* malformed tables */
    snprintf(bad, sizeof bad, "%s/bad.txt", gt_tmpdir());
    gt_write_file(bad, "0 0 1 0 0 0\n0 90 1 0 0 x\n");
    {
        char spec[1100];
        gs_status st;
        snprintf(spec, sizeof spec, "table:%s", bad);
        st = gs_feed_parse(spec, &f, &err);
        gt_check(st == GS_ERR_PARSE && strstr(err.msg, "bad.txt:2:"), "malformed table: %s", st ? err.msg : "accepted");
        gt_write_file(bad, "0 0 1 0 0 0\n0 180 1 0 0 0\n5 0 1 0 0 0\n7 180 1 0 0 0\n");
        st = gs_feed_parse(spec, &f, &err);
        gt_check(st == GS_ERR_PARSE && strstr(err.msg, "point 4"), "irregular grid: %s", st ? err.msg : "accepted");
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_antenna_feeds");
}
