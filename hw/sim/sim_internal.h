/*
 * The cycle-level model's internals (hw/sim/): shared by the box files, the scheduler and the
 * tests' internal hooks.  Not installed; include/grecosim/sim.h is the public API.
 *
 * Time.  One core clock; cycle numbers are uint64.  Within a cycle the boxes run in pipeline
 * order (host first, readback last), so an item pushed at cycle t with latency 0 can be taken by
 * the box downstream in the same cycle, and a slot freed by a pop at cycle t can be refilled by
 * the producer from cycle t + 1.
 *
 * Skipping.  A unit is ticked only at its `next` cycle (the earliest cycle it can act without an
 * outside event) or when a FIFO it waits on changes (a push wakes the consumer at the item's ready
 * cycle, a pop wakes a blocked producer at t + 1), and the clock jumps to the earliest `next`.  A
 * tick is "advance to cycle t": it does everything due and possible at t and nothing else, so
 * extra ticks change nothing (sim_opts.tick_all ticks every unit every cycle to check that).
 * Producers may push items dated later than now when the FIFO has room for all of them
 * ("lookahead"): a consumer only ever frees room, so each of those pushes would have succeeded at
 * its own cycle; sim_opts.no_lookahead (and any trace) turns it off, giving the same counts.
 *
 * Accounting.  Every unit is always in one activity (idle, busy, stalled, starved) since a cycle;
 * changing activity at cycle t adds t - since to the old one's counter, so the counts are exact
 * whatever the tick pattern.
 */
#ifndef GRECOSIM_SIM_INTERNAL_H
#define GRECOSIM_SIM_INTERNAL_H

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/sim.h"

#include "../func/cmdproc.h"

#define SIM_NEVER UINT64_MAX
#define SIM_CMD_END UINT32_MAX /* state item for the end of a stream without FINISH */

/* ---- debug options (tests) ---- */
typedef struct sim_opts {
    int tick_all;           /* tick every unit every cycle (checks the skipping) */
    int no_lookahead;       /* push only items due now (checks the lookahead) */
    const char *block_fifo; /* name of a FIFO that refuses every push (checks the stall detector) */
} sim_opts;

/* gs_sim_run with debug options (NULL: none). */
gs_status gs_sim_run_opts(const gs_machine *m, const gs_cmdbuf *b, gs_frame *fb, gs_sim_stats *stats,
                          const gs_sim_trace *trace, const sim_opts *opts, gs_err *err);

/* ---- units and their activities ---- */
enum { ACT_IDLE = 0, ACT_BUSY = 1, ACT_STALLED = 2, ACT_STARVED = 3, ACT_N = 4 };

typedef struct sim_unit {
    uint64_t next;       /* cycle of the next tick; SIM_NEVER: waits for a FIFO event */
    uint64_t since;      /* cycle the current activity began */
    uint64_t cnt[ACT_N]; /* cycles spent in each activity, up to `since` */
    int act;             /* ACT_* */
    int done;            /* has passed FINISH: idle from now on */
    int paused;          /* starved when the readback barrier began: idle while it lasts */
    int vcd;             /* index of its first VCD signal (busy, stalled, starved), -1: none */
    const char *waits;   /* name of the FIFO it waits on, for the stall message */
} sim_unit;

struct sim;
typedef struct sim_stage {
    char name[GS_SIM_NAME_MAX];
    int nunits;
    sim_unit *unit;
    uint64_t next; /* earliest next of its units (stage-level for geometry) */
    uint64_t items_in, items_out;
    void (*tick)(struct sim *s, uint64_t t);
} sim_stage;

enum { ST_HOST, ST_GEOMETRY, ST_SETUP, ST_EDGE, ST_SPAN, ST_IMAGE, ST_READBACK, ST_VIDEO, ST_N };
#define SIM_TICKED ST_VIDEO /* stages 0 .. SIM_TICKED-1 have a tick function */

/* ---- FIFOs ---- */
/* A bounded FIFO of fixed-size items with latency; `readers` > 1 makes it a broadcast bus (every
 * reader sees every item, a slot is free once all have taken it). */
