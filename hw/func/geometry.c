/*
 * Geometry engine, functional model: transform and "lighting" (the normal-encoding unit).
 *
 * The era's geometry engines (IRIS GTX, VGX) were 32-bit floating-point datapaths, so every
 * operation here is float, in a fixed order, with no fused multiply-add (the build is ISO C11,
 * where GCC does not contract a*b+c), so the result is the same on every host.
 */
#include "grecosim/hw.h"

#include <math.h>

/* Clamp to [0,1]; NaN goes to 0 (the comparisons are false for NaN). */
static float clamp01(float c)
{
    if (c > 1.0f)
        return 1.0f;
    if (c >= 0.0f)
        return c;
    return 0.0f;
}

/*
 * PURPOSE  Transform one host vertex to window coordinates and encode its normal as a colour.
 * INPUT    st: register state (xform, nxform, vp_scale, vp_off); pos: object position, metres;
 *          nrm: object normal (any length; renormalised after the transform).
 * OUTPUT   out->win: x,y pixels, z window depth; out->col: 0.5 + 0.5 n per channel, in [0,1].
 * METHOD   screen = xform * (pos, 1); win = vp_scale * screen + vp_off (per axis);
 *          n = nxform * nrm / |nxform * nrm| (a zero normal stays zero and encodes as 0.5 grey,
 *          which the host decodes as (0,0,1)); col = clamp(0.5 + 0.5 n): the ambient bias comes
 *          ahead of the clamp, so negative components survive (REFERENCES section 2).
 */
void gs_hw_transform_light(const gs_hw_state *st, const float pos[3], const float nrm[3],
                           gs_hw_cvert *out)
{
    float n[3], len2;
    int r;

    for (r = 0; r < 3; r++) {
        float s = st->xform[r][0] * pos[0] + st->xform[r][1] * pos[1] + st->xform[r][2] * pos[2] +
                  st->xform[r][3];
        out->win[r] = st->vp_scale[r] * s + st->vp_off[r];
    }
    for (r = 0; r < 3; r++)
        n[r] = st->nxform[r][0] * nrm[0] + st->nxform[r][1] * nrm[1] + st->nxform[r][2] * nrm[2];
    len2 = n[0] * n[0] + n[1] * n[1] + n[2] * n[2];
    if (len2 > 0.0f && isfinite(len2)) {
        float inv = 1.0f / sqrtf(len2);
        for (r = 0; r < 3; r++)
            n[r] *= inv;
    } else {
        n[0] = n[1] = n[2] = 0.0f;
    }
    for (r = 0; r < 3; r++)
        out->col[r] = clamp01(0.5f + 0.5f * n[r]);
}

/*
 * PURPOSE  Geometry engine with lighting off: transform one host vertex to window coordinates
 *          and pass the host's colour through.
 * INPUT    st: register state (xform, vp_scale, vp_off); pos: object position, metres;
 *          col: colour per channel (nominally in [0,1]).
 * OUTPUT   out->win: x,y pixels, z window depth, bit for bit as gs_hw_transform_light gives
 *          them for the same position (the same float expression in the same order);
 *          out->col: col clamped to [0,1] (NaN to 0).
 */
void gs_hw_transform_colour(const gs_hw_state *st, const float pos[3], const float col[3], gs_hw_cvert *out)
{
    int r;

    for (r = 0; r < 3; r++) {
        float s = st->xform[r][0] * pos[0] + st->xform[r][1] * pos[1] + st->xform[r][2] * pos[2] +
                  st->xform[r][3];
        out->win[r] = st->vp_scale[r] * s + st->vp_off[r];
    }
    for (r = 0; r < 3; r++)
        out->col[r] = clamp01(col[r]);
}

/*
 * PURPOSE  Geometry engine in colour-index mode: transform one host vertex to window coordinates
 *          and carry its colour index.
 * INPUT    st: register state; pos: object position, metres; index: the vertex's index, an
 *          integer 0 .. 2^24 - 1 (every such integer is exact in float).
 * OUTPUT   out->win as gs_hw_transform_light gives it for the same position (the same float
 *          expression in the same order); out->col[0] = index clamped to [0, 2^24 - 1] (NaN to 0),
 *          col[1] = col[2] = 0.  No lighting: the index is not a colour.
 */
void gs_hw_transform_index(const gs_hw_state *st, const float pos[3], float index, gs_hw_cvert *out)
{
    int r;

    for (r = 0; r < 3; r++) {
        float s = st->xform[r][0] * pos[0] + st->xform[r][1] * pos[1] + st->xform[r][2] * pos[2] +
                  st->xform[r][3];
        out->win[r] = st->vp_scale[r] * s + st->vp_off[r];
    }
    if (!(index >= 0.0f))
        index = 0.0f;
    if (index > 16777215.0f)
        index = 16777215.0f;
    out->col[0] = index;
    out->col[1] = out->col[2] = 0.0f;
}
