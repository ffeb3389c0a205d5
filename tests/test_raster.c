/*
 * Rasteriser units: gs_hw_raster_span (the fast DDA path) against gs_hw_frag + gs_hw_zwrite pixel
 * by pixel on random triangles and several machine formats (buffers must be identical); the z test
 * keeps the nearest; two-sided lighting complements a back face's colours exactly; clipping a
 * triangle that crosses depth 0 and 1, the viewport sides and the guard band covers exactly the
 * pixels a double-precision point-in-triangle test finds (away from exact-edge ties), with depths
 * on the exact plane.
 */
#include "testutil.h"

#include "grecosim/hw.h"
#include "grecosim/mesh.h"
#include "grecosim/render.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0x2545F4914F6CDD1Dull;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}
static double urange(double lo, double hi) { return lo + (hi - lo) * urand(); }

static gs_hw_cvert cvert(double x, double y, double z, double r, double g, double b)
{
    gs_hw_cvert v;
    v.win[0] = (float)x;
    v.win[1] = (float)y;
    v.win[2] = (float)z;
    v.col[0] = (float)r;
    v.col[1] = (float)g;
    v.col[2] = (float)b;
    return v;
}

static void state_init(gs_hw_state *st, int w, int h, int two_sided)
{
    memset(st, 0, sizeof *st);
    st->width = w;
    st->height = h;
    st->two_sided = two_sided;
}

/* Rasterise one set-up triangle: fast path into a (if non-NULL), per-pixel path into b (if
 * non-NULL), coverage counts into cnt (if non-NULL). */
static void raster_tri(const gs_machine *m, const gs_hw_tri *t, gs_frame *a, gs_frame *b, int *cnt,
                       int width, long *wa, long *wb)
{
    int y, x, x0, x1;
    for (y = t->ymin; y <= t->ymax; y++) {
        if (!gs_hw_edge_span(t, y, &x0, &x1))
            continue;
        if (a)
            *wa += gs_hw_raster_span(m, t, y, x0, x1, a);
        for (x = x0; x <= x1; x++) {
            if (b) {
                uint32_t z;
                uint16_t rgb[3];
                gs_hw_frag(m, t, x, y, &z, rgb);
                *wb += gs_hw_zwrite(b, x, y, z, rgb);
            }
            if (cnt)
                cnt[y * width + x]++;
        }
    }
}

/* The whole pipeline from window vertices: clip, snap, fan, setup, raster. */
static int render(const gs_machine *m, const gs_hw_state *st, const gs_hw_cvert v[3], gs_frame *a,
                  gs_frame *b, int *cnt, long *wa, long *wb)
{
    gs_hw_cvert poly[9];
    gs_hw_wvert w[9], tri[3];
    gs_hw_tri t;
    int n = gs_hw_clip_triangle(st, v, poly), i, set = 0;
    for (i = 0; i < n; i++)
        gs_hw_snap(m, &poly[i], &w[i]);
    for (i = 1; i + 1 < n; i++) {
        tri[0] = w[0];
        tri[1] = w[i];
        tri[2] = w[i + 1];
        if (!gs_hw_setup(m, st, tri, &t))
            continue;
        set++;
        raster_tri(m, &t, a, b, cnt, st->width, wa, wb);
    }
    return set;
}

static int frames_equal(const gs_frame *a, const gs_frame *b)
{
    size_t n = (size_t)a->width * (size_t)a->height;
    return memcmp(a->z, b->z, n * sizeof *a->z) == 0 && memcmp(a->rgb, b->rgb, 3 * n * sizeof *a->rgb) == 0;
}

