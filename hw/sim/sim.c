/*
 * The cycle-level model: building the machine from its description, the scheduler, the stall
 * detector and the statistics.  The boxes live one per file (host.c, geometry.c, setup.c, edge.c,
 * span.c, image.c); sim_internal.h explains time, skipping and accounting.
 *
 * Stream semantics are gs_hw_execute's, through the same command processor (hw/func/cmdproc.c):
 * the same errors, detected by a first pass over the stream (prepass, gs_cmdcheck_step); the
 * commands before a bad one are simulated and then the error is returned, so the frame holds
 * what gs_hw_execute leaves in it.
 */
#include "sim_internal.h"

__extension__ typedef unsigned __int128 u128;

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/*
 * PURPOSE  Find the first command gs_hw_execute would reject, with its message.
 * INPUT    b: the stream.
 * OUTPUT   *nok: commands to simulate (all, or those before the bad one); *first_vp: index of
 *          the first VIEWPORT among them (SIZE_MAX: none).  Returns GS_OK or the error (message in
 *          err): the command processor's checks (hw/func/cmdproc.c), as gs_hw_execute makes them.
 */
static gs_status prepass(const gs_cmdbuf *b, size_t *nok, size_t *first_vp, gs_err *err)
{
    gs_cmdcheck k;
    gs_status rc;
    size_t i;
    gs_cmdcheck_init(&k);
    *first_vp = SIZE_MAX;
    for (i = 0; i < b->n; i++) {
        *nok = i;
        rc = gs_cmdcheck_step(&k, &b->cmd[i], i, err);
        if (rc != GS_OK)
            return rc;
        if (b->cmd[i].op == GS_CMD_VIEWPORT && *first_vp == SIZE_MAX)
            *first_vp = i;
    }
    *nok = b->n;
    return gs_cmdcheck_end(&k, b->n, err);
}

static uint32_t pow2_at_least(uint32_t n)
{
    uint32_t p = 1;
    while (p < n)
        p <<= 1;
    return p;
}

static gs_status fifo_init(sim_fifo *f, const char *name, int depth, int limit, int latency, size_t isize, int readers,
                           int prod_stage, int prod_unit, int cons_stage, int cons_unit0)
{
    uint32_t size = pow2_at_least((uint32_t)depth);
    memset(f, 0, sizeof *f);
    snprintf(f->name, sizeof f->name, "%.39s", name);
    f->mask = size - 1;
    f->depth = (uint32_t)depth;
    f->limit = (uint32_t)limit;
    f->latency = (uint32_t)latency;
    f->isize = (uint32_t)isize;
    f->readers = readers;
    f->prod_stage = prod_stage;
    f->prod_unit = prod_unit;
    f->cons_stage = cons_stage;
    f->cons_unit0 = cons_unit0;
    f->vcd = -1;
    f->ready = malloc(size * sizeof *f->ready);
    f->items = isize ? malloc(size * isize) : NULL;
    if (!f->ready || (isize && !f->items))
        return GS_ERR_NOMEM;
    return GS_OK;
}

static void fifo_free(sim_fifo *f)
{
    free(f->ready);
    free(f->items);
    f->ready = NULL;
    f->items = NULL;
}

static const char *const stage_names[ST_N] = {"host", "geometry", "setup",    "edge",
                                              "span", "image",    "readback", "video"};

static void sim_free(sim *s)
{
    int e;
    free(s->units);
    fifo_free(&s->host_fifo);
    fifo_free(&s->geo_fifo);
    fifo_free(&s->setup_fifo);
    fifo_free(&s->span_bus);
    if (s->img_fifo)
        for (e = 0; e < s->E; e++)
            fifo_free(&s->img_fifo[e]);
    free(s->img_fifo);
    free(s->geo.slot);
    free(s->span);
    free(s->img);
    free(s->pool);
    free(s->sig_last);
}

/*
 * PURPOSE  Build the machine: units, FIFOs, boxes, the primitive pool, video timing.
 * OUTPUT   GS_OK or GS_ERR_NOMEM (err set); s->... ready for the run.  sim_free releases.
 */
