/*
 * Viewport snap and polygon setup, functional model.  From the snap on, everything is integer
 * and exact: the same inputs give the same bits on every host.
 *
 * Coordinates.  Snapped x,y are in sub-pixel units (pixels * 2^s, s = subpixel_bits).  Pixel
 * (i,j) is sampled at its centre (i + 1/2, j + 1/2), which is not a sub-pixel grid point when
 * s = 0, so samples are handled at doubled resolution: the sample of pixel i is at
 * Xs = 2^(s+1) i + 2^s half-sub-pixel units.
 *
 * Edge functions.  For the directed edge P -> Q (sub-pixel units) the edge function is
 * E(X,Y) = (Py - Qy) X + (Qx - Px) Y + (Px Qy - Qx Py).  gs_hw_tri stores it indexed by pixel:
 *     ea i + eb j + ec = 2 E(Xs/2, Ys/2)      (twice E at the sample of pixel (i,j)),
 *     ea = 2^(s+1) (Py - Qy), eb = 2^(s+1) (Qx - Px), ec = 2^s (Py - Qy + Qx - Px) + 2 (Px Qy - Qx Py),
 * an integer for every s, and the edge processor needs no machine (gs_hw_edge_span takes none, and
 * gs_hw_tri has no sub-pixel field).  NOTE: hw.h's comment reads "X,Y in sub-pixel units"; the
 * pixel-indexed form is the one the span processor steps in, and has the same signs and fill
 * rule (2E > 0 <=> 2E - 1 >= 0 for integer 2E, so ebias = -1 still marks strict edges).
 *
 * Fill rule (Direct3D's top-left rule, restated for y-up window coordinates).  Setup orders the
 * vertices counter-clockwise (positive area with y up; the interior is to the left of each
 * directed edge P -> Q), so E is positive inside.  A sample exactly on an edge (E = 0) belongs to
 * the triangle only if the edge is a top or a left edge:
 *   top edge:  horizontal with the third vertex below it (smaller y).  Walking a CCW triangle,
 *              such an edge runs towards -x: Py == Qy and Qx < Px, i.e. ea == 0 && eb < 0;
 *   left edge: the interior lies to its right (+x).  Walking CCW with the interior on the left,
 *              that is an edge running down (towards -y): Qy < Py, i.e. ea > 0.
 * This is D3D's rule on the image shown with row 0 at the bottom (D3D's y-down screen is our
 * window mirrored in y, which maps our top edges onto its top edges and keeps left as left); a
 * shared edge gives each sample on it to exactly one of the two triangles, because the two
 * triangles walk it in opposite directions, so exactly one of them sees ea > 0 (or, for a
 * horizontal edge, eb < 0).
 *
 * Plane equations and their error.  For an attribute with exact (rational) plane P(i,j) at the
 * sample of pixel (i,j), setup stores integers with
 *     dvdx = round(dP/di), dvdy = round(dP/dj), v(ic,jc) = round(P(ic,jc)),
 *     v0 = v(ic,jc) - dvdx ic - dvdy jc,
 * where (ic,jc) is the centre pixel of the triangle's (viewport-clamped) bounding box, and rounds
 * to nearest, ties towards +infinity, from exact numerators (64-bit where the triangle's ranges
 * allow, else 128-bit: gs_hw_plane_eq).  Then v(i,j) = v0 + dvdx i +
 * dvdy j is the same integer whether it is evaluated directly or iterated (adding dvdx per pixel
 * as the span DDA does).  Error budget, in units of 2^-frac LSB (frac = z_frac_bits or
 * colour_frac_bits):
 *     vertex snap                        <= 1/2      (at the vertices, hence anywhere inside)
 *     anchor value rounding              <= 1/2
 *     slope rounding                     <= (|i - ic| + |j - jc|) / 2
 * so the iterated value is within 1 + (|i - ic| + |j - jc|)/2 units of the exact plane through the
 * float vertices, and the code (gs_hw_frag rounds once more) within 1/2 LSB more.  Over an
 * 8192-pixel span (|i - ic| <= 4096) the interpolation part is at most 2049 units:
 * 2^(11 - frac) + 2^-frac LSB, i.e. 1/8 LSB (+2^-14) with z_frac_bits = 14, 1/32 LSB with 16;
 * for a full 8192 x 8192 triangle twice that (1/4 LSB at 14 bits).  test_quant checks this bound.
 *
 * Range.  The plane coefficients are kept modulo 2^64 (as a fixed-width hardware adder would):
 * on a sliver triangle the exact slopes can exceed int64 (|slope| <= 2^80), but at a covered
 * sample the exact value lies between the vertex values and the rounding error above is small,
 * so the wrapped sum v0 + dvdx i + dvdy j is exact there.  Only covered samples are evaluated.
 */
