/*
 * The cycle-level model (hw/sim/): its frames are gs_hw_execute's bit for bit (built-in targets,
 * random streams of every primitive and mode, malformed streams) on every machine file under
 * hw/machines/; gs_render_sim's are gs_render_fast's; a starved machine (every FIFO one deep)
 * finishes, slower, with the same frame; the stall detector names the box and the FIFO instead of
 * hanging; the counts are consistent (one stage's items out are the next one's items in, busy +
 * stalled + starved <= cycles x units) and do not depend on how the scheduler skips (ticking every
 * unit every cycle, pushing no items ahead); the VCD and CSV traces are well formed and leave the
 * counts alone; the JSON profile; the colour table / RAMDAC.
 */
#include "testutil.h"

#include "grecosim/driver.h"
#include "grecosim/sim.h"
#include "grecosim/targets.h"

#include "../hw/sim/sim_internal.h"

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define MAX_MACHINES 16

static gs_machine machines[MAX_MACHINES];
static char machine_files[MAX_MACHINES][256];
static int nmachines;

static int cmp_str(const void *a, const void *b)
{
    return strcmp((const char *)a, (const char *)b);
}

static void load_machines(void)
{
    DIR *d = opendir("hw/machines");
    struct dirent *de;
    int k;
    if (!d)
        return;
    while ((de = readdir(d)) != NULL && nmachines < MAX_MACHINES) {
        size_t len = strlen(de->d_name);
        if (len > 4 && strcmp(de->d_name + len - 4, ".ini") == 0)
            snprintf(machine_files[nmachines++], sizeof machine_files[0], "hw/machines/%s", de->d_name);
    }
    closedir(d);
    qsort(machine_files, (size_t)nmachines, sizeof machine_files[0], cmp_str);
    for (k = 0; k < nmachines; k++) {
        gs_err err;
        if (gs_machine_load(&machines[k], machine_files[k], &err) != GS_OK) {
            printf("%s\n", err.msg);
            gt_check(0, "load %s", machine_files[k]);
        }
    }
}

static const gs_machine *machine_named(const char *file)
{
    int k;
    for (k = 0; k < nmachines; k++)
        if (strstr(machine_files[k], file))
            return &machines[k];
    return NULL;
}

static int frames_equal(const gs_frame *a, const gs_frame *b)
{
    size_t n;
    if (!a->z || !b->z)
        return !a->z && !b->z;
    if (a->width != b->width || a->height != b->height || a->z_bits != b->z_bits || a->colour_bits != b->colour_bits)
        return 0;
    n = (size_t)a->width * (size_t)a->height;
    return memcmp(a->z, b->z, n * sizeof *a->z) == 0 && memcmp(a->rgb, b->rgb, 3 * n * sizeof *a->rgb) == 0;
}

/* Pixels written (not the clear value) in a frame: so that a comparison compares something. */
static long covered(const gs_frame *f)
{
    size_t i, n;
    long c = 0;
    if (!f->z)
        return 0;
    n = (size_t)f->width * (size_t)f->height;
    for (i = 0; i < n; i++)
        c += f->z[i] != gs_frame_zclear(f) || f->rgb[3 * i] || f->rgb[3 * i + 1] || f->rgb[3 * i + 2];
    return c;
}

/* ---- streams ---- */

static uint64_t rng = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    return gt_urand(&rng);
}
static double urange(double lo, double hi)
{
    return gt_urange(&rng, lo, hi);
}

/*
 * A random stream over a w x h viewport: every primitive type, lit and unlit, depth test on and
 * off, one- and two-sided, triangles crossing depth 0 and 1 and the guard band, degenerate ones,
 * incomplete primitives, CLEAR and READBACK mid-stream, a second VIEWPORT (same or other size),
 * with or without FINISH.
 */
