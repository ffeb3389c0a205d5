/*
 * The GRECO aspect pipeline: one aspect's scattering matrices from the frames it is given.
 *
 * An aspect is evaluated by a chain of terms (src/greco/aspect.c), each in its own file with its
 * own options struct and its own prepare / add / release, in this order:
 *
 *   facets          flat faces: the exact PO integral over each face's visible polygon (visibility
 *                   from the face-ID frame, occluders clipped in screen space): adds to I, and
 *                   takes those faces' pixels out of the pixel sum
 *   po              the PO pixel sum over the decoded frame (back ends: C direct, C recurrence
 *                   over a uniform sweep, OpenCL): adds to the PEC surface integral I (m^2)
 *   silhouette      the shadow-boundary term from the model's contour generator: adds to I
 *   subpixel_edges  the model's edges placed to sub-pixel accuracy: adds to I
 *   (I is turned into S = -j (2 sqrt(pi) / lambda) I here, in one place)
 *   materials       the polarimetric surface sum: replaces S by the weighted sum of the three
 *                   surface terms (their geometry, W_pq per pixel, segment and polygon)
 *   go_check        GO (pi R1 R2) at the frame's specular points: the rows' go_m2, go_kind
 *   sbr             multiple reflections (rays traced from the frame): adds to S
 *   edge_currents   equivalent edge currents (MEC, bitmap edges) and double diffraction: adds to S
 *
 * Every term prepares (reads the frames, extracts its geometry) before any term adds, so a term
 * may use what an earlier term prepared (materials uses the decoded frame, the contour and the
 * edge polygons).  Adding a term is one file and one line in the chain.
 *
 * The chain calls no renderer: the caller (src/run/, gs_rcs_run and the one-aspect evaluator)
 * renders the frames the chain asks for (gs_aspect_frames_wanted: the normal frame, and the
 * material ID pass with gs_aspect_id_classes) and hands them down in gs_aspect_in.
 *
 * Validity.  Each term states the regime its formula holds in and checks it per aspect from what
 * it measures; outside it the term is faded out smoothly or dropped, never extrapolated, and a
 * GS_WARN_* bit says so in the aspect's rows (gs_rcs_row.warnings):
 *   po              the target's largest dimension against the wavelength: PO is a high-frequency
 *                   method; below GS_PO_MIN_SIZE_WAVELENGTHS it is still summed (it is the base of
 *                   the chain) but the rows carry GS_WARN_PO_SIZE.  The pixels per wavelength used:
 *                   below GS_PO_MIN_PPW the rows carry GS_WARN_PO_PPW.  A frame under GS_PO_MIN_RES
 *                   pixels across (an electrically small target) asks for GS_ASPECT_FINE_RES.
 *   silhouette      k R, R the radius of curvature of the contour's normal section along the radar
 *                   direction, per contour segment: the term is the asymptotic form of the band's
 *                   integral for k R >> 1; it is weighted by the quintic smoothstep from 0 at
 *                   k R = GS_SIL_KR0 to 1 at GS_SIL_KR1, and the silhouette window of the pixel sum
 *                   is faded with it (by the contour's mean weight), so a faded term leaves the
 *                   plain tangent-plane sum.  GS_WARN_SILHOUETTE_KR.  A faded aspect asks for a frame
 *                   of at least GS_ASPECT_FINE_RES pixels across (gs_aspect_out.want_res): the
 *                   pixel sum then has to resolve the shadow boundary itself.
 *   subpixel_edges  the pixel is the unit the corrections are placed in: below GS_SUBPIX_MIN_PPW
 *                   pixels per wavelength the term is dropped.  GS_WARN_SUBPIX_PPW.
 */
#ifndef GRECOSIM_ASPECT_H
#define GRECOSIM_ASPECT_H

#include <complex.h>

#include "grecosim/greco.h"

/* ---- each term's options ---- */

