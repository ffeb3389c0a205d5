/*
 * Quantisation: depth and normal codes through the real stages (transform/lighting, snap, setup,
 * span, frag) against exact values computed here in double precision.
 *
 * Depth.  A plane with a known slope (vertices on the sub-pixel grid, so the snap of x,y is
 * exact) over wide viewports: at every covered pixel the depth code is within
 *     1/2 + (1 + (|i - ic| + |j - jc|)/2) 2^-z_frac_bits  LSB
 * of the exact plane through the three (float) vertex depths at the pixel centre, where the last
 * term is setup's stated interpolation bound (hw/func/setup.c: vertex snap 1/2 unit, anchor
 * rounding 1/2 unit, slope rounding 1/2 unit per pixel from the box centre (ic, jc)); over a box
 * of bw x bh pixels |i - ic| + |j - jc| <= ceil(bw/2) + ceil(bh/2).
 *
 * Normals.  A triangle with the same normal at its corners gives the constant colour
 * round(round((0.5 + 0.5 n)(2^b - 1) 2^f) 2^-f), within (1 + 2^-f)/2 code of exact, so each
 * decoded component 2c/(2^b - 1) - 1 is within (1 + 2^-f)/(2^b - 1) (+ float error, < 1e-6 here)
 * of n, and the angle error of the renormalised vector is at most asin(sqrt(3) times that).
 */
#include "testutil.h"

#include "grecosim/hw.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static uint64_t rng_state = 0xD1B54A32D192ED03ull;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) * (1.0 / 9007199254740992.0);
}

static void state_identity(gs_hw_state *st, int w, int h)
{
    int r;
    memset(st, 0, sizeof *st);
    st->width = w;
    st->height = h;
    for (r = 0; r < 3; r++) {
        st->xform[r][r] = 1.0f;
        st->nxform[r][r] = 1.0f;
        st->vp_scale[r] = 1.0f;
    }
}

/* One triangle of a depth plane; returns the worst error over the bound (<= 1 passes). */
static double depth_plane(const gs_machine *m, int W, int H, const double vx[3], const double vy[3],
                          double z00, double zx, double zy, double *worst_lsb, long *npix,
                          double *bound_max)
{
    gs_hw_state st;
    gs_hw_cvert cv[3];
    gs_hw_wvert wv[3];
    gs_hw_tri t;
    double x[3], y[3], z[3], area, gx, gy, zmax = ldexp(1.0, m->z_bits) - 1.0, ratio = 0;
    int k, yy, x0, x1, xx;
    state_identity(&st, W, H);
    for (k = 0; k < 3; k++) {
        float p[3], n[3] = {0, 0, 1};
        p[0] = (float)vx[k];
        p[1] = (float)vy[k];
        p[2] = (float)(z00 + zx * vx[k] + zy * vy[k]);
        gs_hw_transform_light(&st, p, n, &cv[k]);
        gs_hw_snap(m, &cv[k], &wv[k]);
        x[k] = cv[k].win[0];
        y[k] = cv[k].win[1];
        z[k] = cv[k].win[2]; /* the plane the hardware was given: through the float depths */
    }
    area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    gx = ((z[1] - z[0]) * (y[2] - y[0]) - (z[2] - z[0]) * (y[1] - y[0])) / area;
    gy = ((z[2] - z[0]) * (x[1] - x[0]) - (z[1] - z[0]) * (x[2] - x[0])) / area;
    if (!gs_hw_setup(m, &st, wv, &t))
        return 1e9;
    {
        int ic = (t.xmin + t.xmax) / 2, jc = (t.ymin + t.ymax) / 2;
        for (yy = t.ymin; yy <= t.ymax; yy++) {
            if (!gs_hw_edge_span(&t, yy, &x0, &x1))
                continue;
            for (xx = x0; xx <= x1; xx++) {
                uint32_t code;
                uint16_t rgb[3];
                double exact = (z[0] + gx * (xx + 0.5 - x[0]) + gy * (yy + 0.5 - y[0])) * zmax;
                double err, bound;
                gs_hw_frag(m, &t, xx, yy, &code, rgb);
                err = fabs((double)code - exact);
                /* + 1e-6 LSB: the double-precision reference's own rounding at 32 bits */
                bound = 0.5 + (1.0 + 0.5 * (abs(xx - ic) + abs(yy - jc))) * ldexp(1.0, -m->z_frac_bits) + 1e-6;
                if (err > *worst_lsb)
                    *worst_lsb = err;
                if (bound > *bound_max)
                    *bound_max = bound;
                if (err / bound > ratio)
                    ratio = err / bound;
                (*npix)++;
            }
        }
    }
    return ratio;
}