#include "grecosim/hw.h"

#include "fixed.h"

#include <math.h>
#include <string.h>

_Static_assert(sizeof(float) == 4, "snap_unit reads IEEE-754 binary32 floats");


__extension__ typedef __int128 i128;
__extension__ typedef unsigned __int128 u128;

static i128 floor_div128(i128 a, i128 b)
{
    i128 q = a / b;
    if (a % b != 0 && a < 0)
        q--;
    return q;
}

/* Round n / d to nearest, ties towards +infinity; d > 0.  The same integer either way: 64-bit
 * division when 2n + d and 2d fit (the common case), 128-bit otherwise. */
static i128 round_div128(i128 n, i128 d)
{
    const i128 lim = (i128)1 << 61;
    if (n > -lim && n < lim && d < lim)
        return floor_div64((int64_t)(2 * n + d), (int64_t)(2 * d));
    return floor_div128(2 * n + d, 2 * d);
}

/* round(v * scale * 2^frac) exactly, ties up, for v in [0,1] (float), scale < 2^32, frac <= 16. */
static uint64_t snap_unit(float v, uint64_t scale, int frac)
{
    uint32_t bits;
    uint64_t mant, prod;
    int shift;
    if (!(v > 0.0f))
        return 0;                             /* also NaN */
    if (v > 1.0f)
        v = 1.0f;
    memcpy(&bits, &v, sizeof bits);           /* IEEE-754 binary32: v = mant 2^(exp - 150) */
    mant = bits & 0x7fffffu;
    if (bits >> 23)
        mant |= 0x800000u;                    /* normal: implicit leading one */
    shift = ((bits >> 23) ? (int)(bits >> 23) - 150 : -149) + frac; /* v scale 2^frac = prod 2^shift */
    prod = mant * scale;                      /* < 2^24 2^32 = 2^56, exact */
    if (shift >= 0)
        return prod << shift;                 /* unreachable for v <= 1, frac <= 16; exact */
    shift = -shift;
    if (shift >= 58)
        return 0;                             /* prod < 2^56 < half an LSB */
    return (prod + ((uint64_t)1 << (shift - 1))) >> shift;
}

/* Nearest sub-pixel of window coordinate w (pixels), clamped to the guard band. */
static int32_t snap_xy(float w, int s)
{
    double lim = (double)GS_HW_GUARD_PX * (double)(1 << s);
    double d = (double)w * (double)(1 << s); /* exact */
    if (!(d >= -lim))
        d = -lim;
    if (!(d <= lim))
        d = lim;
    return (int32_t)floor(d + 0.5);           /* exact in double: |d| <= 2^22 */
}

/*
 * PURPOSE  Snap a window vertex to the rasteriser's fixed-point formats.
 * INPUT    m: formats; in: window x,y (pixels), z (window depth), colour channels in [0,1].
 * OUTPUT   out: x,y = round(w 2^s); z = round(z (2^z_bits - 1) 2^z_frac_bits); colours
 *          round(c (2^colour_bits - 1) 2^colour_frac_bits); each clamped into its range (x,y to
 *          the guard band, z and c to [0, max code]).  Round to nearest, ties up.
 * METHOD   x,y: scaling by 2^s is exact in double.  z, c: the float's 24-bit significand times
 *          the (up to 32-bit) code maximum is an exact 56-bit integer, shifted with rounding
 *          (a double could not hold z (2^32 - 1) 2^16 exactly).
 */