#define GS_FACETS_AUTO 0   /* flat faces exact, curved faces by pixels (default) */
#define GS_FACETS_EXACT 1  /* as auto, but an error where the facet path cannot run (no face-ID frame) */
#define GS_FACETS_PIXELS 2 /* every face by the pixel sum (flat faces still never tapered) */
typedef struct gs_facet_opts {
    int mode;                  /* GS_FACETS_AUTO (default), GS_FACETS_EXACT or GS_FACETS_PIXELS */
} gs_facet_opts;

typedef struct gs_po_opts {
    gs_quad quad;              /* GS_QUAD_SINC (default) or GS_QUAD_PLAIN */
    int compute;               /* GS_COMPUTE_C (default) or GS_COMPUTE_OPENCL */
    int sweep_direct;          /* 1: the per-frequency direct sum even for a uniform sweep (the pixel sum
                                  and the facet term's); 0 (default): the recurrences
                                  (gs_po_integral_sweep, the facet phasors) from 4 frequencies on */
} gs_po_opts;

typedef struct gs_silhouette_opts {
    int on;                    /* 1 (default): the silhouette term and window (with GS_QUAD_SINC) */
} gs_silhouette_opts;

typedef struct gs_subpixel_edges_opts {
    int on;                    /* 1 (default): model edges to sub-pixel accuracy (with GS_QUAD_SINC) */
} gs_subpixel_edges_opts;

typedef struct gs_materials_opts {
    const gs_material *mats;   /* indexed by the mesh's material id (mesh->nmats entries), or NULL
                                  (default): every face PEC */
} gs_materials_opts;

typedef struct gs_go_check_opts {
    int on;                    /* 1: GO estimate at the specular pixels; 0 (default) */
} gs_go_check_opts;

typedef struct gs_tracer gs_tracer;
typedef struct gs_sbr_opts {
    int bounces;               /* reflections traced: 1 (default) PO only, 2..GS_SBR_MAX_BOUNCES */
    int tracer;                /* gs_tracer_kind (bvh.h): GS_TRACER_AUTO (default), _BVH, _EMBREE */
    double rays_per_wavelength;/* launch density along each screen axis at the highest frequency;
                                  default GS_SBR_RAYS_PER_WAVELENGTH */
} gs_sbr_opts;

typedef struct gs_edge_currents_opts {
    int mode;                  /* GS_EDGES_MEC (default: on the model's edges, none where it has none),
                                  GS_EDGES_BITMAP (edges found in the image), GS_EDGES_NONE */
    int first_order;           /* 1: MEC without the double diffraction across flat faces; 0 (default) */
} gs_edge_currents_opts;

/* The chain's options: one struct per term. */
typedef struct gs_aspect_opts {
    gs_facet_opts facets;
    gs_po_opts po;
    gs_silhouette_opts silhouette;
    gs_subpixel_edges_opts subpixel_edges;
    gs_materials_opts materials;
    gs_go_check_opts go_check;
    gs_sbr_opts sbr;
    gs_edge_currents_opts edge_currents;
} gs_aspect_opts;

/* The defaults, which are the rcs command's. */
void gs_aspect_opts_init(gs_aspect_opts *o);

/* ---- validity ---- */
#define GS_PO_MIN_SIZE_WAVELENGTHS 1.0 /* largest dimension of the target, wavelengths */
#define GS_PO_MIN_PPW 4.0              /* pixels per wavelength of the pixel sum */
#define GS_SIL_KR0 5.0                 /* silhouette weight 0 at and below this k R */
#define GS_SIL_KR1 15.0                /* silhouette weight 1 at and above this k R */
#define GS_ASPECT_FINE_RES 256         /* pixels across the frame asked for where the pixel sum must
                                          resolve the target itself (a faded silhouette term, or a
                                          frame under GS_PO_MIN_RES pixels across) */
#define GS_PO_MIN_RES 32               /* pixels across the frame below which the pixel sum asks for
                                          GS_ASPECT_FINE_RES (a target under 2 wavelengths at 16 px) */
#define GS_SUBPIX_MIN_PPW 2.0          /* pixels per wavelength of the sub-pixel edges */

