/*
 * Fill rule: polygon setup + edge processor (gs_hw_setup, gs_hw_edge_span) against
 *  1. an independent brute-force Direct3D top-left rule, written in D3D's own y-down screen
 *     space (our window mirrored in y), on random triangles at several subpixel_bits;
 *  2. a hand-worked rectangle (which pixel rows and columns an edge through centres keeps);
 *  3. meshes with shared edges (jittered grids, fans, grids with vertices exactly on pixel
 *     centres and on pixel corners): every pixel centre strictly inside the union is covered
 *     exactly once, none outside, none twice anywhere.
 * All arithmetic in the test is exact integer arithmetic on the snapped coordinates.
 */
#include "testutil.h"

#include "grecosim/hw.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define W 96
#define H 80

static uint64_t rng_state = 0x9E3779B97F4A7C15ull;
static uint32_t rnd(void)
{
    return gt_rand32(&rng_state);
}
static int64_t rnd_range(int64_t lo, int64_t hi)
{
    return gt_rand_range(&rng_state, lo, hi);
}

typedef struct pt {
    int64_t x, y; /* sub-pixel units */
} pt;

static gs_machine mach;
static gs_hw_state state;
static int sbits;

static int64_t cross3(pt a, pt b, pt c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

/* Sample of pixel (i,j) in doubled sub-pixel units. */
static pt sample2(int i, int j)
{
    int64_t one = (int64_t)1 << sbits;
    pt p = {2 * one * i + one, 2 * one * j + one};
    return p;
}

/* --- 1. reference: D3D top-left rule in y-down space ------------------------------------ */

/* Is sample s (doubled, y-up) inside triangle t (sub-pixel, y-up, any winding) by D3D's rule
 * applied to the mirrored triangle?  "A top edge is an edge that is exactly horizontal and is
 * above the other edges; a left edge is an edge that is not exactly horizontal and is on the
 * left side of the triangle." */
static int d3d_inside(const pt t[3], pt s)
{
    pt v[3], p = {s.x, -s.y};
    int e;
    for (e = 0; e < 3; e++) {
        v[e].x = 2 * t[e].x;
        v[e].y = -2 * t[e].y; /* D3D screen: y down */
    }
    if (cross3(v[0], v[1], v[2]) == 0)
        return 0;
    for (e = 0; e < 3; e++) {
        pt a = v[e], b = v[(e + 1) % 3], c = v[(e + 2) % 3];
        int64_t side = cross3(a, b, c) > 0 ? 1 : -1;
        int64_t d = cross3(a, b, p) * side;
        if (d > 0)
            continue;
        if (d < 0)
            return 0;
        if (a.y == b.y) {
            if (!(c.y > a.y)) /* top: the third vertex is below it (larger y, y down) */
                return 0;
        } else {
            /* left: the third vertex is to the right (+x) of the edge's line at its height */
            int64_t num = (c.x - a.x) * (b.y - a.y) - (c.y - a.y) * (b.x - a.x);
            if (!((num > 0) == ((b.y - a.y) > 0)))
                return 0;
        }
    }
    return 1;
}

static gs_hw_wvert wv(pt p)
{
    gs_hw_wvert w;
    memset(&w, 0, sizeof w);
    w.x = (int32_t)p.x;
    w.y = (int32_t)p.y;
    return w;
}

/* Rasterise triangle t with setup + span, adding 1 to count[] for each covered pixel.
 * Returns the number of pixels covered; -1 if a span left the bounding box. */
static long raster(const pt t[3], int *count)
{
    gs_hw_wvert v[3];
    gs_hw_tri tri;
    long n = 0;
    int k, y, x0, x1, x;
    for (k = 0; k < 3; k++)
        v[k] = wv(t[k]);
    if (!gs_hw_setup(&mach, &state, v, &tri))
        return 0;
    for (y = tri.ymin; y <= tri.ymax; y++) {
        if (!gs_hw_edge_span(&tri, y, &x0, &x1))
            continue;
        if (x0 < tri.xmin || x1 > tri.xmax || x0 > x1 || y < 0 || y >= H || x0 < 0 || x1 >= W)
            return -1;
        for (x = x0; x <= x1; x++)
            count[y * W + x]++;
        n += x1 - x0 + 1;
    }
    return n;
}

/* Random coordinate: anywhere on the sub-pixel grid, on a pixel centre, or on a pixel edge. */
static int64_t rnd_coord(int extent, int kind)
{
    int64_t one = (int64_t)1 << sbits;
    int64_t px = rnd_range(-8, extent + 8);
    switch (kind) {
    case 0: return rnd_range(-8 * one, (extent + 8) * one);
    case 1: return sbits ? px * one + one / 2 : px; /* centre (s = 0: no centre on the grid) */
    default: return px * one;                      /* pixel edge */
    }
}

static void test_reference(void)
{
    static int count[W * H];
    int si, trial;
    static const int sb[] = {0, 1, 4, 8};
    for (si = 0; si < 4; si++) {
        long mism = 0, covered = 0, ties = 0, bad_span = 0;
        sbits = sb[si];
        mach.subpixel_bits = sbits;
        for (trial = 0; trial < 6000; trial++) {
            pt t[3];
            int k, i, j, kind = (int)(rnd() % 3);
            int size = (int)(1 + rnd() % (trial % 4 == 0 ? 90 : 12));
            int64_t one = (int64_t)1 << sbits;
            int64_t cx = rnd_coord(W, kind), cy = rnd_coord(H, kind);
            for (k = 0; k < 3; k++) {
                if (kind == 0) {
                    t[k].x = cx + rnd_range(-size * one, size * one);
                    t[k].y = cy + rnd_range(-size * one, size * one);
                } else {
                    t[k].x = cx + rnd_range(-size, size) * one;
                    t[k].y = cy + rnd_range(-size, size) * one;
                }
            }
            if (trial % 7 == 0) /* force a horizontal edge */
                t[1].y = t[0].y;
            if (trial % 11 == 0) /* and a vertical one */
                t[2].x = t[1].x;
            memset(count, 0, sizeof count);
            if (raster(t, count) < 0) {
                bad_span++;
                continue;
            }
            for (j = 0; j < H; j++)
                for (i = 0; i < W; i++) {
                    int ref = d3d_inside(t, sample2(i, j));
                    if (ref != count[j * W + i])
                        mism++;
                    covered += ref;
                    if (ref) {
                        pt s = sample2(i, j), d[3];
                        for (k = 0; k < 3; k++) {
                            d[k].x = 2 * t[k].x;
                            d[k].y = 2 * t[k].y;
                        }
                        for (k = 0; k < 3; k++)
                            if (cross3(d[k], d[(k + 1) % 3], s) == 0)
                                ties++;
                    }
                }
        }
        gt_check(mism == 0 && bad_span == 0,
                 "subpixel_bits %d: setup+span vs brute-force D3D top-left rule, 6000 triangles: "
                 "%ld pixels covered (%ld on an edge), %ld mismatches, %ld spans outside the box",
                 sbits, covered, ties, mism, bad_span);
    }
}

/* --- 2. hand-worked rectangle --------------------------------------------------------- */

static void test_rectangle(void)
{
    static int count[W * H];
    int64_t one;
    int i, j, wrong = 0, n = 0, w;
    sbits = 4;
    mach.subpixel_bits = sbits;
    one = (int64_t)1 << sbits;
    /* rectangle with corners on pixel centres x 2.5 .. 5.5, y 2.5 .. 5.5: the left column
     * (x = 2.5) and the top row (y = 5.5, largest y) are kept; the right column and the bottom row
     * are not: pixels i = 2,3,4 and j = 3,4,5. */
    for (w = 0; w < 4; w++) {
        pt a = {2 * one + one / 2, 2 * one + one / 2}, b = {5 * one + one / 2, 2 * one + one / 2};
        pt c = {5 * one + one / 2, 5 * one + one / 2}, d = {2 * one + one / 2, 5 * one + one / 2};
        pt t1[3], t2[3];
        memset(count, 0, sizeof count);
        if (w & 1) { /* the other diagonal */
            pt tt1[3] = {a, b, d}, tt2[3] = {b, c, d};
            memcpy(t1, tt1, sizeof t1);
            memcpy(t2, tt2, sizeof t2);
        } else {
            pt tt1[3] = {a, b, c}, tt2[3] = {a, c, d};
            memcpy(t1, tt1, sizeof t1);
            memcpy(t2, tt2, sizeof t2);
        }
        if (w & 2) { /* clockwise: back-facing, must cover the same pixels */
            pt s = t1[1];
            t1[1] = t1[2];
            t1[2] = s;
            s = t2[1];
            t2[1] = t2[2];
            t2[2] = s;
        }
        raster(t1, count);
        raster(t2, count);
        for (j = 0; j < H; j++)
            for (i = 0; i < W; i++) {
                int want = i >= 2 && i <= 4 && j >= 3 && j <= 5;
                if (count[j * W + i] != want)
                    wrong++;
                n += count[j * W + i];
            }
    }
    gt_check(wrong == 0 && n == 4 * 9,
             "rectangle x,y 2.5..5.5 (both diagonals, both windings): columns 2..4 and rows 3..5 "
             "covered once (left and top edges kept), %d wrong pixels, %d hits (want 36)", wrong, n);
}

/* --- 3. meshes with shared edges ------------------------------------------------------ */

typedef struct mesh2 {
    pt v[4096];
    int nv;
    int tri[8192][3];
    int nt;
    int border[1024]; /* union boundary, a closed polygon of vertex indices */
    int nb;
} mesh2;

/* Winding number of doubled sample s about the border polygon; *on = 1 if s lies on it. */
static int winding(const mesh2 *m, pt s, int *on)
{
    int k, wn = 0;
    *on = 0;
    for (k = 0; k < m->nb; k++) {
        pt a = m->v[m->border[k]], b = m->v[m->border[(k + 1) % m->nb]];
        int64_t c;
        a.x *= 2, a.y *= 2, b.x *= 2, b.y *= 2;
        c = cross3(a, b, s);
        if (c == 0 && (s.x - a.x) * (s.x - b.x) <= 0 && (s.y - a.y) * (s.y - b.y) <= 0)
            *on = 1;
        if (a.y <= s.y) {
            if (b.y > s.y && c > 0)
                wn++;
        } else if (b.y <= s.y && c < 0) {
            wn--;
        }
    }
    return wn;
}

static void check_mesh(const mesh2 *m, const char *what)
{
    static int count[W * H];
    int i, j, k, zero_in = 0, double_hits = 0, outside_hits = 0, inside = 0, boundary = 0, bad = 0;
    memset(count, 0, sizeof count);
    for (k = 0; k < m->nt; k++) {
        pt t[3];
        t[0] = m->v[m->tri[k][0]];
        /* random winding: back faces must cover the same pixels */
        if (rnd() & 1) {
            t[1] = m->v[m->tri[k][1]];
            t[2] = m->v[m->tri[k][2]];
        } else {
            t[1] = m->v[m->tri[k][2]];
            t[2] = m->v[m->tri[k][1]];
        }
        if (raster(t, count) < 0)
            bad++;
    }
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            int on, wn = winding(m, sample2(i, j), &on), c = count[j * W + i];
            if (c > 1)
                double_hits++;
            if (on) {
                boundary++;
                continue;
            }
            if (wn != 0) {
                inside++;
                if (c == 0)
                    zero_in++;
            } else if (c != 0) {
                outside_hits++;
            }
        }
    gt_check(zero_in == 0 && double_hits == 0 && outside_hits == 0 && bad == 0,
             "%s (subpixel_bits %d, %d triangles): %d centres inside, %d on the boundary; "
             "zero hits inside %d, double hits %d, hits outside %d", what, sbits, m->nt, inside,
             boundary, zero_in, double_hits, outside_hits);
}