static gs_status sim_build(sim *s, gs_err *err)
{
    const gs_machine *m = s->m;
    int nunits[ST_N], k, e;
    size_t total = 0, off = 0;
    gs_status rc = GS_OK;
    char name[96];

    s->S = m->span.processors;
    s->M = m->image.engines_per_span;
    s->E = s->S * s->M;
    nunits[ST_HOST] = 1;
    nunits[ST_GEOMETRY] = m->geometry.engines;
    nunits[ST_SETUP] = 1;
    nunits[ST_EDGE] = 1;
    nunits[ST_SPAN] = s->S;
    nunits[ST_IMAGE] = s->E;
    nunits[ST_READBACK] = 1;
    nunits[ST_VIDEO] = s->E;
    for (k = 0; k < ST_N; k++)
        total += (size_t)nunits[k];
    s->units = calloc(total, sizeof *s->units);
    s->nunits = total;
    if (!s->units)
        goto nomem;
    for (k = 0; k < ST_N; k++) {
        sim_stage *g = &s->stage[k];
        int u;
        snprintf(g->name, sizeof g->name, "%s", stage_names[k]);
        g->nunits = nunits[k];
        g->unit = s->units + off;
        off += (size_t)nunits[k];
        g->next = k < SIM_TICKED ? 0 : SIM_NEVER;
        for (u = 0; u < nunits[k]; u++) {
            g->unit[u].next = 0;
            g->unit[u].act = k == ST_VIDEO || k == ST_READBACK ? ACT_IDLE : ACT_STARVED;
            g->unit[u].vcd = -1;
            g->unit[u].waits = "";
        }
    }
    s->stage[ST_HOST].tick = sim_host_tick;
    s->stage[ST_GEOMETRY].tick = sim_geo_tick;
    s->stage[ST_SETUP].tick = sim_setup_tick;
    s->stage[ST_EDGE].tick = sim_edge_tick;
    s->stage[ST_SPAN].tick = sim_span_tick;
    s->stage[ST_IMAGE].tick = sim_image_tick;
    s->stage[ST_READBACK].tick = sim_readback_tick;

    {
        int hw = m->host.fifo_high_water + 1 < m->host.fifo_depth ? m->host.fifo_high_water + 1 : m->host.fifo_depth;
        rc = fifo_init(&s->host_fifo, "host->geometry", m->host.fifo_depth, hw, m->host.latency, 0, 1, ST_HOST, 0,
                       ST_GEOMETRY, 0);
    }
    if (!rc)
        rc = fifo_init(&s->geo_fifo, "geometry->setup", m->geometry.fifo_depth, m->geometry.fifo_depth,
                       m->geometry.latency, sizeof(geo_item), 1, ST_GEOMETRY, 0, ST_SETUP, 0);
    if (!rc)
        rc = fifo_init(&s->setup_fifo, "setup->edge", m->setup.fifo_depth, m->setup.fifo_depth, m->setup.latency,
                       sizeof(ref_item), 1, ST_SETUP, 0, ST_EDGE, 0);
    if (!rc)
        rc = fifo_init(&s->span_bus, "edge->span", m->edge.fifo_depth, m->edge.fifo_depth, m->edge.latency,
                       sizeof(span_item), s->S, ST_EDGE, 0, ST_SPAN, 0);
    if (rc)
        goto nomem;
    s->img_fifo = calloc((size_t)s->E, sizeof *s->img_fifo);
    if (!s->img_fifo)
        goto nomem;
    for (e = 0; e < s->E; e++) {
        snprintf(name, sizeof name, "span%d->image%d.%d", e / s->M, e / s->M, e % s->M);
        if (fifo_init(&s->img_fifo[e], name, m->span.fifo_depth, m->span.fifo_depth, m->span.latency, sizeof(frag_item),
                      1, ST_SPAN, e / s->M, ST_IMAGE, e))
            goto nomem;
    }
    if (s->opts.block_fifo) {
        sim_fifo *all[4] = {&s->host_fifo, &s->geo_fifo, &s->setup_fifo, &s->span_bus};
        for (k = 0; k < 4; k++)
            if (strcmp(all[k]->name, s->opts.block_fifo) == 0)
                all[k]->blocked = 1;
        for (e = 0; e < s->E; e++)
            if (strcmp(s->img_fifo[e].name, s->opts.block_fifo) == 0)
                s->img_fifo[e].blocked = 1;
    }

    s->geo.slot = calloc((size_t)m->geometry.engines, sizeof *s->geo.slot);
    s->span = calloc((size_t)s->S, sizeof *s->span);
    s->img = calloc((size_t)s->E, sizeof *s->img);
    /* set-up primitives alive at once: setup's output, the setup -> edge FIFO, the one the edge
     * walks, the span bus's items and the one each span processor works on */
    s->pool_n = (uint32_t)(m->setup.fifo_depth + m->edge.fifo_depth + s->S + 4);
    s->pool = malloc(s->pool_n * sizeof *s->pool);
    if (!s->geo.slot || !s->span || !s->img || !s->pool)
        goto nomem;
    s->pool_free = UINT32_MAX;
    s->pool_fresh = 0;

    /* derived image-engine costs: access words of z and colour at the memory width */
    {
        uint32_t zw = (uint32_t)((m->z_bits + m->image.mem_bits - 1) / m->image.mem_bits);
        uint32_t cwd = (uint32_t)((3 * m->colour_bits + m->image.mem_bits - 1) / m->image.mem_bits);
        s->zr_cost = zw * (uint32_t)m->image.cycles_z_read;
        s->zw_cost = zw * (uint32_t)m->image.cycles_z_write;
        s->cw_cost = cwd * (uint32_t)m->image.cycles_colour_write;
        s->page_shift = 0;
        while ((1u << s->page_shift) < (uint32_t)m->image.page_pixels)
            s->page_shift++;
        s->bank_mask = (uint32_t)m->image.banks - 1;
    }
    /* video refresh */
    s->refresh = m->video.refresh_cycles_per_line > 0 && m->video.v_active > 0 && m->video.pixel_clock_hz > 0;
    if (s->refresh) {
        double period = (double)m->video.h_total * m->clock_hz / m->video.pixel_clock_hz;
        s->line_fx = (uint64_t)llround(period * 4294967296.0);
        s->refresh_cycles = (uint32_t)m->video.refresh_cycles_per_line;
        s->v_total = (uint32_t)m->video.v_total;
        s->v_active = (uint32_t)m->video.v_active;
    }
    sim_host_init(s);
    if (sim_geo_init(s))
        goto nomem;
    sim_image_init(s);
    return GS_OK;
nomem:
    return gs_err_set(err, GS_ERR_NOMEM, "simulation: out of memory building the machine");
}

