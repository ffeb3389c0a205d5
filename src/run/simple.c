/* Flat calls for bindings (include/grecosim/simple.h): the target through gs_load_target, the
 * job through gs_rcs_job_init and gs_rcs_run, the frame through gs_eval, as the commands do. */
#include "grecosim/simple.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/load.h"
#include "grecosim/run.h"
#include "grecosim/targets.h"

static gs_status unit_of(const char *unit, double *mul, double *div, gs_err *err)
{
    *mul = *div = 1;
    if (!unit || !*unit)
        return GS_OK;
    if (gs_load_unit(unit, mul, div))
        return gs_err_set(err, GS_ERR_ARG, "unit: '%s' must be m, cm, mm, in or ft", unit);
    return GS_OK;
}

/* The job of `grecosim rcs` with no chain flags, its sweeps and target. */
static gs_status open_job(gs_rcs_job *job, gs_mesh *mesh, gs_machine *mach, const char *target, const char *model,
                          const char *unit, const char *freq, const char *theta, const char *phi, gs_err *err)
{
    double mul, div;
    gs_status st;
    size_t f;
    gs_mesh_init(mesh);
    gs_machine_default(mach);
    gs_rcs_job_init(job, mesh, mach);
    if (!freq)
        return gs_err_set(err, GS_ERR_ARG, "freq is required (Hz)");
    if ((st = gs_sweep_parse_freq(freq, "freq", &job->freq_hz, err)) ||
        (st = gs_sweep_parse(theta ? theta : "0", "theta", &job->theta_deg, err)) ||
        (st = gs_sweep_parse(phi ? phi : "0", "phi", &job->phi_deg, err)))
        return st;
    for (f = 0; f < job->freq_hz.n; f++)
        if (!(gs_sweep_value(&job->freq_hz, f) > 0))
            return gs_err_set(err, GS_ERR_ARG, "freq: %g Hz is not a positive frequency", gs_sweep_value(&job->freq_hz, f));
    if ((st = unit_of(unit, &mul, &div, err)))
        return st;
    return gs_load_target(target, model, gs_sweep_max(&job->freq_hz), 0, mul, div, NULL, NULL, mesh, err);
}

gs_status gs_simple_rcs(const char *target, const char *model, const char *unit, const char *freq, const char *theta,
                        const char *phi, int threads, double **rows, size_t *nrows, gs_err *err)
{
    gs_rcs_job job;
    gs_mesh mesh;
    gs_machine mach;
    gs_rcs_row *r = NULL;
    gs_rcs_times tm;
    size_t n = 0, i;
    gs_status st;
    *rows = NULL;
    *nrows = 0;
    if ((st = open_job(&job, &mesh, &mach, target, model, unit, freq, theta, phi, err)))
        goto done;
    if (threads > 0)
        job.threads = threads > GS_MAX_THREADS ? GS_MAX_THREADS : threads;
    if ((st = gs_rcs_run(&job, &r, &n, &tm, err)))
        goto done;
    if (!(*rows = malloc((n ? n : 1) * GS_SIMPLE_RCS_COLS * sizeof **rows))) {
        st = gs_err_set(err, GS_ERR_NOMEM, "rcs: out of memory");
        goto done;
    }
    for (i = 0; i < n; i++) {
        double *o = *rows + i * GS_SIMPLE_RCS_COLS;
        int p;
        o[0] = r[i].theta_deg;
        o[1] = r[i].phi_deg;
        o[2] = r[i].freq_hz;
        for (p = 0; p < GS_NPOL; p++) {
            double complex s = r[i].S.s[p];
            double sig = creal(s) * creal(s) + cimag(s) * cimag(s); /* as the CSV: |S|^2 */
            o[3 + 4 * p] = creal(s);
            o[4 + 4 * p] = cimag(s);
            o[5 + 4 * p] = sig;
            o[6 + 4 * p] = gs_dbsm(sig);
        }
    }
    *nrows = n;
done:
    free(r);
    gs_mesh_release(&mesh);
    return st;
}

