/*
 * Edge processor, functional model: walks the three edges of a set-up triangle (setup.c) and
 * gives the covered span of each row, integer only, exactly the samples the fill rule covers.
 * The span processor (span.c) then works the pixels of that span.
 */
#include "grecosim/hw.h"

#include "fixed.h"

/*
 * PURPOSE  The covered pixels of row y: x0..x1 inclusive, exactly the samples with
 *          ea_k i + eb_k y + ec_k + ebias_k >= 0 for all three edges (no floating point).
 * INPUT    t: a set-up triangle (pixel-indexed, doubled edge functions: see setup.c); y: row.
 * OUTPUT   *x0, *x1 (within t's bounding box); returns 1 if the row has covered pixels, 0 if
 *          none (then *x0, *x1 are untouched).
 * METHOD   Edge k is A i + B with A = ea_k, B = eb_k y + ec_k + ebias_k; each edge bounds i from
 *          one side (A > 0: i >= ceil(-B/A); A < 0: i <= floor(B/-A); A = 0: all or nothing).
 *          The triangle is convex, so the intersection with the box is one span.
 */
int gs_hw_edge_span(const gs_hw_tri *t, int y, int *x0, int *x1)
{
    int64_t lo = t->xmin, hi = t->xmax;
    int k;
    if (y < t->ymin || y > t->ymax)
        return 0;
    for (k = 0; k < 3; k++) {
        int64_t a = t->ea[k];
        int64_t b = t->eb[k] * (int64_t)y + t->ec[k] + t->ebias[k];
        if (a > 0) {
            int64_t i = -floor_div64(b, a); /* ceil(-b/a) */
            if (i > lo)
                lo = i;
        } else if (a < 0) {
            int64_t i = floor_div64(b, -a);
            if (i < hi)
                hi = i;
        } else if (b < 0) {
            return 0;
        }
        if (lo > hi)
            return 0;
    }
    *x0 = (int)lo;
    *x1 = (int)hi;
    return 1;
}

/*
 * PURPOSE  gs_hw_edge_span row after row without a division per row and edge: the same spans.
 * METHOD   Every bound of gs_hw_edge_span is q_k = floor(b_k / A_k), A_k = |ea_k| (a lower bound
 *          -q_k where ea_k > 0, an upper bound q_k where ea_k < 0), with b_k(y) = eb_k y + ec_k +
 *          ebias_k.  Keep b = q A + r, 0 <= r < A; from row y to y + 1, b grows by eb = dq A + dr
 *          (dq = floor(eb / A), 0 <= dr < A, found once), so q grows by dq, r by dr, and by one
 *          more (r - A) where r reaches A: exact integers, two divisions per edge per triangle.
 *          |b| < 2^49 and |q| <= |b|, far inside int64.
 */
void gs_hw_edge_walk_start(const gs_hw_tri *t, int y, gs_hw_edge_walk *w)
{
    int k;
    w->y = y;
    for (k = 0; k < 3; k++) {
        int64_t a = t->ea[k], b = t->eb[k] * (int64_t)y + t->ec[k] + t->ebias[k];
        w->A[k] = a < 0 ? -a : a;
        if (a == 0) {
            w->q[k] = b; /* the row's b itself: all (b >= 0) or nothing */
            w->r[k] = 0;
            w->dq[k] = t->eb[k];
            w->dr[k] = 0;
            continue;
        }
        w->q[k] = floor_div64(b, w->A[k]);
        w->r[k] = b - w->q[k] * w->A[k];
        w->dq[k] = floor_div64(t->eb[k], w->A[k]);
        w->dr[k] = t->eb[k] - w->dq[k] * w->A[k];
    }
}

int gs_hw_edge_walk_row(const gs_hw_tri *t, gs_hw_edge_walk *w, int *x0, int *x1)
{
    int64_t lo = t->xmin, hi = t->xmax;
    int k, any = 1;
    if (w->y < t->ymin || w->y > t->ymax)
        any = 0;
    for (k = 0; k < 3; k++) {
        int64_t a = t->ea[k];
        if (a > 0) {
            if (-w->q[k] > lo)
                lo = -w->q[k];
        } else if (a < 0) {
            if (w->q[k] < hi)
                hi = w->q[k];
        } else if (w->q[k] < 0) {
            any = 0;
        }
        /* on to the next row */
        w->q[k] += w->dq[k];
        w->r[k] += w->dr[k];
        if (a != 0 && w->r[k] >= w->A[k]) {
            w->r[k] -= w->A[k];
            w->q[k]++;
        }
    }
    w->y++;
    if (!any || lo > hi)
        return 0;
    *x0 = (int)lo;
    *x1 = (int)hi;
    return 1;
}