static void test_fast_equals_frag(void)
{
    static const int fmt[][5] = {
        /* z_bits, z_frac, colour_bits, colour_frac, subpixel */
        {16, 0, 4, 0, 0}, {24, 14, 8, 11, 8}, {32, 16, 12, 16, 4}, {32, 0, 12, 0, 8}, {16, 16, 8, 3, 2},
    };
    size_t f;
    for (f = 0; f < sizeof fmt / sizeof fmt[0]; f++) {
        gs_machine m;
        gs_hw_state st;
        gs_frame a, b;
        long wa = 0, wb = 0, frags = 0;
        int k, covered = 0;
        gs_machine_default(&m);
        m.z_bits = fmt[f][0];
        m.z_frac_bits = fmt[f][1];
        m.colour_bits = fmt[f][2];
        m.colour_frac_bits = fmt[f][3];
        m.subpixel_bits = fmt[f][4];
        state_init(&st, 160, 120, (int)f & 1);
        if (gs_frame_alloc(&a, st.width, st.height, &m) != GS_OK ||
            gs_frame_alloc(&b, st.width, st.height, &m) != GS_OK) {
            gt_check(0, "frame alloc");
            return;
        }
        for (k = 0; k < 3000; k++) {
            gs_hw_cvert v[3];
            int i;
            double cx = urange(-20, 180), cy = urange(-20, 140), size = k % 10 == 0 ? 150 : 25;
            for (i = 0; i < 3; i++)
                v[i] = cvert(cx + urange(-size, size), cy + urange(-size, size), urange(-0.1, 1.1),
                             urand(), urand(), urand());
            if (k % 17 == 0) { /* a sliver with a steep depth ramp across it */
                v[1].win[0] = v[0].win[0] + 0.01f;
                v[1].win[1] = v[0].win[1] + 90.0f;
                v[2].win[0] = v[0].win[0] + 0.02f;
                v[2].win[1] = v[0].win[1] + 40.0f;
                v[0].win[2] = 0.0f;
                v[1].win[2] = 1.0f;
            }
            render(&m, &st, v, &a, &b, NULL, &wa, &wb);
        }
        for (k = 0; k < st.width * st.height; k++)
            covered += gs_frame_covered(&a, (size_t)k);
        frags = wa;
        gt_check(frames_equal(&a, &b) && wa == wb,
                 "z %d.%d colour %d.%d subpixel %d: raster_span and frag+zwrite give identical buffers "
                 "over 3000 triangles (%ld vs %ld writes, %d pixels covered)",
                 m.z_bits, m.z_frac_bits, m.colour_bits, m.colour_frac_bits, m.subpixel_bits, frags, wb,
                 covered);
        gs_frame_release(&a);
        gs_frame_release(&b);
    }
}