/* n x n grid over [x0, x0 + n cell] x [y0, ...]; interior vertices jittered by up to jit (sub-pixel
 * units); random diagonals.  off: added to every coordinate (to put vertices on centres). */
static void make_grid(mesh2 *m, int n, int64_t x0, int64_t y0, int64_t cell, int64_t jit)
{
    int i, j;
    m->nv = m->nt = m->nb = 0;
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++) {
            pt p = {x0 + i * cell, y0 + j * cell};
            if (i > 0 && i < n && j > 0 && j < n && jit > 0) {
                p.x += rnd_range(-jit, jit);
                p.y += rnd_range(-jit, jit);
            }
            m->v[m->nv++] = p;
        }
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            int a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
            if (rnd() & 1) {
                int t1[3] = {a, b, c}, t2[3] = {a, c, d};
                memcpy(m->tri[m->nt++], t1, sizeof t1);
                memcpy(m->tri[m->nt++], t2, sizeof t2);
            } else {
                int t1[3] = {a, b, d}, t2[3] = {b, c, d};
                memcpy(m->tri[m->nt++], t1, sizeof t1);
                memcpy(m->tri[m->nt++], t2, sizeof t2);
            }
        }
    for (i = 0; i < n; i++)
        m->border[m->nb++] = i;
    for (j = 0; j < n; j++)
        m->border[m->nb++] = j * (n + 1) + n;
    for (i = n; i > 0; i--)
        m->border[m->nb++] = n * (n + 1) + i;
    for (j = n; j > 0; j--)
        m->border[m->nb++] = j * (n + 1);
}