static void random_stream(gs_cmdbuf *b, int w, int h, int groups)
{
    int g, k;
    double r;
    gt_cmd_viewport(b, w, h, 1.0);
    gt_cmd_op(b, GS_CMD_MODE, (int32_t)GS_MODE_GRECO, 3);
    gt_cmd_op(b, GS_CMD_CLEAR, 0, 0);
    for (g = 0; g < groups; g++) {
        int prim = 1 + (int)(urand() * 5), n;
        r = urand();
        if (r < 0.15) {
            unsigned mode = (urand() < 0.5 ? GS_MODE_TWO_SIDED : 0u) | (urand() < 0.7 ? GS_MODE_DEPTH_TEST : 0u) |
                            (urand() < 0.5 ? GS_MODE_LIGHTING : 0u);
            gt_cmd_op(b, GS_CMD_MODE, (int32_t)mode, (int32_t)(urand() * 9));
        } else if (r < 0.18) {
            gt_cmd_op(b, GS_CMD_CLEAR, 0, 0);
        } else if (r < 0.21) {
            gt_cmd_op(b, GS_CMD_READBACK, 0, 0);
        } else if (r < 0.23) {
            if (urand() < 0.5)
                gt_cmd_viewport(b, w, h, urange(0.5, 1.0));
            else
                gt_cmd_viewport(b, w + 7, h - 3, 1.0);
        }
        n = prim == GS_PRIM_QUADS ? 4 * (1 + (int)(urand() * 3)) : 2 + (int)(urand() * 10);
        if (urand() < 0.2)
            n += 1; /* an incomplete primitive at END */
        gt_cmd_op(b, GS_CMD_BEGIN, prim, 0);
        {
            double cx = urange(-0.2 * w, 1.2 * w), cy = urange(-0.2 * h, 1.2 * h);
            double size = urand() < 0.1 ? 60000.0 : urange(1.0, 0.6 * w);
            for (k = 0; k < n; k++) {
                double x = cx + urange(-size, size), y = cy + urange(-size, size), z = urange(-0.3, 1.3);
                if (urand() < 0.05 && k > 0)
                    x = cx, y = cy; /* degenerate */
                gt_cmd_vertex(b, x, y, z, urange(-1.1, 1.1), urange(-1.1, 1.1), urange(-1.1, 1.1));
            }
        }
        gt_cmd_op(b, GS_CMD_END, 0, 0);
    }
    r = urand();
    if (r < 0.6) {
        gt_cmd_op(b, GS_CMD_READBACK, 0, 0);
        gt_cmd_op(b, GS_CMD_FINISH, 0, 0);
    } else if (r < 0.8) {
        gt_cmd_op(b, GS_CMD_READBACK, 0, 0); /* the stream ends while the host reads back */
    }
}

/* Frame and errors of gs_sim_run against gs_hw_execute on one stream. */
static int compare_exec(const gs_machine *m, const gs_cmdbuf *b, gs_sim_stats *ss, const char *what, int verbose)
{
    gs_frame fe = {0}, fs = {0};
    gs_exec_stats es;
    gs_err e1, e2;
    gs_status r1, r2;
    int ok;
    memset(&e1, 0, sizeof e1);
    memset(&e2, 0, sizeof e2);
    r1 = gs_hw_execute(m, b, &fe, &es, &e1);
    r2 = gs_sim_run(m, b, &fs, ss, NULL, &e2);
    ok = r1 == r2 && (r1 == GS_OK || strcmp(e1.msg, e2.msg) == 0) && frames_equal(&fe, &fs);
    if (ok && r1 == GS_OK && ss)
        ok = ss->pixels == es.writes && ss->primitives == es.tris_in + es.lines;
    if (!ok || verbose)
        printf("  %s on %s: exec %d '%s', sim %d '%s', frames %s, %ld pixels drawn, writes %llu/%llu\n", what, m->name,
               (int)r1, e1.msg, (int)r2, e2.msg, frames_equal(&fe, &fs) ? "equal" : "DIFFER", covered(&fe),
               (unsigned long long)es.writes, ss ? (unsigned long long)ss->pixels : 0ull);
    gs_frame_release(&fe);
    gs_frame_release(&fs);
    return ok;
}

/* A GRECO frame of a built-in target. */
static int target_stream(const char *spec, double chord, double th_deg, double ph_deg, int res, gs_cmdbuf *b,
                         gs_mesh *mesh, gs_view *v)
{
    gs_err err;
    gs_view_req req = {10e9, 16, res, 1024, 2};
    gs_mesh_init(mesh);
    if (gs_target_build(spec, chord, mesh, &err) ||
        gs_view_fit(v, mesh, th_deg * GS_PI / 180, ph_deg * GS_PI / 180, &req, NULL, &err) ||
        gs_driver_encode(mesh, v, b, &err)) {
        printf("%s: %s\n", spec, err.msg);
        return -1;
    }
    return 0;
}

static const struct {
    const char *spec;
    double chord, th, ph;
    int res;
} targets[] = {
    {"sphere:r=1", 0.004, 30, 40, 64}, {"plate:a=1,b=0.5", 0.01, 35, 10, 64}, {"cylinder", 0.01, 80, 20, 56},
    {"dihedral", 0.01, 90, 30, 48},    {"trihedral", 0.01, 50, 45, 48},       {"almond", 0.002, 90, 20, 64},
    {"ogive", 0.002, 70, 0, 48},       {"ellipsoid", 0.01, 20, 70, 40},
};
enum { NTARGETS = sizeof targets / sizeof targets[0] };

/* ---- the checks ---- */