static void test_ztest(void)
{
    gs_machine m;
    gs_hw_state st;
    gs_frame fb[3];
    gs_hw_cvert near_t[3], far_t[3];
    long wa = 0, wb = 0;
    int order, ok = 1, i;
    uint32_t znear = 0;
    gs_machine_default(&m);
    state_init(&st, 64, 64, 0);
    near_t[0] = cvert(5, 5, 0.25, 1, 0, 0);
    near_t[1] = cvert(50, 10, 0.25, 1, 0, 0);
    near_t[2] = cvert(20, 55, 0.25, 1, 0, 0);
    far_t[0] = cvert(10, 8, 0.75, 0, 0, 1);
    far_t[1] = cvert(60, 30, 0.75, 0, 0, 1);
    far_t[2] = cvert(8, 60, 0.75, 0, 0, 1);
    for (order = 0; order < 3; order++) {
        gs_frame_alloc(&fb[order], 64, 64, &m);
        if (order == 0) {
            render(&m, &st, near_t, &fb[0], NULL, NULL, &wa, &wb);
            render(&m, &st, far_t, &fb[0], NULL, NULL, &wa, &wb);
        } else if (order == 1) {
            render(&m, &st, far_t, &fb[1], NULL, NULL, &wa, &wb);
            render(&m, &st, near_t, &fb[1], NULL, NULL, &wa, &wb);
        } else {
            render(&m, &st, near_t, &fb[2], NULL, NULL, &wa, &wb);
            render(&m, &st, far_t, &fb[2], NULL, NULL, &wa, &wb);
            render(&m, &st, near_t, &fb[2], NULL, NULL, &wa, &wb); /* equal depth: LESS keeps */
        }
    }
    {
        gs_hw_wvert w;
        gs_hw_snap(&m, &near_t[0], &w);
        znear = (uint32_t)((w.z + (1 << (m.z_frac_bits - 1))) >> m.z_frac_bits);
    }
    /* pixel (20,20) is inside both */
    i = 20 * 64 + 20;
    ok = frames_equal(&fb[0], &fb[1]) && frames_equal(&fb[0], &fb[2]) && fb[0].z[i] == znear &&
         fb[0].rgb[3 * i] == 255 && fb[0].rgb[3 * i + 2] == 0;
    gt_check(ok, "z test LESS: near-then-far, far-then-near and a repeated equal-depth triangle give the "
                 "same buffers; overlap pixel (20,20) holds z %u (near code %u) colour (%u,%u,%u)",
             fb[0].z[i], znear, fb[0].rgb[3 * i], fb[0].rgb[3 * i + 1], fb[0].rgb[3 * i + 2]);
    {
        uint16_t rgb[3] = {1, 2, 3};
        uint32_t zc = fb[2].z[i];
        int w1 = gs_hw_zwrite(&fb[2], 20, 20, zc, rgb), w2 = gs_hw_zwrite(&fb[2], 20, 20, zc - 1, rgb);
        int w3 = gs_hw_zwrite(&fb[2], -1, 20, 0, rgb) + gs_hw_zwrite(&fb[2], 64, 0, 0, rgb);
        gt_check(w1 == 0 && w2 == 1 && w3 == 0 && fb[2].z[i] == zc - 1 && fb[2].rgb[3 * i + 2] == 3,
                 "gs_hw_zwrite: equal depth rejected (%d), nearer written (%d), outside ignored (%d)",
                 w1, w2, w3);
    }
    for (order = 0; order < 3; order++)
        gs_frame_release(&fb[order]);
}

