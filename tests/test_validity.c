/* Validity of the chain's terms at the library's default settings (gs_rcs_job_init, the rcs
 * command's): a PEC sphere against exact PO (the closed form of REFERENCES section 3, computed
 * here) over k a = 0.1 .. 30, and the NASA almond from 1 MHz to 1 GHz against its own
 * --silhouette off value.  Prints both tables.
 *
 * Required (issue 13): sphere within 0.5 dB for k a >= 5, within 1.5 dB for 1 <= k a < 5, never
 * more than 3 dB above exact PO for k a >= 0.1, a warning on every row with k a < 1; almond never
 * more than 3 dB above --silhouette off, and a warning at every frequency where it is less than
 * one wavelength long (f < c / 0.252374 m = 1.1879 GHz). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "grecosim/run.h"
#include "grecosim/targets.h"
#include "testutil.h"

#define C0 299792458.0

static double exact_po_sphere_dbsm(double a, double ka)
{
    double s = 1.0 - sin(2 * ka) / ka + sin(ka) * sin(ka) / (ka * ka);
    return 10 * log10(s * M_PI * a * a);
}

static double row_db(const gs_rcs_row *r)
{
    double complex s = r->S.s[GS_POL_VV];
    return 10 * log10(creal(s) * creal(s) + cimag(s) * cimag(s));
}

/* One aspect at one frequency with the default chain (silhouette on or off). */
static int run1(const char *spec, double f, double th, int silhouette, double *db, unsigned *warn)
{
    gs_mesh m;
    gs_machine mach;
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_err err;
    gs_mesh_init(&m);
    gs_machine_default(&mach);
    if (gs_target_build(spec, C0 / f * GS_DEFAULT_CHORD_WAVELENGTHS, &m, &err)) {
        printf("target %s: %s\n", spec, err.msg);
        return -1;
    }
    gs_rcs_job_init(&job, &m, &mach);
    job.freq_hz = gs_sweep_point(f);
    job.theta_deg = gs_sweep_point(th);
    job.terms.silhouette.on = silhouette;
    if (gs_rcs_run(&job, &rows, &n, NULL, &err)) {
        printf("rcs: %s\n", err.msg);
        gs_mesh_release(&m);
        return -1;
    }
    *db = row_db(&rows[0]);
    *warn = rows[0].warnings;
    free(rows);
    gs_mesh_release(&m);
    return 0;
}

int main(void)
{
    static const double kas[] = {0.1, 0.2, 0.3, 0.5, 0.8, 1, 1.5, 2, 3, 4, 5, 6, 7, 8, 10, 12, 15, 20, 25, 30};
    static const double fs[] = {1e6, 3e6, 1e7, 3e7, 1e8, 2e8, 3e8, 5e8, 7e8, 1e9};
    const double a = 0.1, d_almond = 0.252374;
    size_t i;

    printf("sphere r = %g m, theta 0, default chain, against exact PO (1 - sin 2ka / ka + sin^2 ka / ka^2) pi a^2:\n", a);
    printf("%6s %12s %10s %10s %8s  %s\n", "ka", "freq (Hz)", "exact PO", "grecosim", "err dB", "warnings");
    for (i = 0; i < sizeof kas / sizeof *kas; i++) {
        double ka = kas[i], f = ka * C0 / (2 * M_PI * a), ref = exact_po_sphere_dbsm(a, ka), db, e;
        unsigned w;
        char spec[64];
        snprintf(spec, sizeof spec, "sphere:r=%g", a);
        if (run1(spec, f, 0, 1, &db, &w)) {
            gt_check(0, "sphere ka %g: run failed", ka);
            continue;
        }
        e = db - ref;
        printf("%6.2f %12.5g %10.3f %10.3f %+8.3f  0x%x\n", ka, f, ref, db, e, w);
        if (ka >= 5)
            gt_check(fabs(e) <= 0.5, "sphere ka %g: %+.3f dB from exact PO (|err| <= 0.5 for ka >= 5)", ka, e);
        else if (ka >= 1)
            gt_check(fabs(e) <= 1.5, "sphere ka %g: %+.3f dB from exact PO (|err| <= 1.5 for 1 <= ka < 5)", ka, e);
        gt_check(e <= 3.0, "sphere ka %g: %+.3f dB, not more than 3 dB above exact PO", ka, e);
        if (ka < 1)
            gt_check(w != 0, "sphere ka %g: the row carries a warning (0x%x)", ka, w);
    }

    printf("almond (d = %g m), theta 0, default chain against --silhouette off:\n", d_almond);
    printf("%12s %10s %10s %8s  %s\n", "freq (Hz)", "default", "sil. off", "diff dB", "warnings");
    for (i = 0; i < sizeof fs / sizeof *fs; i++) {
        double on, off;
        unsigned w, w2;
        if (run1("almond", fs[i], 0, 1, &on, &w) || run1("almond", fs[i], 0, 0, &off, &w2)) {
            gt_check(0, "almond %g Hz: run failed", fs[i]);
            continue;
        }
        printf("%12.4g %10.3f %10.3f %+8.3f  0x%x\n", fs[i], on, off, on - off, w);
        gt_check(on - off <= 3.0, "almond %g Hz: default %.3f dBsm is not more than 3 dB above --silhouette off %.3f",
                 fs[i], on, off);
        if (fs[i] < C0 / d_almond)
            gt_check((w & GS_WARN_PO_SIZE) != 0, "almond %g Hz (%.3g wavelengths long): PO size warning", fs[i],
                     d_almond * fs[i] / C0);
    }
    return gt_finish("test_validity");
}
