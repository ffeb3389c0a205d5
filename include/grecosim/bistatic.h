/*
 * Bistatic physical optics on two frames (REFERENCES section 9; docs/conventions.md, "Bistatic").
 *
 * Directions follow the monostatic convention: the transmitter's direction t = (theta_t, phi_t)
 * and the receiver's r = (theta_r, phi_r) each point from the target towards the antenna.  The
 * incident wave travels along -t; the phase of a point x is e^{+j k (t + r) . x} (the monostatic
 * e^{+j 2 k r . x} at r = t).
 *
 * For a PEC surface the PO current J = 2 n x H_inc radiates, in the receiver's far field,
 *
 *   S_pq = -j (2 sqrt(pi) / lambda) I_pq,
 *   I_pq = Integral over the surface lit by t and seen by r of
 *          [ (e_p . e_q)(n . t) - (e_p . t)(n . e_q) ] e^{j k (t + r) . x} dS,
 *
 * with e_q the transmitter's polarisation (V_t = theta-hat, H_t = phi-hat at t) and e_p the
 * receiver's (V_r, H_r at r): the full S in the two antennas' own bases.  At r = t it is the
 * monostatic S of include/grecosim/greco.h (e_p . t = 0, I_VV = I_HH = I, I_HV = I_VH = 0).
 *
 * On the pixel image.  Both frames are summed, each over its own share of the surface.  A
 * frame's covered pixel (the transmitter's or the receiver's: direction d, the other o) is a
 * patch of projected area D^2 = (n . d) dS with height h = d . x and the decoded tangent plane
 * (slopes s_x = n_x/n_z, s_y = n_y/n_z in that frame's screen axes), so its term is
 *
 *   w D^2 [ (e_p . e_q)(n . t)/n_z - (e_p . t)(n . e_q)/n_z ] e^{j k g} sinc(k D u_x / 2) sinc(k D u_y / 2)
 *
 * with (n . v)/n_z = s_x v_x + s_y v_y + v_z for v in the frame's axes, g = (1 + o_z) h + o_x x +
 * o_y y the path (t + r) . x (x, y the pixel centre), and u = grad g over the pixel's tangent
 * plane: u_x = o_x - (1 + o_z) s_x, u_y = o_y - (1 + o_z) s_y (the exact integral of the linear
 * phase over the pixel square; at r = t the monostatic sinc(k D s_x) sinc(k D s_y)).  The share w
 * of the transmitter's frame is (n . t)^2 / ((n . t)^2 + (n . r)^2) (1 where the surface faces
 * away from the receiver: a sheet seen from behind), the receiver's frame has the rest (0 where
 * the surface faces away from the transmitter): each frame carries the surface mostly where it
 * sees it at the steeper angle, neither frame's grazing band carries weight (there the tangent
 * plane fails, and the transmitter's term (e_p . t)(n . e_q)/(n . t) grows without bound), and at
 * small bistatic angles both frames share the surface evenly.  The two shares, each from its
 * own frame's decoded normal (8-bit colour: about 0.004 of error), add to 1 within about half
 * the sum of the two normals' errors.

 * Matching the two frames.  A pixel's centre point x (from its screen position and its depth) is
 * projected into the other frame.  It is lit (seen) when no surface of that frame lies in front
 * of it: its height towards the other antenna is compared with the heights of the four pixels of
 * the other frame whose centres surround its projection (the bilinear neighbourhood), and it
 * passes if it is no lower than the lowest of the covered ones less a tolerance (an uncovered
 * pixel hides nothing: a point facing the other antenna on the other frame's outline, some of
 * the four uncovered, passes, since the one or two covered heights there are the steep rim; a
 * point facing away with no covered pixel around it is the far side of a body just outside the
 * other frame's outline: hidden).  Where the pixel's decoded normal faces the other antenna the tolerance
 * is GS_BI_DEPTH_TOL depth steps of the coarser frame, GS_BI_PIXEL_TOL of the other frame's pixel
 * and the spread of the four heights (the surface's slope over one pixel); where it faces away (a
 * sheet seen from behind, or the far side of a closed body just beyond the other antenna's
 * silhouette, which the nearer side hides by only 2 a eps at angle eps past it) only the depth
 * steps and GS_BI_SNAP_TOL of the spread (each frame snaps the vertices to its own sub-pixel
 * grid), so that a sheet passes as itself and the far side of a body of radius a is told from the
 * near side from eps ~ sqrt(GS_BI_SNAP_TOL D / (2 a)).  Accuracy: the point is matched to within
 * the other frame's pixel (its four surrounding centres); the decision is right everywhere but in
 * a band about one pixel of the other frame wide along its occlusion boundaries.  Thin sheets (a
 * plate) are seen from either side.
 *
 * Sub-pixel edges (gs_bi_edges_add): each frame's gs_edgefix polygons, the strips between the
 * model's edges and that frame's pixel grid, integrated exactly with the bistatic phase over their
 * face's plane and weighted as a pixel of that face.
 *
 * Cross-polarisation floor: the decoded normals carry the colour quantisation (8 bits: about
 * 0.004), so a flat plate's cross-polar terms, zero in exact PO in its plane of incidence, come
 * out 65 to 75 dB under the co-polar 5 to 10 deg off specular (docs/conventions.md, Bistatic).
 */
