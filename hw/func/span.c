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

/* Depth code of plane value v: fixed_code without branches on the data (the same integer). */
static inline uint32_t zcode(uint64_t v, int zf, uint64_t zh, uint32_t zmax)
{
    int64_t w = (int64_t)(v + zh);
    uint64_t c = (uint64_t)(w < 0 ? 0 : w) >> zf;
    return c > zmax ? zmax : (uint32_t)c;
}

/*
 * PURPOSE  Span processor and image engines for pixels x0..x1 of row y: per pixel the same
 *          codes as gs_hw_frag and the same LESS test and write as gs_hw_zwrite.
 * INPUT    m, t, y, x0..x1 (covered pixels, normally from gs_hw_edge_span); fb (its formats must be
 *          m's).  The range is clipped to the frame buffer.
 * OUTPUT   fb updated; returns the number of fragments written.
 * METHOD   The DDA: the plane values at x0 once, then + dvdx per pixel (modulo 2^64, the same
 *          integers as direct evaluation), the depth code without data branches; colours are
 *          only converted for fragments that pass, and once per span where their slopes are 0 (a
 *          flat-shaded or colour-index triangle: the same code at every pixel).  (A form that
 *          computed a block of 64 depth codes first, for the compiler to vectorise, took 32 %
 *          more instructions on the 100k-triangle meshes' spans of about 6 pixels, and gcc 12 at
 *          -O2 for x86-64 baseline did not vectorise its 64-bit lanes: docs/performance.md.)
 */
int gs_hw_raster_span(const gs_machine *m, const gs_hw_tri *t, int y, int x0, int x1, gs_frame *fb)
{
    const int zf = m->z_frac_bits, cf = m->colour_frac_bits;
    const uint64_t zh = zf ? (uint64_t)1 << (zf - 1) : 0, ch = cf ? (uint64_t)1 << (cf - 1) : 0;
    const uint32_t zmax = (uint32_t)(((uint64_t)1 << m->z_bits) - 1);
    const uint32_t cmax = ((uint32_t)1 << m->colour_bits) - 1;
    const uint64_t dz = (uint64_t)t->dzdx;
    const uint64_t dc0 = (uint64_t)t->dcdx[0], dc1 = (uint64_t)t->dcdx[1], dc2 = (uint64_t)t->dcdx[2];
    uint64_t vz, vc0, vc1, vc2;
    uint32_t *restrict zrow;
    uint16_t *restrict crow;
    int x, written = 0;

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
    if ((dc0 | dc1 | dc2) == 0) {
        const uint16_t k0 = (uint16_t)fixed_code(vc0, cf, ch, cmax), k1 = (uint16_t)fixed_code(vc1, cf, ch, cmax),
                       k2 = (uint16_t)fixed_code(vc2, cf, ch, cmax);
        for (x = x0; x <= x1; x++, vz += dz) {
            uint32_t zc = zcode(vz, zf, zh, zmax);
            if (zc < zrow[x]) {
                uint16_t *c = crow + 3 * (size_t)x;
                zrow[x] = zc;
                c[0] = k0;
                c[1] = k1;
                c[2] = k2;
                written++;
            }
        }
        return written;
    }
    for (x = x0; x <= x1; x++) {
        uint32_t zc = zcode(vz, zf, zh, zmax);
        if (zc < zrow[x]) {
            uint16_t *c = crow + 3 * (size_t)x;
            zrow[x] = zc;
            c[0] = (uint16_t)fixed_code(vc0, cf, ch, cmax);
            c[1] = (uint16_t)fixed_code(vc1, cf, ch, cmax);
            c[2] = (uint16_t)fixed_code(vc2, cf, ch, cmax);
            written++;
        }
        vz += dz;
        vc0 += dc0;
        vc1 += dc1;
        vc2 += dc2;
    }
    return written;
}
