/*
 * The accelerator's functional arithmetic (hw/func/): every number the hardware computes, written
 * once.  The fast renderer chains these calls directly; the cycle-level model (next issue) calls
 * the very same functions from its timed boxes, so both produce identical buffers by construction.
 *
 * Pipeline and the units each stage works in:
 *   host vertex (object metres, float)        -> gs_hw_transform_light  -> gs_hw_cvert
 *   gs_hw_cvert (window coords, float)        -> gs_hw_clip_triangle    -> polygon of gs_hw_cvert
 *   gs_hw_cvert                               -> gs_hw_snap             -> gs_hw_wvert (fixed point)
 *   3 x gs_hw_wvert                           -> gs_hw_setup            -> gs_hw_tri (edge + plane eqs)
 *   gs_hw_tri, row y                          -> gs_hw_edge_span        -> covered x range of the row
 *   gs_hw_tri, pixel (x,y)                    -> gs_hw_frag             -> depth code, colour codes
 *   fragment                                  -> gs_hw_zwrite           -> frame buffer / z-buffer
 *
 * Window coordinates: x to the right, y up, in pixels; pixel (i,j) covers [i,i+1) x [j,j+1) and is
 * sampled at its centre (i+0.5, j+0.5).  Row 0 of the buffers is the bottom row (y = 0).
 * Window depth: 0 nearest the radar, 1 farthest; the z-buffer test is LESS; clear = all ones.
 */
#ifndef GRECOSIM_HW_H
#define GRECOSIM_HW_H

#include "grecosim/common.h"
#include "grecosim/machine.h"

/* Largest viewport side (pixels) and the clipper's x/y guard band (pixels either side of the
 * viewport origin): with subpixel_bits <= 8 edge functions stay below 2^49 and the plane
 * numerators below 2^99 (computed in 128 bits where a triangle's ranges do not allow 64: see
 * gs_hw_plane_eq); see hw/func/clip.c. */
#define GS_HW_MAX_VIEWPORT 8192
#define GS_HW_GUARD_PX 16384

/* Register state written by the host driver (the cycle model carries these as tagged state
 * writes in the command stream). */
typedef struct gs_hw_state {
    int width, height;       /* viewport, pixels */
    float xform[3][4];       /* object metres -> screen metres: rows are screen x, y, z; column 3
                                is the translation */
    float nxform[3][3];      /* object normal -> screen normal (the rotation part) */
    float vp_scale[3];       /* screen metres -> window: x,y in pixels, z in window depth */
    float vp_off[3];         /*   win = vp_scale * screen + vp_off, per axis */
    int two_sided;           /* 1: back-facing triangles show the negated normal */
    int perspective;         /* 1: perspective projection (MODE GS_MODE_PERSPECTIVE): the eye at
                                the screen origin looking along screen -z, w = -screen z; window
                                x,y = (vp_scale * screen + vp_off * w) / w, window depth =
                                (vp_scale[2] * screen z + vp_off[2]) / w (see gs_hw_transform_light) */
    int colour_index;        /* 1: colour-index mode (MODE GS_MODE_COLOUR_INDEX): a vertex's col[0]
                                is an integer index, snapped by gs_hw_snap_index and drawn flat */
} gs_hw_state;

/* Vertex after transform and lighting, in window coordinates (orthographic: w = 1).  In the
 * perspective mode the geometry engine's output is homogeneous: win holds window x, y, depth
 * times w until the clipper divides (its output is window coordinates again, w = 1). */
typedef struct gs_hw_cvert {
    float win[3];            /* x, y pixels; z window depth (0 near .. 1 far); times w before the divide */
    float w;                 /* homogeneous w: 1 orthographic; the eye distance along -z (m) in perspective */
    float col[3];            /* encoded normal colour, each channel in [0,1] */
} gs_hw_cvert;

/* Vertex snapped to the rasteriser's fixed-point formats. */
typedef struct gs_hw_wvert {
    int32_t x, y;            /* pixels * 2^subpixel_bits */
    int64_t z;               /* depth code * 2^z_frac_bits (code 0 .. 2^z_bits - 1) */
    int32_t c[3];            /* colour code * 2^colour_frac_bits (code 0 .. 2^colour_bits - 1) */
} gs_hw_wvert;

