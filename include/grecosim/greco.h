/*
 * GRECO back-end: physical optics summed over the read-back frame and z-buffer.
 *
 * For a perfectly conducting target, monostatic PO (REFERENCES section 2):
 *   I(f)  = sum over covered pixels of D^2 e^{j 2 k h_p} Q_p          (m^2)
 *   sigma = (4 pi / lambda^2) |I|^2
 * with Q_p = 1 for the plain pixel sum and Q_p = sinc(k D n_x/n_z) sinc(k D n_y/n_z) for the
 * tangent-plane (pixel-facet) quadrature, n the decoded screen-space normal.
 * Scattering amplitude (sigma = |S|^2), backscatter alignment: S_VV = S_HH = -j (2 sqrt(pi)/lambda) I,
 * S_HV = S_VH = 0 for PEC.
 */
#ifndef GRECOSIM_GRECO_H
#define GRECOSIM_GRECO_H

#include <complex.h>

#include "grecosim/material.h"
#include "grecosim/render.h"

typedef enum gs_quad { GS_QUAD_SINC = 0, GS_QUAD_PLAIN = 1 } gs_quad;

typedef enum gs_pol { GS_POL_VV = 0, GS_POL_HH = 1, GS_POL_HV = 2, GS_POL_VH = 3 } gs_pol;
#define GS_NPOL 4
const char *gs_pol_name(gs_pol p);

/* Monostatic scattering matrix (sigma_pq = |S_pq|^2, m^2), p = receive, q = transmit. */
typedef struct gs_smatrix {
    double complex s[GS_NPOL]; /* indexed by gs_pol, units m (sqrt of m^2) */
} gs_smatrix;

/* Per-pixel quantities decoded from the frame, compacted to the covered pixels.  Built once per
 * frame and reused for every frequency.  Owner: gs_po_frame_*; released by gs_po_frame_release. */
typedef struct gs_po_frame {
    size_t n;          /* covered pixels */
    double pixel_m;    /* D */
    double *h_m;       /* n heights toward the radar, m */
    double *sx, *sy;   /* n slopes n_x/n_z, n_y/n_z of the tangent plane (dimensionless) */
    double *w;         /* n silhouette-window weights in [0,1], or NULL (all 1) */
    size_t *pix;       /* n pixel indices in the frame (row-major, row 0 bottom) of the entries */
    size_t cap;        /* allocated length of the arrays (reused from frame to frame) */
    int has_w;         /* w is valid for this frame */
} gs_po_frame;

/* The silhouette window: on curved surfaces the pixel sum is tapered smoothly to zero between
 * n_z = GS_PO_WIN_NZ1 and n_z = GS_PO_WIN_NZ0 (a quintic smoothstep), and the tapered-away band
 * at the silhouette is accounted for by the silhouette term (gs_rim) instead: there the
 * tangent-plane model fails (the slope changes too fast within a pixel) and no pixel quadrature
 * resolves the shadow-boundary term.  Since the band has no stationary point, its integral is
 * the silhouette term plus terms that fall off as powers of 1/(2 k width of the taper).  A pixel
 * counts as curved when two adjacent covered pixels within two pixels of it have different colour
 * codes whose normals differ by less than 30 degrees (a larger jump is a crease); flat facets
 * (plates, the faces of a box) are never tapered. */
#define GS_PO_WIN_NZ0 0.15
#define GS_PO_WIN_NZ1 0.60

void gs_po_frame_init(gs_po_frame *pf);
void gs_po_frame_release(gs_po_frame *pf);
/* Decode the frame (depth -> height via the view, colour -> normal) into pf; window: 1 to apply
 * the silhouette window (use with the silhouette term), 0 for none. */
gs_status gs_po_frame_decode(gs_po_frame *pf, const gs_frame *fb, const gs_view *v, int window, gs_err *err);
/* gs_po_frame_decode on up to `threads` threads (bands of rows; the crease map in separable
 * passes): the same pf, bit for bit.  Small frames (under 65,536 pixels or 8 rows a thread) are
 * decoded on this thread. */
gs_status gs_po_frame_decode_mt(gs_po_frame *pf, const gs_frame *fb, const gs_view *v, int window, int threads,
                                gs_err *err);
/* gs_po_frame_decode_mt with a per-pixel map (width * height bytes, or NULL): pixels with
 * GS_PIX_FACET are left out (the facet term integrates their faces exactly), pixels with
 * GS_PIX_FLAT are never tapered by the window (their face is flat in the model). */