static void test_two_sided(void)
{
    static const int cbits[] = {4, 8, 12};
    size_t ci;
    for (ci = 0; ci < 3; ci++) {
        gs_machine m;
        gs_hw_state st;
        gs_frame front, back, plain;
        gs_hw_cvert v[3];
        gs_hw_wvert w[3], wc[3], wr[3];
        gs_hw_tri t;
        long wa = 0, wb = 0;
        int i, k, ok_back, maxerr_ok = 1, npix = 0, back_flag, back_plain_ok = 1;
        int64_t cfull;
        double worst = 0;
        gs_machine_default(&m);
        m.colour_bits = cbits[ci];
        cfull = (((int64_t)1 << m.colour_bits) - 1) << m.colour_frac_bits;
        state_init(&st, 48, 48, 1);
        v[0] = cvert(3.3, 4.1, 0.2, 0.9, 0.15, 0.5);
        v[1] = cvert(44.7, 9.2, 0.5, 0.3, 0.6, 0.75);
        v[2] = cvert(12.5, 45.9, 0.8, 0.55, 0.95, 0.05);
        for (i = 0; i < 3; i++)
            gs_hw_snap(&m, &v[i], &w[i]);
        /* reference: the front-facing triangle with complemented colours */
        for (i = 0; i < 3; i++) {
            wc[i] = w[i];
            for (k = 0; k < 3; k++)
                wc[i].c[k] = (int32_t)(cfull - w[i].c[k]);
        }
        /* the same triangle wound clockwise (back-facing) */
        wr[0] = w[0];
        wr[1] = w[2];
        wr[2] = w[1];
        gs_frame_alloc(&front, 48, 48, &m);
        gs_frame_alloc(&back, 48, 48, &m);
        gs_frame_alloc(&plain, 48, 48, &m);
        gs_hw_setup(&m, &st, wc, &t);
        raster_tri(&m, &t, &front, NULL, NULL, 48, &wa, &wb);
        gs_hw_setup(&m, &st, wr, &t);
        back_flag = t.back;
        raster_tri(&m, &t, &back, NULL, NULL, 48, &wa, &wb);
        ok_back = frames_equal(&front, &back);
        gs_hw_setup(&m, &st, w, &t);
        raster_tri(&m, &t, &plain, NULL, NULL, 48, &wa, &wb);
        for (i = 0; i < 48 * 48; i++) {
            double a[3], b[3], d = 0;
            if (!gs_frame_covered(&plain, (size_t)i))
                continue;
            npix++;
            for (k = 0; k < 3; k++) {
                a[k] = 2.0 * plain.rgb[3 * i + k] / (double)((1 << m.colour_bits) - 1) - 1.0;
                b[k] = 2.0 * back.rgb[3 * i + k] / (double)((1 << m.colour_bits) - 1) - 1.0;
                d = fmax(d, fabs(a[k] + b[k]));
            }
            worst = fmax(worst, d);
            /* each side rounds once: the complement agrees within one code (2/(2^bits-1)) */
            if (d > 2.0 / ((1 << m.colour_bits) - 1) + 1e-12)
                maxerr_ok = 0;
        }
        gt_check(ok_back && back_flag == 1 && maxerr_ok && npix > 500,
                 "two-sided, colour_bits %d: clockwise triangle == front triangle with cmax - c colours "
                 "(%s, back flag %d); signed normal components negated within 1 code (max |n+n'| %.4g, "
                 "%d pixels)",
                 m.colour_bits, ok_back ? "identical" : "DIFFERENT", back_flag, worst, npix);
        /* two_sided off: the back face keeps its colours */
        st.two_sided = 0;
        gs_frame_clear(&back);
        gs_hw_setup(&m, &st, wr, &t);
        raster_tri(&m, &t, &back, NULL, NULL, 48, &wa, &wb);
        back_plain_ok = frames_equal(&back, &plain);
        gt_check(back_plain_ok, "one-sided, colour_bits %d: the clockwise triangle keeps its colours "
                                "(same buffer as counter-clockwise)", m.colour_bits);
        gs_frame_release(&front);
        gs_frame_release(&back);
        gs_frame_release(&plain);
    }
}

/* --- clipping against an exact reference -------------------------------------------------- */

typedef struct dtri {
    double x[3], y[3], z[3];
} dtri;

/* Barycentric depth at (px,py) and the smallest distance (pixels) to an edge line, signed:
 * positive inside.  Returns 0 for a degenerate triangle. */
static int dtri_eval(const dtri *t, double px, double py, double *z, double *dmin)
{
    double area = (t->x[1] - t->x[0]) * (t->y[2] - t->y[0]) - (t->x[2] - t->x[0]) * (t->y[1] - t->y[0]);
    double l[3];
    int k;
    if (area == 0)
        return 0;
    *dmin = INFINITY;
    for (k = 0; k < 3; k++) {
        int a = (k + 1) % 3, b = (k + 2) % 3;
        double ex = t->x[b] - t->x[a], ey = t->y[b] - t->y[a];
        double c = ex * (py - t->y[a]) - ey * (px - t->x[a]); /* cross: twice the sub-area */
        l[k] = c / area;
        *dmin = fmin(*dmin, c / (area > 0 ? 1 : -1) / sqrt(ex * ex + ey * ey));
    }
    *z = l[0] * t->z[0] + l[1] * t->z[1] + l[2] * t->z[2];
    return 1;
}

