/*
 * Shared pieces of the multiple-reflection tests: one RCS sweep through gs_rcs_run with the
 * default chain (16 pixels per wavelength, sinc quadrature, silhouette and sub-pixel edges) and
 * a given bounce count, tracer and materials.
 */
#ifndef GRECOSIM_TEST_SBRTEST_H
#define GRECOSIM_TEST_SBRTEST_H

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/bvh.h"
#include "grecosim/greco.h"
#include "physics.h"

/* theta, phi as START:STOP:STEP texts, one frequency.  Rows malloc'd (caller frees) or NULL
 * after printing the error. */
static inline gs_rcs_row *sbrt_run_threads(const gs_mesh *m, const gs_machine *mach, const char *th, const char *ph,
                                           double f, int bounces, int tracer, const gs_material *mats, int threads,
                                           size_t *n)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    if (ph_job(&job, m, mach, threads, th, ph, NULL))
        return NULL;
    job.freq_hz = ph_point(f);
    job.terms.sbr.bounces = bounces;
    job.terms.sbr.tracer = tracer;
    job.terms.materials.mats = mats;
    if (ph_run(&job, &rows, n, NULL)) {
        free(rows);
        return NULL;
    }
    return rows;
}

static inline gs_rcs_row *sbrt_run(const gs_mesh *m, const gs_machine *mach, const char *th, const char *ph, double f,
                                   int bounces, int tracer, const gs_material *mats, size_t *n)
{
    return sbrt_run_threads(m, mach, th, ph, f, bounces, tracer, mats, 2, n);
}

static inline double sbrt_db(double complex s)
{
    double p = creal(s) * creal(s) + cimag(s) * cimag(s);
    return p > 0 ? 10.0 * log10(p) : -INFINITY;
}

static inline double sbrt_deg(double complex s)
{
    return atan2(cimag(s), creal(s)) * 180.0 / 3.14159265358979323846;
}

#endif
