/*
 * Cycle-level model benchmarks (make bench): the GRECO frame of the 1 m sphere (tessellated for
 * 10 GHz) at 512 x 512 and 1024 x 1024 and of the NASA almond at 9.92 GHz, 16 px/lambda, on each
 * machine file: host time of the fast path and of the cycle-level model (medians of REPS runs),
 * their ratio, and simulated cycles per host second.  One machine-readable line per case:
 *   bench case=NAME machine=M width=W height=H cycles=C frame_ms=.. fast_ms=.. sim_ms=.. sim_over_fast=..
 * sim_mcycles_s=..
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "grecosim/targets.h"

#include "benchutil.h"

#define REPS 5

static void fail(const gs_err *e)
{
    fprintf(stderr, "bench_sim: %s\n", e->msg);
    exit(1);
}

static void run_case(const char *name, const gs_mesh *m, const char *machine_file, double freq, int res)
{
    gs_machine mach;
    gs_view v;
    gs_view_req req = {freq, 16, res, GS_HW_MAX_VIEWPORT, 2};
    gs_frame fb = {0};
    gs_render_stats rs;
    gs_err err;
    double tf[REPS], ts[REPS];
    int r, capped;
    if (gs_machine_load(&mach, machine_file, &err) ||
        gs_view_fit(&v, m, 30 * GS_PI / 180, 40 * GS_PI / 180, &req, &capped, &err))
        fail(&err);
    for (r = 0; r < REPS; r++) {
        double t0 = now_s(), t1, t2;
        if (gs_render_fast(&mach, m, &v, &fb, NULL, &err))
            fail(&err);
        t1 = now_s();
        if (gs_render_sim(&mach, m, &v, &fb, &rs, &err))
            fail(&err);
        t2 = now_s();
        tf[r] = t1 - t0;
        ts[r] = t2 - t1;
    }
    {
        double mf = median(tf, REPS), ms = median(ts, REPS);
        const char *base = strrchr(machine_file, '/');
        base = base ? base + 1 : machine_file;
        printf("bench case=%s machine=%s width=%d height=%d cycles=%llu frame_ms=%.3f fast_ms=%.3f sim_ms=%.3f "
               "sim_over_fast=%.1f sim_mcycles_s=%.2f\n",
               name, base, v.width, v.height, (unsigned long long)rs.sim_cycles, rs.sim_frame_s * 1e3, mf * 1e3,
               ms * 1e3, ms / mf, rs.sim_cycles / ms / 1e6);
    }
    gs_frame_release(&fb);
}

int main(void)
{
    static const char *machines[] = {"hw/machines/vgx.ini", "hw/machines/gtx.ini", "hw/machines/gt.ini",
                                     "hw/machines/crx24z.ini", "hw/machines/ideal.ini"};
    gs_mesh sphere, almond;
    gs_err err;
    size_t k;
    gs_mesh_init(&sphere);
    gs_mesh_init(&almond);
    if (gs_target_build("sphere:r=1", GS_C0 / 10e9 * GS_DEFAULT_CHORD_WAVELENGTHS, &sphere, &err) ||
        gs_target_build("almond", GS_C0 / 9.92e9 * GS_DEFAULT_CHORD_WAVELENGTHS, &almond, &err))
        fail(&err);
    printf("# medians of %d runs; the sphere and almond GRECO frames on the cycle-level model\n", REPS);
    run_case("sphere512", &sphere, "hw/machines/vgx.ini", 10e9, 512);
    run_case("sphere1024", &sphere, "hw/machines/vgx.ini", 10e9, 1024);
    for (k = 0; k < sizeof machines / sizeof *machines; k++)
        run_case("almond", &almond, machines[k], 9.92e9, 0);
    gs_mesh_release(&sphere);
    gs_mesh_release(&almond);
    return 0;
}
