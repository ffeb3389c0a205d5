/*
 * Image engines, their frame-buffer memory, video refresh and readback.
 *
 * Image engines: S x M of them; engine (i, j) owns the pixels with x mod S = i and y mod M = j,
 * stored in its own memory at address (y / M) * ceil(width / S) + x / S.  Per fragment: the z
 * test and writes of gs_hw_zwrite (depth test on: z read, then z and colour writes if it passes)
 * or the colour write alone (depth test off, as hw/func/exec.c), each costing its cycles per
 * access word (ceil(bits / mem_bits) words), plus cycles_page_miss when the pixel's page
 * (page_pixels pixels) is not the open row of its bank (page number mod banks).  A CLEAR fills
 * the engine's pixels, clear_pixels_per_cycle of them a cycle (a VRAM block write).  Items in =
 * fragments and state items; out = fragments written.
 *
 * Video refresh: every displayed line (line L of the frame with L mod v_total < v_active) starts
 * at cycle floor(L * h_total * clock_hz / pixel_clock_hz) and takes refresh_cycles_per_line
 * memory cycles from every engine (the VRAM transfer that reloads the shift registers); it closes
 * the open rows.  An access that would start inside such a window waits for its end; one that
 * spans its start is stretched by it.  The video stage's busy count is the memory time taken.
 *
 * Readback: when every engine has taken the READBACK item (so every fragment before it is
 * written), the host reads colour and z over the readback bus: width * height * (ceil(3
 * colour_bits / 8) + ceil(z_bits / 8)) bytes in bus_bytes transfers at bus_clock_hz; meanwhile
 * every box waits (idle) and the host sends nothing.
 */
#include "sim_internal.h"

__extension__ typedef unsigned __int128 u128;

#include <math.h>
#include <string.h>

/* ---- video timing ---- */

static uint64_t line_start(const sim *s, uint64_t L)
{
    return (uint64_t)(((u128)L * s->line_fx) >> 32);
}

/* The line in progress at cycle t (the last one starting at or before t). */
static uint64_t line_of(const sim *s, uint64_t t)
{
    uint64_t L = (uint64_t)(((u128)t << 32) / s->line_fx);
    while (L > 0 && line_start(s, L) > t)
        L--;
    while (line_start(s, L + 1) <= t)
        L++;
    return L;
}

static int displayed(const sim *s, uint64_t L)
{
    return L % s->v_total < s->v_active;
}

/* The first displayed line at or after L. */
static uint64_t next_displayed(const sim *s, uint64_t L)
{
    uint64_t k = L % s->v_total;
    return k < s->v_active ? L : L + (s->v_total - k);
}

uint64_t sim_video_stolen(const sim *s, uint64_t t)
{
    uint64_t L, n, disp, stolen, k, Ld, s0;
    if (!s->refresh || t == 0)
        return 0;
    L = line_of(s, t - 1);
    n = L + 1;
    disp = n / s->v_total * s->v_active + (n % s->v_total < s->v_active ? n % s->v_total : s->v_active);
    stolen = disp * s->refresh_cycles;
    k = L % s->v_total;
    Ld = k < s->v_active ? L : L - (k - (s->v_active - 1));
    s0 = line_start(s, Ld);
    if (s0 + s->refresh_cycles > t)
        stolen -= s0 + s->refresh_cycles - t;
    return stolen;
}

static void close_rows(sim *s, image_box *g)
{
    memset(g->open_row, 0xff, sizeof(uint32_t) * (size_t)(s->bank_mask + 1));
}

/*
 * PURPOSE  Time one memory operation of engine g that may start at cycle t and costs `cost`
 *          cycles (plus a page miss when use_page and page is not open).
 * OUTPUT   The cycle it ends; the engine's open rows and next refresh window updated.
 */
static uint64_t mem_access(sim *s, image_box *g, uint64_t t, uint64_t cost, uint32_t page, int use_page)
{
    const uint64_t r = s->refresh_cycles;
    uint64_t end;
    if (g->nw_start <= t) {
        /* refresh windows began since the last access: rows closed, maybe wait for one */
        uint64_t L = line_of(s, t);
        close_rows(s, g);
        if (displayed(s, L) && t < line_start(s, L) + r)
            t = line_start(s, L) + r;
        g->nw_line = next_displayed(s, L + 1);
        g->nw_start = line_start(s, g->nw_line);
    }
    if (use_page) {
        uint32_t b = page & s->bank_mask;
        if (g->open_row[b] != page) {
            cost += (uint64_t)s->m->image.cycles_page_miss;
            g->open_row[b] = page;
        }
    }
    end = t + cost;
    while (g->nw_start < end) {
        end += r;
        close_rows(s, g);
        g->nw_line = next_displayed(s, g->nw_line + 1);
        g->nw_start = line_start(s, g->nw_line);
    }
    return end;
}