#define SIM_MAX_READERS 16
typedef struct sim_fifo {
    char name[40];
    uint32_t mask;  /* ring slots - 1 (a power of 2 at least depth) */
    uint32_t depth; /* capacity, items */
    uint32_t limit; /* pushes allowed while count < limit (depth; host: high-water mark + 1) */
    uint32_t latency;
    uint32_t isize; /* bytes per item (0: no payload, the host words) */
    unsigned char *items;
    uint64_t *ready;                /* per slot: cycle the item can be popped */
    uint64_t tail;                  /* items pushed */
    uint64_t head[SIM_MAX_READERS]; /* items popped, per reader */
    uint64_t minhead;               /* the slowest reader's head */
    int readers;
    int prod_stage, prod_unit;  /* woken at t + 1 when room appears */
    int cons_stage, cons_unit0; /* reader r is unit cons_unit0 + r of cons_stage */
    int prod_waiting;
    int cons_waiting[SIM_MAX_READERS];
    int blocked; /* debug: refuses every push */
    int vcd;     /* its VCD occupancy signal, -1: none */
} sim_fifo;

/* ---- items ---- */
enum { IT_TRI = 1, IT_LINE = 2, IT_STATE = 3, IT_SPAN = 4, IT_FRAG = 5 };

typedef struct geo_item { /* geometry -> setup */
    uint32_t kind;        /* IT_TRI (v[0..2]), IT_LINE (v[0..1]) or IT_STATE */
    uint32_t cmd;         /* IT_STATE: index of the command (or SIM_CMD_END) */
    gs_hw_wvert v[3];     /* snapped vertices */
} geo_item;

typedef struct ref_item { /* setup -> edge */
    uint32_t kind;        /* IT_TRI, IT_LINE: pool slot in ref; IT_STATE: command in ref */
    uint32_t ref;
} ref_item;

typedef struct span_item { /* edge -> span processors */
    uint32_t kind;         /* IT_SPAN (pool slot in ref), IT_LINE (pool slot), IT_STATE (command) */
    uint32_t ref;
    int32_t y, x0, x1; /* IT_SPAN: row and covered columns */
} span_item;

typedef struct frag_item { /* span processor -> image engine */
    uint32_t kind;         /* IT_FRAG or IT_STATE (command in x) */
    uint32_t addr;         /* pixel address in the engine's own memory */
    int32_t x, y;
    uint32_t z;
    uint16_t rgb[3];
} frag_item;

/* ---- the set-up primitive pool (triangles and lines shared by the span processors) ---- */
typedef struct sim_prim {
    union {
        gs_hw_tri tri;
        gs_hw_line line;
    } u;
    uint32_t refs; /* owners: the edge processor while it walks it, and one per span
                      processor per span item still to be done */
    uint32_t next_free;
} sim_prim;

/* ---- boxes ---- */
#define GEO_MAX_OUT 16 /* items one geometry unit may produce (two clipped triangles of a quad: 14) */
typedef struct geo_unit {
    uint64_t cost; /* engine cycles */
    int nout;
    geo_item out[GEO_MAX_OUT];
} geo_unit;

typedef struct geo_slot {
    int state; /* 0 empty, 1 busy (until done_at), 2 waiting to emit */
    uint64_t done_at;
    int emitted;
    geo_unit u;
} geo_slot;

typedef struct host_box {
    size_t ci;             /* command being sent */
    unsigned wi, cw;       /* words of it sent, words it has */
    uint64_t wpc_fx;       /* bus words per cycle, 16.16 fixed point */
    uint64_t cap_fx;       /* credit the bus can bank */
    uint64_t r_ref, t_ref; /* credit left after the sends of cycle t_ref */
    uint64_t t_send;       /* earliest cycle of the next send */
    int phase, after;      /* sending / going idle at idle_at, then `after` / waiting for the
                              readback / done */
    uint64_t idle_at;      /* cycle after the last word before a wait */
    uint64_t resume;       /* waiting for the readback: the cycle it ends (SIM_NEVER: unknown) */
} host_box;