void gs_hw_snap(const gs_machine *m, const gs_hw_cvert *in, gs_hw_wvert *out)
{
    gs_hw_snap_pos(m, in, out);
    gs_hw_snap_colour(m, in->col, out->c);
}

/* gs_hw_snap's x, y and z alone. */
void gs_hw_snap_pos(const gs_machine *m, const gs_hw_cvert *in, gs_hw_wvert *out)
{
    uint64_t zmax = ((uint64_t)1 << m->z_bits) - 1;
    out->x = snap_xy(in->win[0], m->subpixel_bits);
    out->y = snap_xy(in->win[1], m->subpixel_bits);
    out->z = (int64_t)snap_unit(in->win[2], zmax, m->z_frac_bits);
}

/* gs_hw_snap's colour codes of col alone. */
void gs_hw_snap_colour(const gs_machine *m, const float col[3], int32_t c[3])
{
    uint64_t cmax = ((uint64_t)1 << m->colour_bits) - 1;
    int k;
    for (k = 0; k < 3; k++)
        c[k] = (int32_t)snap_unit(col[k], cmax, m->colour_frac_bits);
}

int gs_hw_index_bits(const gs_machine *m)
{
    int n = 3 * m->colour_bits;
    return m->colourindex.index_bits < n ? m->colourindex.index_bits : n;
}

/*
 * PURPOSE  Snap a window vertex in colour-index mode.
 * INPUT    m: formats; in: window x, y, z as for gs_hw_snap; in->col[0] the index (an integer
 *          in float; clipped vertices interpolate between equal indices, a + t (a - a) = a
 *          exactly, so a clipped polygon keeps its index).
 * OUTPUT   out: x, y, z as gs_hw_snap; c[k] the k-th colour_bits-bit digit of the index,
 *          low digit in R, times 2^colour_frac_bits.
 */
void gs_hw_snap_index(const gs_machine *m, const gs_hw_cvert *in, gs_hw_wvert *out)
{
    gs_hw_snap_pos(m, in, out);
    gs_hw_index_codes(m, in->col[0], out->c);
}

/* gs_hw_snap_index's colour codes of index f alone. */
void gs_hw_index_codes(const gs_machine *m, float f, int32_t c[3])
{
    const int b = m->colour_bits, nb = gs_hw_index_bits(m);
    const uint32_t imax = (uint32_t)(((uint64_t)1 << nb) - 1), cmax = ((uint32_t)1 << b) - 1;
    uint32_t ix;
    int k;
    if (!(f >= 0.0f))
        f = 0.0f;
    ix = f >= (float)imax ? imax : (uint32_t)f;
    for (k = 0; k < 3; k++)
        c[k] = (int32_t)((k * b < 32 ? (ix >> (k * b)) & cmax : 0u) << m->colour_frac_bits);
}

uint32_t gs_hw_decode_index(const gs_machine *m, const uint16_t rgb[3])
{
    const int b = m->colour_bits, nb = gs_hw_index_bits(m);
    uint64_t ix = (uint64_t)rgb[0] | ((uint64_t)rgb[1] << b) | ((uint64_t)rgb[2] << (2 * b));
    return (uint32_t)(ix & (((uint64_t)1 << nb) - 1));
}

/* |x| as unsigned (exact for every int64). */
static inline uint64_t mag64(int64_t x) { return x < 0 ? (uint64_t)0 - (uint64_t)x : (uint64_t)x; }

/* The least b with u < 2^b (0 for 0). */
static inline int bits_of(uint64_t u) { return u ? 64 - __builtin_clzll(u) : 0; }

