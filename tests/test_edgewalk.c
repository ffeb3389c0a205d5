/*
 * The edge walk (gs_hw_edge_walk_start / gs_hw_edge_walk_row, hw/func/edge.c), which the fast
 * renderer steps row by row, against gs_hw_edge_span (a division per edge and row, the edge
 * processor's definition): the same answer and span on every row of random triangles set up by
 * gs_hw_setup, from their first row and from rows in the middle (a thread's band), with 0..8
 * sub-pixel bits, vertices from sub-pixel slivers to the whole guard band, horizontal and
 * vertical edges, both windings.
 */
#include "testutil.h"

#include "grecosim/hw.h"
#include "grecosim/machine.h"

#include <string.h>

int main(void)
{
    uint64_t rs = 0x2545F4914F6CDD1Dull;
    gs_machine m;
    gs_hw_state st;
    long tris = 0, rows = 0, bad = 0, covered = 0, n;
    gs_machine_default(&m);
    memset(&st, 0, sizeof st);
    st.width = 700;
    st.height = 500;
    for (n = 0; n < 30000; n++) {
        gs_hw_wvert v[3];
        gs_hw_tri t;
        int k, y, y0;
        int s = (int)(gt_xorshift(&rs) % 9), scale = (int)(gt_xorshift(&rs) % 4);
        int32_t lim = (int32_t)GS_HW_GUARD_PX << s;
        m.subpixel_bits = s;
        memset(v, 0, sizeof v);
        for (k = 0; k < 3; k++) {
            int32_t span = scale == 0 ? 40 << s : scale == 1 ? 800 << s : scale == 2 ? 4 << s : lim;
            int32_t cx = (int32_t)(gt_xorshift(&rs) % (uint64_t)(700 << s)), cy = (int32_t)(gt_xorshift(&rs) % (uint64_t)(500 << s));
            v[k].x = scale == 3 ? (int32_t)(gt_xorshift(&rs) % (2 * (uint64_t)lim + 1)) - lim
                                : cx + (int32_t)(gt_xorshift(&rs) % (uint64_t)(2 * span + 1)) - span;
            v[k].y = scale == 3 ? (int32_t)(gt_xorshift(&rs) % (2 * (uint64_t)lim + 1)) - lim
                                : cy + (int32_t)(gt_xorshift(&rs) % (uint64_t)(2 * span + 1)) - span;
        }
        if (gt_xorshift(&rs) % 8 == 0)
            v[1].y = v[0].y; /* a horizontal edge */
        if (gt_xorshift(&rs) % 8 == 0)
            v[2].x = v[1].x; /* a vertical edge */
        if (!gs_hw_setup(&m, &st, v, &t))
            continue;
        tris++;
        for (y0 = t.ymin; y0 <= t.ymax; y0 += (t.ymax - t.ymin) / 3 + 1) {
            gs_hw_edge_walk w;
            gs_hw_edge_walk_start(&t, y0, &w);
            for (y = y0; y <= t.ymax; y++) {
                int a0 = -1, a1 = -1, b0 = -1, b1 = -1;
                int ra = gs_hw_edge_span(&t, y, &a0, &a1), rb = gs_hw_edge_walk_row(&t, &w, &b0, &b1);
                rows++;
                covered += ra;
                if (ra != rb || (ra && (a0 != b0 || a1 != b1))) {
                    if (bad < 5)
                        printf("  row %d: edge_span %d [%d, %d], walk %d [%d, %d]\n", y, ra, a0, a1, rb, b0, b1);
                    bad++;
                }
            }
        }
    }
    printf("  %ld triangles, %ld rows walked (%ld with a covered span)\n", tris, rows, covered);
    gt_check(bad == 0 && tris > 10000 && covered > 100000,
             "edge walk = gs_hw_edge_span on every row (%ld differ; %ld triangles, %ld covered rows)", bad, tris, covered);
    return gt_finish("test_edgewalk");
}