typedef struct geo_box {
    size_t ci;            /* command whose words are being read */
    unsigned have, cw;    /* words of it read, words it has */
    int pending;          /* a formed unit waits for its engine */
    int end_sent;         /* the FINISH (or end-of-stream) unit is formed */
    geo_unit unit;        /* the unit being formed / waiting */
    uint64_t issue_ready; /* earliest cycle of the next dispatch */
    uint64_t front_next;  /* front end: next cycle a word becomes readable (SIM_NEVER: none queued) */
    uint64_t disp, emit;  /* units dispatched / emitted (slot = count mod engines) */
    geo_slot *slot;
    /* the command processor (hw/func/cmdproc.c, as gs_hw_execute's): registers, assembly and
     * the fan; it emits into `unit` */
    gs_cmdproc proc;
} geo_box;

typedef struct setup_box {
    int state; /* 0 wants input, 1 busy until busy_until, 2 has output to push, 3 done */
    uint64_t busy_until;
    ref_item out;
    int have_out;
    gs_hw_state st; /* width, height, two_sided */
} setup_box;

typedef struct edge_box {
    int state;       /* edge.c's E_*: wants input, walks a triangle, pushes one item, busy
                        until busy_until, done */
    uint64_t t_last; /* cycle of the last push (or of the start) */
    uint64_t busy_until;
    ref_item cur;
    int y;          /* next row of the triangle */
    int emitted;    /* spans put on the bus for it */
    span_item pend; /* the span found and not yet pushed */
    int have_pend;
    int finishing; /* the item pushed was FINISH: done when busy_until comes */
} edge_box;

typedef struct span_box {
    int state;       /* span.c's P_*: wants input, works a span / line / state item, busy
                        until busy_until, done */
    uint64_t t_last; /* cycle of the last fragment (or the start + span cost) */
    uint64_t busy_until;
    span_item cur;
    int x;          /* next column (spans) or line pixel (lines) */
    int sent;       /* fragments / state copies pushed */
    int width;      /* frame-buffer width (VIEWPORT) */
    uint32_t pitch; /* pixels per row of an engine's memory: ceil(width / S) */
    frag_item pend; /* a fragment found and not yet pushed */
    int have_pend;
    int finishing;    /* the item was FINISH: done when busy_until comes */
    uint64_t t_start; /* cycle the current item was taken */
    uint32_t addr;    /* engine-memory address of the next own pixel of a span */
} span_box;

typedef struct image_box {
    uint64_t busy_until;        /* end of the memory operation in progress */
    int depth_test;             /* MODE's depth test, as it reached this engine */
    int at_barrier;             /* waits at a frame-buffer resize */
    uint64_t nw_line, nw_start; /* next displayed video line not yet passed, and its start cycle */
    uint32_t open_row[64];      /* per bank, UINT32_MAX: closed */
} image_box;

typedef struct readback_box {
    int tokens;          /* engines that have taken the READBACK item */
    int finish_tokens;   /* engines that have passed the end of the stream */
    int barrier_tokens;  /* engines waiting at a frame-buffer resize */
    uint64_t busy_until; /* end of the readback in progress */
    int busy;
} readback_box;

/* ---- the whole machine ---- */
typedef struct sim {
    const gs_machine *m;
    const gs_cmdbuf *b;
    size_t ncmd; /* commands simulated (the stream, or its prefix before an error) */
    gs_frame *fb;
    sim_opts opts;
    int lookahead;
    int S, M, E; /* span processors, engines per span processor, engines */

    sim_stage stage[ST_N];
    sim_unit *units; /* all units, stage by stage */
    size_t nunits;

    sim_fifo host_fifo, geo_fifo, setup_fifo, span_bus;
    sim_fifo *img_fifo; /* E engine input FIFOs */

    host_box host;
    geo_box geo;
    setup_box setup;
    edge_box edge;
    span_box *span;
    image_box *img;
    readback_box rb;

    sim_prim *pool;
    uint32_t pool_n, pool_free, pool_fresh; /* slots, free list, first slot never used */

    /* video refresh windows */
    int refresh;      /* 0: none */
    uint64_t line_fx; /* video line period in core cycles, 32.32 fixed point */
    uint32_t refresh_cycles;
    uint32_t v_total, v_active;

    /* derived costs */
    uint32_t zr_cost, zw_cost, cw_cost; /* per fragment, access words included */
    uint32_t page_shift, bank_mask;

    uint64_t now;
    uint64_t end_cycle; /* cycle the last box finished */
    int finished;
    int barrier; /* the readback barrier is on */

    /* functional counts (gs_exec_stats'; vertices, triangles and lines: geo.proc's) */
    uint64_t tris_setup, fragments, writes;

    /* errors raised inside a box (allocation at a resize) */
    gs_status st;
    gs_err *err;

    /* traces */
    FILE *vcd, *csv;
    uint64_t csv_every, csv_next;
    int nsig;
    int32_t *sig_last; /* last value written per VCD signal */
    uint64_t vcd_time; /* last "#time" written */
    int vcd_started;
} sim;