#define GS_PIX_FLAT 1u
#define GS_PIX_FACET 2u
gs_status gs_po_frame_decode_map_mt(gs_po_frame *pf, const gs_frame *fb, const gs_view *v, int window,
                                    const unsigned char *map, int threads, gs_err *err);

/* The PO integral I (m^2) at each of nfreq frequencies. */
void gs_po_integral(const gs_po_frame *pf, gs_quad quad, const double *freq_hz, size_t nfreq,
                    double complex *I_out);
/* gs_po_integral with the frequencies split over up to `threads` threads (<= 1: this one); each
 * frequency is summed as by gs_po_integral, so the result is the same, bit for bit. */
void gs_po_integral_mt(const gs_po_frame *pf, gs_quad quad, const double *freq_hz, size_t nfreq,
                       double complex *I_out, int threads);

/* ---- silhouette (shadow-boundary) term ----
 *
 * Where a smooth surface turns away from the radar (n . r = 0) the lit region ends, and exact PO
 * has a term from that end: near the silhouette the profile is h = h_s + sqrt(2 R (x_s - x)) and
 * the integral over it gives, per unit length of silhouette in the image plane,
 *     dI = -e^{j 2 k h_s} / (4 k^2 R) dl
 * (R: radius of curvature of the normal section along r; for a sphere of radius a this is the
 * -2 pi / (4 k^2) that makes 1 - sin(2ka)/(ka) in the exact PO).  It lives in a band of width
 * (lambda/4)^2 / (2R) at the silhouette, far below a pixel, so no pixel quadrature can resolve it,
 * and the tangent-plane form tapers it away.  It is taken from the model instead: the contour
 * where the interpolated vertex normals satisfy n . r = 0, crossed triangle by triangle, each
 * segment with its height, image-plane length and 1/R from the normal field's gradient, and its
 * visibility tested against the z-buffer.  Flat-shaded meshes have no smooth silhouette. */
typedef struct gs_rim {
    size_t n;          /* visible contour segments */
    double *h_m;       /* n heights toward the radar at segment midpoints, m */
    double *dh_m;      /* n height differences end to end, m (phase varies along the segment) */
    double *w;         /* n weights dl / R (image-plane length over radius), dimensionless */
    size_t hidden;     /* segments found but occluded in the z-buffer */
    /* ---- for materials (issue 8 section 1): per segment ---- */
    int32_t *face;     /* n faces of the mesh the segments lie on */
    double *ox, *oy;   /* n unit outward normals in the image plane (screen x, y) */
    double *kap;       /* n normal-section curvatures 1/R along r, 1/m */
} gs_rim;

void gs_rim_init(gs_rim *rim);
void gs_rim_release(gs_rim *rim);
gs_status gs_rim_extract(gs_rim *rim, const gs_mesh *m, const gs_view *v, const gs_frame *fb, gs_err *err);
/* Add the silhouette term at each frequency to I (m^2). */
void gs_rim_integral(const gs_rim *rim, const double *freq_hz, size_t nfreq, double complex *I_acc);
/* The term (m^2) of segment s that gs_rim_integral adds at frequency f. */
double complex gs_rim_term(const gs_rim *rim, double freq_hz, size_t s);

/* ---- model edges in the pixel image ----
 *
 * Pixel-centre coverage puts a straight edge of the target (a plate's rim, the end of a
 * cylinder, the line where two faces meet) on the pixel grid, up to half a pixel off; across a
 * long edge that is a phase error of 2 k (D/2) tan(t) in the edge's contribution, which moves
 * sidelobes and nulls.  The model knows where its edges are: for every pixel that an edge
 * crosses, the part of the pixel on the wrong side is integrated exactly (the face's plane over
 * the clipped polygon, Gordon's closed form) and added or taken away.  Ownership comes from the
 * z-buffer (a pixel whose depth matches the face's plane belongs to it; nearer means the edge is
 * hidden there).  Each edge corrects only within its own slab (between the perpendiculars
 * through its ends), so at a corner the part of the corner pixel beyond both slabs, or inside
 * both, is left as the grid has it: at most one pixel's area per right angle of turning of the
 * boundary (4 D^2 for a rectangle), against about D/2 per unit length of edge without the
 * correction.  A pixel shown by a farther surface than the edge's face is left alone. */
