/*
 * The PO integral on an OpenCL device (gs_po_integral_cl) against the C sum (gs_po_integral) on
 * every built-in target, 3 aspects x 5 frequencies 2..12 GHz, images 96..192 pixels, both
 * quadratures: sigma within 1e-4 relative, and two runs bit-identical.  The results are not
 * bit-identical to the C sum: the device adds the pixels in another order (strided lanes, then
 * the lanes' partials) and uses its own sin/cos (OpenCL allows 4 ulp in double).  Then a timing
 * printout (not checked) of C vs OpenCL on a ~1024 x 1024 frame at 64 frequencies.  Skips (77) in
 * a build without OpenCL or where no platform or device is found.
 *
 * The uniform-sweep entry point (gs_po_integral_sweep_cl: the phase and sinc recurrences of
 * po_sweep.c on the device) against the C direct sum on the same targets x aspects x a 64- and a
 * 300-frequency sweep 2..12 GHz, both quadratures: sigma within 1e-4 relative and two runs
 * bit-identical.  Not bit-identical to the C sum: the terms come from the recurrence (seeded by
 * the device's sincos), and the pixels are added in another order (vector slots of a work-item's
 * block, then the work-items).
 */
#include "testutil.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "grecosim/greco.h"
#include "grecosim/po_cl.h"
#include "grecosim/targets.h"

/* No LeakSanitizer suppression: under SANITIZE=address,undefined with PoCL 3.1 and the ocl-icd
 * loader, LSan reported no leaks (other ICDs may: then suppress only theirs, e.g.
 * __lsan_default_suppressions returning "leak:libpocl\nleak:libOpenCL\n"). */

#define NF 5
/* double devices; float devices (no cl_khr_fp64, or GS_CL_FP32=1) round each pixel's phase to a
 * float and measured up to ~1.3e-3 on sidelobes, so they get 1e-2 (and a warning) */
#define TOL_FP64 1e-4
#define TOL_FP32 1e-2

static const double aspects[][2] = {{20, 10}, {75, 140}, {130, 290}};
#define NASPECT (sizeof aspects / sizeof aspects[0])
/* the sweeps: 64 and 300 uniform frequencies 2..12 GHz */
static const size_t sweep_nf[] = {64, 300};
#define NSWEEP 2
#define SWEEP_MAX 300

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double sigma_of(double complex I_po, double f)
{
    double lambda = GS_C0 / f;
    return 4 * GS_PI / (lambda * lambda) * (creal(I_po) * creal(I_po) + cimag(I_po) * cimag(I_po));
}

/* The kernels' own sin/cos (gs_sincos8, through the gs_trig_check kernel) against libm on 2^20
 * arguments: uniform in +-1e5 rad, within 1e-9 of multiples of pi/2 (where the reduced argument is
 * tiny), tiny and zero values, and beyond the fast path's 1e6 rad (the built-in sincos).  The
 * bound, 4e-16 absolute (and 4e-16 relative below pi/4), is the reduction's rounding (x - n P1
 * exact, one rounding in - n P2), the series' (< 3e-19 truncation, ~1 ulp of Horner rounding)
 * and libm's own (< 1 ulp). */