/* ---- helpers used by every box ---- */
static inline sim_unit *sim_u(sim *s, int stage, int unit)
{
    return &s->stage[stage].unit[unit];
}

void sim_vcd_change(sim *s, int sig, int32_t value);

/* Switch unit u to activity act at cycle t (t >= u->since). */
static inline void unit_set(sim *s, sim_unit *u, int act, uint64_t t)
{
    if (u->act == act)
        return;
    u->cnt[u->act] += t - u->since;
    u->since = t;
    if (s->vcd && u->vcd >= 0) {
        if (u->act != ACT_IDLE)
            sim_vcd_change(s, u->vcd + u->act - 1, 0);
        if (act != ACT_IDLE)
            sim_vcd_change(s, u->vcd + act - 1, 1);
    }
    u->act = act;
}

/* A unit with nothing to wait for: starved, or idle after FINISH or during the readback. */
static inline void unit_wait_input(sim *s, sim_unit *u, uint64_t t, const char *fifo)
{
    u->waits = fifo;
    if (u->done)
        unit_set(s, u, ACT_IDLE, t);
    else if (s->barrier) {
        unit_set(s, u, ACT_IDLE, t);
        u->paused = 1;
    } else
        unit_set(s, u, ACT_STARVED, t);
}

static inline void sim_wake(sim *s, int stage, int unit, uint64_t t)
{
    sim_unit *u = &s->stage[stage].unit[unit];
    if (t < u->next)
        u->next = t;
    if (t < s->stage[stage].next)
        s->stage[stage].next = t;
}

/* FIFO: items queued (pushed, not yet popped by the slowest reader). */
static inline uint32_t fifo_count(const sim_fifo *f)
{
    return (uint32_t)(f->tail - f->minhead);
}
static inline int fifo_room(const sim_fifo *f)
{
    return !f->blocked && fifo_count(f) < f->limit;
}
static inline uint32_t fifo_slot(const sim_fifo *f, uint64_t n)
{
    return (uint32_t)n & f->mask;
}

/* Push the item (copied from src unless NULL) dated cycle t: readable from t + latency.  The
 * caller has checked fifo_room. */
static inline void *fifo_push(sim *s, sim_fifo *f, const void *src, uint64_t t)
{
    uint32_t k = fifo_slot(f, f->tail);
    uint64_t ready = t + f->latency;
    void *dst = f->isize ? f->items + (size_t)k * f->isize : NULL;
    int r;
    f->ready[k] = ready;
    if (src && dst)
        memcpy(dst, src, f->isize);
    f->tail++;
    for (r = 0; r < f->readers; r++)
        if (f->cons_waiting[r]) {
            f->cons_waiting[r] = 0;
            sim_wake(s, f->cons_stage, f->cons_unit0 + r, ready);
        }
    if (s->vcd && f->vcd >= 0)
        sim_vcd_change(s, f->vcd, (int32_t)fifo_count(f));
    return dst;
}

/* The item reader r would pop at cycle t, or NULL if there is none readable yet (then *ready is
 * the cycle the next one becomes readable, SIM_NEVER if the FIFO is empty). */