/* Readback barrier: on at cycle t, every starved unit is idle (the host is reading the frame and
 * nothing is upstream); off at t, they are starved again. */
void sim_barrier(sim *s, int on, uint64_t t)
{
    size_t i;
    s->barrier = on;
    for (i = 0; i < s->nunits; i++) {
        sim_unit *u = &s->units[i];
        if (on && u->act == ACT_STARVED) {
            unit_set(s, u, ACT_IDLE, t);
            u->paused = 1;
        } else if (!on && u->paused) {
            u->paused = 0;
            if (u->act == ACT_IDLE && !u->done)
                unit_set(s, u, ACT_STARVED, t);
        }
    }
}

static int any_busy(const sim *s)
{
    size_t i;
    for (i = 0; i < s->nunits; i++)
        if (s->units[i].act == ACT_BUSY)
            return 1;
    return 0;
}

/* The stall message: the most downstream box whose output is blocked, else the most upstream one
 * still waiting for input. */
static gs_status stall_error(sim *s, uint64_t c, gs_err *err)
{
    int k, u;
    for (k = SIM_TICKED - 1; k >= 0; k--)
        for (u = 0; u < s->stage[k].nunits; u++)
            if (s->stage[k].unit[u].act == ACT_STALLED) {
                if (s->stage[k].nunits > 1)
                    return gs_err_set(err, GS_ERR_RANGE, "simulation stalled at cycle %llu: %s %d waits on FIFO %s",
                                      (unsigned long long)c, s->stage[k].name, u, s->stage[k].unit[u].waits);
                return gs_err_set(err, GS_ERR_RANGE, "simulation stalled at cycle %llu: %s waits on FIFO %s",
                                  (unsigned long long)c, s->stage[k].name, s->stage[k].unit[u].waits);
            }
    for (k = 0; k < SIM_TICKED; k++)
        for (u = 0; u < s->stage[k].nunits; u++)
            if (!s->stage[k].unit[u].done && s->stage[k].unit[u].act != ACT_BUSY)
                return gs_err_set(err, GS_ERR_RANGE, "simulation stalled at cycle %llu: %s waits on FIFO %s",
                                  (unsigned long long)c, s->stage[k].name, s->stage[k].unit[u].waits);
    return gs_err_set(err, GS_ERR_RANGE, "simulation stalled at cycle %llu", (unsigned long long)c);
}

