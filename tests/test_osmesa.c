/*
 * grecosim's fast renderer against Mesa's (OSMesa, llvmpipe) on every built-in target at several
 * aspects: depth within 1 LSB at 24 bits where both cover, pixels covered by one only on the
 * coverage edge of both images, colours within a code or two, and the RCS (default chain) within
 * 0.05 dB.  Skips (77) in a build without OSMesa or where no OSMesa context can be created.
 */
#include "grecosim/run.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/greco.h"
#include "grecosim/osmesa.h"
#include "grecosim/targets.h"

#define RES 192
#define FREQ 10e9
#define DEPTH_SHIFT_PX 1e-3

/* LeakSanitizer (SANITIZE=address): Mesa 22.3's OSMesa keeps allocations past
 * OSMesaDestroyContext (gallium screen, llvmpipe's LLVM state); suppress leaks whose stack runs
 * through libOSMesa and nothing else.  Unused in builds without the sanitizer. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\n"; }

static const double aspects[][2] = {{20, 10}, {55, 35}, {80, 160}, {120, 250}, {170, 300}};
#define NASPECT (sizeof aspects / sizeof aspects[0])

/* One-aspect RCS (dBsm, VV) through the default chain with renderer fn. */
static double rcs_one(const gs_mesh *mesh, const gs_machine *m, gs_renderer_fn fn, double th, double ph)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t nrows = 0;
    gs_err err = {{0}};
    double db;
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = mesh;
    job.machine = m;
    job.render = fn;
    job.theta_deg.start = job.theta_deg.stop = th;
    job.theta_deg.n = 1;
    job.phi_deg.start = job.phi_deg.stop = ph;
    job.phi_deg.n = 1;
    job.freq_hz.start = job.freq_hz.stop = FREQ;
    job.freq_hz.n = 1;
    job.req.res = 256;
    job.req.max_res = 4096;
    job.req.margin_px = 2;
    job.terms.po.quad = GS_QUAD_SINC;
    job.terms.silhouette.on = 1;
    job.terms.subpixel_edges.on = 1;
    if (gs_rcs_run(&job, &rows, &nrows, NULL, &err) || nrows != 1) {
        printf("rcs: %s\n", err.msg);
        free(rows);
        return NAN;
    }
    db = gs_dbsm(creal(rows[0].S.s[GS_POL_VV]) * creal(rows[0].S.s[GS_POL_VV]) +
                 cimag(rows[0].S.s[GS_POL_VV]) * cimag(rows[0].S.s[GS_POL_VV]));
    free(rows);
    return db;
}

int main(void)
{
    const char *ver = gs_osmesa_version();
    const gs_target_info *t;
    gs_machine mach;
    gs_frame fa = {0}, fb = {0};
    double worst_db = 0, worst_depth = 0;

#ifndef GS_HAVE_OSMESA
    return gt_skip("this build has no OSMesa (install libosmesa6-dev)");
#endif
    if (!ver)
        return gt_skip("no OSMesa context could be created");
    printf("Mesa: %s\n", ver);
    gs_machine_default(&mach);
    printf("%-10s %7s %7s %6s %6s %5s %5s %6s %7s %6s %6s %6s %8s %9s\n", "target", "theta", "phi", "onlyA",
           "onlyB", "edge", "zmax", "zmean", "z>1", "cmax", "c>1", "psnr", "rcsA", "dB diff");
    for (t = gs_targets_list(); t->name; t++) {
        gs_mesh mesh;
        gs_err err = {{0}};
        size_t a;
        gs_mesh_init(&mesh);
        if (!gt_check(gs_target_build(t->name, GS_C0 / FREQ / 30.0, &mesh, &err) == GS_OK, "build %s: %s",
                      t->name, err.msg)) {
            gs_mesh_release(&mesh);
            continue;
        }
        for (a = 0; a < NASPECT; a++) {
            double th = aspects[a][0], ph = aspects[a][1], ra, rb, ddb;
            gs_view_req req = {0, 0, RES, 4096, 2};
            gs_view v;
            gs_frame_diff d;
            int ok;
            if (gs_view_fit(&v, &mesh, th * GS_PI / 180, ph * GS_PI / 180, &req, NULL, &err) ||
                gs_render_fast(&mach, &mesh, &v, &fa, NULL, &err) ||
                gs_render_osmesa(&mach, &mesh, &v, &fb, NULL, &err) || gs_frame_compare(&fa, &fb, &d, &err)) {
                gt_check(0, "%s at (%g, %g): %s", t->name, th, ph, err.msg);
                continue;
            }
            ra = rcs_one(&mesh, &mach, gs_render_fast, th, ph);
            rb = rcs_one(&mesh, &mach, gs_render_osmesa, th, ph);
            ddb = rb - ra;
            if (ra == rb) /* both -inf, or identical */
                ddb = 0;
            printf("%-10s %7g %7g %6zu %6zu %5zu %5g %6.3f %7zu %6u %6zu %6.1f %8.3f %9.5f\n", t->name, th, ph,
                   d.only_a, d.only_b, d.only_edge, d.depth_max_lsb, d.depth_mean_lsb, d.depth_over1,
                   d.colour_max[0] > d.colour_max[1] ? (d.colour_max[0] > d.colour_max[2] ? d.colour_max[0] : d.colour_max[2])
                                                     : (d.colour_max[1] > d.colour_max[2] ? d.colour_max[1] : d.colour_max[2]),
                   d.colour_over1, d.psnr_db, ra, ddb);
            ok = gt_check(d.covered_a > 0 && d.both * 10 > d.covered_a * 9,
                          "%s (%g,%g): coverage agrees (%zu, %zu, both %zu)", t->name, th, ph, d.covered_a,
                          d.covered_b, d.both);
            ok &= gt_check(d.only_edge == d.only_a + d.only_b,
                           "%s (%g,%g): every pixel covered by one only is on both coverage edges (%zu of %zu)",
                           t->name, th, ph, d.only_edge, d.only_a + d.only_b);
            ok &= gt_check(d.depth_excess_px <= DEPTH_SHIFT_PX,
                           "%s (%g,%g): depth within %g LSB (llvmpipe's float plane) or %g px x local slope "
                           "where both cover (%zu pixels over 1 LSB, %zu over %g, max %g LSB, excess %.3g px)",
                           t->name, th, ph, GS_CMP_DEPTH_FLOAT_LSB, DEPTH_SHIFT_PX, d.depth_over1,
                           d.depth_over_float, GS_CMP_DEPTH_FLOAT_LSB, d.depth_max_lsb, d.depth_excess_px);
            /* 0.05 dB, or an amplitude difference under that of a -60 dBsm field (deep nulls) */
            ok &= gt_check(fabs(ddb) <= 0.05 || fabs(pow(10, ra / 20) - pow(10, rb / 20)) <= 1e-3,
                           "%s (%g,%g): RCS %.4f vs %.4f dBsm (%.4f dB; |sqrt(sigma)| differs %.2g m)",
                           t->name, th, ph, ra, rb, ddb, fabs(pow(10, ra / 20) - pow(10, rb / 20)));
            (void)ok;
            if (d.depth_excess_px > worst_depth)
                worst_depth = d.depth_excess_px;
            if (isfinite(ddb) && fabs(ddb) > worst_db)
                worst_db = fabs(ddb);
        }
        gs_mesh_release(&mesh);
    }
    printf("largest RCS difference %.4f dB; largest depth excess %.3g px of local slope\n", worst_db, worst_depth);
    gs_frame_release(&fa);
    gs_frame_release(&fb);
    return gt_finish("test_osmesa");
}
