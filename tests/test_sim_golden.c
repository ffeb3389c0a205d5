/*
 * Golden timing of the cycle-level model: frame cycles and per-stage counts (busy, stalled,
 * starved, items in, items out) of fixed workloads on every machine file, against the committed
 * values in tests/data/sim_golden.txt.  The model is deterministic, so the comparison is exact;
 * every value is printed with its delta so that a reviewer sees what a change did.
 *
 * Workloads: the GRECO frame of a small sphere and of a plate (built-in targets through the host
 * driver), and a fixed hand-made stream of quads, strips, lines and line strips, lit and unlit,
 * with the depth test on and off.
 *
 * After an intended timing change: GS_UPDATE_GOLDEN=1 build/tests/test_sim_golden rewrites the
 * file (run from the repository root), and the diff goes into the commit.
 */
#include "testutil.h"

#include "grecosim/driver.h"
#include "grecosim/sim.h"
#include "grecosim/targets.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#define GOLDEN "tests/data/sim_golden.txt"
#define MAX_LINES 4096

typedef struct golden {
    char key[160]; /* "workload machine.ini stage" or "workload machine.ini cycles" */
    unsigned long long v[5];
    int n;
    int used;
} golden;

static golden table[MAX_LINES];
static int ntable;

static void load_golden(void)
{
    FILE *f = fopen(GOLDEN, "r");
    char line[512];
    while (f && fgets(line, sizeof line, f) && ntable < MAX_LINES) {
        golden *g = &table[ntable];
        char w[64], m[64], s[64];
        int n;
        if (line[0] == '#')
            continue;
        n = sscanf(line, "%63s %63s %63s %llu %llu %llu %llu %llu", w, m, s, &g->v[0], &g->v[1], &g->v[2], &g->v[3],
                   &g->v[4]);
        if (n < 4)
            continue;
        snprintf(g->key, sizeof g->key, "%.50s %.50s %.50s", w, m, s);
        g->n = n - 3;
        ntable++;
    }
    if (f)
        fclose(f);
}

static golden *find(const char *key)
{
    int k;
    for (k = 0; k < ntable; k++)
        if (strcmp(table[k].key, key) == 0)
            return &table[k];
    return NULL;
}

static FILE *update;
static int mismatches, missing;

/* Compare (or record) one line of values; prints it with deltas. */
static void record(const char *key, const unsigned long long *v, int n)
{
    golden *g = find(key);
    int k, same = g && g->n == n;
    if (update) {
        fprintf(update, "%s", key);
        for (k = 0; k < n; k++)
            fprintf(update, " %llu", v[k]);
        fputc('\n', update);
    }
    for (k = 0; same && k < n; k++)
        same = g->v[k] == v[k];
    printf("  %-40s", key);
    for (k = 0; k < n; k++) {
        long long d = g && g->n == n ? (long long)v[k] - (long long)g->v[k] : 0;
        if (d)
            printf(" %llu (%+lld)", v[k], d);
        else
            printf(" %llu", v[k]);
    }
    printf("%s\n", !g ? "  [no golden value]" : same ? "" : "  [CHANGED]");
    if (!g)
        missing++;
    else if (!same)
        mismatches++;
    if (g)
        g->used = 1;
}

/* The hand-made stream: 96 x 64 window = object coordinates; no random numbers. */
static void mixed_stream(gs_cmdbuf *b)
{
    int k;
    gt_cmd_viewport(b, 96, 64, 1.0);
    gt_cmd_op(b, GS_CMD_MODE, (int32_t)(GS_MODE_DEPTH_TEST | GS_MODE_LIGHTING), 2);
    gt_cmd_op(b, GS_CMD_CLEAR, 0, 0);
    gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_QUADS, 0);
    for (k = 0; k < 12; k++) {
        double x = 2 + 7.5 * k, y = 3 + 2 * (k % 5), z = 0.1 + 0.06 * k;
        gt_cmd_vertex(b, x, y, z, 0.1 * k, 0.2, 1);
        gt_cmd_vertex(b, x + 14, y, z, 0.1 * k, -0.2, 1);
        gt_cmd_vertex(b, x + 14, y + 20, z + 0.2, -0.3, 0.2, 1);
        gt_cmd_vertex(b, x, y + 20, z + 0.2, 0.2, 0.1, 1);
    }
    gt_cmd_op(b, GS_CMD_END, 0, 0);
    gt_cmd_op(b, GS_CMD_MODE, (int32_t)GS_MODE_DEPTH_TEST, 0);
    gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_TRISTRIP, 0);
    for (k = 0; k < 30; k++)
        gt_cmd_vertex(b, 1 + 3.1 * k, 30 + 12 * (k & 1), 1.2 - 0.04 * k, 0.9, 0.1 * (k % 10), 0.4);
    gt_cmd_op(b, GS_CMD_END, 0, 0);
    gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_LINES, 0);
    for (k = 0; k < 40; k++) {
        gt_cmd_vertex(b, 3 + 2.2 * k, 2 + 1.4 * k, 0.05, 1, 0, 0);
        gt_cmd_vertex(b, 90 - 1.7 * k, 60 - 0.5 * k, 0.95, 0, 1, 0);
    }
    gt_cmd_op(b, GS_CMD_END, 0, 0);
    gt_cmd_op(b, GS_CMD_MODE, 0, 0);
    gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_LINESTRIP, 0);
    for (k = 0; k < 50; k++)
        gt_cmd_vertex(b, 48 + 40 * ((k * 37) % 101) / 101.0 - 20, 32 + 28 * ((k * 53) % 97) / 97.0 - 14, 0.5, 0.5, 0.5,
                      1);
    gt_cmd_op(b, GS_CMD_END, 0, 0);
    gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
    gt_cmd_vertex(b, -200, -100, 0.5, 1, 1, 0);
    gt_cmd_vertex(b, 300, 10, 0.5, 0, 1, 1);
    gt_cmd_vertex(b, 40, 500, 0.5, 1, 0, 1);
    gt_cmd_op(b, GS_CMD_END, 0, 0);
    gt_cmd_op(b, GS_CMD_READBACK, 0, 0);
    gt_cmd_op(b, GS_CMD_FINISH, 0, 0);
}