/*
 * Plane coefficients of one attribute (see the file comment), in 64-bit arithmetic where the
 * triangle's own ranges allow it and in 128-bit where they do not; both give the same integers.
 *
 * Range analysis.  After the guard-band check of gs_hw_setup, |X|, |Y| <= 2^14 2^8 = 2^22
 * (GS_HW_GUARD_PX = 2^14 pixels, subpixel_bits s <= 8), so every vertex difference has
 * |dx|, |dy| <= 2^23 and area2 <= 2 (2^23)^2 = 2^47.  Values are codes times 2^frac: z below
 * (2^32 - 1) 2^16 < 2^48 (z_bits <= 32, z_frac_bits <= 16), colours below (2^12 - 1) 2^16 < 2^28,
 * so |dv| < 2^48.  The anchor sample xs = 2^(s+1) ic + 2^s (ic <= 8191) is below 2^22, so
 * |xs - 2 X0| < 2^22 + 2^23 < 2^24, and the same in y.  In the worst case therefore
 * |nx|, |ny| < 2 2^48 2^23 = 2^72 and |num| < 2 2^72 2^24 = 2^97: no fixed 64-bit form holds the
 * formats' extremes (a full-depth sliver across the guard band), and 128 bits always do.
 *
 * Per triangle, with D = max(|dx1|, |dy1|, |dx2|, |dy2|), W = max(|dv1|, |dv2|),
 * A = max(|xs - 2 X0|, |ys - 2 Y0|) and b(x) the bits of |x| (|x| < 2^b(x)):
 *     |nx|, |ny| <= 2 W D < 2^(1 + b(W) + b(D)),
 *     |num| <= (|nx| + |ny|) A < 2^(2 + b(W) + b(D) + b(A)),
 *     |nx 2^s|, |ny 2^s| < 2^(1 + b(W) + b(D) + s).
 * If b(W) + b(D) + max(b(A), s) <= 58, every product and sum above is below 2^60, and the
 * roundings' 2n + d (|n| < 2^60, d = 2 area2 <= 2^48) below 2^62: all exact in int64, so each
 * intermediate equals the 128-bit one and so do the results (round_div128 itself divides in
 * 64 bits for such n and d).  The small triangles of a tessellated mesh at screen resolution
 * pass with a wide margin (b(D), b(A) ~ 8..12 and b(W) <= 36 with the default formats);
 * tests/test_plane64.c compares the two forms bit for bit at the formats' extremes.
 *
 * X, Y: vertex positions (sub-pixel units); V: vertex values (fixed point); area2 > 0: twice the
 * signed area; s: subpixel bits; (ic, jc) the anchor pixel.  path: GS_HW_PLANE_AUTO (64 bits
 * where allowed), GS_HW_PLANE_64 (64 bits, or return 0 where not allowed) or GS_HW_PLANE_128.
 */
