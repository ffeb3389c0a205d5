/*
 * Span processor (depth and colour per fragment), functional model.  Integer only; see setup.c
 * for the sample positions, the fill rule and the plane equations (kept modulo 2^64, exact at
 * covered samples).  The edge processor, which finds the covered span of each row, is edge.c.
 */
#include "grecosim/hw.h"

/* Plane value v0 + dvdx x + dvdy y, modulo 2^64 (exact at covered samples: setup.c). */
static inline uint64_t plane_at(int64_t v0, int64_t dvdx, int64_t dvdy, int x, int y)
{
    return (uint64_t)v0 + (uint64_t)dvdx * (uint64_t)(int64_t)x + (uint64_t)dvdy * (uint64_t)(int64_t)y;
}

/* Code of fixed-point value v with frac fraction bits: (v + half) >> frac, clamped to
 * [0, max].  half = 2^(frac-1), or 0 when frac = 0. */
static inline uint32_t fixed_code(uint64_t v, int frac, uint64_t half, uint32_t max)
{
    int64_t w = (int64_t)(v + half);
    uint64_t c;
    if (w < 0)
        return 0;
    c = (uint64_t)w >> frac;
    return c > max ? max : (uint32_t)c;
}

/*
 * PURPOSE  Depth and colour codes of covered pixel (x,y).
 * INPUT    m: formats (z_bits, z_frac_bits, colour_bits, colour_frac_bits); t; x, y.
 * OUTPUT   *z = (zfixed + half) >> z_frac_bits clamped to 0 .. 2^z_bits - 1; rgb likewise with
 *          the colour format.
 */
void gs_hw_frag(const gs_machine *m, const gs_hw_tri *t, int x, int y, uint32_t *z, uint16_t rgb[3])
{
    const int zf = m->z_frac_bits, cf = m->colour_frac_bits;
    const uint64_t zh = zf ? (uint64_t)1 << (zf - 1) : 0, ch = cf ? (uint64_t)1 << (cf - 1) : 0;
    const uint32_t zmax = (uint32_t)(((uint64_t)1 << m->z_bits) - 1);
    const uint32_t cmax = ((uint32_t)1 << m->colour_bits) - 1;
    int k;
    *z = fixed_code(plane_at(t->z0, t->dzdx, t->dzdy, x, y), zf, zh, zmax);
    for (k = 0; k < 3; k++)
        rgb[k] = (uint16_t)fixed_code(plane_at(t->c0[k], t->dcdx[k], t->dcdy[k], x, y), cf, ch, cmax);
}

/* Pixels per block of the span loop: the depth codes of a block are computed first (a loop
 * without calls or branches on the data, fixed-width integer steps, which the compiler can
 * vectorise), then tested and written. */
#define SPAN_BLOCK 64

/* The depth codes of n <= SPAN_BLOCK pixels from plane value v stepping by dv:
 * zc[i] = fixed_code(v + i dv) (modulo 2^64: the same integers as the DDA's repeated adds). */
static inline void span_zcodes(uint64_t v, uint64_t dv, int n, int zf, uint64_t zh, uint32_t zmax,
                               uint32_t *restrict zc)
{
    int i;
    for (i = 0; i < n; i++) {
        int64_t w = (int64_t)(v + (uint64_t)i * dv + zh);
        uint64_t c = (uint64_t)(w < 0 ? 0 : w) >> zf;
        zc[i] = c > zmax ? zmax : (uint32_t)c;
    }
}

/*
 * PURPOSE  Span processor and image engines for pixels x0..x1 of row y: per pixel the same
 *          codes as gs_hw_frag and the same LESS test and write as gs_hw_zwrite.
 * INPUT    m, t, y, x0..x1 (covered pixels, normally from gs_hw_edge_span); fb (its formats must be
 *          m's).  The range is clipped to the frame buffer.
 * OUTPUT   fb updated; returns the number of fragments written.
 * METHOD   The DDA: the plane values at x0 once, then + dvdx per pixel (modulo 2^64, the same
 *          integers as direct evaluation), in blocks of SPAN_BLOCK pixels, the block's depth
 *          codes first (span_zcodes), then the test and the writes; colours are only converted
 *          for fragments that pass, and once per span where their slopes are 0 (a flat-shaded or
 *          colour-index triangle: the same code at every pixel).
 */