gs_status gs_simple_render(const char *target, const char *model, const char *unit, double freq_hz, double theta_deg,
                           double phi_deg, int *width, int *height, uint16_t **rgb, uint32_t **z, double **height_m,
                           double *pixel_m, int *z_bits, int *colour_bits, gs_err *err)
{
    gs_rcs_job job;
    gs_mesh mesh;
    gs_machine mach;
    gs_eval *e = NULL;
    gs_rcs_row row;
    const gs_frame *fb;
    const gs_view *v;
    char fs[64];
    size_t npix, i;
    gs_status st;
    *rgb = NULL;
    *z = NULL;
    *height_m = NULL;
    if (!(freq_hz > 0))
        return gs_err_set(err, GS_ERR_ARG, "freq: %g Hz is not a positive frequency", freq_hz);
    snprintf(fs, sizeof fs, "%.17g", freq_hz);
    if ((st = open_job(&job, &mesh, &mach, target, model, unit, fs, NULL, NULL, err)) ||
        (st = gs_eval_open(&e, &job, err)) || (st = gs_eval_aspect(e, theta_deg, phi_deg, NULL, &row, NULL, err)))
        goto done;
    fb = gs_eval_frame(e);
    v = gs_eval_view(e);
    npix = (size_t)fb->width * (size_t)fb->height;
    *rgb = malloc(3 * npix * sizeof **rgb);
    *z = malloc(npix * sizeof **z);
    *height_m = malloc(npix * sizeof **height_m);
    if (!*rgb || !*z || !*height_m) {
        free(*rgb);
        free(*z);
        free(*height_m);
        *rgb = NULL;
        *z = NULL;
        *height_m = NULL;
        st = gs_err_set(err, GS_ERR_NOMEM, "render: out of memory");
        goto done;
    }
    memcpy(*rgb, fb->rgb, 3 * npix * sizeof **rgb);
    memcpy(*z, fb->z, npix * sizeof **z);
    for (i = 0; i < npix; i++)
        (*height_m)[i] = gs_frame_covered(fb, i) ? gs_view_height(v, fb, fb->z[i]) : NAN;
    *width = fb->width;
    *height = fb->height;
    *pixel_m = v->pixel_m;
    *z_bits = fb->z_bits;
    *colour_bits = fb->colour_bits;
done:
    gs_eval_close(e);
    gs_mesh_release(&mesh);
    return st;
}

const char *gs_simple_target_name(size_t i)
{
    const gs_target_info *t = gs_targets_list();
    size_t k;
    for (k = 0; k < i && t[k].name; k++)
        ;
    return t[k].name;
}

const char *gs_simple_target_help(size_t i)
{
    const gs_target_info *t = gs_targets_list();
    size_t k;
    for (k = 0; k < i && t[k].name; k++)
        ;
    return t[k].name ? t[k].help : NULL;
}

gs_status gs_simple_load_model(const char *path, const char *unit, double **pos, size_t *nverts, uint32_t **tri,
                               uint16_t **mat, size_t *nfaces, char ***mat_names, size_t *nmats, gs_err *err)
{
    gs_mesh m;
    double mul, div;
    gs_status st;
    size_t i;
    *pos = NULL;
    *tri = NULL;
    *mat = NULL;
    *mat_names = NULL;
    *nverts = *nfaces = *nmats = 0;
    gs_mesh_init(&m);
    if ((st = unit_of(unit, &mul, &div, err)) || (st = gs_load_target(NULL, path, 0, 0, mul, div, NULL, NULL, &m, err)))
        goto done;
    *pos = malloc((m.nverts ? m.nverts : 1) * 3 * sizeof **pos);
    *tri = malloc((m.nfaces ? m.nfaces : 1) * 3 * sizeof **tri);
    *mat = malloc((m.nfaces ? m.nfaces : 1) * sizeof **mat);
    *mat_names = calloc(m.nmats ? m.nmats : 1, sizeof **mat_names);
    if (!*pos || !*tri || !*mat || !*mat_names) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto fail;
    }
    for (i = 0; i < m.nverts; i++) {
        (*pos)[3 * i] = m.pos[i].x;
        (*pos)[3 * i + 1] = m.pos[i].y;
        (*pos)[3 * i + 2] = m.pos[i].z;
    }
    for (i = 0; i < m.nfaces; i++) {
        memcpy(*tri + 3 * i, m.tri[i], 3 * sizeof **tri);
        (*mat)[i] = m.mat ? m.mat[i] : 0;
    }
    for (i = 0; i < m.nmats; i++)
        if (!((*mat_names)[i] = malloc(strlen(m.mat_names[i]) + 1))) {
            st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
            goto fail;
        } else {
            strcpy((*mat_names)[i], m.mat_names[i]);
        }
    *nverts = m.nverts;
    *nfaces = m.nfaces;
    *nmats = m.nmats;
    goto done;
fail:
    free(*pos);
    free(*tri);
    free(*mat);
    gs_simple_free_names(*mat_names, m.nmats);
    *pos = NULL;
    *tri = NULL;
    *mat = NULL;
    *mat_names = NULL;
done:
    gs_mesh_release(&m);
    return st;
}

void gs_simple_free(void *p) { free(p); }

void gs_simple_free_names(char **names, size_t n)
{
    size_t i;
    if (!names)
        return;
    for (i = 0; i < n; i++)
        free(names[i]);
    free(names);
}
