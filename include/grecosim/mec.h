/*
 * Edge diffraction by the method of equivalent currents (MEC), monostatic, PEC wedges.
 *
 * Physical optics over the pixel image already holds the PO part of every edge's return (the
 * end-point term of the surface integral at the edge).  What PO lacks is the *fringe* part: the
 * exact first-order diffraction of the local wedge minus its PO.  It is radiated by equivalent
 * edge currents along the edge, an electric current driven by the incident E along the edge and
 * a magnetic current driven by the incident H along it (Ryan and Peters; Michaeli, IEEE Trans. AP
 * 32(3):252-258, 1984 and AP-34(7):912-918, 1986, "fringe current components").  In backscatter
 * Michaeli's angle alpha_1 = arccos(sin beta cos phi / sin beta') is phi itself, and the
 * E-driven electric and H-driven magnetic parts of his fringe currents reduce to the
 * two-dimensional fringe coefficients of the wedge in the plane across the edge (the sum of his
 * two face terms is Keller's coefficient at phi = phi'), with the 1/sin^2 beta of the Ryan-Peters
 * currents:
 *
 *   per unit length of edge, in the PO normalisation of include/grecosim/greco.h
 *   (S_pq = -j (2 sqrt(pi)/lambda) I for PO, phase e^{+j 2 k r.x}):
 *
 *     dS_VV/dl = [ (t.V)^2 c_s + (t.H)^2 c_h ] / sin^2 beta  e^{j 2 k r.x}
 *     dS_HH/dl = [ (t.H)^2 c_s + (t.V)^2 c_h ] / sin^2 beta  e^{j 2 k r.x}
 *     dS_HV/dl = dS_VH/dl = (t.V)(t.H) (c_s - c_h) / sin^2 beta  e^{j 2 k r.x}
 *
 *   t the edge's unit tangent, sin^2 beta = (t.V)^2 + (t.H)^2, V = theta-hat, H = phi-hat;
 *   c_s, c_h the soft (E along the edge) and hard (H along the edge) co-polar fringe
 *   coefficients of a wedge of exterior angle n pi seen at angle phi from its face 0:
 *
 *     c_s = (1/sqrt(pi)) (sin(pi/n)/n) [1/(cos(pi/n) - 1) - 1/(cos(pi/n) - cos(2 phi/n))] - p
 *     c_h = -(1/sqrt(pi)) (sin(pi/n)/n) [1/(cos(pi/n) - 1) + 1/(cos(pi/n) - cos(2 phi/n))] - p
 *     p   = (1/(2 sqrt(pi))) [ tan(phi) (face 0 lit, phi < pi) + tan(n pi - phi) (face n lit) ]
 *
 *   The bracket is Keller's diffraction coefficient (J. B. Keller, JOSA 52(2):116-130, 1962; the
 *   non-uniform form of Kouyoumjian and Pathak, Proc. IEEE 62(11):1448-1461, 1974) at phi = phi'
 *   times sqrt(2k) e^{j pi/4}
 *   (the factor that maps a two-dimensional coefficient onto this S); p is the exact PO end-point
 *   term of the lit faces, (1/(2 sqrt(pi))) (n.r)/(r.d) per face (d: into the face, normal to the
 *   edge), for any beta.  Both poles of the bracket (phi = pi/2 and n pi - pi/2, the specular
 *   directions of the faces) cancel against p: the fringe coefficients are finite and real, and
 *   they do not depend on frequency.  A straight piece of edge of length L thus adds
 *   L w_pq e^{j 2 k h_mid} sinc(k dh) at each frequency, dh the height difference of its ends.
 *
 * Checks: a half-plane (n = 2) seen edge-on from its free side with E along the edge gives
 * c_s = -1/sqrt(pi): sigma = L^2 / pi, the knife edge of Keller's theory; on the Keller cone
 * (beta = 90 deg) the terms are exactly Keller minus PO.  The coefficients are symmetric in p, q,
 * so S_HV = S_VH (reciprocity) by construction.
 *
 * Limits: re-entrant sectors (n < 1, e.g. the inside of a dihedral) are left out: there the
 * backscatter direction lies on a double-reflection boundary of the wedge, which single-bounce
 * PO does not contain.  Off the Keller cone Michaeli's general currents have an electric term
 * driven by H along the edge that is not included here.  No corner (vertex) diffraction, no
 * multiple diffraction except the double diffraction across flat faces (the block at the end).
 */
#ifndef GRECOSIM_MEC_H
#define GRECOSIM_MEC_H

#include <complex.h>

#include "grecosim/common.h"
#include "grecosim/material.h"
#include "grecosim/render.h"

/* The fringe coefficients c_s, c_h (dimensionless) of a wedge of exterior angle n pi (1 <= n
 * <= 2) seen at phi (0 <= phi <= n pi, radians from face 0) in backscatter; lit0, litn say
 * which faces the PO image holds (normally phi < pi and n pi - phi < pi).  Finite at the faces'
 * specular directions (the poles cancel; evaluated there as the mean of the two sides). */
