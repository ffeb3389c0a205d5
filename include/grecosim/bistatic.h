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
 * On the pixel image.  The transmitter's frame gives the lit surface: each covered pixel is a
 * patch of projected area D^2 = (n . t) dS with height h = t . x and the decoded tangent plane
 * (slopes s_x = n_x/n_z, s_y = n_y/n_z in the transmitter's screen axes).  In those axes
 * V_t = (0, -1, 0) and H_t = (1, 0, 0), so (n . e_q)/(n . t) is -s_y for V and s_x for H, and the
 * pixel's term is
 *
 *   D^2 [ (e_p . e_q) - (e_p . t) c_q ] e^{j k g} sinc(k D u_x / 2) sinc(k D u_y / 2)
 *
 * with g = (1 + r_z) h + r_x x + r_y y the path (t + r) . x (r_x, r_y, r_z: r in the
 * transmitter's screen axes, x, y the pixel centre) and u = grad g over the pixel's tangent
 * plane: u_x = r_x - (1 + r_z) s_x, u_y = r_y - (1 + r_z) s_y (the exact integral of the linear
 * phase over the pixel square; at r = t it is the monostatic sinc(k D s_x) sinc(k D s_y)).
 *
 * Matching the two frames.  The pixel's centre point x (from its screen position and its depth)
 * is projected into the receiver's frame.  It is seen when no surface of that frame lies in front
 * of it: its height r . x is compared with the heights of the four receiver pixels whose centres
 * surround its projection (the bilinear neighbourhood); it is seen if it is no lower than the
 * lowest of the covered ones less a tolerance: GS_BI_DEPTH_TOL depth steps of the coarser frame,
 * GS_BI_PIXEL_TOL receiver pixels, and the spread of the four heights (the surface's slope over
 * one pixel, since each frame snaps the vertices to its own sub-pixel grid); an uncovered
 * receiver pixel hides nothing.  A point on the visible surface lies within the range of the
 * surface's heights at the surrounding centres, so the test decides every point right except in
 * a band about one receiver pixel wide along the receiver's occlusion boundaries (its silhouette
 * and the edges of what hides what), where the height range over one pixel cell reaches behind
 * the point.  Thin sheets (a plate) are seen from either side.
 */
#ifndef GRECOSIM_BISTATIC_H
#define GRECOSIM_BISTATIC_H

#include <complex.h>

#include "grecosim/greco.h"

#define GS_BI_DEPTH_TOL 2.0 /* depth steps of the coarser of the two frames */
#define GS_BI_PIXEL_TOL 0.25 /* receiver pixels (as a height) */

/* The bistatic pixel terms of one transmitter frame and receiver frame, compacted to the lit and
 * seen pixels, for every frequency.  Owner: gs_bi_frame_*; released by gs_bi_frame_release. */
typedef struct gs_bi_frame {
    size_t n;                  /* lit and seen pixels */
    size_t lit;                /* covered pixels of the transmitter's frame */
    double *g_m;               /* n paths (t + r) . x, m */
    double *ux, *uy;           /* n phase gradients over the pixel (dimensionless), see above */
    double *amp;               /* 4 n real amplitudes D^2 [...], m^2, indexed [gs_pol * n + i] */
    double pixel_m;            /* D of the transmitter's frame */
    size_t cap;
} gs_bi_frame;

void gs_bi_frame_init(gs_bi_frame *bf);
void gs_bi_frame_release(gs_bi_frame *bf);

/* Unit vectors of a direction (degrees): r, V = theta-hat, H = phi-hat. */
void gs_bi_basis(double theta_deg, double phi_deg, gs_vec3 *r, gs_vec3 *V, gs_vec3 *H);

/*
 * PURPOSE  The lit-and-seen pixel terms of one bistatic aspect.
 * INPUT    pf: the transmitter's frame decoded without the silhouette window
 *          (gs_po_frame_decode) from fbt with view vt; fbr, vr: the receiver's frame and view.
 * OUTPUT   bf.  GS_ERR_NOMEM.
 */
gs_status gs_bi_frame_build(gs_bi_frame *bf, const gs_po_frame *pf, const gs_frame *fbt, const gs_view *vt,
                            const gs_frame *fbr, const gs_view *vr, gs_err *err);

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

/* The bistatic angle between the two directions, degrees. */
double gs_bi_angle_deg(double theta_t_deg, double phi_t_deg, double theta_r_deg, double phi_r_deg);

#endif
