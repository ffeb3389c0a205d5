/*
 * Clipper, functional model: Sutherland-Hodgman against window depth [0,1] and an x/y guard band.
 *
 * Guard band.  Window x and y are clipped to [-GS_HW_GUARD_PX, +GS_HW_GUARD_PX] pixels, an
 * absolute band of 2^14 pixels that contains every viewport up to 8192 x 8192 with at least
 * 8192 pixels to spare on each side, so that only huge or far-off triangles are clipped in x,y at
 * all (the rasteriser's bounding box and edge functions discard what lies outside the viewport).
 * Its purpose is range, not culling: with subpixel_bits <= 8 a snapped coordinate is at most
 * 2^14 * 2^8 = 2^22 sub-pixel units, an edge-function coefficient ea, eb at most 2^23, ec at most
 * 2^45, and an edge function evaluated at (twice) a sample position at most about 2^49 -- far
 * inside int64; the plane-equation numerators of polygon setup stay below 2^98 (done in 128-bit
 * arithmetic, see setup.c).  Snapped x,y fit int32 with room to spare.
 *
 * Watertightness.  Each intersection is computed from the vertex inside the plane towards the one
 * outside it, whichever way the polygon walks the edge, so two triangles sharing an edge get
 * bit-identical clip vertices on it, and the clipped coordinate is set exactly to the plane.
 * Attributes (x, y, z, colour) interpolate linearly in window space, which is exact for the
 * orthographic projection (w = 1).  Arithmetic is float, as in the geometry engines.
 */
#include "grecosim/hw.h"

#include <math.h>
#include <string.h>


/* A convex polygon gains at most one vertex per plane: 3 + 6 = 9.  Rounding can make a clipped
 * polygon very slightly non-convex among nearly collinear vertices, which could in principle add
 * more; the work buffers are larger and a polygon that would not fit out[9] is dropped. */
enum { CLIP_PLANES = 6, CLIP_MAX = 9, CLIP_BUF = 24 };

/* Signed distance of v to clip plane p (inside when >= 0), in the plane's own units. */
static float plane_dist(const gs_hw_cvert *v, int p)
{
    const float g = (float)GS_HW_GUARD_PX;
    switch (p) {
    case 0: return v->win[2];              /* z >= 0 */
    case 1: return 1.0f - v->win[2];       /* z <= 1 */
    case 2: return v->win[0] + g;          /* x >= -G */
    case 3: return g - v->win[0];          /* x <= G */
    case 4: return v->win[1] + g;          /* y >= -G */
    default: return g - v->win[1];         /* y <= G */
    }
}

/* The coordinate plane p fixes, and its value there. */
static void plane_pin(gs_hw_cvert *v, int p)
{
    const float g = (float)GS_HW_GUARD_PX;
    static const int axis[CLIP_PLANES] = {2, 2, 0, 0, 1, 1};
    static const float sign[CLIP_PLANES] = {0, 1, -1, 1, -1, 1};
    v->win[axis[p]] = p < 2 ? sign[p] : sign[p] * g;
}

/* Intersection of segment (in -> out) with plane p; din >= 0 > dout are their distances. */
static void intersect(const gs_hw_cvert *in, const gs_hw_cvert *out, float din, float dout, int p,
                      gs_hw_cvert *r)
{
    float t = din / (din - dout);
    int k;
    for (k = 0; k < 3; k++) {
        r->win[k] = in->win[k] + t * (out->win[k] - in->win[k]);
        r->col[k] = in->col[k] + t * (out->col[k] - in->col[k]);
    }
    r->w = 1.0f;
    plane_pin(r, p);
}

/* ---- the perspective mode: the same planes in homogeneous window coordinates ----
 * Vertices carry X = x w, Y = y w, Z = z w and w (gs_hw_transform_light); the planes are
 * 0 <= Z (the near plane: w = near), Z <= w (far), -G w <= X <= G w, -G w <= Y <= G w.  A vertex
 * behind the eye (w <= 0) is outside the near plane, so clipping it there before the divide is
 * what keeps the divide finite and the triangle right side out.  Intersections interpolate X, Y,
 * Z, w and the colours linearly in homogeneous space (the perspective-correct point on the
 * edge), inside -> outside, and the pinned coordinate is set exactly onto the plane (Z = 0,
 * Z = w, X = +-G w, ...). */
static float plane_dist_h(const gs_hw_cvert *v, int p)
{
    const float g = (float)GS_HW_GUARD_PX;
    switch (p) {
    case 0: return v->win[2];
    case 1: return v->w - v->win[2];
    case 2: return v->win[0] + g * v->w;
    case 3: return g * v->w - v->win[0];
    case 4: return v->win[1] + g * v->w;
    default: return g * v->w - v->win[1];
    }
}