void sim_image_init(sim *s)
{
    int e;
    for (e = 0; e < s->E; e++) {
        image_box *g = &s->img[e];
        close_rows(s, g);
        g->nw_line = 0;
        g->nw_start = s->refresh ? 0 : SIM_NEVER;
    }
}

/* ---- readback ---- */

uint64_t sim_readback_cycles(const sim *s)
{
    const gs_machine *m = s->m;
    double bytes, transfers, cycles;
    if (!s->fb || !s->fb->z || !(m->readback.bus_clock_hz > 0))
        return 0;
    bytes = (double)s->fb->width * (double)s->fb->height * (double)((3 * m->colour_bits + 7) / 8 + (m->z_bits + 7) / 8);
    transfers = ceil(bytes / m->readback.bus_bytes);
    cycles = transfers * m->clock_hz / m->readback.bus_clock_hz;
    return (uint64_t)ceil(cycles * (1.0 - 1e-12));
}

static void readback_start(sim *s, uint64_t t)
{
    readback_box *rb = &s->rb;
    sim_unit *u = sim_u(s, ST_READBACK, 0);
    uint64_t d = sim_readback_cycles(s);
    const gs_machine *m = s->m;
    if (d < 1)
        d = 1;
    rb->busy = 1;
    rb->busy_until = t + d;
    rb->tokens = 0;
    unit_set(s, u, ACT_BUSY, t);
    s->stage[ST_READBACK].items_in++;
    if (s->fb && s->fb->z)
        s->stage[ST_READBACK].items_out += (uint64_t)s->fb->width * (uint64_t)s->fb->height *
                                           (uint64_t)((3 * m->colour_bits + 7) / 8 + (m->z_bits + 7) / 8);
    sim_barrier(s, 1, t);
    sim_host_resume(s, t + d);
    sim_wake(s, ST_READBACK, 0, t + d);
}

void sim_readback_tick(sim *s, uint64_t t)
{
    readback_box *rb = &s->rb;
    sim_unit *u = sim_u(s, ST_READBACK, 0);
    if (rb->busy && t >= rb->busy_until) {
        rb->busy = 0;
        unit_set(s, u, ACT_IDLE, rb->busy_until);
        sim_barrier(s, 0, rb->busy_until);
        if (s->rb.finish_tokens == s->E) { /* the stream ended during the readback */
            s->finished = 1;
            s->end_cycle = rb->busy_until;
        }
    }
    u->next = rb->busy ? rb->busy_until : SIM_NEVER;
    s->stage[ST_READBACK].next = u->next;
}

/* ---- image engines ---- */

/* Pixels engine e owns in a w x h frame. */
static uint64_t engine_pixels(const sim *s, int e, int w, int h)
{
    int i = e / s->M, j = e % s->M;
    uint64_t nx = w > i ? (uint64_t)((w - 1 - i) / s->S + 1) : 0;
    uint64_t ny = h > j ? (uint64_t)((h - 1 - j) / s->M + 1) : 0;
    return nx * ny;
}

/* Clear engine e's pixels: colour codes 0, depth 2^z_bits - 1 (gs_frame_clear, per engine). */
static void engine_clear(sim *s, int e)
{
    gs_frame *fb = s->fb;
    const uint32_t zc = gs_frame_zclear(fb);
    int i = e / s->M, j = e % s->M, x, y;
    for (y = j; y < fb->height; y += s->M) {
        uint32_t *zrow = fb->z + (size_t)y * (size_t)fb->width;
        uint16_t *crow = fb->rgb + 3 * (size_t)y * (size_t)fb->width;
        for (x = i; x < fb->width; x += s->S) {
            zrow[x] = zc;
            crow[3 * x] = crow[3 * x + 1] = crow[3 * x + 2] = 0;
        }
    }
}

/* The last engine reached a VIEWPORT of another size: the new frame buffer (gs_cmdproc_frame, as
 * gs_hw_execute gets it). */