static void test_clip_case(const char *what, const double x[3], const double y[3], const double z[3])
{
    gs_machine m;
    gs_hw_state st;
    gs_frame fb;
    gs_hw_cvert v[3];
    dtri t;
    int *cnt, i, j, k, set;
    long wa = 0, wb = 0;
    int in_ok = 0, in_miss = 0, out_hit = 0, dbl = 0, ties = 0, zbad = 0;
    double zerr = 0, gz, gx, gy, zbound;
    const int W = 200, H = 150;
    gs_machine_default(&m);
    m.z_bits = 16;
    state_init(&st, W, H, 1);
    for (k = 0; k < 3; k++) {
        v[k] = cvert(x[k], y[k], z[k], 0.5, 0.5, 0.5);
        t.x[k] = v[k].win[0]; /* the float vertex, exactly */
        t.y[k] = v[k].win[1];
        t.z[k] = v[k].win[2];
    }
    /* depth gradient, window depth per pixel (for the distance to the z = 0 and z = 1 lines) */
    {
        double area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.x[2] - t.x[0]) * (t.y[1] - t.y[0]);
        gx = ((t.z[1] - t.z[0]) * (t.y[2] - t.y[0]) - (t.z[2] - t.z[0]) * (t.y[1] - t.y[0])) / area;
        gy = ((t.z[2] - t.z[0]) * (t.x[1] - t.x[0]) - (t.z[1] - t.z[0]) * (t.x[2] - t.x[0])) / area;
        gz = sqrt(gx * gx + gy * gy);
    }
    /* Depth bound, LSB: 1/2 (code rounding) + the plane iterator's (1/2 + (W + H)/4) 2^-14, and
     * the clip vertices: they keep their exact depth 0 or 1 but their x,y snap by up to 2^-(s+1)
     * pixels (plus float error in the intersection, far below 1e-4 pixel here), which moves
     * the plane by the depth gradient times that. */
    zbound = 0.5 + (0.5 + (W + H) / 4.0) / 16384.0 +
             65535.0 * (fabs(gx) + fabs(gy)) * (ldexp(1.0, -(m.subpixel_bits + 1)) + 1e-4);
    cnt = calloc((size_t)W * H, sizeof *cnt);
    gs_frame_alloc(&fb, W, H, &m);
    set = render(&m, &st, v, &fb, NULL, cnt, &wa, &wb);
    for (j = 0; j < H; j++)
        for (i = 0; i < W; i++) {
            double zc = 0, dmin = 0, px = i + 0.5, py = j + 0.5;
            int c = cnt[j * W + i], inside;
            if (c > 1)
                dbl++;
            dtri_eval(&t, px, py, &zc, &dmin);
            /* ties: within 0.01 pixel of an edge or of the z = 0 / z = 1 lines */
            if (fabs(dmin) < 0.01 || fabs(zc) / gz < 0.01 || fabs(zc - 1.0) / gz < 0.01) {
                ties++;
                continue;
            }
            inside = dmin > 0 && zc > 0 && zc < 1;
            if (inside && c == 1) {
                double e = fabs(gs_hw_decode_depth(&fb, fb.z[j * W + i]) - zc) * 65535.0;
                in_ok++;
                zerr = fmax(zerr, e);
                if (e > zbound)
                    zbad++;
            } else if (inside) {
                in_miss++;
            } else if (c) {
                out_hit++;
            }
        }
    gt_check(in_miss == 0 && out_hit == 0 && dbl == 0 && in_ok > 100 && zbad == 0,
             "clip %s (%d sub-triangles): %d pixels inside, %d missed, %d outside hit, %d double, %d "
             "near an edge skipped; depth within %.3f LSB of the plane (z16, bound %.3f)",
             what, set, in_ok, in_miss, out_hit, dbl, ties, zerr, zbound);
    free(cnt);
    gs_frame_release(&fb);
}