int gs_hw_plane_eq(const int64_t X[3], const int64_t Y[3], const int64_t V[3], int64_t area2, int s, int64_t ic,
                   int64_t jc, int path, int64_t *v0, int64_t *dvdx, int64_t *dvdy)
{
    if (path != GS_HW_PLANE_128) {
        int64_t dx1 = X[1] - X[0], dy1 = Y[1] - Y[0], dx2 = X[2] - X[0], dy2 = Y[2] - Y[0];
        int64_t dv1 = V[1] - V[0], dv2 = V[2] - V[0];
        int64_t one = (int64_t)1 << s;
        int64_t ax = 2 * one * ic + one - 2 * X[0], ay = 2 * one * jc + one - 2 * Y[0];
        /* the OR of magnitudes has the bits of their maximum */
        int bd = bits_of(mag64(dx1) | mag64(dy1) | mag64(dx2) | mag64(dy2));
        int bw = bits_of(mag64(dv1) | mag64(dv2)), ba = bits_of(mag64(ax) | mag64(ay));
        if (bw + bd + (ba > s ? ba : s) <= 58) {
            int64_t nx = dv1 * dy2 - dv2 * dy1, ny = dv2 * dx1 - dv1 * dx2;
            int64_t num = nx * ax + ny * ay;
            int64_t va = V[0] + floor_div64(2 * num + 2 * area2, 4 * area2); /* round(num / (2 area2)) */
            int64_t sx = floor_div64(2 * nx * one + area2, 2 * area2), sy = floor_div64(2 * ny * one + area2, 2 * area2);
            *dvdx = sx;
            *dvdy = sy;
            *v0 = (int64_t)((uint64_t)va - (uint64_t)sx * (uint64_t)ic - (uint64_t)sy * (uint64_t)jc);
            return GS_HW_PLANE_64;
        }
        if (path == GS_HW_PLANE_64)
            return 0;
    }
    {
        i128 dx1 = X[1] - X[0], dy1 = Y[1] - Y[0], dx2 = X[2] - X[0], dy2 = Y[2] - Y[0];
        i128 dv1 = (i128)V[1] - V[0], dv2 = (i128)V[2] - V[0];
        /* P(X,Y) = V0 + (nx (X - X0) + ny (Y - Y0)) / area2,  |nx|, |ny| < 2^72 */
        i128 nx = dv1 * dy2 - dv2 * dy1;
        i128 ny = dv2 * dx1 - dv1 * dx2;
        i128 one = (i128)1 << s; /* sub-pixel units per pixel */
        i128 xs = 2 * one * ic + one, ys = 2 * one * jc + one; /* anchor sample, half sub-pixels */
        i128 num = nx * (xs - 2 * (i128)X[0]) + ny * (ys - 2 * (i128)Y[0]); /* < 2^97 */
        i128 va = V[0] + round_div128(num, 2 * (i128)area2);
        i128 sx = round_div128(nx * one, area2);
        i128 sy = round_div128(ny * one, area2);
        /* wrap to 64 bits (see the file comment, "Range") */
        uint64_t ux = (uint64_t)(u128)sx, uy = (uint64_t)(u128)sy;
        uint64_t u0 = (uint64_t)(u128)va - ux * (uint64_t)ic - uy * (uint64_t)jc;
        *dvdx = (int64_t)ux;
        *dvdy = (int64_t)uy;
        *v0 = (int64_t)u0;
    }
    return GS_HW_PLANE_128;
}

/*
 * PURPOSE  Set up a snapped triangle: facing, edge functions, bounding box, plane equations.
 * INPUT    m: formats; st: viewport size and two_sided; v: three snapped vertices, any winding.
 *          Vertices outside the guard band (not produced by gs_hw_snap) are rejected.
 * OUTPUT   t (see hw.h); returns 1 if the triangle may cover a sample of the viewport, 0 if it
 *          is degenerate (zero area) or its bounding box misses every sample of the viewport.
 * METHOD   Area sign gives facing (CCW with y up = front); a back-facing triangle is reordered
 *          to CCW and, if st->two_sided, its colours complemented (cmax - c: the exact negated
 *          normal under the 2c/cmax - 1 decode).  Edge functions and top-left biases as in the
 *          file comment; the bounding box holds exactly the samples within the vertices' x and
 *          y extents; plane equations by plane_eq.
 */