static void test_depth(void)
{
    static const int cfg[][4] = {
        /* z_bits, z_frac_bits, viewport w, h */
        {16, 14, 8192, 6}, {24, 14, 8192, 6}, {32, 14, 8192, 6}, {32, 16, 8192, 6},
        {24, 8, 8192, 6},  {16, 14, 6, 8192}, {24, 14, 512, 512}, {32, 14, 512, 512},
    };
    size_t c;
    for (c = 0; c < sizeof cfg / sizeof cfg[0]; c++) {
        gs_machine m;
        int W = cfg[c][2], H = cfg[c][3];
        double worst = 0, ratio = 0, bmax = 0, r;
        long npix = 0;
        /* depth 0.04 .. 0.95 across the viewport, steeper in x than in y */
        double zx = 0.61 / W, zy = 0.29 / H, z00 = 0.04;
        /* two triangles covering the viewport, corners on the 1/256-pixel grid */
        double ax[3] = {-0.25, W + 0.25, W + 0.25}, ay[3] = {-0.25, -0.25, H + 0.25};
        double bx[3] = {-0.25, W + 0.25, -0.25}, by[3] = {-0.25, H + 0.25, H + 0.25};
        gs_machine_default(&m);
        m.z_bits = cfg[c][0];
        m.z_frac_bits = cfg[c][1];
        r = depth_plane(&m, W, H, ax, ay, z00, zx, zy, &worst, &npix, &bmax);
        ratio = fmax(ratio, r);
        r = depth_plane(&m, W, H, bx, by, z00, zx, zy, &worst, &npix, &bmax);
        ratio = fmax(ratio, r);
        gt_check(ratio <= 1.0 && npix == (long)W * H,
                 "depth z%d.%d, %dx%d plane, slope %.4g LSB/pixel in x: %ld pixels, worst error %.4f LSB "
                 "(bound up to %.4f LSB; worst error/bound %.3f)",
                 m.z_bits, m.z_frac_bits, W, H, zx * (ldexp(1.0, m.z_bits) - 1), npix, worst, bmax,
                 ratio);
    }
    {
        gs_frame fb;
        gs_machine m;
        int ok = 1;
        static const int zb[] = {16, 24, 32};
        int i;
        for (i = 0; i < 3; i++) {
            gs_machine_default(&m);
            m.z_bits = zb[i];
            gs_frame_alloc(&fb, 1, 1, &m);
            ok &= gs_hw_decode_depth(&fb, 0) == 0.0 && gs_hw_decode_depth(&fb, gs_frame_zclear(&fb)) == 1.0 &&
                  gs_frame_zclear(&fb) == (uint32_t)((1ull << zb[i]) - 1) && fb.z[0] == gs_frame_zclear(&fb) &&
                  fabs(gs_hw_decode_depth(&fb, 1) * (ldexp(1.0, zb[i]) - 1) - 1.0) < 1e-9;
            gs_frame_release(&fb);
        }
        gt_check(ok, "depth decode: code 0 -> 0, 2^b - 1 -> 1 (the clear code), one LSB = 1/(2^b - 1), "
                     "b = 16, 24, 32");
    }
}