static void test_targets(void)
{
    int t, k, all = 1, fast_ok = 1, runs = 0;
    for (t = 0; t < NTARGETS; t++) {
        gs_cmdbuf b;
        gs_mesh mesh;
        gs_view v;
        gs_cmdbuf_init(&b);
        if (target_stream(targets[t].spec, targets[t].chord, targets[t].th, targets[t].ph, targets[t].res, &b, &mesh,
                          &v)) {
            all = 0;
            continue;
        }
        for (k = 0; k < nmachines; k++) {
            gs_sim_stats ss;
            gs_frame ff = {0}, fsim = {0};
            gs_render_stats rf, rs;
            gs_err err;
            all &= compare_exec(&machines[k], &b, &ss, targets[t].spec, 0);
            runs++;
            if (gs_render_fast(&machines[k], &mesh, &v, &ff, &rf, &err) ||
                gs_render_sim(&machines[k], &mesh, &v, &fsim, &rs, &err) || !frames_equal(&ff, &fsim) ||
                rf.tris_in != rs.tris_in || rf.tris_setup != rs.tris_setup || rf.fragments != rs.fragments ||
                rf.writes != rs.writes || rs.sim_cycles != ss.cycles ||
                fabs(rs.sim_frame_s - ss.frame_s) > 1e-12 * ss.frame_s) {
                printf("  %s on %s: gs_render_sim differs from gs_render_fast (tris %llu/%llu setup %llu/%llu frags "
                       "%llu/%llu writes %llu/%llu cycles %llu/%llu)\n",
                       targets[t].spec, machines[k].name, (unsigned long long)rs.tris_in,
                       (unsigned long long)rf.tris_in, (unsigned long long)rs.tris_setup,
                       (unsigned long long)rf.tris_setup, (unsigned long long)rs.fragments,
                       (unsigned long long)rf.fragments, (unsigned long long)rs.writes, (unsigned long long)rf.writes,
                       (unsigned long long)rs.sim_cycles, (unsigned long long)ss.cycles);
                fast_ok = 0;
            }
            gs_frame_release(&ff);
            gs_frame_release(&fsim);
        }
        printf("  %-16s %3dx%-3d %6zu commands: %d machines\n", targets[t].spec, v.width, v.height, b.n, nmachines);
        gs_mesh_release(&mesh);
        gs_cmdbuf_release(&b);
    }
    gt_check(all && runs == NTARGETS * nmachines,
             "built-in targets (%d) on every machine file (%d): gs_sim_run's frame is gs_hw_execute's bit for bit",
             NTARGETS, nmachines);
    gt_check(fast_ok,
             "gs_render_sim gives gs_render_fast's frame and counts (tris, setup, fragments, writes), and the cycles");
}

static void test_random_streams(void)
{
    int k, s, all = 1, n = 0, nstreams = 12;
    long drawn = 0;
    const char *env = getenv("GS_SIM_STREAMS"); /* more for a stress run */
    if (env && atoi(env) > 0)
        nstreams = atoi(env);
    for (s = 0; s < nstreams; s++) {
        gs_cmdbuf b;
        gs_frame fe = {0};
        gs_err err;
        int w = 24 + (int)(urand() * 60), h = 20 + (int)(urand() * 50);
        gs_cmdbuf_init(&b);
        random_stream(&b, w, h, 30 + (int)(urand() * 40));
        if (gs_hw_execute(&machines[0], &b, &fe, NULL, &err) == GS_OK)
            drawn += covered(&fe);
        gs_frame_release(&fe);
        for (k = 0; k < nmachines; k++) {
            gs_sim_stats ss;
            char what[64];
            snprintf(what, sizeof what, "random stream %d (%zu commands)", s, b.n);
            all &= compare_exec(&machines[k], &b, &ss, what, 0);
            n++;
        }
        gs_cmdbuf_release(&b);
    }
    gt_check(all && drawn > 0,
             "%d random streams (every primitive, lit/unlit, depth test on/off, clipping, CLEAR/READBACK/VIEWPORT "
             "mid-stream) on every machine: frames equal gs_hw_execute's (%ld pixels drawn on %s)",
             n, drawn, machines[0].name);
}