void gs_mec_fringe(double n, double phi, int lit0, int litn, double *c_s, double *c_h);

/* The per-unit-length coefficients w[0..2] = dS_VV/dl, dS_HH/dl, dS_HV/dl (dimensionless) of a
 * straight edge with unit tangent t for the radar direction (theta, phi).  d0 is the unit vector
 * normal to t in face 0 pointing into it; d1 the same for face 1, or NULL for a boundary edge
 * (a half-plane, exterior angle 2 pi).  The sector between the faces that contains the radar
 * direction is the wedge's exterior.  Returns 0 (w zeroed) where there is no term: a re-entrant
 * sector (n < 1), the radar along the edge (sin beta < GS_MEC_MIN_SINB). */
#define GS_MEC_MIN_SINB 1e-3
int gs_mec_edge_coeffs(gs_vec3 t, gs_vec3 d0, const gs_vec3 *d1, double theta_rad, double phi_rad, double w[3]);

/* The visible pieces of edge of one aspect, each with its coefficients. */
typedef struct gs_mec {
    size_t n;          /* pieces */
    double *h_m;       /* n heights toward the radar of the piece midpoints, m */
    double *dh_m;      /* n height differences end to end, m */
    double *w;         /* 3 n weights: length times dS_VV/dl, dS_HH/dl, dS_HV/dl, m */
    size_t cap;        /* allocated pieces */
    size_t samples;    /* edge samples tested against the z-buffer */
    size_t hidden;     /* of which occluded */
    size_t skipped;    /* edges without a term at this aspect (re-entrant, along the radar) */
    const gs_material *mats; /* set before gs_mec_extract (NULL: every face PEC): an edge with a
                                non-PEC face is dropped, the coefficients being a PEC wedge's */
    size_t dropped_mat;      /* edges dropped so (the edge_material warning) */
} gs_mec;

void gs_mec_init(gs_mec *mec);
void gs_mec_release(gs_mec *mec);

/* Sample spacing along an edge: the smaller of a quarter wavelength at the highest frequency
 * and one pixel, so that every pixel an edge crosses is tested. */
#define GS_MEC_SAMPLE_LAMBDA 0.25

/* The model's edges (m->edges: boundary and crease) seen through v: sampled at the spacing above
 * (freq_max_hz the sweep's highest frequency), each sample's visibility tested against the
 * z-buffer (visible when a pixel around it is empty or no nearer than the adjacent faces' planes
 * there, within a few z steps), runs of visible samples merged into straight pieces.  Replaces
 * mec's contents.  GS_ERR_NOMEM. */
gs_status gs_mec_extract(gs_mec *mec, const gs_mesh *m, const gs_view *v, const gs_frame *fb, double freq_max_hz,
                         gs_err *err);

/* The same from the image alone (--edges bitmap): edges found where 4-adjacent pixels differ in
 * coverage, in depth by more than their planes allow, or in normal by more than
 * GS_MEC_BITMAP_CREASE_RAD; the face normals of the wedge decoded from the pixels on both sides,
 * the edge direction from the jump's orientation over a 4 x 3 block.  Boundaries whose face is
 * grazing (n_z below GS_MEC_BITMAP_MIN_NZ) and curved (a smooth silhouette, not an edge) are left
 * out. */
#define GS_MEC_BITMAP_CREASE_RAD (30.0 * GS_PI / 180.0)
#define GS_MEC_BITMAP_MIN_NZ 0.5
gs_status gs_mec_extract_bitmap(gs_mec *mec, const gs_view *v, const gs_frame *fb, gs_err *err);

/* Append a straight piece: midpoint height h_m, end-to-end height difference dh_m, per-unit-
 * length coefficients w (as gs_mec_edge_coeffs), length len_m.  The arrays keep their capacity
 * from aspect to aspect.  GS_ERR_NOMEM. */
gs_status gs_mec_push(gs_mec *mec, double h_m, double dh_m, const double w[3], double len_m, gs_err *err);

/* Add the edge term at each of nfreq frequencies: acc[3 f + 0..2] += S_VV, S_HH, S_HV (m). */
void gs_mec_integral(const gs_mec *mec, const double *freq_hz, size_t nfreq, double complex *acc);