static inline void *fifo_peek(const sim_fifo *f, int r, uint64_t t, uint64_t *ready)
{
    uint32_t k;
    if (f->head[r] == f->tail) {
        *ready = SIM_NEVER;
        return NULL;
    }
    k = fifo_slot(f, f->head[r]);
    if (f->ready[k] > t) {
        *ready = f->ready[k];
        return NULL;
    }
    return f->isize ? f->items + (size_t)k * f->isize : (void *)f->ready; /* no payload: any non-NULL */
}

/* Pop reader r's head at cycle t; wakes a blocked producer at t + 1 if room appeared. */
static inline void fifo_pop(sim *s, sim_fifo *f, int r, uint64_t t)
{
    f->head[r]++;
    if (f->readers > 1) {
        uint64_t mh = f->head[0];
        int q;
        for (q = 1; q < f->readers; q++)
            if (f->head[q] < mh)
                mh = f->head[q];
        if (mh == f->minhead)
            return;
        s->stage[f->cons_stage].items_in += mh - f->minhead;
        f->minhead = mh;
    } else {
        f->minhead = f->head[0];
        s->stage[f->cons_stage].items_in++;
    }
    if (f->prod_waiting && fifo_room(f)) {
        f->prod_waiting = 0;
        sim_wake(s, f->prod_stage, f->prod_unit, t + 1);
    }
    if (s->vcd && f->vcd >= 0)
        sim_vcd_change(s, f->vcd, (int32_t)fifo_count(f));
}

/* Reader r waits for an item: wake it at `ready` (already known) or at the next push. */
static inline void fifo_wait(sim *s, sim_fifo *f, int r, uint64_t ready, sim_unit *u)
{
    if (ready == SIM_NEVER) {
        f->cons_waiting[r] = 1;
        u->next = SIM_NEVER;
    } else {
        u->next = ready;
    }
    (void)s;
}

/* ---- the pool ---- */
/* A free slot with one reference (the caller's), UINT32_MAX if none; slots never used before are
 * handed out in order, so the pool's memory is only touched as far as it is needed. */
static inline uint32_t pool_get(sim *s)
{
    uint32_t k = s->pool_free;
    if (k != UINT32_MAX)
        s->pool_free = s->pool[k].next_free;
    else if (s->pool_fresh < s->pool_n)
        k = s->pool_fresh++;
    else
        return UINT32_MAX;
    s->pool[k].refs = 1;
    return k;
}
static inline void pool_unref(sim *s, uint32_t k, uint32_t n)
{
    s->pool[k].refs -= n;
    if (s->pool[k].refs == 0) {
        s->pool[k].next_free = s->pool_free;
        s->pool_free = k;
    }
}

/* ---- boxes (one file each) ---- */
void sim_host_init(sim *s);
void sim_host_tick(sim *s, uint64_t t);
void sim_host_resume(sim *s, uint64_t end);
gs_status sim_geo_init(sim *s);
void sim_geo_tick(sim *s, uint64_t t);
void sim_setup_tick(sim *s, uint64_t t);
void sim_edge_tick(sim *s, uint64_t t);
void sim_span_tick(sim *s, uint64_t t);
void sim_image_init(sim *s);
void sim_image_tick(sim *s, uint64_t t);
void sim_readback_tick(sim *s, uint64_t t);
/* Refresh cycles taken from one engine's memory in cycles [0, t). */
uint64_t sim_video_stolen(const sim *s, uint64_t t);
/* Readback duration, cycles. */
uint64_t sim_readback_cycles(const sim *s);
/* Readback barrier: begins (all boxes upstream are empty) / ends at cycle t. */
void sim_barrier(sim *s, int on, uint64_t t);

/* ---- traces (trace.c) ---- */
gs_status sim_trace_open(sim *s, const gs_sim_trace *tr, gs_err *err);
void sim_trace_time(sim *s, uint64_t t); /* before processing cycle t */
void sim_trace_close(sim *s, uint64_t end);

/* Fill the public stats at cycle t (counts up to t). */
void sim_stats_fill(sim *s, uint64_t t, gs_sim_stats *st);

#endif