static void test_clipping(void)
{
    {
        /* crosses depth 0 (left) and depth 1 (right), the left and right viewport sides */
        double x[3] = {-60.25, 263.5, 90.125}, y[3] = {20.5, 60.75, 140.25}, z[3] = {-0.45, 1.35, 0.5};
        test_clip_case("depth 0 and 1, left and right sides", x, y, z);
    }
    {
        /* also the top and bottom, the other winding */
        double x[3] = {30.0625, 180.5, 120.25}, y[3] = {-70.5, 210.25, -30.75}, z[3] = {1.6, -0.7, 0.4};
        test_clip_case("depth 0 and 1, top and bottom, clockwise", x, y, z);
    }
    {
        /* a vertex far outside the guard band (x = -40000): the guard-band clip plane */
        double x[3] = {-40000.0, 190.5, 150.25}, y[3] = {75.5, 10.25, 140.75}, z[3] = {-3.0, 0.8, 0.6};
        test_clip_case("guard band at x = -40000, depth 0", x, y, z);
    }
    {
        /* both x guard planes and the y ones */
        double x[3] = {-50000.0, 60000.0, 100.5}, y[3] = {-30000.25, 20.5, 45000.75}, z[3] = {0.2, 0.3, 0.9};
        test_clip_case("all four guard planes", x, y, z);
    }
    {
        gs_hw_state st;
        gs_hw_cvert v[3], out[9];
        int n1, n2;
        state_init(&st, 100, 100, 0);
        v[0] = cvert(10, 10, -0.5, 0, 0, 0);
        v[1] = cvert(90, 10, -0.1, 0, 0, 0);
        v[2] = cvert(50, 90, -0.9, 0, 0, 0);
        n1 = gs_hw_clip_triangle(&st, v, out);
        v[1].win[0] = NAN;
        v[0].win[2] = 0.5f;
        n2 = gs_hw_clip_triangle(&st, v, out);
        gt_check(n1 == 0 && n2 == 0, "clip: a triangle wholly in front of depth 0 is rejected (%d), a "
                                     "NaN vertex drops the triangle (%d)", n1, n2);
    }
}

/* A sliver whose long edge A -> B runs 2 x (1025, 1024) pixels between two pixel centres and
 * passes through a third, M, half way; C = A + (1,1) sub-pixel units makes it 7e-4 sub-pixel
 * wide (area2 = 512), with depth 0.3 -> 0.6 along the edge and 1 at C.  The exact depth slope
 * (~2^65 per pixel at z 32.16) does not fit int64, so setup's plane coefficients wrap modulo 2^64;
 * where the edge is a left edge M is covered and must get the edge's depth at M, and raster_span
 * must agree with frag.  Mirrored in x and y: four variants, two with a left edge. */