/* A set-up triangle: edge functions and plane equations, all integer. */
typedef struct gs_hw_tri {
    /* Edge function i indexed by pixel: ea[i]*x + eb[i]*y + ec[i] is twice the edge function (in
     * sub-pixel units squared) at the centre of pixel (x, y).  The centre is inside when every
     * edge function is > 0, or == 0 on a top or left edge (top-left rule, as Direct3D). */
    int64_t ea[3], eb[3], ec[3];
    int64_t ebias[3];        /* 0 for top/left edges, -1 otherwise: inside <=> E_i + ebias >= 0 */
    int xmin, xmax, ymin, ymax; /* pixel bounding box, clamped to the viewport (inclusive) */
    /* Plane equations evaluated at pixel centres: v(i,j) = v0 + dvdx*i + dvdy*j (exact integer
     * iteration, the way a span processor's DDA adds the slope each pixel), fixed point with
     * z_frac_bits / colour_frac_bits below the LSB.  The coefficients are kept modulo 2^64: a
     * sliver's slope may exceed int64, yet the value is exact at every covered sample. */
    int64_t z0, dzdx, dzdy;
    int64_t c0[3], dcdx[3], dcdy[3];
    int back;                /* 1 if the triangle faces away (clockwise in window) */
} gs_hw_tri;

/* The frame buffer and z-buffer, as read back to the host. */
typedef struct gs_frame {
    int width, height;
    int z_bits, colour_bits;
    uint32_t *z;             /* width*height depth codes, row 0 bottom; clear = 2^z_bits - 1 */
    uint16_t *rgb;           /* 3*width*height colour codes (R,G,B per pixel), clear = 0 */
} gs_frame;

/* --- the units --- */

/* Geometry engine: transform position and normal (float, as the era's engines), encode the
 * screen-space normal n into colour col = 0.5 + 0.5 n (a bias ahead of the lighting clamp, so
 * negative components survive; see docs/conventions.md for the decode error). */
void gs_hw_transform_light(const gs_hw_state *st, const float pos[3], const float nrm[3],
                           gs_hw_cvert *out);

/* Geometry engine with lighting off: transform the position as gs_hw_transform_light does, pass
 * the host's colour (clamped to [0,1]). */
void gs_hw_transform_colour(const gs_hw_state *st, const float pos[3], const float col[3], gs_hw_cvert *out);

/* Geometry engine in colour-index mode: transform the position as gs_hw_transform_light does
 * (the same bits), carry the index (an integer 0 .. 2^24 - 1, exact in float) in col[0], and 0 in
 * col[1], col[2].  A value outside that range or not finite is clamped (NaN to 0). */
void gs_hw_transform_index(const gs_hw_state *st, const float pos[3], float index, gs_hw_cvert *out);

/* Clipper: clip triangle v[0..2] to the window guard band and depth [0,1]; writes a convex
 * polygon of 0..9 vertices into out (fan order), returns the count.  With st->perspective the
 * planes are homogeneous (0 <= Z <= w, the near plane being Z = 0, |X|,|Y| <= G w), and every
 * output vertex is divided by its w: window coordinates, w = 1. */
int gs_hw_clip_triangle(const gs_hw_state *st, const gs_hw_cvert v[3], gs_hw_cvert out[9]);
/* The same, and *cut = 1 when a plane actually cut the triangle (not trivially accepted). */
int gs_hw_clip_triangle_cut(const gs_hw_state *st, const gs_hw_cvert v[3], gs_hw_cvert out[9], int *cut);

/* 1 if vertex v is finite and inside every clip plane; gs_hw_clip_triangle returns a triangle of
 * three such vertices unchanged (3 vertices, the same bits). */
int gs_hw_clip_inside(const gs_hw_cvert *v);

/* Line clipper: clip segment v[0] -> v[1] in place to depth 0..1, then to the x/y guard band, each
 * cut from the inside end towards the outside one with the cut coordinate set exactly onto the
 * plane; returns 0 if nothing is left or a coordinate is not finite. */
int gs_hw_clip_line(gs_hw_cvert v[2]);
/* The line clipper in the homogeneous planes of the perspective mode, then the divide (window
 * coordinates out, w = 1); the same rules otherwise; *cut = 1 when a plane cut the line. */
int gs_hw_clip_line_persp(gs_hw_cvert v[2], int *cut);

/* Viewport snap: float window vertex to fixed point (round to nearest). */
void gs_hw_snap(const gs_machine *m, const gs_hw_cvert *in, gs_hw_wvert *out);

/* Its two halves: x, y, z alone; the colour codes of col alone (gs_hw_snap = both). */
void gs_hw_snap_pos(const gs_machine *m, const gs_hw_cvert *in, gs_hw_wvert *out);
void gs_hw_snap_colour(const gs_machine *m, const float col[3], int32_t c[3]);

