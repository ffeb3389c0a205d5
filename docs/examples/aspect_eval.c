/* Example: one aspect at a time, and the S matrix, with the one-aspect evaluator.
 *
 *   aspect_eval TARGET FREQ THETA PHI [THETA PHI ...]
 *
 * opens one evaluator (gs_eval: the frames and the chain of gs_rcs_run, on this thread) and
 * evaluates each aspect in turn, as an interactive program or an optimiser's loop would, printing
 * the full scattering matrix S_pq (m, complex) and sigma_VV, sigma_HH in dBsm, and the terms that
 * left their regime (the rows' warnings). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "grecosim/run.h"
#include "grecosim/targets.h"

int main(int argc, char **argv)
{
    gs_mesh mesh;
    gs_machine mach;
    gs_rcs_job job;
    gs_eval *e = NULL;
    gs_err err;
    double f;
    int a, p;

    if (argc < 5 || (argc - 3) % 2 != 0 || gs_parse_double(argv[2], &f) || !(f > 0)) {
        fprintf(stderr, "usage: aspect_eval TARGET FREQ THETA PHI [THETA PHI ...]\n");
        return 2;
    }
    gs_mesh_init(&mesh);
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, &mesh, &mach);
    job.freq_hz = gs_sweep_point(f);
    if (gs_target_build(argv[1], GS_C0 / f * GS_DEFAULT_CHORD_WAVELENGTHS, &mesh, &err) ||
        gs_eval_open(&e, &job, &err)) {
        fprintf(stderr, "aspect_eval: %s\n", err.msg);
        return 2;
    }
    for (a = 3; a + 1 < argc; a += 2) {
        double th, ph;
        gs_rcs_row row;
        if (gs_parse_double(argv[a], &th) || gs_parse_double(argv[a + 1], &ph)) {
            fprintf(stderr, "aspect_eval: '%s %s' is not an aspect\n", argv[a], argv[a + 1]);
            return 2;
        }
        if (gs_eval_aspect(e, th, ph, NULL, &row, NULL, &err)) {
            fprintf(stderr, "aspect_eval: %s\n", err.msg);
            return 1;
        }
        printf("theta %g phi %g f %g:", th, ph, f);
        for (p = 0; p < GS_NPOL; p++)
            printf(" S_%s = %.6g%+.6gj", gs_pol_name((gs_pol)p), creal(row.S.s[p]), cimag(row.S.s[p]));
        printf("; VV %.4f dBsm, HH %.4f dBsm; warnings 0x%x\n",
               gs_dbsm(creal(row.S.s[GS_POL_VV]) * creal(row.S.s[GS_POL_VV]) +
                       cimag(row.S.s[GS_POL_VV]) * cimag(row.S.s[GS_POL_VV])),
               gs_dbsm(creal(row.S.s[GS_POL_HH]) * creal(row.S.s[GS_POL_HH]) +
                       cimag(row.S.s[GS_POL_HH]) * cimag(row.S.s[GS_POL_HH])),
               row.warnings);
    }
    gs_eval_close(e);
    gs_mesh_release(&mesh);
    return 0;
}