static void check_trig(gs_cl *cl)
{
    enum { NT = 1 << 20 };
    double *x = malloc(3 * NT * sizeof *x), *s = x + NT, *c = x + 2 * NT, worst = 0, worst_rel = 0, at = 0, at_rel = 0;
    uint64_t rs = 777;
    gs_err err = {{0}};
    size_t i, nzero = 0, zero_bad = 0;
    if (!x) {
        gt_check(0, "trig check: out of memory");
        return;
    }
    for (i = 0; i < NT; i++) {
        switch (i % 8) {
        case 0: case 1: case 2: case 3: x[i] = gt_urange(&rs, -1e5, 1e5); break;
        case 4: x[i] = (double)gt_rand_range(&rs, -60000, 60000) * (GS_PI / 2) + gt_urange(&rs, -1e-9, 1e-9); break;
        case 5: x[i] = gt_urange(&rs, -1, 1) * pow(10.0, -(double)(i % 300)); break;
        case 6: x[i] = gt_urange(&rs, -GS_PI / 4, GS_PI / 4); break;
        default: x[i] = i % 64 == 7 ? 0.0 : gt_urange(&rs, -3e6, 3e6); break;
        }
    }
    x[NT - 1] = 1e6;
    x[NT - 2] = -1e6;
    x[NT - 3] = 1.0000001e6;
    if (gs_cl_trig_check(cl, x, NT, s, c, &err) != GS_OK) {
        gt_check(0, "trig check: %s", err.msg);
        free(x);
        return;
    }
    for (i = 0; i < NT; i++) {
        double es = fabs(s[i] - sin(x[i])), ec = fabs(c[i] - cos(x[i])), e = es > ec ? es : ec;
        if (!(e <= worst)) {
            worst = e;
            at = x[i];
        }
        if (fabs(x[i]) <= GS_PI / 4 && x[i] != 0) {
            double r = es / fabs(sin(x[i]));
            if (!(r <= worst_rel)) {
                worst_rel = r;
                at_rel = x[i];
            }
        } else if (x[i] == 0) {
            nzero++;
            zero_bad += !(s[i] == 0 && c[i] == 1);
        }
    }
    gt_check(nzero > 0 && zero_bad == 0, "kernel sin/cos of 0: exactly (0, 1) for %zu of %zu zeros", nzero - zero_bad, nzero);
    gt_check(worst <= 4e-16, "kernel sin/cos vs libm on %d arguments to 3e6 rad: worst absolute error %.2e (<= 4e-16) at x = %.17g",
             NT, worst, at);
    gt_check(worst_rel <= 4e-16, "kernel sin vs libm for |x| <= pi/4: worst relative error %.2e (<= 4e-16) at x = %.17g",
             worst_rel, at_rel);
    free(x);
}

static int frame_of(const gs_mesh *m, double th, double ph, int res, gs_po_frame *pf)
{
    gs_view_req req = {0, 0, res, 4096, 2};
    gs_machine mach;
    gs_view v;
    gs_frame fb = {0};
    gs_err err = {{0}};
    int rc = 0;
    gs_machine_default(&mach);
    if (gs_view_fit(&v, m, th * GS_PI / 180, ph * GS_PI / 180, &req, NULL, &err) ||
        gs_render_fast(&mach, m, &v, &fb, NULL, &err) || gs_po_frame_decode(pf, &fb, &v, 1, &err)) {
        printf("render/decode: %s\n", err.msg);
        rc = -1;
    }
    gs_frame_release(&fb);
    return rc;
}

