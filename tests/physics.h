/*
 * Shared pieces of the physics validation tests: run the whole chain (target -> fast renderer ->
 * GRECO PO) at the default settings, and the closed forms of REFERENCES section 3, computed here
 * independently of the code under test.
 */
#ifndef GRECOSIM_TEST_PHYSICS_H
#define GRECOSIM_TEST_PHYSICS_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/greco.h"
#include "grecosim/targets.h"

#define PH_PI 3.14159265358979323846
#define PH_C0 299792458.0

static inline double ph_sinc(double u) { return fabs(u) < 1e-8 ? 1.0 : sin(u) / u; }
static inline double ph_db(double x) { return 10.0 * log10(x); }

/* ---- closed forms (REFERENCES section 3), monostatic PEC, angles in radians ---- */

/* Sphere radius a: exact PO, sigma / (pi a^2). */
static inline double ph_sphere_po(double ka) { return 1.0 - sin(2 * ka) / ka + sin(ka) * sin(ka) / (ka * ka); }

/* Plate a (along the plane of incidence) by b, tilt t from the normal. */
static inline double ph_plate(double a, double b, double lambda, double t)
{
    double k = 2 * PH_PI / lambda, s = ph_sinc(k * a * sin(t));
    return 4 * PH_PI * pow(a * b / lambda, 2) * cos(t) * cos(t) * s * s;
}

/* Disc radius r, t from the normal (libm's j1). */
static inline double ph_disc(double r, double lambda, double t)
{
    double k = 2 * PH_PI / lambda, x = 2 * k * r * sin(t), j = fabs(x) < 1e-9 ? 1.0 : 2 * j1(x) / x;
    return 4 * pow(PH_PI, 3) * pow(r, 4) / (lambda * lambda) * cos(t) * cos(t) * j * j;
}

/* Finite cylinder radius r, length l, t from the axis. */
static inline double ph_cylinder(double r, double l, double lambda, double t)
{
    double k = 2 * PH_PI / lambda, s = ph_sinc(k * l * cos(t));
    return k * r * l * l * sin(t) * s * s;
}

/* Ellipsoid semi-axes a, b, c along x, y, z: GO. */
static inline double ph_ellipsoid_go(double a, double b, double c, double t, double p)
{
    double d = a * a * pow(sin(t) * cos(p), 2) + b * b * pow(sin(t) * sin(p), 2) + c * c * pow(cos(t), 2);
    return PH_PI * a * a * b * b * c * c / (d * d);
}

/* Monostatic RCS (m^2) of mesh at (theta, phi) degrees and freq through the public chain
 * (gs_rcs_run: fast renderer, PO; model_terms: the silhouette term and sub-pixel edges, which
 * go with the sinc quadrature; ph_rcs has them on, as rcs does by default). */
static inline double ph_rcs_with(const gs_mesh *m, double theta_deg, double phi_deg, double freq, double ppw,
                                 gs_quad quad, const gs_machine *mach, int model_terms)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_err err;
    double complex s;
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = m;
    job.machine = mach;
    job.theta_deg.start = job.theta_deg.stop = theta_deg;
    job.phi_deg.start = job.phi_deg.stop = phi_deg;
    job.freq_hz.start = job.freq_hz.stop = freq;
    job.theta_deg.n = job.phi_deg.n = job.freq_hz.n = 1;
    job.req.ppw = ppw;
    job.req.max_res = 4096;
    job.req.margin_px = 2;
    job.terms.po.quad = quad;
    job.terms.silhouette.on = model_terms;
    job.terms.subpixel_edges.on = model_terms;
    if (gs_rcs_run(&job, &rows, &n, NULL, &err) || n != 1) {
        printf("chain failed: %s\n", err.msg);
        free(rows);
        return NAN;
    }
    s = rows[0].S.s[GS_POL_VV];
    free(rows);
    return creal(s) * creal(s) + cimag(s) * cimag(s);
}

static inline double ph_rcs(const gs_mesh *m, double theta_deg, double phi_deg, double freq, double ppw,
                            gs_quad quad, const gs_machine *mach)
{
    return ph_rcs_with(m, theta_deg, phi_deg, freq, ppw, quad, mach, 1);
}

/* A one-value sweep. */
static inline gs_sweep ph_point(double v)
{
    gs_sweep s;
    memset(&s, 0, sizeof s);
    s.start = s.stop = v;
    s.n = 1;
    return s;
}

/* job: the default chain for mesh on mach (sinc quadrature, silhouette and edges, 16 pixels per
 * wavelength at the highest frequency, images to 4096 pixels with a 2-pixel margin) on threads
 * threads; theta, phi and freq from START:STOP:STEP texts, each NULL to leave to the caller.
 * Returns 0, or -1 after printing the parse error. */
static inline int ph_job(gs_rcs_job *job, const gs_mesh *m, const gs_machine *mach, int threads, const char *th,
                         const char *ph, const char *fr)
{
    gs_err err;
    gs_rcs_job_init(job, NULL, NULL);
    job->terms.edge_currents.mode = GS_EDGES_NONE; /* PO references; the edge-current tests set it */
    job->mesh = m;
    job->machine = mach;
    job->threads = threads;
    if ((th && gs_sweep_parse(th, "--theta", &job->theta_deg, &err)) ||
        (ph && gs_sweep_parse(ph, "--phi", &job->phi_deg, &err)) ||
        (fr && gs_sweep_parse(fr, "--freq", &job->freq_hz, &err))) {
        printf("sweep: %s\n", err.msg);
        return -1;
    }
    job->req.ppw = 16;
    job->req.max_res = 4096;
    job->req.margin_px = 2;
    job->terms.po.quad = GS_QUAD_SINC;
    job->terms.silhouette.on = 1;
    job->terms.subpixel_edges.on = 1;
    return 0;
}

/* gs_rcs_run(job): rows malloc'd (the caller frees); times may be NULL.  Returns 0, or -1 after
 * printing the error. */
static inline int ph_run(const gs_rcs_job *job, gs_rcs_row **rows, size_t *n, gs_rcs_times *times)
{
    gs_err err;
    if (gs_rcs_run(job, rows, n, times, &err)) {
        printf("rcs: %s\n", err.msg);
        return -1;
    }
    return 0;
}

/* A sweep through gs_rcs_run at a fixed resolution with the default chain (sinc, silhouette,
 * edges): theta, phi, freq as START:STOP:STEP texts; rows malloc'd (the caller frees); times may
 * be NULL.  Returns 0, or -1 after printing the error. */
static inline int ph_rcs_sweep(const gs_mesh *m, const gs_machine *mach, gs_renderer_fn fn, int threads, const char *th,
                               const char *ph, const char *fr, int res, gs_rcs_row **rows, size_t *n, gs_rcs_times *times)
{
    gs_rcs_job job;
    if (ph_job(&job, m, mach, threads, th, ph, fr))
        return -1;
    job.render = fn;
    job.req.ppw = 0;
    job.req.res = res;
    return ph_run(&job, rows, n, times);
}

/* Build a built-in target at the default chord (GS_DEFAULT_CHORD_WAVELENGTHS). */
static inline int ph_target(const char *spec, double freq, gs_mesh *m)
{
    gs_err err;
    gs_mesh_init(m);
    if (gs_target_build(spec, PH_C0 / freq * GS_DEFAULT_CHORD_WAVELENGTHS, m, &err)) {
        printf("target %s failed: %s\n", spec, err.msg);
        return -1;
    }
    return 0;
}

#endif
