/* Aspects in parallel: gs_rcs_run with 2, 3 and 7 threads gives the rows of one thread, bit for
 * bit and in the same order, on the fast path and on the cycle-level model; and one aspect on
 * several threads (its pixel sum split over them: the sweep recurrence by pixel blocks, the direct
 * sum by frequencies) gives the rows of one thread too. */
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "physics.h"
#include "testutil.h"

static int run(const gs_mesh *m, const gs_machine *mach, gs_renderer_fn fn, int threads, const char *th, const char *ph,
               gs_rcs_row **rows, size_t *n)
{
    return ph_rcs_sweep(m, mach, fn, threads, th, ph, "6e9:10e9:2e9", 64, rows, n, NULL);
}

int main(void)
{
    static const char *targets[] = {"almond", "trihedral:a=0.2", "cylinder:r=0.05,l=0.2"};
    static const int counts[] = {2, 3, 7};
    gs_machine mach;
    size_t t, c;
    gs_machine_default(&mach);
    gt_check(gs_default_threads() >= 1, "gs_default_threads() = %d (cores)", gs_default_threads());
    for (t = 0; t < sizeof targets / sizeof *targets; t++) {
        gs_mesh m;
        gs_err err;
        gs_rcs_row *ref = NULL;
        size_t nref = 0;
        int k;
        gs_mesh_init(&m);
        if (gs_target_build(targets[t], 3e8 / 10e9 / 30, &m, &err)) {
            gt_check(0, "build %s: %s", targets[t], err.msg);
            continue;
        }
        for (k = 0; k < 2; k++) {
            gs_renderer_fn fn = k ? gs_render_sim : gs_render_fast;
            const char *ph = k ? "0:90:30" : "0:180:10";
            if (run(&m, &mach, fn, 1, "60:120:30", ph, &ref, &nref)) {
                gt_check(0, "%s: one thread runs", targets[t]);
                continue;
            }
            for (c = 0; c < sizeof counts / sizeof *counts; c++) {
                gs_rcs_row *rows = NULL;
                size_t n = 0, i, diff = 0;
                if (run(&m, &mach, fn, counts[c], "60:120:30", ph, &rows, &n)) {
                    gt_check(0, "%s: %d threads run", targets[t], counts[c]);
                    continue;
                }
                for (i = 0; i < n && i < nref; i++)
                    diff += memcmp(&rows[i], &ref[i], sizeof rows[i]) != 0;
                gt_check(n == nref && diff == 0, "%s, %s: %d threads give the %zu rows of one thread (%zu differ)", targets[t],
                         k ? "sim" : "fast", counts[c], nref, diff);
                free(rows);
            }
            free(ref);
            ref = NULL;
        }
        gs_mesh_release(&m);
    }
    /* one aspect of a 1 m sphere at 400 px (about 125,000 covered pixels, 4 blocks of
     * GS_PO_SWEEP_BLOCK): 9 frequencies (the recurrence) and 3 (the direct sum) */
    {
        static const char *fr[] = {"6e9:10e9:0.5e9", "6e9:10e9:2e9"};
        gs_mesh m;
        size_t k;
        if (ph_target("sphere:r=1", 10e9, &m)) {
            gt_check(0, "build sphere");
        } else {
            for (k = 0; k < 2; k++) {
                gs_rcs_row *ref = NULL, *rows = NULL;
                size_t nref = 0, n = 0, c2, i, diff;
                if (ph_rcs_sweep(&m, &mach, gs_render_fast, 1, "50", "20", fr[k], 400, &ref, &nref, NULL)) {
                    gt_check(0, "one aspect, one thread runs");
                    continue;
                }
                for (c2 = 0; c2 < sizeof counts / sizeof *counts; c2++) {
                    if (ph_rcs_sweep(&m, &mach, gs_render_fast, counts[c2], "50", "20", fr[k], 400, &rows, &n, NULL)) {
                        gt_check(0, "one aspect, %d threads run", counts[c2]);
                        continue;
                    }
                    for (i = 0, diff = 0; i < n && i < nref; i++)
                        diff += memcmp(&rows[i], &ref[i], sizeof rows[i]) != 0;
                    gt_check(n == nref && diff == 0, "sphere, one aspect, --freq %s (%s): %d threads give the %zu rows of one thread (%zu differ)",
                             fr[k], k ? "direct sum" : "recurrence", counts[c2], nref, diff);
                    free(rows);
                    rows = NULL;
                }
                free(ref);
            }
            gs_mesh_release(&m);
        }
    }
    return gt_finish("test_threads");
}