#define GS_EDGEFIX_MAXV 8
typedef struct gs_edgefix {
    size_t n;          /* correction polygons */
    double *xy;        /* n * GS_EDGEFIX_MAXV * 2 vertices, screen metres, relative to cx, cy */
    unsigned char *nv; /* n vertex counts */
    double *cx, *cy;   /* n polygon centroids, screen metres */
    double *h0, *gx, *gy; /* n planes: h = h0 + gx (x - cx) + gy (y - cy), m */
    double *area;      /* n areas, m^2 */
    double *sign;      /* n signs: +1 add, -1 take away */
    int32_t *face;     /* n faces of the mesh whose planes the polygons lie in (materials) */
} gs_edgefix;

void gs_edgefix_init(gs_edgefix *ef);
void gs_edgefix_release(gs_edgefix *ef);
gs_status gs_edgefix_extract(gs_edgefix *ef, const gs_mesh *m, const gs_view *v, const gs_frame *fb, gs_err *err);
/* Add the corrections at each frequency to I (m^2). */
void gs_edgefix_integral(const gs_edgefix *ef, const double *freq_hz, size_t nfreq, double complex *I_acc);
/* The correction (m^2) of polygon i that gs_edgefix_integral adds at frequency f. */
double complex gs_edgefix_term(const gs_edgefix *ef, double freq_hz, size_t i);
/* Polygon i's sign times the integral over it of e^{j (ax dx + ay dy)} (m^2), (dx, dy) from its
 * centroid (ax, ay in 1/m): gs_edgefix_term is e^{j 2 k h0} times this at a = 2 k (gx, gy). */
double complex gs_edgefix_poly(const gs_edgefix *ef, size_t i, double ax, double ay);

/* The contribution (m^2) of entry i of pf to the PO integral at frequency f (the terms that
 * gs_po_integral sums: D^2 e^{j 2 k h} times the quadrature and window weights). */
double complex gs_po_pixel_term(const gs_po_frame *pf, gs_quad quad, double freq_hz, size_t i);

/* The terms of entries i0 .. i0 + n - 1 of pf (n <= GS_PO_BLOCK) at wavenumber k (rad/m), over
 * D^2: t[j] = w cos(2 k h), u[j] = w sin(2 k h), w the quadrature and window weights; the sines
 * and cosines by gs_sincos_n.  What gs_po_integral, gs_po_pixel_term and the material sum add. */
#define GS_PO_BLOCK 256
void gs_po_block(const gs_po_frame *pf, gs_quad quad, double k, size_t i0, size_t n, double *t, double *u);

/* Scattering matrix of a PEC target from its PO integral at frequency f. */
void gs_po_smatrix_pec(double complex i_po, double freq_hz, gs_smatrix *S);

/* sigma (m^2) -> dBsm (-INFINITY for 0). */
double gs_dbsm(double sigma_m2);

/* One result row: an aspect, a frequency, the scattering matrix. */
typedef struct gs_rcs_row {
    double theta_deg, phi_deg, freq_hz;
    gs_smatrix S;
    /* ---- GO check (job->go_check; include/grecosim/curvature.h) ---- */
    double go_m2;              /* GO estimate sum pi |R1 R2| over the aspect's specular points, m^2
                                  (the same at every frequency); NAN when undefined or not asked */
    int go_kind;               /* gs_go_kind: GS_GO_POINT, _NONE, _SINGLY, _FLAT (0 if not asked) */
    unsigned warnings;         /* GS_WARN_* bits (include/grecosim/aspect.h): the terms that left their
                                  regime at this aspect and frequency and were faded or dropped */
    double rx_theta_deg, rx_phi_deg; /* the receiver's direction (include/grecosim/bistatic.h): the
                                  radar's own (theta, phi) in a monostatic run */
} gs_rcs_row;

#define GS_MAX_THREADS 64 /* threads of one job, or of one aspect's frame-wide work */

#define GS_EDGES_NONE 0
#define GS_EDGES_MEC 1    /* equivalent edge currents on the model's edges */
#define GS_EDGES_BITMAP 2 /* equivalent edge currents on edges found in the image */

#define GS_COMPUTE_C 0
#define GS_COMPUTE_OPENCL 1 /* include/grecosim/po_cl.h; one OpenCL context per worker thread */

