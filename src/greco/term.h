/*
 * The aspect pipeline's term interface (internal to src/greco): a term is a struct of functions,
 * chained in one place (aspect.c's chain[]), as softpipe chains its stages.
 *
 * Per aspect the chain runs every active term's prepare in order, then every active term's add
 * in order; the PEC surface integral I (ctx->ipo) is turned into the rows' S after the surface
 * terms' adds (stage GS_TERM_SURFACE) and before the others' (GS_TERM_S).
 */
#ifndef GRECOSIM_TERM_H
#define GRECOSIM_TERM_H

#include "grecosim/aspect.h"

/* What the terms of one aspect share.  Owned by the evaluator; reset per aspect. */
typedef struct gs_aspect_ctx {
    const gs_mesh *mesh;
    const gs_aspect_opts *o;
    const gs_tracer *tracer;   /* sbr's shared tracer, or NULL */
    const gs_aspect_in *in;    /* this aspect's frames and frequencies */
    int model;                 /* the quadrature takes model terms (GS_QUAD_SINC) */
    gs_po_frame pf;            /* the decoded frame (po's prepare) */
    gs_po_frame pf_plain;      /* the frame decoded without the window (gs_aspect_plain_frame) */
    int has_plain;             /* pf_plain is this aspect's */
    const gs_rim *rim;         /* the contour (silhouette's prepare), or NULL when off */
    const gs_edgefix *ef;      /* the edge polygons (subpixel_edges' prepare), or NULL when off */
    double *sil_fade;          /* nfreq weights of the silhouette term and window in [0, 1] (silhouette's
                                  prepare), or NULL: 1 at every frequency */
    int sil_partial;           /* some sil_fade is below 1 */
    unsigned char *subpix_on;  /* nfreq flags: the sub-pixel edges hold at this frequency */
    int polarimetric;          /* materials are active: the surface terms add nothing to ipo */
    const unsigned char *pixmap; /* width * height GS_PIX_* bits (facets' prepare), or NULL */
    int all_flat;              /* every face of the mesh is flat (facets' prepare): no taper at all */
    const unsigned char *facet_face; /* nfaces: 1 where the facet term integrates the face exactly
                                  (facets' prepare), or NULL */
    const void *facet_state;   /* the facet term's state when it integrates faces (for materials) */
    double complex *ipo;       /* nfreq PEC surface integral, m^2 */
    gs_rcs_row *rows;          /* nfreq rows */
    gs_aspect_out *out;        /* measures, want_res */
    double *freqs;             /* a copy of the last aspect's nfreq frequencies, Hz */
    size_t nfreq;
    size_t cap;                /* allocated length of sil_fade, subpix_on, ipo, freqs */
    int bistatic;              /* this aspect is bistatic (in->bistatic, receiver not the transmitter):
                                  po fills ibi, from which the rows' S are formed */
    double complex *ibi;       /* 4 nfreq bistatic surface integrals I_pq, m^2 ([4 f + gs_pol]) */
} gs_aspect_ctx;

#define GS_TERM_SURFACE 0 /* adds to ctx->ipo */
#define GS_TERM_S 1       /* adds to (or sets) the rows' S */

typedef struct gs_term {
    const char *name;
    int stage;                 /* GS_TERM_SURFACE or GS_TERM_S */
    size_t state_size;         /* bytes of the term's per-evaluator state (zeroed at open) */
    /* 1 if the term takes part with these options and mesh */
    int (*active)(const gs_aspect_opts *o, const gs_mesh *mesh);
    /* per evaluator: set up the state (may be NULL) */
    gs_status (*open)(void *state, const gs_mesh *mesh, const gs_aspect_opts *o, gs_err *err);
    /* per aspect: read the frames, extract what the term needs (may be NULL) */
    gs_status (*prepare)(void *state, gs_aspect_ctx *c, gs_err *err);
    /* per aspect: add the term's contribution (may be NULL) */
    gs_status (*add)(void *state, gs_aspect_ctx *c, gs_err *err);
    /* per evaluator: free the state (may be NULL) */
    void (*release)(void *state);
} gs_term;

/* The terms, one file each (term_*.c). */
extern const gs_term gs_term_facets, gs_term_po, gs_term_silhouette, gs_term_subpixel_edges, gs_term_materials, gs_term_go_check,
    gs_term_sbr, gs_term_edge_currents;

/* The facet term wants the face-ID frame (aspect.c asks it for gs_aspect_frames_wanted); it
 * integrates every face given that frame (every face is flat and the options let it). */
int gs_term_facets_wants_frame(const void *state);
int gs_term_facets_covers_all(const void *state, const gs_aspect_opts *o);
/* With materials: the facet term's faces with their materials' weights, added to the rows' S
 * (the materials term calls it after its pixel sum). */
gs_status gs_term_facets_add_pol(const void *state, gs_aspect_ctx *c, const gs_po_mat *pm, gs_err *err);
/* The frame decoded with the facet term's pixel map (po's prepare, gs_aspect_plain_frame). */
gs_status gs_aspect_decode(gs_aspect_ctx *c, gs_po_frame *pf, int window, gs_err *err);

/* The materials term's ID pass classes (aspect.c asks it for gs_aspect_id_classes). */
int gs_term_materials_classes(const void *state, const uint16_t **face_class);

/* The frame decoded without the silhouette window (for a faded silhouette term: the window drops
 * the pixels it weights 0), decoded on the first call of an aspect. */
gs_status gs_aspect_plain_frame(gs_aspect_ctx *c, const gs_po_frame **pf, gs_err *err);

/* The quintic smoothstep of t clamped to [0, 1]. */
static inline double gs_smooth5(double t)
{
    if (t <= 0)
        return 0;
    if (t >= 1)
        return 1;
    return t * t * t * (t * (6 * t - 15) + 10);
}

#endif