static void test_sliver(void)
{
    gs_machine m;
    gs_hw_state st;
    int variant, covered = 0, ok = 1;
    double worst = 0, slope = 0;
    gs_machine_default(&m);
    m.z_bits = 32;
    m.z_frac_bits = 16;
    m.subpixel_bits = 8;
    state_init(&st, 64, 64, 0);
    for (variant = 0; variant < 4; variant++) {
        const int64_t one = 256;
        int sx = variant & 1 ? -1 : 1, sy = variant & 2 ? -1 : 1;
        int64_t mx = 20 * one + one / 2, my = 30 * one + one / 2; /* M: centre of pixel (20,30) */
        int64_t zmax = (((int64_t)1 << 32) - 1) << 16;
        int64_t za = (int64_t)(0.3 * (double)zmax) & ~(int64_t)1, zb = (int64_t)(0.6 * (double)zmax) & ~(int64_t)1;
        gs_hw_wvert w[3];
        gs_hw_tri t;
        gs_frame a, b;
        long wa = 0, wb = 0;
        int x0, x1;
        memset(w, 0, sizeof w);
        w[0].x = (int32_t)(mx - sx * 1025 * one);
        w[0].y = (int32_t)(my - sy * 1024 * one);
        w[0].z = za;
        w[1].x = (int32_t)(mx + sx * 1025 * one);
        w[1].y = (int32_t)(my + sy * 1024 * one);
        w[1].z = zb;
        w[2].x = w[0].x + sx;
        w[2].y = w[0].y + sy;
        w[2].z = zmax;
        if (!gs_hw_setup(&m, &st, w, &t)) {
            ok = 0;
            continue;
        }
        /* exact |dz/dx| per pixel = |dz1 dy2 - dz2 dy1| 2^s / |area2| */
        slope = fmax(slope, fabs(((double)(w[1].z - w[0].z) * (double)(w[2].y - w[0].y) -
                                  (double)(w[2].z - w[0].z) * (double)(w[1].y - w[0].y)) * 256.0 / 512.0));
        gs_frame_alloc(&a, 64, 64, &m);
        gs_frame_alloc(&b, 64, 64, &m);
        raster_tri(&m, &t, &a, &b, NULL, 64, &wa, &wb);
        ok &= frames_equal(&a, &b) && wa == wb;
        if (gs_hw_edge_span(&t, 30, &x0, &x1) && x0 <= 20 && 20 <= x1) {
            double code = (double)a.z[30 * 64 + 20], want = (double)((za + zb) / 2) / 65536.0;
            covered++;
            worst = fmax(worst, fabs(code - want));
            ok &= wa == 1 && fabs(code - want) <= 0.5 + (1.0 + 0.5 * 64) / 65536.0;
        } else {
            ok &= wa == 0;
        }
        gs_frame_release(&a);
        gs_frame_release(&b);
    }
    gt_check(ok && covered == 2,
             "sliver, exact depth slope %.3g per pixel (int64 max 9.2e18): plane kept modulo 2^64; the "
             "centre on its left edge covered in %d of 4 mirror variants (want 2), its depth within %.3f "
             "LSB of the edge's; raster_span == frag", slope, covered, worst);
}

/* gs_render_fast against the units chained by hand (gs_view_state, transform_light per corner,
 * clip, snap, setup, span, frag, zwrite) on a small smooth and a flat mesh (a bumpy sheet, part
 * of it off the viewport); stats; buffer reuse; a refused view size. */