/* Index bits a frame of machine m holds in colour-index mode: min(index_bits, 3 colour_bits). */
int gs_hw_index_bits(const gs_machine *m);
/* Viewport snap in colour-index mode: x, y, z as gs_hw_snap; the index i = col[0] (truncated,
 * clamped to 0 .. 2^gs_hw_index_bits - 1) packed into the colour codes, low bits first:
 * c[k] = ((i >> (k colour_bits)) & (2^colour_bits - 1)) 2^colour_frac_bits. */
void gs_hw_snap_index(const gs_machine *m, const gs_hw_cvert *in, gs_hw_wvert *out);
/* gs_hw_snap_index's colour codes of index f alone (gs_hw_snap_index = gs_hw_snap_pos + these). */
void gs_hw_index_codes(const gs_machine *m, float f, int32_t c[3]);
/* The index packed in colour codes rgb (gs_hw_snap_index's packing), as the host decodes it. */
uint32_t gs_hw_decode_index(const gs_machine *m, const uint16_t rgb[3]);

/* Polygon setup.  Returns 1 if the triangle may cover pixels, 0 if it is degenerate or outside
 * the viewport.  Two-sided: a back-facing triangle's colours are complemented (the negated
 * normal) when st->two_sided.  Colour-index mode (st->colour_index): flat, the colour planes
 * constant at v[0]'s codes (zero slopes, no complement), so every fragment shows v[0]'s index. */
int gs_hw_setup(const gs_machine *m, const gs_hw_state *st, const gs_hw_wvert v[3], gs_hw_tri *t);

/* One attribute's plane equation as gs_hw_setup computes it (hw/func/setup.c: the rounding, the
 * anchor pixel (ic, jc), the range analysis).  X, Y: the CCW vertices (sub-pixel units, within
 * the guard band); V: their fixed-point values (0 .. 2^48 - 1); area2 > 0 twice the area; s the
 * subpixel bits.  path: GS_HW_PLANE_AUTO takes 64-bit arithmetic where the triangle's ranges
 * allow it, else 128-bit; GS_HW_PLANE_64 returns 0 where they do not; GS_HW_PLANE_128 always
 * 128-bit.  Returns the path taken (64 or 128), and *v0, *dvdx, *dvdy (modulo 2^64). */
enum { GS_HW_PLANE_AUTO = 0, GS_HW_PLANE_64 = 64, GS_HW_PLANE_128 = 128 };
int gs_hw_plane_eq(const int64_t X[3], const int64_t Y[3], const int64_t V[3], int64_t area2, int s, int64_t ic,
                   int64_t jc, int path, int64_t *v0, int64_t *dvdx, int64_t *dvdy);

/* Edge processor (edge.c): walks the triangle's edges at row y; the covered pixels of the row are
 * x0..x1 inclusive; returns 0 if none. */
int gs_hw_edge_span(const gs_hw_tri *t, int y, int *x0, int *x1);

/* Span processor: depth code and colour codes of pixel (x,y) (which must be covered). */
void gs_hw_frag(const gs_machine *m, const gs_hw_tri *t, int x, int y, uint32_t *z, uint16_t rgb[3]);

/* Image engine: z test LESS and write; returns 1 if the fragment was written. */
int gs_hw_zwrite(gs_frame *fb, int x, int y, uint32_t z, const uint16_t rgb[3]);

/* Span processor + image engines for a whole span, the same arithmetic as gs_hw_frag and
 * gs_hw_zwrite pixel by pixel (used by the fast path); returns fragments written. */
int gs_hw_raster_span(const gs_machine *m, const gs_hw_tri *t, int y, int x0, int x1, gs_frame *fb);

/* --- buffers --- */
gs_status gs_frame_alloc(gs_frame *fb, int width, int height, const gs_machine *m);
void gs_frame_clear(gs_frame *fb);
void gs_frame_release(gs_frame *fb);
uint32_t gs_frame_zclear(const gs_frame *fb);           /* 2^z_bits - 1 */
static inline int gs_frame_covered(const gs_frame *fb, size_t pix) { return fb->z[pix] != gs_frame_zclear(fb); }

/* --- decoding on the host (the documented formats) --- */
/* Window depth in [0,1] of a depth code. */
double gs_hw_decode_depth(const gs_frame *fb, uint32_t code);
/* Unit screen-space normal from the colour codes of pixel pix (2c/(2^bits-1) - 1, renormalised). */
void gs_hw_decode_normal(const gs_frame *fb, size_t pix, double n[3]);

#endif