/* Fan of n triangles about c with rim points from dirs[] (sub-pixel offsets), CCW. */
static void make_fan(mesh2 *m, pt c, const pt *rim, int n)
{
    int k;
    m->nv = m->nt = m->nb = 0;
    m->v[m->nv++] = c;
    for (k = 0; k < n; k++) {
        m->v[m->nv++] = rim[k];
        m->border[m->nb++] = 1 + k;
    }
    for (k = 0; k < n; k++) {
        m->tri[m->nt][0] = 0;
        m->tri[m->nt][1] = 1 + k;
        m->tri[m->nt][2] = 1 + (k + 1) % n;
        m->nt++;
    }
}

static void test_meshes(void)
{
    static mesh2 m;
    static const int sb[] = {0, 2, 4, 8};
    int si, rep, k;
    for (si = 0; si < 4; si++) {
        int64_t one;
        sbits = sb[si];
        mach.subpixel_bits = sbits;
        one = (int64_t)1 << sbits;
        for (rep = 0; rep < 3; rep++) {
            /* jittered grid: random points in a square (the cell size is not a pixel multiple) */
            int64_t cell = (int64_t)(7 * one + (sbits ? rnd_range(0, one - 1) : 0));
            make_grid(&m, 10, 3 * one + rnd_range(0, one), 2 * one + rnd_range(0, one), cell,
                      cell / 5);
            check_mesh(&m, "jittered grid 10x10");
        }
        /* a grid partly outside the viewport (the bounding-box clamp) */
        make_grid(&m, 12, -20 * one - 3, -15 * one + 1, 11 * one + 1, 2 * one);
        check_mesh(&m, "jittered grid crossing the viewport corner");
        /* vertices exactly on pixel corners: edges along pixel edges, diagonals through centres */
        make_grid(&m, 16, 4 * one, 4 * one, 4 * one, 0);
        check_mesh(&m, "grid with vertices on pixel corners");
        make_grid(&m, 30, 2 * one, 3 * one, 2 * one, 0);
        check_mesh(&m, "fine grid with vertices on pixel corners");
        if (sbits > 0) {
            /* vertices exactly on pixel centres: horizontal, vertical and diagonal edges through
             * rows and columns of centres (top and left rules both exercised) */
            make_grid(&m, 16, 4 * one + one / 2, 3 * one + one / 2, 3 * one, 0);
            check_mesh(&m, "grid with vertices on pixel centres");
            make_grid(&m, 12, 4 * one + one / 2, 3 * one + one / 2, 5 * one, one);
            check_mesh(&m, "grid on pixel centres, interior jittered by whole pixels");
        }
        {
            /* fan around a centre vertex: rim on a circle (snapped) */
            pt c = {48 * one + (sbits ? one / 2 : 0), 40 * one + (sbits ? one / 2 : 0)}, rim[64];
            int n = 37;
            for (k = 0; k < n; k++) {
                double a = 2.0 * 3.14159265358979 * k / n;
                rim[k].x = c.x + (int64_t)(35.0 * one * cos(a));
                rim[k].y = c.y + (int64_t)(35.0 * one * sin(a));
            }
            make_fan(&m, c, rim, n);
            check_mesh(&m, "fan of 37 about a centre vertex");
            /* spokes along lattice directions through centres: ties on every spoke */
            {
                static const int dir[16][2] = {{4, 0}, {4, 1}, {4, 2}, {4, 4}, {2, 4}, {1, 4},
                                               {0, 4}, {-1, 4}, {-3, 3}, {-4, 1}, {-4, -1},
                                               {-4, -4}, {-1, -4}, {0, -4}, {3, -3}, {4, -2}};
                for (k = 0; k < 16; k++) {
                    rim[k].x = c.x + dir[k][0] * 8 * one;
                    rim[k].y = c.y + dir[k][1] * 8 * one;
                }
                make_fan(&m, c, rim, 16);
                check_mesh(&m, "fan of 16 lattice spokes through pixel centres");
            }
        }
    }
}

int main(void)
{
    gs_machine_default(&mach);
    memset(&state, 0, sizeof state);
    state.width = W;
    state.height = H;
    state.two_sided = 1;
    test_rectangle();
    test_reference();
    test_meshes();
    return gt_finish("test_fillrule");
}