/* Bits of gs_rcs_row.warnings: which terms left their regime at the row's aspect and frequency. */
#define GS_WARN_PO_SIZE 1u          /* target smaller than GS_PO_MIN_SIZE_WAVELENGTHS */
#define GS_WARN_PO_PPW 2u           /* pixel sum below GS_PO_MIN_PPW pixels per wavelength */
#define GS_WARN_SILHOUETTE_KR 4u    /* silhouette term faded (k R below GS_SIL_KR1 on some segment) */
#define GS_WARN_SUBPIX_PPW 8u       /* sub-pixel edges dropped (below GS_SUBPIX_MIN_PPW) */
#define GS_WARN_PO_RES 16u         /* frame under GS_PO_MIN_RES pixels across: drawn again finer */
#define GS_WARN_COUNT 5
/* Name of warning bit i (0..GS_WARN_COUNT-1) as written in the CSV's warnings column. */
const char *gs_warn_name(int i);
/* The names of the bits set in w, joined by sep, into buf (empty for none). */
void gs_warn_join(unsigned w, const char *sep, char *buf, size_t n);
/* "what was measured against which limit" for bit i, e.g. "silhouette term: k R down to 1.12
 * (holds from 15): faded" */
void gs_warn_describe(int i, double measured, char *buf, size_t n);

/* What the chain measured over the aspects it evaluated (for one message per term and cause). */
typedef struct gs_aspect_measures {
    unsigned warnings;         /* union of the rows' bits */
    double size_wavelengths;   /* smallest target size seen, wavelengths (GS_WARN_PO_SIZE) */
    double ppw;                /* fewest pixels per wavelength seen (GS_WARN_PO_PPW, _SUBPIX_PPW) */
    double sil_kr;             /* smallest k R of a faded silhouette segment (GS_WARN_SILHOUETTE_KR) */
    double px;                 /* fewest pixels across a first frame (GS_WARN_PO_RES) */
} gs_aspect_measures;
void gs_aspect_measures_init(gs_aspect_measures *m);
void gs_aspect_measures_merge(gs_aspect_measures *into, const gs_aspect_measures *from);
/* The measured value behind warning bit i. */
double gs_aspect_measures_value(const gs_aspect_measures *m, int i);

/* ---- the chain ---- */

#define GS_FRAME_NORMAL 1u /* the GRECO frame: colour = normal, z = depth */
#define GS_FRAME_ID 2u     /* the material ID pass (include/grecosim/idpass.h) */
#define GS_FRAME_FACES 4u  /* the face-ID frame (colour-index mode, gs_idpass_render_faces) */

/* What the chain is given for one aspect. */
typedef struct gs_aspect_in {
    double theta_deg, phi_deg; /* the aspect, as the rows give it */
    const gs_view *v;          /* the aspect's view */
    const gs_frame *fb;        /* the normal frame */
    const int16_t *id_class;   /* GS_FRAME_ID: the material class of each pixel of fb (-1 uncovered),
                                  decoded from the ID frame by the caller; NULL otherwise */
    const int32_t *face_id;    /* GS_FRAME_FACES: the face shown at each pixel of fb (-1 none), from the
                                  face-ID frame; NULL otherwise (or where the renderer has no
                                  colour-index mode: the facet term then leaves every face to pixels) */
    const double *freq_hz;     /* nfreq frequencies, Hz */
    size_t nfreq;
    int uniform;               /* 1: freq_hz[i] = f0_hz + i df_hz (a START:STOP:STEP sweep) */
    double f0_hz, df_hz;
    double freq_max_hz;        /* the highest frequency of the job (edge sampling, ray density) */
    int threads;               /* threads for the frame-wide work (decode, pixel sums) */
    /* ---- bistatic (include/grecosim/bistatic.h): theta_deg, phi_deg, v and fb are the
     * transmitter's ---- */
    int bistatic;              /* 1: the receiver is at (rx_theta_deg, rx_phi_deg) and seen in fb_rx */
    double rx_theta_deg, rx_phi_deg;
    const gs_view *v_rx;       /* the receiver's view and frame (visibility) */
    const gs_frame *fb_rx;
} gs_aspect_in;

