/* The cycle-level model leaves the frame the functional path leaves, so `rcs --renderer sim`
 * gives the same numbers as `--renderer fast`: every built-in target, several aspects and
 * frequencies, and random meshes, on several machine files, compared exactly. */
#include <stdlib.h>
#include <string.h>

#include "grecosim/run.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "physics.h"
#include "testutil.h"

static double urand(uint64_t *s) { return (double)(gt_rand(s) >> 11) * (1.0 / 9007199254740992.0); }

static int run(const gs_mesh *m, const gs_machine *mach, gs_renderer_fn fn, gs_rcs_row **rows, size_t *n, gs_rcs_times *tm)
{
    return ph_rcs_sweep(m, mach, fn, 1, "30:150:60", "0:90:45", "8e9:10e9:1e9", 48, rows, n, tm);
}

static void compare(const char *what, const gs_mesh *m, const gs_machine *mach)
{
    gs_rcs_row *a = NULL, *b = NULL;
    size_t na = 0, nb = 0, i, diff = 0;
    gs_rcs_times ta, tb;
    if (run(m, mach, gs_render_fast, &a, &na, &ta) || run(m, mach, gs_render_sim, &b, &nb, &tb)) {
        gt_check(0, "%s on %s: runs", what, mach->name);
        free(a);
        free(b);
        return;
    }
    for (i = 0; i < na && i < nb; i++)
        diff += memcmp(&a[i].S, &b[i].S, sizeof a[i].S) != 0;
    gt_check(na == nb && na > 0 && diff == 0 && tb.sim_cycles > 0,
             "%s on %s: %zu rows, %zu differ between fast and sim (sim: %llu cycles, %.3g s simulated)", what, mach->name, na,
             diff, (unsigned long long)tb.sim_cycles, tb.sim_frame_s);
    free(a);
    free(b);
}

int main(void)
{
    static const char *targets[] = {"sphere:r=0.1",   "plate:a=0.2,b=0.1", "disc:r=0.1", "cylinder:r=0.05,l=0.2",
                                    "ellipsoid:a=0.1,b=0.07,c=0.04", "dihedral:a=0.2,b=0.15", "trihedral:a=0.15",
                                    "trihedral:a=0.15,shape=square", "almond", "ogive"};
    static const char *machines[] = {"hw/machines/vgx.ini", "hw/machines/gt.ini", "hw/machines/crx24z.ini"};
    size_t t, k;
    uint64_t seed = 12345;
    for (k = 0; k < sizeof machines / sizeof *machines; k++) {
        gs_machine mach;
        gs_err err;
        if (gs_machine_load(&mach, machines[k], &err)) {
            gt_check(0, "load %s: %s", machines[k], err.msg);
            continue;
        }
        for (t = 0; t < sizeof targets / sizeof *targets; t++) {
            gs_mesh m;
            gs_mesh_init(&m);
            if (gs_target_build(targets[t], 3e8 / 10e9 / 30, &m, &err)) {
                gt_check(0, "build %s: %s", targets[t], err.msg);
                continue;
            }
            compare(targets[t], &m, &mach);
            gs_mesh_release(&m);
        }
        /* random meshes: a soup of triangles, smooth and flat */
        {
            int flat;
            for (flat = 0; flat < 2; flat++) {
                gs_mesh m;
                int i;
                gs_mesh_init(&m);
                if (gs_mesh_reserve(&m, 900, 300, !flat))
                    return 1;
                for (i = 0; i < 300; i++) {
                    uint32_t v[3];
                    int c;
                    for (c = 0; c < 3; c++) {
                        double x = urand(&seed) - 0.5, y = urand(&seed) - 0.5, z = urand(&seed) - 0.5;
                        gs_vec3 n = gs_v3_unit(gs_v3(urand(&seed) - 0.5, urand(&seed) - 0.5, urand(&seed) - 0.5));
                        if (gs_mesh_add_vertex(&m, gs_v3(0.2 * x, 0.2 * y, 0.2 * z), n, &v[c]))
                            return 1;
                    }
                    if (gs_mesh_add_face(&m, v[0], v[1], v[2], 0))
                        return 1;
                }
                compare(flat ? "random flat soup" : "random smooth soup", &m, &mach);
                gs_mesh_release(&m);
            }
        }
    }
    return gt_finish("test_sim_rcs");
}
