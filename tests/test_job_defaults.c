/* One job with real defaults: a job from gs_rcs_job_init gives, for the same target, exactly the
 * rows the rcs command prints with no chain flags (compared to its printed digits: %.10e for
 * re and im), so every library default equals the CLI default (edge currents included: the plate
 * and the trihedral have model edges); a zeroed job is refused with a message, not run with a
 * different chain. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/targets.h"
#include "testutil.h"

#define C0 299792458.0

static void check_target(const char *spec, const char *th, const char *ph, const char *fr)
{
    gs_mesh m;
    gs_machine mach;
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0, r, same = 0, lines = 0;
    gs_err err;
    char cmd[1024], *out = malloc(1 << 20);
    int rc;
    gs_mesh_init(&m);
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, &m, &mach);
    if (!out || gs_sweep_parse(th, "--theta", &job.theta_deg, &err) || gs_sweep_parse(ph, "--phi", &job.phi_deg, &err) ||
        gs_sweep_parse(fr, "--freq", &job.freq_hz, &err) ||
        gs_target_build(spec, C0 / gs_sweep_max(&job.freq_hz) * GS_DEFAULT_CHORD_WAVELENGTHS, &m, &err) ||
        gs_rcs_run(&job, &rows, &n, NULL, &err)) {
        gt_check(0, "%s: library run: %s", spec, err.msg);
        free(out);
        gs_mesh_release(&m);
        return;
    }
    snprintf(cmd, sizeof cmd, "{ %s rcs --target %s --theta %s --phi %s --freq %s --pol VV,HH 2>/dev/null; }",
             gt_build_path("grecosim"), spec, th, ph, fr);
    rc = gt_run(cmd, out, 1 << 20);
    {
        char *line = strchr(out, '\n');
        for (r = 0; line && r < n; r++) {
            int p;
            for (p = 0; p < 2; p++) {
                char want[256];
                double complex s = rows[r].S.s[p ? GS_POL_HH : GS_POL_VV];
                char *next = strchr(line + 1, '\n');
                int len;
                snprintf(want, sizeof want, "%.10g,%.10g,%.0f,%s,", rows[r].theta_deg, rows[r].phi_deg,
                         rows[r].freq_hz, p ? "HH" : "VV");
                len = (int)strlen(want);
                lines++;
                if (next && strncmp(line + 1, want, (size_t)len) == 0) {
                    char tail[128];
                    const char *c = line + 1;
                    int k;
                    for (k = 0; k < 6; k++)
                        c = strchr(c, ',') + 1; /* past theta..rcs_dbsm */
                    snprintf(tail, sizeof tail, "%.10e,%.10e,", creal(s), cimag(s));
                    if (strncmp(c, tail, strlen(tail)) == 0)
                        same++;
                }
                line = next;
            }
        }
    }
    gt_check(rc == 0 && lines == 2 * n && same == 2 * n,
             "%s (theta %s, phi %s, freq %s): library defaults and 'grecosim rcs' agree on %zu of %zu rows' S "
             "(edge currents %s)",
             spec, th, ph, fr, same, 2 * n, m.nedges ? "on the model's edges" : "none: no model edges");
    free(rows);
    free(out);
    gs_mesh_release(&m);
}

int main(void)
{
    gs_rcs_job job;
    gs_aspect_opts o;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_err err = {{0}};
    gs_mesh m;
    gs_machine mach;
    gs_status st;

    gs_rcs_job_init(&job, NULL, NULL);
    gs_aspect_opts_init(&o);
    printf("gs_rcs_job_init: ppw %g, res %d, max_res %d, margin %d, threads %d (cores %d); quad %d, silhouette %d, "
           "subpixel_edges %d, edge_currents %d (first order %d), bounces %d, rays/lambda %g, go %d, compute %d\n",
           job.req.ppw, job.req.res, job.req.max_res, job.req.margin_px, job.threads, gs_default_threads(),
           (int)job.terms.po.quad, job.terms.silhouette.on, job.terms.subpixel_edges.on, job.terms.edge_currents.mode,
           job.terms.edge_currents.first_order, job.terms.sbr.bounces, job.terms.sbr.rays_per_wavelength,
           job.terms.go_check.on, job.terms.po.compute);
    gt_check(memcmp(&o, &job.terms, sizeof o) == 0, "the job's chain options are gs_aspect_opts_init's");
    gt_check(job.terms.edge_currents.mode == GS_EDGES_MEC && job.terms.silhouette.on && job.terms.subpixel_edges.on,
             "defaults name what they are: edge_currents MEC, silhouette on, subpixel_edges on");

    /* a zeroed job is refused */
    gs_mesh_init(&m);
    gs_machine_default(&mach);
    gs_target_build("plate:a=0.3,b=0.3", 0.001, &m, &err);
    memset(&job, 0, sizeof job);
    job.mesh = &m;
    job.machine = &mach;
    job.freq_hz = gs_sweep_point(10e9);
    job.theta_deg = job.phi_deg = gs_sweep_point(30);
    st = gs_rcs_run(&job, &rows, &n, NULL, &err);
    gt_check(st == GS_ERR_ARG && rows == NULL && strstr(err.msg, "gs_rcs_job_init"),
             "a zeroed job is refused: status %d, \"%s\"", (int)st, err.msg);
    gs_mesh_release(&m);

    check_target("plate:a=0.3,b=0.3", "0:60:30", "0", "10e9");
    check_target("trihedral:a=0.3", "55", "45", "10e9");
    check_target("sphere:r=0.5", "0:90:45", "0", "3e9:4e9:0.5e9");
    check_target("almond", "90", "0:90:45", "6e9:10e9:1e9");
    return gt_finish("test_job_defaults");
}
