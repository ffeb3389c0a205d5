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