/* Malformed streams: the same status and message as gs_hw_execute, and the same partial frame. */
static void test_malformed(void)
{
    int all = 1, c;
    for (c = 0; c < 7; c++) {
        gs_cmdbuf b;
        gs_sim_stats ss;
        char what[64];
        gs_cmdbuf_init(&b);
        if (c == 6) {
            gt_cmd_op(&b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0); /* before any VIEWPORT */
        } else {
            random_stream(&b, 40, 30, 10);
            switch (c) {
            case 0:
                gt_cmd_op(&b, GS_CMD_VERTEX, 0, 0);
                break; /* outside BEGIN/END (or after FINISH) */
            case 1:
                gt_cmd_op(&b, 99, 0, 0);
                break; /* unknown opcode */
            case 2:
                gt_cmd_op(&b, GS_CMD_MODE, 0x80, 0);
                break; /* unknown flag */
            case 3:
                gt_cmd_op(&b, GS_CMD_BEGIN, GS_PRIM_LINES, 0); /* the stream ends inside */
                gt_cmd_vertex(&b, 1, 1, 0.5, 1, 0, 0);
                gt_cmd_vertex(&b, 30, 20, 0.5, 0, 1, 0);
                break;
            case 4:
                gt_cmd_op(&b, GS_CMD_FINISH, 0, 0);
                gt_cmd_op(&b, GS_CMD_CLEAR, 0, 0);
                break; /* after FINISH */
            default:
                gt_cmd_op(&b, GS_CMD_MODE, (int32_t)GS_MODE_GRECO, 9);
                break; /* 9 lights */
            }
        }
        snprintf(what, sizeof what, "malformed stream %d", c);
        all &= compare_exec(machine_named("vgx.ini"), &b, &ss, what, 1);
        gs_cmdbuf_release(&b);
    }
    gt_check(all, "malformed streams: the same error (status and message) and the same partial frame as gs_hw_execute");
}

/* A copy of m with every FIFO `depth` deep (latencies kept; the host's high-water mark at the
 * depth). */
static gs_machine with_fifos(const gs_machine *m, int depth)
{
    gs_machine r = *m;
    r.host.fifo_depth = r.geometry.fifo_depth = r.setup.fifo_depth = r.edge.fifo_depth = r.span.fifo_depth = depth;
    r.host.fifo_high_water = depth;
    return r;
}

static int stats_equal(const gs_sim_stats *a, const gs_sim_stats *b)
{
    size_t k;
    if (a->cycles != b->cycles || a->nstages != b->nstages || a->pixels != b->pixels ||
        a->primitives != b->primitives || strcmp(a->bottleneck, b->bottleneck) != 0)
        return 0;
    for (k = 0; k < a->nstages; k++)
        if (memcmp(&a->stage[k], &b->stage[k], sizeof a->stage[k]) != 0)
            return 0;
    return 1;
}

