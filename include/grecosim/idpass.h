/*
 * The material ID pass: a second frame of the same view in which every face shows a colour code
 * for its material class instead of its normal, so that each covered pixel of the GRECO frame
 * can be given the material of the face it shows.
 *
 * The pass draws a copy of the mesh with unshared vertices whose "normals" are chosen, for this
 * view, so that the geometry engine's normal encoding (colour = 0.5 + 0.5 n_screen, renormalised)
 * lands every corner of a face of class i on one grid point of colour space: channel codes
 * (s a, s b) in e = min(colour_bits, 8) bits (s = 4 at 8 bits, 2 at 6..7, 1 below), with the
 * screen-z component positive (at least 0.31).  Positions, faces and their order are the mesh's,
 * so coverage, depth and the z test are the same as in the GRECO frame with any renderer (fast,
 * sim, osmesa).  A back face shows every code complemented (two-sided lighting); its decoded z is
 * then negative, and the host complements it back.  Decoding rounds each channel to the nearest
 * grid point (tolerance s/2 codes), which absorbs a renderer's off-by-one colour rounding.
 */
#ifndef GRECOSIM_IDPASS_H
#define GRECOSIM_IDPASS_H

#include "grecosim/render.h"

typedef struct gs_idpass {
    gs_mesh mesh;          /* the copy: 3 vertices per face of the source mesh */
    size_t src_faces;      /* faces of the source mesh the copy was built for (0: not built) */
    const gs_mesh *src;    /* the source mesh it was built for */
    gs_frame fb;           /* the last ID frame */
    int ebits, step;       /* code grid: e bits, step s */
    int ngrid;             /* grid points per axis */
    int *cell;             /* ngrid*ngrid: class of grid point (a, b), or -1 */
    int (*code)[2];        /* nclass grid points (a, b) */
    int nclass;
    gs_render_stats stats; /* the renderer's counts for the last ID frame */
    /* ---- the face-ID frame (colour-index mode, render.h) ---- */
    gs_frame ffb;          /* the last face-ID frame */
    int32_t *face;         /* per pixel of ffb: the face it shows, or -1 (gs_idpass_render_faces) */
    size_t face_cap;       /* allocated entries of face */
    gs_render_stats fstats;/* the renderer's counts for the last face-ID frame */
} gs_idpass;

void gs_idpass_init(gs_idpass *ip);
void gs_idpass_release(gs_idpass *ip);
/* How many classes the pass can tell apart at colour_bits bits. */
int gs_idpass_capacity(int colour_bits);
/*
 * PURPOSE  Render the ID frame of mesh for view v: face f shows class face_class[f] (< nclass).
 * INPUT    the same machine, mesh, view and renderer as the GRECO frame; face_class: mesh->nfaces
 *          entries.  The copy is built on the first call for a mesh and reused after (the
 *          normals are rewritten for each view).
 * OUTPUT   ip->fb.  GS_ERR_RANGE if nclass exceeds gs_idpass_capacity; the renderer's errors;
 *          GS_ERR_NOMEM.
 */
gs_status gs_idpass_render(gs_idpass *ip, const gs_machine *m, const gs_mesh *mesh, const uint16_t *face_class,
                           int nclass, const gs_view *v, gs_renderer_fn render, gs_err *err);
/* Class shown at pixel pix of ip->fb: 0..nclass-1, or -1 (uncovered, or not a code). */
int gs_idpass_class(const gs_idpass *ip, size_t pix);
/* gs_idpass_class of every pixel of ip->fb into cls (width * height entries). */
void gs_idpass_classes(const gs_idpass *ip, int16_t *cls);

/*
 * PURPOSE  The face-ID frame of mesh for view v: the face shown at each pixel, from the machine's
 *          colour-index mode (render.h: gs_render_fast_faces, gs_render_sim_faces), into ip->face.
 * INPUT    m, mesh, v: as the GRECO frame; render: a face-ID renderer (gs_renderer_fn); threads:
 *          > 1 with gs_render_fast_faces draws it in bands (gs_render_fast_faces_mt, the same frame).
 * OUTPUT   ip->ffb, ip->fstats, ip->face[width * height]: 0 .. nfaces - 1, or -1 where no face (or a
 *          code beyond the mesh, which a correct frame never has).  The renderer's errors
 *          (GS_ERR_RANGE past gs_render_face_capacity), GS_ERR_NOMEM.
 */
gs_status gs_idpass_render_faces(gs_idpass *ip, const gs_machine *m, const gs_mesh *mesh, const gs_view *v,
                                 gs_renderer_fn render, int threads, gs_err *err);
/* The face-ID renderer that goes with a GRECO renderer: gs_render_fast -> gs_render_fast_faces,
 * gs_render_sim -> gs_render_sim_faces; NULL for a renderer without a colour-index mode (OSMesa). */
gs_renderer_fn gs_idpass_face_renderer(gs_renderer_fn render);

#endif