static void test_normals(void)
{
    static const int cb[] = {8, 10, 12};
    size_t c;
    for (c = 0; c < 3; c++) {
        gs_machine m;
        gs_hw_state st;
        gs_frame fb;
        double M, chan_bound, ang_bound, worst_chan = 0, worst_ang = 0;
        int trial, bad = 0, miss = 0;
        gs_machine_default(&m);
        m.colour_bits = cb[c];
        M = ldexp(1.0, m.colour_bits) - 1.0;
        chan_bound = (1.0 + ldexp(1.0, -m.colour_frac_bits)) / M + 1e-6;
        ang_bound = asin(sqrt(3.0) * chan_bound);
        state_identity(&st, 4, 4);
        gs_frame_alloc(&fb, 4, 4, &m);
        for (trial = 0; trial < 20000; trial++) {
            double n[3], len, d[3], dot;
            float nf[3];
            gs_hw_cvert cv[3];
            gs_hw_wvert wv[3];
            gs_hw_tri t;
            static const float px[3][3] = {{0.25f, 0.25f, 0.5f}, {3.75f, 0.5f, 0.5f}, {0.5f, 3.5f, 0.5f}};
            int k, x0, x1;
            uint32_t z;
            uint16_t rgb[3];
            do {
                for (k = 0; k < 3; k++)
                    n[k] = 2.0 * urand() - 1.0;
                len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
            } while (len < 0.1 || len > 1.0);
            for (k = 0; k < 3; k++) {
                n[k] /= len;
                if (trial < 6) /* the axes, both signs: codes 0 and 2^b - 1 */
                    n[k] = (k == trial / 2) ? (trial % 2 ? -1.0 : 1.0) : 0.0;
                nf[k] = (float)n[k];
            }
            for (k = 0; k < 3; k++) {
                gs_hw_transform_light(&st, px[k], nf, &cv[k]);
                gs_hw_snap(&m, &cv[k], &wv[k]);
            }
            if (!gs_hw_setup(&m, &st, wv, &t) || !gs_hw_edge_span(&t, 1, &x0, &x1) || x0 > 1 || x1 < 1) {
                miss++;
                continue;
            }
            gs_hw_frag(&m, &t, 1, 1, &z, rgb);
            gs_frame_clear(&fb);
            gs_hw_zwrite(&fb, 1, 1, z, rgb);
            for (k = 0; k < 3; k++)
                worst_chan = fmax(worst_chan, fabs(2.0 * rgb[k] / M - 1.0 - n[k]));
            gs_hw_decode_normal(&fb, 1 * 4 + 1, d);
            dot = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
            {
                double cx = d[1] * n[2] - d[2] * n[1], cy = d[2] * n[0] - d[0] * n[2], cz = d[0] * n[1] - d[1] * n[0];
                double ang = atan2(sqrt(cx * cx + cy * cy + cz * cz), dot);
                worst_ang = fmax(worst_ang, ang);
                if (ang > ang_bound)
                    bad++;
            }
            if (trial < 6) {
                int want = (int)M, axis = trial / 2;
                if (rgb[axis] != (trial % 2 ? 0 : want))
                    bad++;
            }
        }
        gt_check(bad == 0 && miss == 0 && worst_chan <= chan_bound,
                 "normal encode/decode, colour %d.%d, 20000 random unit normals: worst component error "
                 "%.3g (bound (1 + 2^-%d)/%g = %.3g), worst angle %.4f deg (bound %.4f deg)",
                 m.colour_bits, m.colour_frac_bits, worst_chan, m.colour_frac_bits, M, chan_bound,
                 worst_ang * 180 / 3.14159265358979, ang_bound * 180 / 3.14159265358979);
        gs_frame_release(&fb);
    }
    {
        /* decode by hand: (M, 0, (M-1)/2) at 8 bits -> (1, -1, -1/255) / |.| */
        gs_frame fb;
        gs_machine m;
        double d[3], e[3] = {1.0, -1.0, -1.0 / 255.0}, len;
        int k, ok = 1;
        gs_machine_default(&m);
        gs_frame_alloc(&fb, 1, 1, &m);
        fb.rgb[0] = 255;
        fb.rgb[1] = 0;
        fb.rgb[2] = 127;
        gs_hw_decode_normal(&fb, 0, d);
        len = sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
        for (k = 0; k < 3; k++)
            ok &= fabs(d[k] - e[k] / len) < 1e-15;
        gt_check(ok, "decode by hand: codes (255, 0, 127) -> (%.6f, %.6f, %.6f), want (1, -1, -1/255) "
                     "normalised", d[0], d[1], d[2]);
        gs_frame_release(&fb);
    }
}

int main(void)
{
    test_depth();
    test_normals();
    return gt_finish("test_quant");
}
