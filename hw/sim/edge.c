/*
 * Edge processor: walks each set-up triangle row by row (gs_hw_edge_span) and puts one span per
 * covered row on the span bus, which every span processor reads.  A triangle costs
 * cycles_per_triangle to start and cycles_per_span per span; a line or a state item is one item
 * on the bus (cycles_per_span, resp. 1 cycle).  Items in = primitives and state items from setup;
 * out = items put on the bus (each read by every span processor).
 */
#include "sim_internal.h"

enum { E_IN, E_WALK, E_ONE, E_BUSY, E_DONE };

static int is_end(const sim *s, const span_item *it)
{
    return it->kind == IT_STATE && (it->ref == SIM_CMD_END || s->b->cmd[it->ref].op == GS_CMD_FINISH);
}

/*
 * Push b->pend, due at cycle T.  Returns 1 if pushed (at max(T, t)), 0 if it must wait (then
 * next is set: T if T is still ahead, else the push is blocked and the unit stalled).
 */
static int push_pending(sim *s, edge_box *b, uint64_t T, uint64_t t)
{
    sim_fifo *bus = &s->span_bus;
    sim_unit *u = sim_u(s, ST_EDGE, 0);
    uint64_t P = T > t ? T : t;
    if (T > t && !s->lookahead) {
        u->next = T;
        return 0;
    }
    if (!fifo_room(bus)) {
        if (T > t) {
            u->next = T;
        } else {
            unit_set(s, u, ACT_STALLED, T);
            u->waits = bus->name;
            bus->prod_waiting = 1;
        }
        return 0;
    }
    unit_set(s, u, ACT_BUSY, t);
    fifo_push(s, bus, &b->pend, P);
    s->stage[ST_EDGE].items_out++;
    if (b->pend.kind != IT_STATE)
        s->pool[b->pend.ref].refs += (uint32_t)s->S;
    b->have_pend = 0;
    b->t_last = P;
    return 1;
}

void sim_edge_tick(sim *s, uint64_t t)
{
    const gs_machine *m = s->m;
    edge_box *b = &s->edge;
    sim_unit *u = sim_u(s, ST_EDGE, 0);
    sim_stage *g = &s->stage[ST_EDGE];
    sim_fifo *in = &s->setup_fifo;

    u->next = SIM_NEVER;
    for (;;) {
        switch (b->state) {
        case E_DONE:
            g->next = u->next = SIM_NEVER;
            return;
        case E_BUSY:
            if (t < b->busy_until) {
                g->next = u->next = b->busy_until;
                return;
            }
            if (b->finishing) {
                u->done = 1;
                unit_set(s, u, ACT_IDLE, b->busy_until);
                b->state = E_DONE;
                break;
            }
            b->state = E_IN;
            break;
        case E_IN: {
            uint64_t ready = SIM_NEVER;
            const ref_item *it = fifo_peek(in, 0, t, &ready);
            if (!it) {
                unit_wait_input(s, u, t, in->name);
                fifo_wait(s, in, 0, ready, u);
                g->next = u->next;
                return;
            }
            unit_set(s, u, ACT_BUSY, t);
            b->cur = *it;
            fifo_pop(s, in, 0, t);
            b->have_pend = 0;
            if (b->cur.kind == IT_TRI) {
                b->y = s->pool[b->cur.ref].u.tri.ymin;
                b->emitted = 0;
                b->t_last = t + (uint64_t)m->edge.cycles_per_triangle;
                b->busy_until = t + 1; /* a triangle takes at least a cycle */
                b->state = E_WALK;
            } else {
                b->pend.kind = b->cur.kind;
                b->pend.ref = b->cur.ref;
                b->pend.y = b->pend.x0 = b->pend.x1 = 0;
                b->have_pend = 1;
                b->t_last = t;
                b->state = E_ONE;
            }
            break;
        }
        case E_WALK: {
            const gs_hw_tri *tri = &s->pool[b->cur.ref].u.tri;
            if (!b->have_pend) {
                int x0 = 0, x1 = -1;
                while (b->y <= tri->ymax && !gs_hw_edge_span(tri, b->y, &x0, &x1))
                    b->y++;
                if (b->y > tri->ymax) {
                    pool_unref(s, b->cur.ref, 1);
                    if (b->t_last > b->busy_until)
                        b->busy_until = b->t_last;
                    b->state = E_BUSY;
                    break;
                }
                b->pend.kind = IT_SPAN;
                b->pend.ref = b->cur.ref;
                b->pend.y = b->y;
                b->pend.x0 = x0;
                b->pend.x1 = x1;
                b->have_pend = 1;
                b->y++;
                s->fragments += (uint64_t)(x1 - x0 + 1);
            }
            if (!push_pending(s, b, b->t_last + (uint64_t)m->edge.cycles_per_span, t)) {
                g->next = u->next;
                return;
            }
            b->emitted++;
            break;
        }
        case E_ONE: {
            uint64_t cost = b->pend.kind == IT_LINE ? (uint64_t)m->edge.cycles_per_span : 1;
            int end = is_end(s, &b->pend);
            uint32_t ref = b->pend.ref, kind = b->pend.kind;
            if (!push_pending(s, b, b->t_last + cost, t)) {
                g->next = u->next;
                return;
            }
            if (kind == IT_LINE)
                pool_unref(s, ref, 1);
            b->finishing = end;
            b->busy_until = b->t_last;
            b->state = E_BUSY;
            break;
        }
        }
    }
}