/* Host time of one evaluation, seconds. */
typedef struct gs_aspect_times {
    double prepare_s;          /* every term's prepare but sbr's: decoding, contours, edges */
    double trace_s;            /* sbr's prepare: the rays */
    double add_s;              /* every term's add: the sums */
} gs_aspect_times;

/* What one evaluation gives besides the rows. */
typedef struct gs_aspect_out {
    int want_res;              /* > 0: the chain asks for the aspect again on a frame of at least this
                                  many pixels across its larger extent (a faded silhouette term) */
    gs_aspect_measures meas;   /* this aspect's measures */
    gs_aspect_times times;
} gs_aspect_out;

/* One evaluator: the chain's term states and buffers, for one thread.  gs_aspect_open gives it
 * for mesh (which must outlive it) with options o (copied); tracer: the rays' shared tracer for
 * o->sbr.bounces >= 2 (gs_tracer_open), else NULL.  Closed by gs_aspect_close. */
typedef struct gs_aspect gs_aspect;
gs_status gs_aspect_open(gs_aspect **a, const gs_mesh *mesh, const gs_aspect_opts *o, const gs_tracer *tracer,
                         gs_err *err);
void gs_aspect_close(gs_aspect *a);
/* The frames the chain needs (GS_FRAME_* bits). */
unsigned gs_aspect_frames_wanted(const gs_aspect *a);
/* For GS_FRAME_ID: the class of each face (mesh->nfaces entries) and the class count. */
void gs_aspect_id_classes(const gs_aspect *a, const uint16_t **face_class, int *nclass);
/*
 * PURPOSE  Evaluate the chain at one aspect.
 * INPUT    in: the frames and the frequencies.
 * OUTPUT   rows[0..nfreq-1]: theta, phi (in's), freq, S, go_m2, go_kind, warnings (the
 *          rest zero).  out (may be NULL): measures, times, want_res.
 *          GS_ERR_* of the terms (an OpenCL platform missing, out of memory, a bad option).
 */
gs_status gs_aspect_eval(gs_aspect *a, const gs_aspect_in *in, gs_rcs_row *rows, gs_aspect_out *out, gs_err *err);

/* The per-pixel channel of the last evaluation: each covered pixel's PO pixel-sum term (m^2) at
 * frequency f, 0 elsewhere, into po (fb->width * fb->height entries, row-major, row 0 bottom):
 * what the po term sums (the silhouette window faded as the last evaluation faded it). */
void gs_aspect_pixel_terms(const gs_aspect *a, double freq_hz, double complex *po);
/* (po must be zeroed by the caller; only covered pixels are written.) */
/* The decoded frame of the last evaluation (for displays of the per-pixel sum). */
const gs_po_frame *gs_aspect_po_frame(const gs_aspect *a);

/* ---- bistatic aspects ----
 * With in->bistatic the po term sums the bistatic PO of include/grecosim/bistatic.h over the
 * transmitter's and the receiver's frames, lit by one and seen by the other, in all four
 * polarisations, and subpixel_edges adds both frames' edge polygons with the bistatic phase; the
 * other terms are monostatic-only (the facet term's exact face integrals (facets pixels is
 * allowed: every face by the pixel sum), the silhouette term is an end-point form of the monostatic
 * integral, the edge currents are Michaeli's backscatter reduction, the materials' weights and
 * the rays' launch are formed for backscatter, and GO's specular points are the monostatic ones):
 * gs_aspect_eval refuses a bistatic aspect with any of them active (GS_ERR_ARG naming it), and
 * gs_aspect_opts_bistatic turns them off.  A bistatic aspect whose receiver is
 * the transmitter (the same theta and phi) is the monostatic aspect: its rows are the monostatic
 * chain's, bit for bit. */
void gs_aspect_opts_bistatic(gs_aspect_opts *o);
/* The name of the first active term of a that is monostatic-only, or NULL. */
const char *gs_aspect_monostatic_only(const gs_aspect *a);

/* The chain's term names, in order, NULL-terminated (for messages and docs). */
const char *const *gs_aspect_term_names(void);

#endif
