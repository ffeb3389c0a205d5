/*
 * Reference renderer: the same GRECO frame drawn by Mesa's OpenGL off-screen (OSMesa, llvmpipe),
 * to check grecosim's rasteriser against an independent implementation (REFERENCES section 6).
 *
 * The view, window, depth and colour encodings are those of docs/conventions.md.  Per-vertex
 * colours 0.5 + 0.5 n are computed on the host by gs_hw_transform_light (flat meshes: the face
 * normal), complemented (1 - c) for a triangle whose snapped window winding is clockwise (facing
 * as the hardware's setup decides it); lighting, culling, dithering and multisampling off, smooth
 * shading, glDepthRange(0,1), test GL_LESS, cleared to 1, faces drawn in mesh order.  The frame
 * comes back as 24-bit depth codes (OSMesaGetDepthBuffer's raw values, low 24 bits, not the
 * bit-replicated glReadPixels ones) and 8-bit colour codes, whatever the machine's formats;
 * uncovered pixels hold the clear code 2^24 - 1 and colour 0.
 *
 * Two ways to hand Mesa the vertices:
 *   gs_render_osmesa     the window x,y that the hardware's viewport snap gives (gs_hw_snap with
 *                        the machine's subpixel_bits, so on llvmpipe's 1/256 grid too), window
 *                        depth from gs_hw_transform_light; GL matrices identity (NDC on the
 *                        host, in double).  Both renderers then see the same triangles, and what
 *                        differs is rasterisation and interpolation alone.
 *   gs_render_osmesa_gl  object metres through GL matrices: modelview = gs_view_state's xform,
 *                        projection = its viewport scale/offset composed with window -> NDC.
 *                        llvmpipe builds the depth plane from the unsnapped float positions
 *                        while grecosim's hardware uses the snapped ones: on steep surfaces the
 *                        depths then differ by up to (depth slope per pixel) / 2^(subpixel+1).
 */
#ifndef GRECOSIM_OSMESA_H
#define GRECOSIM_OSMESA_H

#include <stddef.h>
#include <stdint.h>

#include "grecosim/render.h"

/* A gs_renderer_fn.  m: its subpixel_bits decide snapping and facing; its z_bits and
 * colour_bits are ignored (the frame is z 24, colour 8).  fb: zero-initialised or an earlier
 * frame (released and reallocated).  stats (may be NULL): tris_in faces, tris_setup triangles
 * sent to GL, fragments and writes the covered pixels of the result.
 * Errors: GS_ERR_RANGE for a bad view size, GS_ERR_ARG for a face index out of range or a build
 * without OSMesa ("renderer osmesa: this build has no OSMesa (install libosmesa6-dev)"),
 * GS_ERR_INTERNAL if the context cannot be created or has no 24-bit depth, GS_ERR_NOMEM. */
gs_status gs_render_osmesa(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                           gs_render_stats *stats, gs_err *err);

gs_status gs_render_osmesa_gl(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                              gs_render_stats *stats, gs_err *err);

/* "GL_VERSION; GL_RENDERER" of an OSMesa context (created once, 1x1, and destroyed), in a static
 * buffer; NULL in a build without OSMesa or if no context can be created.  Not thread-safe. */
/* The face-ID frames of the two (render.h: the bytes of f + 1 in R, G, B, flat, 8 bits a channel). */
gs_status gs_render_osmesa_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                 gs_render_stats *stats, gs_err *err);
gs_status gs_render_osmesa_gl_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                    gs_render_stats *stats, gs_err *err);
const char *gs_osmesa_version(void);

/* llvmpipe evaluates the depth plane in float (24-bit mantissa): at 24 bits a depth code near
 * 2^24 carries the rounding of each term, measured up to 6 LSB on flat faces.  Differences up to
 * this many LSB count as float rounding; beyond it gs_frame_diff gives them as a sample shift. */
#define GS_CMP_DEPTH_FLOAT_LSB 8.0

/* Differences between two frames of the same view (e.g. grecosim's and OSMesa's). */
typedef struct gs_frame_diff {
    size_t covered_a, covered_b, both;  /* pixels covered by a, by b, by both */
    size_t only_a, only_b;              /* covered by one and not the other */
    size_t only_edge;                   /* only-one pixels on the coverage edge of both images: a
                                           neighbour (8-connected) uncovered in the image that covers
                                           it and one covered in the image that does not */
    int depth_bits;                     /* depth differences are LSB of this many bits (the finer) */
    double depth_max_lsb;               /* over pixels both cover (codes rescaled if the formats differ) */
    double depth_mean_lsb;
    size_t depth_over1;                 /* pixels both cover with more than 1 LSB difference */
    size_t depth_over_float;            /* pixels both cover with more than GS_CMP_DEPTH_FLOAT_LSB */
    double depth_excess_px;             /* over those: largest (difference - GS_CMP_DEPTH_FLOAT_LSB) /
                                           local depth slope (LSB per
                                           pixel, the largest step to a 4-neighbour both cover, in a or
                                           b): the sample shift, in pixels, that would explain the
                                           excess; INFINITY where the slope is 0 */
    unsigned colour_max[3];             /* per channel, codes scaled to 8 bits, over pixels both cover */
    double colour_mean[3];
    size_t colour_over1;                /* pixels both cover with a channel differing by more than 1 */
    double psnr_db;                     /* of the colour images (8-bit scale, every pixel and channel);
                                           INFINITY if identical */
} gs_frame_diff;

/* Compare frames a and b of the same size (GS_ERR_ARG otherwise; formats may differ). */
gs_status gs_frame_compare(const gs_frame *a, const gs_frame *b, gs_frame_diff *d, gs_err *err);

#endif