/* ======== second-order (double) edge diffraction across flat faces: src/greco/mec2.c ========
 *
 * Two straight boundary edges (half-planes) of one planar face that are parallel (within
 * GS_MEC2_PARALLEL_RAD) and face each other across it at distance w exchange a wave that
 * grazes along the face: edge 1 diffracts the incident wave along the face, edge 2 diffracts it
 * again back to the radar, and the reverse (equal by reciprocity in backscatter).  In the plane
 * across the edges (two-dimensional GTD, time e^{+j w t}; Keller's half-plane coefficient in the
 * Kouyoumjian-Pathak form, hard: D_h(phi, phi') = -e^{-j pi/4} / (2 sqrt(2 pi k))
 * [sec((phi - phi')/2) + sec((phi + phi')/2)], with the factor 1/2 once for the grazing
 * incidence on edge 2 of the field that edge 1 launches along the face; R. A. Ross, IEEE Trans.
 * AP-14(3):329-335, 1966; Knott, Shaeffer and Tuley, "Radar Cross Section", the strip by GTD):
 *
 *   D_2 = 2 (1/2) D_h(0, phi_1) D_h(phi_2, 0) e^{-j k w} / sqrt(w),   phi_1 + phi_2 = pi,
 *       = -j e^{-j k w} / (pi k sqrt(w) sin phi_1)
 *
 * phi_1 the radar's angle from the face at edge 1 (sec(phi_1/2) sec(phi_2/2) = 2 / sin phi_1).
 * The soft coefficient vanishes at grazing (sec - sec = 0): only the hard part couples.  In the
 * normalisation of the first-order terms above (S per unit length = -sqrt(2k) e^{j pi/4} D for
 * the hard, H-scalar case, as c_h), per unit length of the common length:
 *
 *   c_2 = (sqrt(2)/pi) e^{j (3 pi/4 - k_t w)} / (sqrt(k_t w) sin phi_1),   k_t = k sin beta,
 *
 *   dS_VV/dl = (t.H)^2 c_2 / sin^2 beta,  dS_HH/dl = (t.V)^2 c_2 / sin^2 beta,
 *   dS_HV/dl = dS_VH/dl = -(t.V)(t.H) c_2 / sin^2 beta     (c_s = 0, c_h = c_2 in the rule above)
 *
 * with the two-way phase e^{j k (r.x_1 + r.x_2)}, x_1, x_2 the points of the two edges straight
 * across from each other: linear along the edges, integrated over the visible common length as
 * the first-order pieces (a sinc).  On the Keller cone beta = 90 deg (the principal plane of a
 * plate across the edges) this is the two-dimensional GTD result exactly; off it the transverse
 * problem with k sin beta and the first-order 1/sin^2 beta are used, an extension, not derived.
 * Limits: no term within GS_MEC2_MIN_SINPHI of grazing (sin phi_1 below it: there non-uniform GTD
 * diverges and UTD transition functions would be needed); the path across the face is assumed to
 * lie on the face (convex faces: no hole or notch between the edges is checked); no third and
 * higher orders; no double diffraction between edges of different faces; pairs are searched over
 * all boundary edges at every aspect (O(B^2), B the boundary edges: nothing on closed bodies). */
#define GS_MEC2_PARALLEL_RAD (1.0 * GS_PI / 180.0)
#define GS_MEC2_MIN_SINPHI 0.1

typedef struct gs_mec2 {
    size_t n;       /* pieces of common length, both edges visible */
    double *h_m;    /* n mean heights (r.x_1 + r.x_2)/2 of the piece midpoints, m */
    double *dh_m;   /* n height differences end to end, m */
    double *wt_m;   /* n transverse path lengths w sin beta, m */
    double *w;      /* 3 n: length times the frequency-free part of dS_VV/dl, dS_HH/dl, dS_HV/dl, m */
    size_t cap;
    size_t pairs;   /* edge pairs with a term at this aspect */
} gs_mec2;

void gs_mec2_init(gs_mec2 *mec2);
void gs_mec2_release(gs_mec2 *mec2);

/* The per-unit-length coefficients of one pair, without the frequency factor
 * e^{j (3 pi/4 - k wt)} / sqrt(k wt): w[0..2] = (sqrt(2)/pi) / sin phi_1 / sin^2 beta times
 * (t.H)^2, (t.V)^2, -(t.V)(t.H); *wt_m = w_perp sin beta.  t the edges' common direction, n the
 * face normal, w_perp the distance across.  Returns 0 (w zeroed) where there is no term. */
int gs_mec2_pair_coeffs(gs_vec3 t, gs_vec3 n, double w_perp_m, double theta_rad, double phi_rad, double w[3],
                        double *wt_m);

/* The pairs of the model's boundary edges at the aspect of v, sampled along the common length as
 * gs_mec_extract does, a sample kept when both points across are visible.  mats (indexed by the
 * mesh's material ids, or NULL: all PEC): pairs with a face that is not PEC are left out (the
 * coefficients are the PEC half-plane's).  GS_ERR_NOMEM. */
gs_status gs_mec2_extract(gs_mec2 *mec2, const gs_mesh *m, const gs_material *mats, const gs_view *v, const gs_frame *fb,
                          double freq_max_hz, gs_err *err);

/* acc[3 f + 0..2] += S_VV, S_HH, S_HV (m) of the double diffraction at each frequency. */
void gs_mec2_integral(const gs_mec2 *mec2, const double *freq_hz, size_t nfreq, double complex *acc);

/* One point's visibility by the first-order rule (src/greco/mec.c), face the adjacent face. */
int gs_mec_point_visible(const gs_mesh *m, int32_t face, const gs_view *v, const gs_frame *fb, gs_vec3 x);
/* ======== end second-order edge diffraction ======== */

#endif
