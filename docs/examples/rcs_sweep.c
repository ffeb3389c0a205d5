/* Example: a monostatic RCS sweep from C, as 'grecosim rcs' does it.
 *
 *   rcs_sweep TARGET THETA PHI FREQ [none]
 *
 * builds a built-in target (e.g. "plate:a=0.3,b=0.3"), sweeps theta and phi (START:STOP:STEP or one
 * value) at the frequencies FREQ, with the rcs command's chain (gs_rcs_job_init), or without edge
 * currents with "none", and prints "theta,phi,freq,VV dBsm,HH dBsm" per row.  Build:
 *   cc -Iinclude rcs_sweep.c build/libgrecosim.a -lm -pthread (and the optional libraries of
 *   build/features) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/targets.h"

static double dbsm(double complex s) { return gs_dbsm(creal(s) * creal(s) + cimag(s) * cimag(s)); }

int main(int argc, char **argv)
{
    gs_mesh mesh;
    gs_machine mach;
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0, i;
    gs_err err;

    if (argc < 5) {
        fprintf(stderr, "usage: rcs_sweep TARGET THETA PHI FREQ [none]\n");
        return 2;
    }
    gs_mesh_init(&mesh);
    gs_machine_default(&mach);               /* hw/machines/default.ini, built in */
    gs_rcs_job_init(&job, &mesh, &mach);     /* the rcs command's defaults */
    if (gs_sweep_parse(argv[2], "theta", &job.theta_deg, &err) || gs_sweep_parse(argv[3], "phi", &job.phi_deg, &err) ||
        gs_sweep_parse(argv[4], "freq", &job.freq_hz, &err) ||
        /* tessellated to lambda/300 at the highest frequency, as the CLI does */
        gs_target_build(argv[1], GS_C0 / gs_sweep_max(&job.freq_hz) * GS_DEFAULT_CHORD_WAVELENGTHS, &mesh, &err)) {
        fprintf(stderr, "rcs_sweep: %s\n", err.msg);
        return 2;
    }
    if (argc > 5 && strcmp(argv[5], "none") == 0)
        job.terms.edge_currents.mode = GS_EDGES_NONE;
    if (gs_rcs_run(&job, &rows, &n, NULL, &err)) {
        fprintf(stderr, "rcs_sweep: %s\n", err.msg);
        gs_mesh_release(&mesh);
        return 1;
    }
    for (i = 0; i < n; i++)
        printf("%g,%g,%g,%.4f,%.4f\n", rows[i].theta_deg, rows[i].phi_deg, rows[i].freq_hz,
               dbsm(rows[i].S.s[GS_POL_VV]), dbsm(rows[i].S.s[GS_POL_HH]));
    free(rows);
    gs_mesh_release(&mesh);
    return 0;
}