#ifndef GRECOSIM_BISTATIC_H
#define GRECOSIM_BISTATIC_H

#include <complex.h>

#include "grecosim/greco.h"

#define GS_BI_DEPTH_TOL 2.0 /* depth steps of the coarser of the two frames */
#define GS_BI_PIXEL_TOL 0.25 /* receiver pixels (as a height), facing the receiver */
#define GS_BI_SNAP_TOL 0.01  /* of the heights' spread over the cell, facing away */

/* The bistatic pixel terms of one transmitter frame and receiver frame, compacted to the lit and
 * seen pixels, for every frequency.  Owner: gs_bi_frame_*; released by gs_bi_frame_release. */
typedef struct gs_bi_frame {
    size_t n;                  /* lit and seen pixels of both frames with a share */
    double *g_m;               /* n paths (t + r) . x, m */
    double *ux, *uy;           /* n phase gradients over the pixel times D (m), see above */
    double *amp;               /* 4 n real amplitudes w D^2 [...], m^2, indexed [gs_pol * n + i] */
    size_t cap;
} gs_bi_frame;

void gs_bi_frame_init(gs_bi_frame *bf);
void gs_bi_frame_release(gs_bi_frame *bf);

/*
 * PURPOSE  The lit-and-seen pixel terms of one bistatic aspect.
 * INPUT    pt: the transmitter's frame fbt (view vt) decoded without the silhouette window
 *          (gs_po_frame_decode); pr: the receiver's frame fbr (view vr) decoded the same way.
 * OUTPUT   bf.  GS_ERR_NOMEM.
 */
gs_status gs_bi_frame_build(gs_bi_frame *bf, const gs_po_frame *pt, const gs_frame *fbt, const gs_view *vt,
                            const gs_po_frame *pr, const gs_frame *fbr, const gs_view *vr, gs_err *err);

/* The sub-pixel edge polygons ef of frame a (fba, va; of_tx: the transmitter's), extracted by
 * gs_edgefix_extract, added to I_acc[4 f + gs_pol] at the frequencies with on[f] (on NULL: all):
 * each polygon's exact integral of the bistatic phase over its plane, weighted as a pixel of its
 * face's normal (amplitude and the frame's share), where the other frame (fbb, vb) does not hide
 * its centroid; vt, vr the transmitter's and receiver's views. */
void gs_bi_edges_add(const gs_edgefix *ef, int of_tx, const gs_frame *fba, const gs_view *va, const gs_frame *fbb,
                     const gs_view *vb, const gs_view *vt, const gs_view *vr, const double *freq_hz,
                     const unsigned char *on, size_t nfreq, double complex *I_acc);

/* I_pq (m^2) at each of nfreq frequencies, into I_out[4 f + gs_pol], with GS_QUAD_SINC the
 * tangent-plane quadrature (GS_QUAD_PLAIN: without the sinc factors), on up to `threads` threads
 * over the frequencies (the same sums, bit for bit, for any count). */
void gs_bi_integral(const gs_bi_frame *bf, gs_quad quad, const double *freq_hz, size_t nfreq, double complex *I_out,
                    int threads);

/* The receiver's direction for a sweep given relative to the transmitter's (theta_t, phi_t):
 * GS_RX_ABSOLUTE: (d_theta, d_phi) itself; GS_RX_SPECULAR: (theta_t + d_theta, phi_t + 180 + d_phi),
 * the mirror image in the xy-plane offset by (d_theta, d_phi); GS_RX_FORWARD:
 * (180 - theta_t + d_theta, phi_t + 180 + d_phi), the direction the incident wave travels, offset.
 * The result is folded to theta in [0, 180] (theta beyond a pole goes over it: phi + 180) and phi in
 * [0, 360) for the specular and forward forms; absolute directions are given back unchanged. */
#define GS_RX_ABSOLUTE 0
#define GS_RX_SPECULAR 1
#define GS_RX_FORWARD 2
void gs_bi_rx_direction(int ref, double theta_t_deg, double phi_t_deg, double d_theta_deg, double d_phi_deg,
                        double *theta_r_deg, double *phi_r_deg);

#endif