static void resize(sim *s, const gs_cmd *c, size_t idx, uint64_t t)
{
    int e;
    s->st = gs_cmdproc_frame(s->m, s->fb, 1, c->i[0], c->i[1], idx, s->err);
    s->rb.barrier_tokens = 0;
    for (e = 0; e < s->E; e++) {
        s->img[e].at_barrier = 0;
        if (s->img[e].busy_until < t + 1)
            s->img[e].busy_until = t + 1; /* every engine goes on at the next cycle */
        sim_wake(s, ST_IMAGE, e, t + 1);
    }
}

static void image_unit_tick(sim *s, int e, uint64_t t)
{
    const gs_machine *m = s->m;
    image_box *g = &s->img[e];
    sim_unit *u = sim_u(s, ST_IMAGE, e);
    sim_fifo *f = &s->img_fifo[e];

    u->next = SIM_NEVER;
    for (;;) {
        uint64_t ready = SIM_NEVER, end;
        const frag_item *it;
        if (t < g->busy_until) {
            u->next = g->busy_until;
            return;
        }
        if (u->done) {
            if (u->act != ACT_IDLE) {
                unit_set(s, u, ACT_IDLE, g->busy_until);
                if (++s->rb.finish_tokens == s->E && !s->rb.busy) {
                    /* (a readback still running ends the frame when it is done) */
                    s->finished = 1;
                    s->end_cycle = g->busy_until;
                }
            }
            return;
        }
        if (g->at_barrier)
            return;
        it = fifo_peek(f, 0, t, &ready);
        if (!it) {
            unit_wait_input(s, u, t, f->name);
            fifo_wait(s, f, 0, ready, u);
            return;
        }
        unit_set(s, u, ACT_BUSY, t);
        if (it->kind == IT_FRAG) {
            uint64_t cost;
            if (g->depth_test) {
                int w = gs_hw_zwrite(s->fb, it->x, it->y, it->z, it->rgb);
                s->writes += (uint64_t)w;
                cost = s->zr_cost + (w ? s->zw_cost + s->cw_cost : 0);
            } else {
                gs_frame *fb = s->fb;
                if (it->x >= 0 && it->y >= 0 && it->x < fb->width && it->y < fb->height) {
                    memcpy(fb->rgb + 3 * ((size_t)it->y * (size_t)fb->width + (size_t)it->x), it->rgb,
                           3 * sizeof *it->rgb);
                    s->writes++;
                }
                cost = s->cw_cost;
            }
            end = mem_access(s, g, t, cost, it->addr >> s->page_shift, 1);
            s->stage[ST_IMAGE].items_out = s->writes;
        } else {
            uint32_t ref = (uint32_t)it->x;
            const gs_cmd *c = ref == SIM_CMD_END ? NULL : &s->b->cmd[ref];
            end = t + 1;
            if (!c || c->op == GS_CMD_FINISH) {
                u->done = 1;
            } else if (c->op == GS_CMD_MODE) {
                g->depth_test = ((unsigned)c->i[0] & GS_MODE_DEPTH_TEST) != 0;
            } else if (c->op == GS_CMD_CLEAR) {
                uint64_t rate = (uint64_t)m->image.clear_pixels_per_cycle;
                engine_clear(s, e);
                end = mem_access(s, g, t, (engine_pixels(s, e, s->fb->width, s->fb->height) + rate - 1) / rate, 0, 0);
                close_rows(s, g);
            } else if (c->op == GS_CMD_READBACK) {
                if (++s->rb.tokens == s->E)
                    readback_start(s, t);
            } else if (c->op == GS_CMD_VIEWPORT) {
                if (c->i[0] != s->fb->width || c->i[1] != s->fb->height) {
                    fifo_pop(s, f, 0, t);
                    g->busy_until = t + 1;
                    g->at_barrier = 1;
                    unit_set(s, u, ACT_STALLED, t);
                    u->waits = "the frame-buffer resize";
                    if (++s->rb.barrier_tokens == s->E)
                        resize(s, c, ref, t);
                    return;
                }
            }
        }
        fifo_pop(s, f, 0, t);
        g->busy_until = end > t ? end : t + 1;
    }
}

void sim_image_tick(sim *s, uint64_t t)
{
    sim_stage *g = &s->stage[ST_IMAGE];
    uint64_t nx = SIM_NEVER;
    int e;
    for (e = 0; e < s->E; e++) {
        sim_unit *u = &g->unit[e];
        if (s->opts.tick_all || u->next <= t)
            image_unit_tick(s, e, t);
        if (u->next < nx)
            nx = u->next;
    }
    g->next = nx;
}