/* Progress marker for tick_all: FIFO traffic is visible as the counts moving. */
static uint64_t traffic(const sim *s)
{
    uint64_t n = 0;
    int k;
    for (k = 0; k < SIM_TICKED; k++)
        n += s->stage[k].items_in + s->stage[k].items_out;
    return n;
}

/*
 * PURPOSE  Run the boxes until the last one has passed the end of the stream.
 * METHOD   Event mode: jump to the earliest `next` of any stage, tick the stages due in pipeline
 *          order (again if a stage became due at the same cycle).  tick_all: every cycle, every
 *          unit.  The stall detector fires when no unit is busy and nothing can happen for
 *          stall_cycles.
 */
static gs_status run_loop(sim *s, gs_err *err)
{
    const uint64_t stall = (uint64_t)s->m->stall_cycles;
    uint64_t t = 0;
    int k, first = 1;

    if (s->opts.tick_all) {
        uint64_t last_progress = 0, tr = traffic(s);
        for (t = 0; !s->finished; t++) {
            uint64_t tr2;
            s->now = t;
            sim_trace_time(s, t);
            for (k = 0; k < SIM_TICKED; k++)
                s->stage[k].tick(s, t);
            if (s->st)
                return s->st;
            tr2 = traffic(s);
            if (tr2 != tr || any_busy(s))
                last_progress = t;
            else if (t - last_progress >= stall)
                return stall_error(s, last_progress + stall, err);
            tr = tr2;
        }
        return GS_OK;
    }

    while (!s->finished) {
        uint64_t tn = SIM_NEVER;
        int pass;
        for (k = 0; k < SIM_TICKED; k++)
            if (s->stage[k].next < tn)
                tn = s->stage[k].next;
        if (!first && (tn == SIM_NEVER || tn - t > stall) && !any_busy(s))
            return stall_error(s, t + stall, err);
        first = 0;
        t = tn;
        s->now = t;
        sim_trace_time(s, t);
        for (pass = 0;; pass++) {
            int again = 0;
            for (k = 0; k < SIM_TICKED; k++)
                if (s->stage[k].next <= t)
                    s->stage[k].tick(s, t);
            if (s->st)
                return s->st;
            if (s->finished)
                break;
            for (k = 0; k < SIM_TICKED; k++)
                if (s->stage[k].next <= t)
                    again = 1;
            if (!again)
                break;
            if (pass > 64)
                return gs_err_set(err, GS_ERR_INTERNAL, "simulation: no progress within cycle %llu",
                                  (unsigned long long)t);
        }
    }
    return GS_OK;
}

/* Per-unit counts at cycle t (the current activity counted up to t). */
static void unit_counts(const sim_unit *u, uint64_t t, uint64_t c[ACT_N])
{
    int a;
    for (a = 0; a < ACT_N; a++)
        c[a] = u->cnt[a];
    if (t > u->since)
        c[u->act] += t - u->since;
}

