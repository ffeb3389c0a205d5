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
 * PURPOSE  The position part of the geometry engine (both lighting modes).
 * INPUT    st: xform, vp_scale, vp_off, perspective; pos: object position, metres.
 * OUTPUT   out->win, out->w.
 * METHOD   screen s = xform * (pos, 1).  Orthographic: win = vp_scale * s + vp_off per axis,
 *          w = 1.  Perspective (the eye at the screen origin looking along -z): w = -s_z, the
 *          eye distance along the axis; the homogeneous window coordinates are
 *          X = vp_scale[0] s_x + vp_off[0] w, Y likewise, Z = vp_scale[2] s_z + vp_off[2], so
 *          that after the clipper's divide window x = vp_scale[0] s_x / w + vp_off[0] and the
 *          window depth is vp_off[2] / w - vp_scale[2]: an affine function of 1/w (exactly planar
 *          over a flat triangle in window space, as the span processor interpolates it).  The
 *          host chooses vp_scale[2] = -far / (far - near) and vp_off[2] = -near far / (far - near)
 *          for depth 0 at w = near and 1 at w = far (src/render/view.c).
 */
static void transform_pos(const gs_hw_state *st, const float pos[3], gs_hw_cvert *out)
{
    float s[3];
    int r;

    for (r = 0; r < 3; r++) {
        s[r] = st->xform[r][0] * pos[0] + st->xform[r][1] * pos[1] + st->xform[r][2] * pos[2] + st->xform[r][3];
        if (!st->perspective)
            out->win[r] = st->vp_scale[r] * s[r] + st->vp_off[r];
    }
    if (!st->perspective) {
        out->w = 1.0f;
        return;
    }
    out->w = -s[2];
    out->win[0] = st->vp_scale[0] * s[0] + st->vp_off[0] * out->w;
    out->win[1] = st->vp_scale[1] * s[1] + st->vp_off[1] * out->w;
    out->win[2] = st->vp_scale[2] * s[2] + st->vp_off[2];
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

    transform_pos(st, pos, out);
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

    transform_pos(st, pos, out);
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
    transform_pos(st, pos, out);
    if (!(index >= 0.0f))
        index = 0.0f;
    if (index > 16777215.0f)
        index = 16777215.0f;
    out->col[0] = index;
    out->col[1] = out->col[2] = 0.0f;
}