static void test_starved(void)
{
    const char *files[] = {"vgx.ini", "gtx.ini", "crx24z.ini", "ideal.ini"};
    int f, w, ok = 1;
    for (w = 0; w < 2; w++) {
        gs_cmdbuf b;
        gs_mesh mesh;
        gs_view v;
        gs_cmdbuf_init(&b);
        /* a fill-heavy frame (the plate, few vertices, many pixels) and a geometry-heavy one */
        if (target_stream(w ? "sphere:r=1" : "plate:a=1,b=0.5", 0.01, 30, 40, w ? 48 : 96, &b, &mesh, &v)) {
            gt_check(0, "stream");
            return;
        }
        for (f = 0; f < 4; f++) {
            const gs_machine *m = machine_named(files[f]);
            gs_machine starved, deep;
            gs_frame f1 = {0}, f2 = {0}, fe = {0};
            gs_sim_stats s1, s2, s3;
            gs_err err;
            sim_opts o = {1, 1, NULL};
            int good;
            if (!m)
                continue;
            starved = with_fifos(m, 1);
            deep = with_fifos(m, 4096);
            good = gs_hw_execute(m, &b, &fe, NULL, &err) == GS_OK &&
                   gs_sim_run(&starved, &b, &f1, &s1, NULL, &err) == GS_OK &&
                   gs_sim_run(&deep, &b, &f2, &s2, NULL, &err) == GS_OK && frames_equal(&fe, &f1) &&
                   frames_equal(&fe, &f2) && s1.cycles > s2.cycles;
            /* the starved machine ticked every cycle without lookahead: the same counts */
            good =
                good && gs_sim_run_opts(&starved, &b, &f1, &s3, NULL, &o, &err) == GS_OK && stats_equal(&s1, &s3);
            printf("  %-10s %-16s every FIFO 1 deep: %8llu cycles, 4096 deep: %8llu cycles (%.2fx); stalled cycles "
                   "host %llu / %llu, span %llu / %llu\n",
                   w ? "sphere" : "plate", m->name, (unsigned long long)s1.cycles, (unsigned long long)s2.cycles,
                   (double)s1.cycles / (double)s2.cycles, (unsigned long long)s1.stage[ST_HOST].stalled,
                   (unsigned long long)s2.stage[ST_HOST].stalled, (unsigned long long)s1.stage[ST_SPAN].stalled,
                   (unsigned long long)s2.stage[ST_SPAN].stalled);
            ok &= good;
            gs_frame_release(&f1);
            gs_frame_release(&f2);
            gs_frame_release(&fe);
        }
        gs_mesh_release(&mesh);
        gs_cmdbuf_release(&b);
    }
    gt_check(ok, "starved machines (every FIFO one deep) finish with the same frame, slower than with 4096-deep "
                 "FIFOs, and ticking every cycle gives the same counts");
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A FIFO that refuses every push (the internal hook): the run ends with GS_ERR_RANGE naming it. */
static void test_stall_detector(void)
{
    static const char *fifos[] = {"host->geometry", "geometry->setup", "setup->edge",
                                  "edge->span",     "span0->image0.0", "span4->image4.3"};
    const gs_machine *vgx = machine_named("vgx.ini");
    gs_machine m;
    gs_cmdbuf b;
    gs_mesh mesh;
    gs_view v;
    int k, all = 1;
    if (!vgx) {
        gt_check(0, "vgx.ini");
        return;
    }
    m = *vgx;
    m.stall_cycles = 5000;
    gs_cmdbuf_init(&b);
    if (target_stream("sphere:r=1", 0.01, 30, 40, 48, &b, &mesh, &v))
        return;
    for (k = 0; k < 6; k++) {
        int mode;
        for (mode = 0; mode < 2; mode++) {
            gs_frame fb = {0};
            gs_sim_stats ss;
            gs_err err;
            sim_opts o = {mode, mode, fifos[k]};
            double t0 = now_s(), dt;
            gs_status st;
            memset(&err, 0, sizeof err);
            st = gs_sim_run_opts(&m, &b, &fb, &ss, NULL, &o, &err);
            dt = now_s() - t0;
            if (st != GS_ERR_RANGE || !strstr(err.msg, "simulation stalled at cycle") || !strstr(err.msg, fifos[k]) ||
                dt > 30)
                all = 0;
            printf("  blocked %-16s%s: status %d, \"%s\" (%.3f s)\n", fifos[k], mode ? " (tick every cycle)" : "",
                   (int)st, err.msg, dt);
            gs_frame_release(&fb);
        }
    }
    gt_check(all,
             "a FIFO that never takes an item: GS_ERR_RANGE \"simulation stalled at cycle C: BOX waits on FIFO F\" "
             "naming that FIFO, within stall_cycles, no hang");
    gs_mesh_release(&mesh);
    gs_cmdbuf_release(&b);
}

/* Items out of one stage = items in of the next; busy + stalled + starved <= cycles x units. */
static int counts_consistent(const gs_sim_stats *s, char *why, size_t n)
{
    size_t k;
    double best = -1;
    const char *bn = "";
    for (k = ST_HOST; k < ST_IMAGE; k++)
        if (s->stage[k].items_out != s->stage[k + 1].items_in) {
            snprintf(why, n, "%s out %llu != %s in %llu", s->stage[k].name, (unsigned long long)s->stage[k].items_out,
                     s->stage[k + 1].name, (unsigned long long)s->stage[k + 1].items_in);
            return 0;
        }
    for (k = 0; k < s->nstages; k++) {
        const gs_stage_stats *g = &s->stage[k];
        double u = (double)g->busy / ((double)s->cycles * g->units);
        if (g->busy + g->stalled + g->starved > s->cycles * (uint64_t)g->units) {
            snprintf(why, n, "%s: busy %llu + stalled %llu + starved %llu > %llu cycles x %d", g->name,
                     (unsigned long long)g->busy, (unsigned long long)g->stalled, (unsigned long long)g->starved,
                     (unsigned long long)s->cycles, g->units);
            return 0;
        }
        if (u > best) {
            best = u;
            bn = g->name;
        }
    }
    if (strcmp(bn, s->bottleneck) != 0) {
        snprintf(why, n, "bottleneck %s, highest utilisation %s", s->bottleneck, bn);
        return 0;
    }
    if (s->stage[ST_HOST].items_in == 0 || s->cycles == 0) {
        snprintf(why, n, "nothing ran");
        return 0;
    }
    return 1;
}

static void test_counts(void)
{
    int k, t, all = 1, n = 0;
    for (t = 0; t < 3; t++) {
        gs_cmdbuf b;
        gs_mesh mesh;
        gs_view v;
        gs_cmdbuf_init(&b);
        if (target_stream(targets[t].spec, targets[t].chord, targets[t].th, targets[t].ph, targets[t].res, &b, &mesh,
                          &v))
            return;
        for (k = 0; k < nmachines; k++) {
            gs_frame fb = {0};
            gs_sim_stats ss;
            gs_err err;
            char why[256] = "";
            if (gs_sim_run(&machines[k], &b, &fb, &ss, NULL, &err) != GS_OK ||
                !counts_consistent(&ss, why, sizeof why)) {
                printf("  %s on %s: %s\n", targets[t].spec, machines[k].name, why);
                all = 0;
            }
            n++;
            gs_frame_release(&fb);
        }
        gs_mesh_release(&mesh);
        gs_cmdbuf_release(&b);
    }
    gt_check(all,
             "counts consistent on %d runs: items out of each stage = items in of the next (host .. image), "
             "busy + stalled + starved <= cycles x units, bottleneck = highest busy / (cycles x units)",
             n);
}

/* The scheduler's skipping and lookahead change no count. */
static void test_skipping(void)
{
    int k, s, all = 1, n = 0, nstreams = 3;
    const char *env = getenv("GS_SIM_SKIP_STREAMS"); /* more for a stress run */
    if (env && atoi(env) > 0)
        nstreams = atoi(env);
    for (s = 0; s < nstreams; s++) {
        gs_cmdbuf b;
        gs_mesh mesh;
        gs_view v;
        gs_cmdbuf_init(&b);
        if (s == 0) {
            if (target_stream("sphere:r=1", 0.01, 30, 40, 40, &b, &mesh, &v))
                return;
            gs_mesh_release(&mesh);
        } else {
            random_stream(&b, 40, 30, 20);
        }
        for (k = 0; k < 2 * nmachines; k++) {
            /* each machine as it is, and starved (every FIFO one deep) */
            gs_machine mk = k < nmachines ? machines[k] : with_fifos(&machines[k - nmachines], 1);
            gs_sim_stats ref, alt;
            gs_frame f0 = {0}, f1 = {0};
            gs_err err;
            int mode;
            gs_status r0 = gs_sim_run(&mk, &b, &f0, &ref, NULL, &err);
            for (mode = 1; mode < 4; mode++) {
                sim_opts o = {mode & 1, (mode >> 1) & 1, NULL};
                gs_status r1 = gs_sim_run_opts(&mk, &b, &f1, &alt, NULL, &o, &err);
                n++;
                if (r0 != r1 || (r0 == GS_OK && (!stats_equal(&ref, &alt) || !frames_equal(&f0, &f1)))) {
                    size_t q;
                    printf("  stream %d on %s%s, tick_all %d no_lookahead %d: cycles %llu / %llu, frames %s\n", s,
                           mk.name, k < nmachines ? "" : " (starved)", o.tick_all, o.no_lookahead,
                           (unsigned long long)alt.cycles, (unsigned long long)ref.cycles,
                           frames_equal(&f0, &f1) ? "equal" : "DIFFER");
                    for (q = 0; q < ref.nstages && r0 == GS_OK; q++)
                        if (memcmp(&ref.stage[q], &alt.stage[q], sizeof ref.stage[q]) != 0)
                            printf("    %s: busy %llu/%llu stalled %llu/%llu starved %llu/%llu in %llu/%llu out "
                                   "%llu/%llu\n",
                                   ref.stage[q].name, (unsigned long long)alt.stage[q].busy,
                                   (unsigned long long)ref.stage[q].busy, (unsigned long long)alt.stage[q].stalled,
                                   (unsigned long long)ref.stage[q].stalled, (unsigned long long)alt.stage[q].starved,
                                   (unsigned long long)ref.stage[q].starved, (unsigned long long)alt.stage[q].items_in,
                                   (unsigned long long)ref.stage[q].items_in,
                                   (unsigned long long)alt.stage[q].items_out,
                                   (unsigned long long)ref.stage[q].items_out);
                    all = 0;
                }
            }
            gs_frame_release(&f0);
            gs_frame_release(&f1);
        }
        gs_cmdbuf_release(&b);
    }
    gt_check(all,
             "%d runs (every machine, as it is and starved) ticking every unit every cycle and/or pushing no "
             "items ahead give the event-driven run's counts and frames exactly",
             n);
}

/* VCD and CSV traces: well formed, and the counts of the untraced run. */
static void test_traces(void)
{
    const gs_machine *m = machine_named("vgx.ini");
    char vpath[4200], cpath[4200], line[1024], last_row[8192] = "";
    gs_cmdbuf b;
    gs_mesh mesh;
    gs_view v;
    gs_frame f0 = {0}, f1 = {0};
    gs_sim_stats s0, s1;
    gs_sim_trace tr;
    gs_err err;
    FILE *vf, *cf;
    long times = 0, changes = 0, vars = 0, rows = 0;
    unsigned long long t, tprev = 0, c, cprev = 0;
    int mono = 1, header = 0, enddefs = 0, timescale = 0, scopes = 0, multiples = 1, csv_header = 0;
    const uint64_t every = 2000;

    gs_cmdbuf_init(&b);
    if (!m || target_stream("sphere:r=1", 0.01, 30, 40, 40, &b, &mesh, &v))
        return;
    snprintf(vpath, sizeof vpath, "%s/run.vcd", gt_tmpdir());
    snprintf(cpath, sizeof cpath, "%s/run.csv", gt_tmpdir());
    vf = fopen(vpath, "w");
    cf = fopen(cpath, "w");
    tr.vcd = vf;
    tr.csv = cf;
    tr.csv_every = every;
    mono = gs_sim_run(m, &b, &f0, &s0, NULL, &err) == GS_OK && gs_sim_run(m, &b, &f1, &s1, &tr, &err) == GS_OK;
    gt_check(mono && stats_equal(&s0, &s1) && frames_equal(&f0, &f1),
             "a traced run (VCD + CSV every %llu cycles) has the untraced run's counts and frame (%llu cycles)",
             (unsigned long long)every, (unsigned long long)s1.cycles);
    fclose(vf);
    fclose(cf);

    vf = fopen(vpath, "r");
    while (vf && fgets(line, sizeof line, vf)) {
        if (strncmp(line, "$timescale", 10) == 0)
            timescale = 1;
        else if (strncmp(line, "$scope", 6) == 0)
            scopes++;
        else if (strncmp(line, "$var", 4) == 0)
            vars++;
        else if (strncmp(line, "$enddefinitions", 15) == 0)
            enddefs = 1;
        else if (line[0] == '#' && sscanf(line + 1, "%llu", &t) == 1) {
            if (times > 0 && t <= tprev)
                mono = 0;
            tprev = t;
            times++;
        } else if (enddefs && (line[0] == '0' || line[0] == '1' || line[0] == 'b'))
            changes++;
    }
    if (vf)
        fclose(vf);
    gt_check(timescale && scopes >= 8 && vars == 3 * (1 + 4 + 1 + 1 + 5 + 20 + 1) + 4 + 20 && enddefs && times > 10 &&
                 mono && changes > 100 && tprev == s1.cycles,
             "VCD: $timescale, %d $scope, %ld $var (FIFO occupancies, busy/stalled/starved per unit), $enddefinitions, "
             "%ld increasing #times up to %llu (frame %llu), %ld value changes",
             scopes, vars, times, tprev, (unsigned long long)s1.cycles, changes);

    cf = fopen(cpath, "r");
    while (cf && fgets(line, sizeof line, cf)) {
        if (!header) {
            header = 1;
            csv_header =
                strncmp(line, "cycle,host_busy,host_stalled,host_starved,host_in,host_out,geometry_busy", 72) == 0;
            continue;
        }
        if (sscanf(line, "%llu", &c) != 1)
            continue;
        if (c != s1.cycles && c % every != 0)
            multiples = 0;
        if (rows > 0 && c <= cprev)
            multiples = 0;
        cprev = c;
        rows++;
        snprintf(last_row, sizeof last_row, "%s", line);
    }
    if (cf)
        fclose(cf);
    {
        char want[8192];
        size_t k, off;
        off = (size_t)snprintf(want, sizeof want, "%llu", (unsigned long long)s1.cycles);
        for (k = 0; k < s1.nstages; k++)
            off += (size_t)snprintf(want + off, sizeof want - off, ",%llu,%llu,%llu,%llu,%llu",
                                    (unsigned long long)s1.stage[k].busy, (unsigned long long)s1.stage[k].stalled,
                                    (unsigned long long)s1.stage[k].starved, (unsigned long long)s1.stage[k].items_in,
                                    (unsigned long long)s1.stage[k].items_out);
        snprintf(want + off, sizeof want - off, "\n");
        gt_check(csv_header && rows == (long)(s1.cycles / every) + (s1.cycles % every != 0) && multiples &&
                     strcmp(last_row, want) == 0,
                 "CSV: header, %ld rows at multiples of %llu and the last at the frame's end with the final counts",
                 rows, (unsigned long long)every);
    }
    gs_frame_release(&f0);
    gs_frame_release(&f1);
    gs_mesh_release(&mesh);
    gs_cmdbuf_release(&b);
}

static void test_profile_outputs(void)
{
    const gs_machine *m = machine_named("vgx.ini");
    char path[4200], text[8192];
    gs_cmdbuf b;
    gs_mesh mesh;
    gs_view v;
    gs_frame fb = {0};
    gs_sim_stats ss;
    gs_err err;
    FILE *f;
    size_t n = 0;
    gs_cmdbuf_init(&b);
    if (!m || target_stream("plate:a=1,b=0.5", 0.01, 35, 10, 64, &b, &mesh, &v))
        return;
    snprintf(path, sizeof path, "%s/profile.json", gt_tmpdir());
    if (gs_sim_run(m, &b, &fb, &ss, NULL, &err) != GS_OK || gs_sim_write_json(path, &ss, &err) != GS_OK) {
        gt_check(0, "profile JSON: %s", err.msg);
        return;
    }
    f = fopen(path, "r");
    if (f) {
        n = fread(text, 1, sizeof text - 1, f);
        fclose(f);
    }
    text[n] = 0;
    gt_check(strstr(text, "\"machine\": \"POWERVision VGX\"") && strstr(text, "\"cycles\": ") &&
                 strstr(text, "\"bottleneck\": ") && strstr(text, "\"stages\": [") &&
                 strstr(text, "{\"name\": \"image\", \"units\": 20") && strstr(text, "\"utilisation\": ") &&
                 text[n - 2] == '}',
             "profile JSON names the machine, cycles, bottleneck and every stage (%zu bytes)", n);
    gs_sim_print_table(stdout, &ss);
    gs_frame_release(&fb);
    gs_mesh_release(&mesh);
    gs_cmdbuf_release(&b);
}

static void test_colourtable(void)
{
    gs_machine m;
    gs_colourtable *t = malloc(sizeof *t);
    gs_frame fb = {0};
    uint8_t img[3 * 4 * 3];
    int c, ident = 1;
    if (!t)
        return;
    gs_machine_default(&m);
    m.colourtable.entries = 256;
    m.colourtable.gamma = 1000;
    gs_colourtable_init(t, &m);
    for (c = 0; c < 256; c++)
        ident &= gs_colourtable_lookup(t, 8, c % 3, (unsigned)c) == c;
    m.colourtable.entries = 4096;
    gs_colourtable_init(t, &m);
    for (c = 0; c < 256; c++)
        ident &= gs_colourtable_lookup(t, 8, 1, (unsigned)c) == c;
    for (c = 0; c < 4096; c++)
        ident &= gs_colourtable_lookup(t, 12, 2, (unsigned)c) == (uint8_t)((255 * c + 2047) / 4095);
    gt_check(ident, "linear colour tables (256 and 4096 entries, gamma 1.0) show 8-bit codes unchanged and 12-bit "
                    "codes as round(255 c / 4095)");
    m.colourtable.entries = 256;
    m.colourtable.gamma = 2000;
    gs_colourtable_init(t, &m);
    gt_check(gs_colourtable_lookup(t, 8, 0, 128) == 181 && gs_colourtable_lookup(t, 8, 0, 0) == 0 &&
                 gs_colourtable_lookup(t, 8, 0, 255) == 255 && gs_colourtable_lookup(t, 8, 0, 64) == 128,
             "gamma 2.0 map: 128 -> %d (255 sqrt(128/255) = 181), 64 -> %d (128), ends fixed",
             gs_colourtable_lookup(t, 8, 0, 128), gs_colourtable_lookup(t, 8, 0, 64));
    m.colourtable.gamma = 1000;
    gs_colourtable_init(t, &m);
    gs_colourtable_set(t, 10, 200, 100, 50);
    gt_check(gs_colourtable_lookup(t, 8, 0, 10) == 200 && gs_colourtable_lookup(t, 8, 1, 10) == 100 &&
                 gs_colourtable_lookup(t, 8, 2, 10) == 50,
             "a loaded entry maps each channel through its own column");
    gs_machine_default(&m);
    if (gs_frame_alloc(&fb, 4, 3, &m) == GS_OK) {
        int ok;
        m.colourtable.entries = 256;
        gs_colourtable_init(t, &m);
        fb.rgb[0] = 7;                    /* pixel (0, 0): bottom-left */
        fb.rgb[3 * (2 * 4 + 3) + 2] = 99; /* pixel (3, 2): top-right */
        gs_colourtable_image(t, &fb, img);
        ok = img[3 * (2 * 4 + 0)] == 7 && img[3 * (0 * 4 + 3) + 2] == 99 && img[0] == 0;
        gt_check(ok, "gs_colourtable_image writes the top row first (buffer row 0 is the bottom)");
        gs_frame_release(&fb);
    }
    free(t);
}

int main(void)
{
    load_machines();
    if (nmachines < 6 || !machine_named("vgx.ini") || !machine_named("gtx.ini") || !machine_named("crx24z.ini")) {
        gt_check(0, "machine files under hw/machines/ (%d found)", nmachines);
        return gt_finish("test_sim");
    }
    test_targets();
    test_random_streams();
    test_malformed();
    test_starved();
    test_stall_detector();
    test_counts();
    test_skipping();
    test_traces();
    test_profile_outputs();
    test_colourtable();
    return gt_finish("test_sim");
}