void sim_stats_fill(sim *s, uint64_t t, gs_sim_stats *st)
{
    const gs_machine *m = s->m;
    int k, u;
    double best = -1;
    memset(st, 0, sizeof *st);
    snprintf(st->machine, sizeof st->machine, "%s", m->name);
    st->cycles = t;
    st->clock_hz = m->clock_hz;
    st->frame_s = (double)t / m->clock_hz;
    st->nstages = ST_N;
    for (k = 0; k < ST_N; k++) {
        gs_stage_stats *g = &st->stage[k];
        snprintf(g->name, sizeof g->name, "%s", s->stage[k].name);
        g->units = s->stage[k].nunits;
        if (k == ST_VIDEO) {
            g->busy = sim_video_stolen(s, t) * (uint64_t)s->E;
            g->items_in = g->items_out = 0;
        } else {
            for (u = 0; u < s->stage[k].nunits; u++) {
                uint64_t c[ACT_N];
                unit_counts(&s->stage[k].unit[u], t, c);
                g->busy += c[ACT_BUSY];
                g->stalled += c[ACT_STALLED];
                g->starved += c[ACT_STARVED];
            }
            g->items_in = s->stage[k].items_in;
            g->items_out = s->stage[k].items_out;
        }
        if (t > 0) {
            double util = (double)g->busy / ((double)t * g->units);
            if (util > best) {
                best = util;
                snprintf(st->bottleneck, sizeof st->bottleneck, "%s", g->name);
            }
        }
    }
    if (s->refresh && s->line_fx) {
        /* lines scanned out during the frame */
        uint64_t lines = (uint64_t)(((u128)t << 32) / s->line_fx);
        st->stage[ST_VIDEO].items_out = lines;
        st->stage[ST_VIDEO].items_in = lines;
    }
    st->primitives = s->geo.proc.tris_in + s->geo.proc.lines;
    st->pixels = s->writes;
    st->counts.cmds = s->ncmd;
    st->counts.vertices = s->geo.proc.vertices;
    st->counts.tris_in = s->geo.proc.tris_in;
    st->counts.tris_setup = s->tris_setup;
    st->counts.lines = s->geo.proc.lines;
    st->counts.fragments = s->fragments;
    st->counts.writes = s->writes;
    if (s->fb && s->fb->z)
        st->fb_bytes = (uint64_t)s->fb->width * (uint64_t)s->fb->height *
                       (uint64_t)((3 * m->colour_bits + 7) / 8 + (m->z_bits + 7) / 8);
}

/*
 * PURPOSE  Simulate a command stream on the machine (see sim.h), with debug options.
 * INPUT    m, b, fb (zero-initialised or an earlier frame), trace (may be NULL), opts (may be NULL).
 * OUTPUT   fb as gs_hw_execute leaves it; stats (may be NULL); GS_OK, the stream's error after
 *          simulating the commands before it, GS_ERR_RANGE for a stall (stats then hold the
 *          counts up to the last cycle simulated), GS_ERR_NOMEM.
 */
gs_status gs_sim_run_opts(const gs_machine *m, const gs_cmdbuf *b, gs_frame *fb, gs_sim_stats *stats,
                          const gs_sim_trace *trace, const sim_opts *opts, gs_err *err)
{
    sim s;
    gs_err perr;
    gs_status pre, rc;
    size_t first_vp;
    double t0 = now_s();

    memset(&s, 0, sizeof s);
    memset(&perr, 0, sizeof perr);
    if (opts)
        s.opts = *opts;
    s.m = m;
    s.b = b;
    s.fb = fb;
    s.err = err;
    pre = prepass(b, &s.ncmd, &first_vp, &perr);
    if (first_vp != SIZE_MAX) {
        rc = gs_cmdproc_frame(m, fb, 0, b->cmd[first_vp].i[0], b->cmd[first_vp].i[1], first_vp, err);
        if (rc)
            return rc;
    }
    s.lookahead = !s.opts.no_lookahead && !(trace && (trace->vcd || (trace->csv && trace->csv_every)));
    rc = sim_build(&s, err);
    if (!rc)
        rc = sim_trace_open(&s, trace, err);
    if (!rc) {
        rc = run_loop(&s, err);
        if (rc == GS_ERR_RANGE && stats) /* stalled: the counts up to where it stopped */
            sim_stats_fill(&s, s.now, stats);
    }
    if (!rc) {
        size_t i;
        for (i = 0; i < s.nunits; i++)
            unit_set(&s, &s.units[i], ACT_IDLE, s.end_cycle);
        sim_trace_close(&s, s.end_cycle);
        if (stats) {
            sim_stats_fill(&s, s.end_cycle, stats);
            stats->host_s = now_s() - t0;
            stats->sim_cycles_per_s = stats->host_s > 0 ? (double)stats->cycles / stats->host_s : 0;
        }
    }
    sim_free(&s);
    if (first_vp == SIZE_MAX)
        gs_frame_release(fb);
    if (rc)
        return rc;
    if (pre) {
        if (err)
            *err = perr;
        return pre;
    }
    return GS_OK;
}

gs_status gs_sim_run(const gs_machine *m, const gs_cmdbuf *b, gs_frame *fb, gs_sim_stats *stats,
                     const gs_sim_trace *trace, gs_err *err)
{
    return gs_sim_run_opts(m, b, fb, stats, trace, NULL, err);
}