int gs_hw_setup(const gs_machine *m, const gs_hw_state *st, const gs_hw_wvert v[3], gs_hw_tri *t)
{
    const int s = m->subpixel_bits;
    const int64_t lim = (int64_t)GS_HW_GUARD_PX << s;
    const int64_t one = (int64_t)1 << s;
    const gs_hw_wvert *p[3];
    int64_t X[3], Y[3], area2, minx, maxx, miny, maxy, lo, hi;
    int64_t cfull = ((((int64_t)1 << m->colour_bits) - 1)) << m->colour_frac_bits;
    int64_t V[3];
    int k, ch;

    for (k = 0; k < 3; k++)
        if (v[k].x < -lim || v[k].x > lim || v[k].y < -lim || v[k].y > lim)
            return 0;
    area2 = ((int64_t)v[1].x - v[0].x) * ((int64_t)v[2].y - v[0].y) -
            ((int64_t)v[2].x - v[0].x) * ((int64_t)v[1].y - v[0].y);
    if (area2 == 0)
        return 0;
    memset(t, 0, sizeof *t);
    t->back = area2 < 0;
    p[0] = &v[0];
    p[1] = t->back ? &v[2] : &v[1];
    p[2] = t->back ? &v[1] : &v[2];
    if (area2 < 0)
        area2 = -area2;
    for (k = 0; k < 3; k++) {
        X[k] = p[k]->x;
        Y[k] = p[k]->y;
    }

    /* bounding box: pixels whose sample (2^(s+1) i + 2^s, doubled) lies in [2 min, 2 max] */
    minx = maxx = X[0];
    miny = maxy = Y[0];
    for (k = 1; k < 3; k++) {
        if (X[k] < minx) minx = X[k];
        if (X[k] > maxx) maxx = X[k];
        if (Y[k] < miny) miny = Y[k];
        if (Y[k] > maxy) maxy = Y[k];
    }
    lo = -floor_div64(-(2 * minx - one), 2 * one);
    hi = floor_div64(2 * maxx - one, 2 * one);
    if (lo < 0) lo = 0;
    if (hi > st->width - 1) hi = st->width - 1;
    if (lo > hi)
        return 0;
    t->xmin = (int)lo;
    t->xmax = (int)hi;
    lo = -floor_div64(-(2 * miny - one), 2 * one);
    hi = floor_div64(2 * maxy - one, 2 * one);
    if (lo < 0) lo = 0;
    if (hi > st->height - 1) hi = st->height - 1;
    if (lo > hi)
        return 0;
    t->ymin = (int)lo;
    t->ymax = (int)hi;

    /* edge k runs P = p[k] -> Q = p[k+1]; positive inside (CCW); pixel-indexed, doubled:
     * |ea|, |eb| <= 2^32, |ec| < 2^47, |ea i + eb j + ec| < 2^48 in the viewport */
    for (k = 0; k < 3; k++) {
        int q = (k + 1) % 3;
        int64_t a = Y[k] - Y[q], b = X[q] - X[k];
        t->ea[k] = 2 * one * a;
        t->eb[k] = 2 * one * b;
        t->ec[k] = one * (a + b) + 2 * (X[k] * Y[q] - X[q] * Y[k]);
        t->ebias[k] = (a > 0 || (a == 0 && b < 0)) ? 0 : -1;
    }

    {
        int64_t ic = ((int64_t)t->xmin + t->xmax) / 2, jc = ((int64_t)t->ymin + t->ymax) / 2;
        for (k = 0; k < 3; k++)
            V[k] = p[k]->z;
        gs_hw_plane_eq(X, Y, V, area2, s, ic, jc, GS_HW_PLANE_AUTO, &t->z0, &t->dzdx, &t->dzdy);
        if (st->colour_index) {
            /* flat: v[0]'s index at every sample, no colour planes to set up */
            for (ch = 0; ch < 3; ch++) {
                t->c0[ch] = v[0].c[ch];
                t->dcdx[ch] = t->dcdy[ch] = 0;
            }
            return 1;
        }
        for (ch = 0; ch < 3; ch++) {
            for (k = 0; k < 3; k++) {
                int64_t c = p[k]->c[ch];
                V[k] = (t->back && st->two_sided) ? cfull - c : c;
            }
            gs_hw_plane_eq(X, Y, V, area2, s, ic, jc, GS_HW_PLANE_AUTO, &t->c0[ch], &t->dcdx[ch], &t->dcdy[ch]);
        }
    }
    return 1;
}