static void test_render_fast(void)
{
    int flat;
    for (flat = 0; flat < 2; flat++) {
        gs_mesh mesh;
        gs_machine m;
        gs_view v;
        gs_hw_state st;
        gs_frame fb, ref;
        gs_render_stats stats;
        gs_err err;
        gs_status rc;
        const int n = 24;
        int i, j, ok = 1;
        long wa = 0, wb = 0, setups = 0;
        uint32_t *zptr;
        gs_mesh_init(&mesh);
        gs_machine_default(&m);
        if (gs_mesh_reserve(&mesh, (size_t)(n + 1) * (n + 1), 2 * (size_t)n * n, !flat) != GS_OK) {
            gt_check(0, "mesh reserve");
            return;
        }
        for (j = 0; j <= n; j++)
            for (i = 0; i <= n; i++) {
                double x = -1.2 + 2.6 * i / n, y = -1.0 + 2.0 * j / n, z = 0.3 * sin(3 * x) * cos(2 * y);
                gs_vec3 nn = gs_v3_unit(gs_v3(-0.9 * cos(3 * x) * cos(2 * y), 0.6 * sin(3 * x) * sin(2 * y), 1));
                uint32_t idx;
                gs_mesh_add_vertex(&mesh, gs_v3(x + 0.4 * z, y, z), nn, &idx);
            }
        for (j = 0; j < n; j++)
            for (i = 0; i < n; i++) {
                uint32_t a = (uint32_t)(j * (n + 1) + i), b = a + 1, c = a + (uint32_t)n + 2, d = a + (uint32_t)n + 1;
                gs_mesh_add_face(&mesh, a, b, c, 0);
                gs_mesh_add_face(&mesh, a, c, d, 0);
            }
        memset(&v, 0, sizeof v);
        v.theta_rad = 0.3;
        v.phi_rad = 0.2;
        v.ez = gs_radar_dir(v.theta_rad, v.phi_rad);
        v.ex = gs_phi_hat(v.theta_rad, v.phi_rad);
        v.ey = gs_v3_scale(gs_theta_hat(v.theta_rad, v.phi_rad), -1.0);
        v.pixel_m = 0.02;
        v.width = 110; /* the sheet overhangs the right side */
        v.height = 96;
        v.x0_m = -1.1;
        v.y0_m = -0.96;
        v.hmin_m = -1.5;
        v.hmax_m = 1.5;
        memset(&fb, 0, sizeof fb);
        rc = gs_render_fast(&m, &mesh, &v, &fb, &stats, &err);
        if (rc != GS_OK) {
            gt_check(0, "gs_render_fast: %s", err.msg);
            gs_mesh_release(&mesh);
            return;
        }
        /* reference by hand */
        gs_view_state(&v, &st);
        gs_frame_alloc(&ref, v.width, v.height, &m);
        for (i = 0; i < (int)mesh.nfaces; i++) {
            gs_hw_cvert cv[3];
            int k;
            for (k = 0; k < 3; k++) {
                gs_vec3 p = mesh.pos[mesh.tri[i][k]];
                gs_vec3 nn = flat ? gs_mesh_face_normal(&mesh, (size_t)i) : mesh.nrm[mesh.tri[i][k]];
                float pf[3] = {(float)p.x, (float)p.y, (float)p.z}, nf[3] = {(float)nn.x, (float)nn.y, (float)nn.z};
                gs_hw_transform_light(&st, pf, nf, &cv[k]);
            }
            setups += render(&m, &st, cv, NULL, &ref, NULL, &wa, &wb);
        }
        ok = frames_equal(&fb, &ref) && stats.tris_in == mesh.nfaces && (long)stats.tris_setup == setups &&
             (long)stats.writes == wb && stats.fragments >= stats.writes;
        {
            long covered = 0;
            for (i = 0; i < v.width * v.height; i++)
                covered += gs_frame_covered(&fb, (size_t)i);
            gt_check(ok && covered > 2000,
                     "gs_render_fast, %s mesh of %zu faces: identical to the units chained by hand (%s); stats "
                     "in %llu setup %llu (by hand %ld) fragments %llu writes %llu (by hand %ld); %ld pixels covered",
                     flat ? "flat" : "smooth", mesh.nfaces, frames_equal(&fb, &ref) ? "yes" : "NO",
                     (unsigned long long)stats.tris_in, (unsigned long long)stats.tris_setup, setups,
                     (unsigned long long)stats.fragments, (unsigned long long)stats.writes, wb, covered);
        }
        /* a second frame of the same size reuses the arrays and gives the same image */
        zptr = fb.z;
        rc = gs_render_fast(&m, &mesh, &v, &fb, NULL, &err);
        ok = rc == GS_OK && fb.z == zptr && frames_equal(&fb, &ref);
        v.width = 50;
        rc = gs_render_fast(&m, &mesh, &v, &fb, NULL, &err);
        ok = ok && rc == GS_OK && fb.width == 50 && fb.height == 96;
        v.width = 9000;
        rc = gs_render_fast(&m, &mesh, &v, &fb, NULL, &err);
        gt_check(ok && rc == GS_ERR_RANGE,
                 "gs_render_fast: same size reuses the buffer, a new size reallocates, 9000 px is refused (%s)",
                 err.msg);
        gs_frame_release(&fb);
        gs_frame_release(&ref);
        gs_mesh_release(&mesh);
    }
}

int main(void)
{
    test_fast_equals_frag();
    test_ztest();
    test_two_sided();
    test_sliver();
    test_clipping();
    test_render_fast();
    return gt_finish("test_raster");
}