int main(void)
{
    static const int res[NASPECT] = {96, 144, 192};
    double freq[NF], worst[2] = {0, 0}, t_open, TOL;
    const char *worst_at[2] = {"", ""};
    char worst_buf[2][128];
    const gs_target_info *t;
    gs_cl *cl = NULL;
    gs_err err = {{0}};
    gs_po_frame pf, small;
    double complex keep[2][NF];
    size_t i, ncase = 0, nsame = 0;
    int q, same_all = 1, keep_set = 0, sw_same_all = 1;
    double sw_worst[2] = {0, 0};
    char sw_worst_at[2][160] = {"", ""};
    size_t sw_ncase = 0, sw_nsame = 0;
    static double complex swc[SWEEP_MAX], sw1[SWEEP_MAX], sw2[SWEEP_MAX];
    static double swf[SWEEP_MAX];

#ifndef GS_HAVE_OPENCL
    return gt_skip("this build has no OpenCL (install ocl-icd-opencl-dev and an ICD such as pocl-opencl-icd)");
#endif
    t_open = now_s();
    if (gs_cl_open(&cl, &err) != GS_OK) {
        char why[700];
        snprintf(why, sizeof why, "no OpenCL platform or device usable: %s", err.msg);
        return gt_skip(why);
    }
    printf("OpenCL device: %s (%s), opened in %.3f s (program from source or the binary cache)\n",
           gs_cl_device_name(cl), gs_cl_fp64(cl) ? "double, cl_khr_fp64" : "float with compensated sums",
           now_s() - t_open);
    TOL = gs_cl_fp64(cl) ? TOL_FP64 : TOL_FP32;
    if (!gs_cl_fp64(cl))
        printf("warning: float device: tolerance %g instead of %g\n", TOL_FP32, TOL_FP64);
    if (gs_cl_fp64(cl))
        check_trig(cl);
    for (i = 0; i < NF; i++)
        freq[i] = 2e9 + 2.5e9 * (double)i;
    gs_po_frame_init(&pf);
    gs_po_frame_init(&small);

    for (t = gs_targets_list(); t->name; t++) {
        gs_mesh mesh;
        size_t a;
        gs_mesh_init(&mesh);
        if (gs_target_build(t->name, GS_C0 / freq[NF - 1] / 30.0, &mesh, &err) != GS_OK) {
            gt_check(0, "build %s: %s", t->name, err.msg);
            gs_mesh_release(&mesh);
            continue;
        }
        for (a = 0; a < NASPECT; a++) {
            if (frame_of(&mesh, aspects[a][0], aspects[a][1], res[a], &pf)) {
                gt_check(0, "%s (%g,%g): frame", t->name, aspects[a][0], aspects[a][1]);
                continue;
            }
            for (q = 0; q < 2; q++) {
                gs_quad quad = q ? GS_QUAD_PLAIN : GS_QUAD_SINC;
                double complex Ic[NF], I1[NF], I2[NF];
                gs_po_integral(&pf, quad, freq, NF, Ic);
                if (gs_po_integral_cl(cl, &pf, quad, freq, NF, I1, &err) != GS_OK ||
                    gs_po_integral_cl(cl, &pf, quad, freq, NF, I2, &err) != GS_OK) {
                    gt_check(0, "%s: OpenCL integral: %s", t->name, err.msg);
                    continue;
                }
                for (i = 0; i < NF; i++) {
                    double sc = sigma_of(Ic[i], freq[i]), sl = sigma_of(I1[i], freq[i]);
                    double r = fabs(sl - sc) / sc;
                    ncase++;
                    if (!(r <= worst[q])) {
                        worst[q] = r;
                        snprintf(worst_buf[q], sizeof worst_buf[q], "%s (%g,%g) %zu px %.1f GHz sigma %.6e m^2",
                                 t->name, aspects[a][0], aspects[a][1], pf.n, freq[i] / 1e9, sc);
                        worst_at[q] = worst_buf[q];
                    }
                    if (!(r <= TOL))
                        gt_check(0, "%s (%g,%g) %s %.1f GHz: sigma C %.9e, OpenCL %.9e, rel %.2e", t->name,
                                 aspects[a][0], aspects[a][1], q ? "plain" : "sinc", freq[i] / 1e9, sc, sl, r);
                }
                if (memcmp(I1, I2, sizeof I1) == 0)
                    nsame++;
                else
                    same_all = 0;
                {
                    int k;
                    for (k = 0; k < NSWEEP; k++) {
                        size_t ns = sweep_nf[k];
                        double f0 = 2e9, df = 10e9 / (double)(ns - 1);
                        for (i = 0; i < ns; i++)
                            swf[i] = f0 + (double)i * df;
                        gs_po_integral(&pf, quad, swf, ns, swc);
                        if (gs_po_integral_sweep_cl(cl, &pf, quad, f0, df, ns, sw1, &err) != GS_OK ||
                            gs_po_integral_sweep_cl(cl, &pf, quad, f0, df, ns, sw2, &err) != GS_OK) {
                            gt_check(0, "%s: OpenCL sweep: %s", t->name, err.msg);
                            continue;
                        }
                        for (i = 0; i < ns; i++) {
                            double sc = sigma_of(swc[i], swf[i]), sl = sigma_of(sw1[i], swf[i]);
                            double r = fabs(sl - sc) / sc;
                            if (!(r <= sw_worst[q])) {
                                sw_worst[q] = r;
                                snprintf(sw_worst_at[q], sizeof sw_worst_at[q],
                                         "%s (%g,%g) %zu px %zu freqs %.3f GHz sigma %.6e m^2", t->name,
                                         aspects[a][0], aspects[a][1], pf.n, ns, swf[i] / 1e9, sc);
                            }
                            if (!(r <= TOL))
                                gt_check(0, "%s (%g,%g) %s sweep of %zu, %.3f GHz: sigma C %.9e, OpenCL sweep %.9e, "
                                         "rel %.2e", t->name, aspects[a][0], aspects[a][1], q ? "plain" : "sinc", ns,
                                         swf[i] / 1e9, sc, sl, r);
                        }
                        sw_ncase++;
                        if (memcmp(sw1, sw2, ns * sizeof *sw1) == 0)
                            sw_nsame++;
                        else
                            sw_same_all = 0;
                    }
                }
                if (!keep_set && q == 1) {
                    /* a small frame kept to rerun after the large one (grown buffers) */
                    memcpy(keep[0], I1, sizeof I1);
                    small.n = 0;
                    keep_set = 1;
                    frame_of(&mesh, aspects[a][0], aspects[a][1], res[a], &small);
                }
            }
        }
        gs_mesh_release(&mesh);
    }
    gt_check(worst[0] <= TOL, "sinc quadrature: worst |sigma_cl - sigma_c| / sigma_c = %.3e (<= %g) at %s", worst[0],
             TOL, worst_at[0]);
    gt_check(worst[1] <= TOL, "plain quadrature: worst |sigma_cl - sigma_c| / sigma_c = %.3e (<= %g) at %s", worst[1],
             TOL, worst_at[1]);
    printf("%zu targets x %zu aspects x 2 quadratures x %d frequencies compared\n", ncase / NF / NASPECT / 2,
           NASPECT, NF);
    gt_check(same_all && nsame > 0, "two runs bit-identical in %zu of %zu cases (%zu frequencies compared)", nsame,
             ncase / NF, ncase);
    gt_check(sw_worst[0] <= TOL, "sweep (64, 300 frequencies), sinc: worst rel sigma vs C direct %.3e (<= %g) at %s",
             sw_worst[0], TOL, sw_worst_at[0]);
    gt_check(sw_worst[1] <= TOL, "sweep (64, 300 frequencies), plain: worst rel sigma vs C direct %.3e (<= %g) at %s",
             sw_worst[1], TOL, sw_worst_at[1]);
    gt_check(sw_same_all && sw_nsame > 0, "sweep: two runs bit-identical in %zu of %zu cases", sw_nsame, sw_ncase);

    /* timing: a ~1024 x 1024 frame (sphere, 821k covered pixels) at 64 frequencies */
    {
        enum { NT = 64 };
        double ft[NT], tc, tl0, tl1, worst_t = 0;
        double complex Ic[NT], Il[NT];
        gs_mesh mesh;
        gs_mesh_init(&mesh);
        for (i = 0; i < NT; i++)
            ft[i] = 2e9 + 10e9 * (double)i / (NT - 1);
        if (gs_target_build("sphere:r=1", GS_C0 / 12e9 / 30.0, &mesh, &err) == GS_OK &&
            frame_of(&mesh, 30, 40, 1024, &pf) == 0) {
            double t0 = now_s();
            gs_po_integral(&pf, GS_QUAD_SINC, ft, NT, Ic);
            tc = now_s() - t0;
            t0 = now_s();
            if (gt_check(gs_po_integral_cl(cl, &pf, GS_QUAD_SINC, ft, NT, Il, &err) == GS_OK, "large frame: %s",
                         err.msg)) {
                tl0 = now_s() - t0;
                t0 = now_s();
                gs_po_integral_cl(cl, &pf, GS_QUAD_SINC, ft, NT, Il, &err);
                tl1 = now_s() - t0;
                for (i = 0; i < NT; i++) {
                    double sc = sigma_of(Ic[i], ft[i]), r = fabs(sigma_of(Il[i], ft[i]) - sc) / sc;
                    worst_t = r > worst_t ? r : worst_t;
                }
                printf("timing (not checked): %zu pixels x %d frequencies, sinc: C %.3f s, OpenCL %.3f s "
                       "(first call, buffers grown) %.3f s (second), worst rel sigma %.2e\n",
                       pf.n, NT, tc, tl0, tl1, worst_t);
                /* the same 64 frequencies as a uniform sweep on the device */
                t0 = now_s();
                if (gt_check(gs_po_integral_sweep_cl(cl, &pf, GS_QUAD_SINC, ft[0], ft[1] - ft[0], NT, Il, &err) ==
                                 GS_OK,
                             "large frame, sweep: %s", err.msg)) {
                    double ts0 = now_s() - t0, ts;
                    t0 = now_s();
                    gs_po_integral_sweep_cl(cl, &pf, GS_QUAD_SINC, ft[0], ft[1] - ft[0], NT, Il, &err);
                    ts = now_s() - t0;
                    worst_t = 0;
                    for (i = 0; i < NT; i++) {
                        double sc = sigma_of(Ic[i], ft[i]), r = fabs(sigma_of(Il[i], ft[i]) - sc) / sc;
                        worst_t = r > worst_t ? r : worst_t;
                    }
                    printf("timing (not checked): the same as a uniform sweep on the device %.3f s (first call) "
                           "%.3f s (second; C direct / OpenCL sweep %.1f x), worst rel sigma %.2e\n",
                           ts0, ts, tc / ts, worst_t);
                }
            }
        } else {
            printf("timing frame: %s\n", err.msg);
        }
        gs_mesh_release(&mesh);
    }
    /* the small frame again on the grown buffers: the same bits as before */
    if (keep_set && small.n > 0) {
        gs_po_integral_cl(cl, &small, GS_QUAD_PLAIN, freq, NF, keep[1], &err);
        gt_check(memcmp(keep[0], keep[1], sizeof keep[0]) == 0,
                 "small frame after the large one (buffers grown): bit-identical to its first run");
    }
    /* an empty frame and zero frequencies */
    {
        gs_po_frame e;
        double complex z[NF];
        gs_po_frame_init(&e);
        e.pixel_m = 1e-3;
        for (i = 0; i < NF; i++)
            z[i] = 1;
        gt_check(gs_po_integral_cl(cl, &e, GS_QUAD_SINC, freq, NF, z, &err) == GS_OK && z[0] == 0 && z[NF - 1] == 0,
                 "empty frame: I = 0");
        gt_check(gs_po_integral_cl(cl, &e, GS_QUAD_SINC, freq, 0, NULL, &err) == GS_OK, "no frequencies: ok");
        for (i = 0; i < NF; i++)
            z[i] = 1;
        gt_check(gs_po_integral_sweep_cl(cl, &e, GS_QUAD_SINC, 2e9, 1e9, NF, z, &err) == GS_OK && z[0] == 0 &&
                     z[NF - 1] == 0,
                 "sweep, empty frame: I = 0");
        gt_check(gs_po_integral_sweep_cl(cl, &e, GS_QUAD_SINC, 2e9, 1e9, 0, NULL, &err) == GS_OK,
                 "sweep, no frequencies: ok");
        gt_check(gs_po_integral_sweep_cl(cl, &e, GS_QUAD_SINC, 2e9, -1e9, NF, z, &err) == GS_ERR_ARG,
                 "sweep, frequencies reaching 0: GS_ERR_ARG");
    }
    gs_po_frame_release(&small);
    gs_po_frame_release(&pf);
    gs_cl_close(cl);
    return gt_finish("test_po_cl");
}