static int target_stream(const char *spec, double chord, double th, double ph, int res, gs_cmdbuf *b)
{
    gs_mesh mesh;
    gs_view v;
    gs_err err;
    gs_view_req req = {10e9, 16, res, 1024, 2};
    int rc = 0;
    gs_mesh_init(&mesh);
    if (gs_target_build(spec, chord, &mesh, &err) ||
        gs_view_fit(&v, &mesh, th * GS_PI / 180, ph * GS_PI / 180, &req, NULL, &err) ||
        gs_driver_encode(&mesh, &v, b, &err)) {
        printf("%s: %s\n", spec, err.msg);
        rc = -1;
    }
    gs_mesh_release(&mesh);
    return rc;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp((const char *)a, (const char *)b);
}

int main(void)
{
    static const char *names[] = {"sphere48", "plate64", "mixed"};
    char files[32][128];
    int nfiles = 0, w, k;
    DIR *d = opendir("hw/machines");
    struct dirent *de;
    const char *upd = getenv("GS_UPDATE_GOLDEN");

    while (d && (de = readdir(d)) != NULL && nfiles < 32) {
        size_t len = strlen(de->d_name);
        if (len > 4 && strcmp(de->d_name + len - 4, ".ini") == 0)
            snprintf(files[nfiles++], sizeof files[0], "%.120s", de->d_name);
    }
    if (d)
        closedir(d);
    qsort(files, (size_t)nfiles, sizeof files[0], cmp_str);
    load_golden();
    if (upd && *upd && strcmp(upd, "0") != 0) {
        update = fopen(GOLDEN, "w");
        if (!update) {
            perror(GOLDEN);
            return 1;
        }
        fprintf(update, "# Golden timing of the cycle-level model (tests/test_sim_golden.c): per workload and machine\n"
                        "# file, the frame's cycles, then per stage: busy stalled starved items_in items_out.\n"
                        "# Regenerate with GS_UPDATE_GOLDEN=1 build/tests/test_sim_golden after an intended change.\n");
    }
    printf("workload machine stage: busy stalled starved items_in items_out (delta against %s)\n", GOLDEN);
    for (w = 0; w < 3; w++) {
        gs_cmdbuf b;
        gs_cmdbuf_init(&b);
        if (w == 0   ? target_stream("sphere:r=1", 0.01, 30, 40, 48, &b)
            : w == 1 ? target_stream("plate:a=1,b=0.5", 0.01, 35, 10, 64, &b)
                     : (mixed_stream(&b), 0)) {
            gt_check(0, "workload %s", names[w]);
            continue;
        }
        for (k = 0; k < nfiles; k++) {
            char path[256], key[160];
            gs_machine m;
            gs_frame fb = {0};
            gs_sim_stats ss;
            gs_err err;
            unsigned long long v[5];
            size_t s;
            snprintf(path, sizeof path, "hw/machines/%.120s", files[k]);
            if (gs_machine_load(&m, path, &err) || gs_sim_run(&m, &b, &fb, &ss, NULL, &err)) {
                gt_check(0, "%s on %s: %s", names[w], files[k], err.msg);
                continue;
            }
            snprintf(key, sizeof key, "%.20s %.100s cycles", names[w], files[k]);
            v[0] = ss.cycles;
            record(key, v, 1);
            for (s = 0; s < ss.nstages; s++) {
                snprintf(key, sizeof key, "%.20s %.100s %.31s", names[w], files[k], ss.stage[s].name);
                v[0] = ss.stage[s].busy;
                v[1] = ss.stage[s].stalled;
                v[2] = ss.stage[s].starved;
                v[3] = ss.stage[s].items_in;
                v[4] = ss.stage[s].items_out;
                record(key, v, 5);
            }
            printf("  %s on %s: %llu cycles = %.6g ms, bottleneck %s\n", names[w], m.name,
                   (unsigned long long)ss.cycles, ss.frame_s * 1e3, ss.bottleneck);
            gs_frame_release(&fb);
        }
        gs_cmdbuf_release(&b);
    }
    if (update) {
        fclose(update);
        printf("wrote %s\n", GOLDEN);
        gt_check(1, "golden values rewritten (GS_UPDATE_GOLDEN)");
        return gt_finish("test_sim_golden");
    }
    {
        int unused = 0;
        for (k = 0; k < ntable; k++)
            unused += !table[k].used;
        gt_check(ntable > 0 && missing == 0 && mismatches == 0 && unused == 0,
                 "frame cycles and per-stage counts of 3 workloads on %d machine files equal %s (%d lines: %d changed, "
                 "%d without a golden value, %d golden values not produced)",
                 nfiles, GOLDEN, ntable, mismatches, missing, unused);
    }
    return gt_finish("test_sim_golden");
}