static void intersect_h(const gs_hw_cvert *in, const gs_hw_cvert *out, float din, float dout, int p, gs_hw_cvert *r)
{
    static const int axis[CLIP_PLANES] = {2, 2, 0, 0, 1, 1};
    static const float sign[CLIP_PLANES] = {0, 1, -1, 1, -1, 1};
    const float g = (float)GS_HW_GUARD_PX;
    float t = din / (din - dout);
    int k;
    for (k = 0; k < 3; k++) {
        r->win[k] = in->win[k] + t * (out->win[k] - in->win[k]);
        r->col[k] = in->col[k] + t * (out->col[k] - in->col[k]);
    }
    r->w = in->w + t * (out->w - in->w);
    r->win[axis[p]] = p < 2 ? sign[p] * r->w : sign[p] * g * r->w;
}

/* The divide: homogeneous -> window coordinates (w > 0 inside the near plane). */
static void divide(gs_hw_cvert *v)
{
    float inv = 1.0f / v->w;
    v->win[0] *= inv;
    v->win[1] *= inv;
    v->win[2] *= inv;
    v->w = 1.0f;
}

static float dist_mode(int persp, const gs_hw_cvert *v, int p)
{
    return persp ? plane_dist_h(v, p) : plane_dist(v, p);
}

static int finite_vert(const gs_hw_cvert *v)
{
    int k;
    for (k = 0; k < 3; k++)
        if (!isfinite(v->win[k]) || !isfinite(v->col[k]))
            return 0;
    return 1;
}

/* 1 if v is finite and inside all six planes (outcode 0): a triangle of three such vertices is
 * passed through unchanged. */
int gs_hw_clip_inside(const gs_hw_cvert *v)
{
    int p;
    if (!finite_vert(v))
        return 0;
    for (p = 0; p < CLIP_PLANES; p++)
        if (!(plane_dist(v, p) >= 0.0f))
            return 0;
    return 1;
}

/*
 * PURPOSE  Clip a triangle to depth [0,1] and the x/y guard band.
 * INPUT    st: register state (unused by the band, which is absolute; kept for the interface);
 *          v: the triangle in window coordinates.
 * OUTPUT   out: a convex polygon of 0 or 3..9 vertices in the input's winding (fan order).
 *          Returns the count.  A vertex with a non-finite coordinate drops the triangle.
 * METHOD   Trivial accept / reject on the six plane outcodes, else Sutherland-Hodgman plane by
 *          plane, intersections computed inside -> outside (see the file comment).
 */
int gs_hw_clip_triangle(const gs_hw_state *st, const gs_hw_cvert v[3], gs_hw_cvert out[9])
{
    int cut;
    return gs_hw_clip_triangle_cut(st, v, out, &cut);
}

int gs_hw_clip_triangle_cut(const gs_hw_state *st, const gs_hw_cvert v[3], gs_hw_cvert out[9], int *cut)
{
    gs_hw_cvert buf[2][CLIP_BUF];
    unsigned code[3] = {0, 0, 0};
    const int persp = st->perspective;
    int i, p, n, cur;

    *cut = 0;
    for (i = 0; i < 3; i++) {
        if (!finite_vert(&v[i]) || (persp && !isfinite(v[i].w)))
            return 0;
        for (p = 0; p < CLIP_PLANES; p++)
            if (!(dist_mode(persp, &v[i], p) >= 0.0f))
                code[i] |= 1u << p;
    }
    if ((code[0] | code[1] | code[2]) == 0) {
        memcpy(out, v, 3 * sizeof *v);
        if (persp)
            for (i = 0; i < 3; i++)
                divide(&out[i]);
        return 3;
    }
    if (code[0] & code[1] & code[2])
        return 0;
    *cut = 1;

    memcpy(buf[0], v, 3 * sizeof *v);
    n = 3;
    cur = 0;
    for (p = 0; p < CLIP_PLANES && n > 0; p++) {
        const gs_hw_cvert *src = buf[cur];
        gs_hw_cvert *dst = buf[cur ^ 1];
        float d[CLIP_BUF];
        int m = 0, nout = 0;
        /* Skip a plane only when every current vertex is inside it: the pass would be a copy.
         * (Testing the current vertices, not the original ones, keeps a shared edge's clipping
         * a function of that edge alone, even when rounding puts a clip vertex an ulp out.) */
        for (i = 0; i < n; i++) {
            d[i] = dist_mode(persp, &src[i], p);
            nout += !(d[i] >= 0.0f);
        }
        if (nout == 0)
            continue;
        for (i = 0; i < n; i++) {
            int j = (i + 1) % n;
            const gs_hw_cvert *a = &src[i], *b = &src[j];
            float da = d[i], db = d[j];
            int ain = da >= 0.0f, bin = db >= 0.0f;
            if (m + 2 > CLIP_BUF)
                return 0;
            if (ain)
                dst[m++] = *a;
            if (ain && !bin)
                (persp ? intersect_h : intersect)(a, b, da, db, p, &dst[m++]);
            else if (!ain && bin)
                (persp ? intersect_h : intersect)(b, a, db, da, p, &dst[m++]);
        }
        n = m;
        cur ^= 1;
    }
    if (n < 3 || n > CLIP_MAX)
        return 0;
    memcpy(out, buf[cur], (size_t)n * sizeof *out);
    if (persp)
        for (i = 0; i < n; i++)
            divide(&out[i]);
    return n;
}