/* ---- the pixel sum over a uniform frequency sweep (docs/performance.md) ----
 *
 * I_out[i] = gs_po_integral at f0_hz + i df_hz (i < nfreq), summed with exact per-pixel
 * recurrences of the phase (a rotation) and of the two sinc factors (the three-term sine
 * recurrence in Reinsch's form) in the frequency index instead of a sincos and two sines per
 * pixel and frequency; the recurrences are seeded from libm every GS_PO_SWEEP_RESEED frequencies.
 * Relative rounding error per pixel term about 1e-16 * GS_PO_SWEEP_RESEED, so
 * |I - I_direct| <~ 1e-12 sum |terms|.  Worth it from about 4 frequencies (10 sines and cosines per
 * pixel to seed).  GS_ERR_ARG for non-finite or non-positive frequencies, an unknown quad or
 * missing arrays; GS_ERR_NOMEM.  nfreq = 0 does nothing. */
#define GS_PO_SWEEP_RESEED 1024
gs_status gs_po_integral_sweep(const gs_po_frame *pf, gs_quad quad, double f0_hz, double df_hz, size_t nfreq,
                               double complex *I_out, gs_err *err);
/* gs_po_integral_sweep on up to `threads` threads (<= 1: this one): the pixels go in fixed blocks of
 * GS_PO_SWEEP_BLOCK, each summed on its own and the blocks added in order, so the result is the
 * same, bit for bit, for any thread count (gs_po_integral_sweep is threads = 1). */
#define GS_PO_SWEEP_BLOCK 32768
gs_status gs_po_integral_sweep_mt(const gs_po_frame *pf, gs_quad quad, double f0_hz, double df_hz, size_t nfreq,
                                  double complex *I_out, int threads, gs_err *err);
/* The instruction set gs_po_integral_sweep's kernels use on this CPU: "avx512f+fma", "avx2+fma" or
 * "generic" (GS_SWEEP_NO_AVX512 in the environment rules out the first). */
const char *gs_po_sweep_isa(void);

/* ---- materials: the polarimetric PO sum (issue 8 section 1; src/greco/po_mat.c) ----
 *
 * With non-PEC materials (job->mats) each covered pixel's PO term is weighted by the 2 x 2
 * polarimetric weight of gs_material_po_weight at its decoded normal and its face's material
 * (from the material ID pass, include/grecosim/idpass.h, when the model has more than one
 * distinct material): S_pq = -j (2 sqrt(pi) / lambda) sum of W_pq x term.  The silhouette term
 * is weighted by the mean of W over its endpoint integral (incidence cosines j t kap / (2 k),
 * Gauss-Laguerre in t), the sub-pixel edge polygons by W at their face's plane; boundaries
 * between materials are placed to sub-pixel accuracy as model edges are.  Summed directly per
 * frequency in C (no sweep recurrence, no OpenCL).  docs/conventions.md, "Materials". */
typedef struct gs_po_mat gs_po_mat;
/* Per-worker state for mesh with materials mats (mesh->nmats entries). */
gs_status gs_po_mat_open(gs_po_mat **pm, const gs_mesh *mesh, const gs_material *mats, gs_err *err);
void gs_po_mat_close(gs_po_mat *pm);
/* The scattering matrices rows[f].S (only S is written) of one aspect: fb, pf (decoded from fb),
 * rim and ef (NULL when off) as the PEC chain has them; id_class: the material class of each
 * pixel of fb (-1 uncovered) from the ID pass, drawn by the caller when
 * gs_po_mat_face_classes gives more than one class (NULL otherwise). */
gs_status gs_po_mat_aspect(gs_po_mat *pm, const gs_view *v, const gs_frame *fb, const int16_t *id_class,
                           const gs_po_frame *pf, gs_quad quad, const gs_rim *rim, const gs_edgefix *ef,
                           const double *freq_hz, size_t nfreq, gs_rcs_row *rows, gs_err *err);
/* The class of each face (mesh->nfaces entries, into *face_class when not NULL) for the ID pass,
 * and the number of classes (returned; 1: no ID pass needed). */
int gs_po_mat_face_classes(const gs_po_mat *pm, const uint16_t **face_class);
/* Faces (skip[f] != 0, mesh->nfaces entries, kept by the caller) that the facet term integrates
 * exactly: their material-seam corrections are left out of gs_po_mat_aspect; NULL: none. */
void gs_po_mat_skip_faces(gs_po_mat *pm, const unsigned char *skip);
/* The weights W (VV, HH, HV) of face's material for screen normal n toward the radar. */
void gs_po_mat_face_weight(const gs_po_mat *pm, size_t face, const double n[3], double complex W[3]);
/* Gauss-Laguerre rule for the weight t e^{-t} on [0, inf): n nodes t[] and weights w[] (sum 1). */
void gs_po_mat_laguerre(int n, double *t, double *w);
#define GS_PO_MAT_LAGUERRE 8

#endif