int gs_hw_raster_span(const gs_machine *m, const gs_hw_tri *t, int y, int x0, int x1, gs_frame *fb)
{
    const int zf = m->z_frac_bits, cf = m->colour_frac_bits;
    const uint64_t zh = zf ? (uint64_t)1 << (zf - 1) : 0, ch = cf ? (uint64_t)1 << (cf - 1) : 0;
    const uint32_t zmax = (uint32_t)(((uint64_t)1 << m->z_bits) - 1);
    const uint32_t cmax = ((uint32_t)1 << m->colour_bits) - 1;
    const uint64_t dz = (uint64_t)t->dzdx;
    const uint64_t dc0 = (uint64_t)t->dcdx[0], dc1 = (uint64_t)t->dcdx[1], dc2 = (uint64_t)t->dcdx[2];
    const int flat = (dc0 | dc1 | dc2) == 0;
    uint64_t vz, vc0, vc1, vc2;
    uint32_t *restrict zrow;
    uint16_t *restrict crow;
    uint32_t zc[SPAN_BLOCK];
    uint16_t k0 = 0, k1 = 0, k2 = 0;
    int x, i, n, written = 0;

    if (y < 0 || y >= fb->height)
        return 0;
    if (x0 < 0)
        x0 = 0;
    if (x1 > fb->width - 1)
        x1 = fb->width - 1;
    if (x0 > x1)
        return 0;
    zrow = fb->z + (size_t)y * (size_t)fb->width;
    crow = fb->rgb + 3 * (size_t)y * (size_t)fb->width;
    vz = plane_at(t->z0, t->dzdx, t->dzdy, x0, y);
    vc0 = plane_at(t->c0[0], t->dcdx[0], t->dcdy[0], x0, y);
    vc1 = plane_at(t->c0[1], t->dcdx[1], t->dcdy[1], x0, y);
    vc2 = plane_at(t->c0[2], t->dcdx[2], t->dcdy[2], x0, y);
    if (flat) {
        k0 = (uint16_t)fixed_code(vc0, cf, ch, cmax);
        k1 = (uint16_t)fixed_code(vc1, cf, ch, cmax);
        k2 = (uint16_t)fixed_code(vc2, cf, ch, cmax);
    }
    for (x = x0; x <= x1; x += n) {
        n = x1 - x + 1 < SPAN_BLOCK ? x1 - x + 1 : SPAN_BLOCK;
        span_zcodes(vz, dz, n, zf, zh, zmax, zc);
        vz += (uint64_t)n * dz;
        if (flat) {
            for (i = 0; i < n; i++)
                if (zc[i] < zrow[x + i]) {
                    uint16_t *c = crow + 3 * (size_t)(x + i);
                    zrow[x + i] = zc[i];
                    c[0] = k0;
                    c[1] = k1;
                    c[2] = k2;
                    written++;
                }
            continue;
        }
        for (i = 0; i < n; i++) {
            if (zc[i] < zrow[x + i]) {
                uint16_t *c = crow + 3 * (size_t)(x + i);
                zrow[x + i] = zc[i];
                c[0] = (uint16_t)fixed_code(vc0, cf, ch, cmax);
                c[1] = (uint16_t)fixed_code(vc1, cf, ch, cmax);
                c[2] = (uint16_t)fixed_code(vc2, cf, ch, cmax);
                written++;
            }
            vc0 += dc0;
            vc1 += dc1;
            vc2 += dc2;
        }
    }
    return written;
}