/* ---- lines ---- */

/* Signed distance to clip plane p (inside >= 0): depth 0 and 1, then the x/y guard band, the
 * planes and order of hw/func/clip.c. */
static float line_plane_dist(const gs_hw_cvert *v, int p)
{
    const float g = (float)GS_HW_GUARD_PX;
    switch (p) {
    case 0:
        return v->win[2];
    case 1:
        return 1.0f - v->win[2];
    case 2:
        return v->win[0] + g;
    case 3:
        return g - v->win[0];
    case 4:
        return v->win[1] + g;
    default:
        return g - v->win[1];
    }
}

/* Move out (outside plane p, distance dout < 0) onto the plane, towards in (din >= 0). */
static void line_intersect(const gs_hw_cvert *in, gs_hw_cvert *out, float din, float dout, int p)
{
    static const int axis[6] = {2, 2, 0, 0, 1, 1};
    static const float pin[6] = {
        0.0f, 1.0f, -(float)GS_HW_GUARD_PX, (float)GS_HW_GUARD_PX, -(float)GS_HW_GUARD_PX, (float)GS_HW_GUARD_PX};
    float t = din / (din - dout);
    gs_hw_cvert r;
    int k;
    for (k = 0; k < 3; k++) {
        r.win[k] = in->win[k] + t * (out->win[k] - in->win[k]);
        r.col[k] = in->col[k] + t * (out->col[k] - in->col[k]);
    }
    r.w = 1.0f;
    r.win[axis[p]] = pin[p];
    *out = r;
}

/* Clip segment v[0] -> v[1] in place; returns 0 if nothing is left (or a coordinate is not
 * finite, as the triangle clipper drops such triangles). */
int gs_hw_clip_line(gs_hw_cvert v[2])
{
    int p, k, e;
    for (e = 0; e < 2; e++)
        for (k = 0; k < 3; k++)
            if (!isfinite(v[e].win[k]) || !isfinite(v[e].col[k]))
                return 0;
    for (p = 0; p < 6; p++) {
        float d0 = line_plane_dist(&v[0], p), d1 = line_plane_dist(&v[1], p);
        int in0 = d0 >= 0.0f, in1 = d1 >= 0.0f;
        if (in0 && in1)
            continue;
        if (!in0 && !in1)
            return 0;
        if (in0)
            line_intersect(&v[0], &v[1], d0, d1, p);
        else
            line_intersect(&v[1], &v[0], d1, d0, p);
    }
    return 1;
}

/* The perspective mode's line clipper: the homogeneous planes, inside -> outside, then the
 * divide. */
int gs_hw_clip_line_persp(gs_hw_cvert v[2], int *cut)
{
    int p, k, e;
    *cut = 0;
    for (e = 0; e < 2; e++) {
        if (!isfinite(v[e].w))
            return 0;
        for (k = 0; k < 3; k++)
            if (!isfinite(v[e].win[k]) || !isfinite(v[e].col[k]))
                return 0;
    }
    for (p = 0; p < 6; p++) {
        float d0 = plane_dist_h(&v[0], p), d1 = plane_dist_h(&v[1], p);
        int in0 = d0 >= 0.0f, in1 = d1 >= 0.0f;
        gs_hw_cvert r;
        if (in0 && in1)
            continue;
        if (!in0 && !in1)
            return 0;
        *cut = 1;
        if (in0) {
            intersect_h(&v[0], &v[1], d0, d1, p, &r);
            v[1] = r;
        } else {
            intersect_h(&v[1], &v[0], d1, d0, p, &r);
            v[0] = r;
        }
    }
    divide(&v[0]);
    divide(&v[1]);
    return 1;
}
