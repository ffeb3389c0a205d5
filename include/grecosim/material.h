/*
 * Surface materials and their local plane-wave reflection coefficients (REFERENCES section 2).
 *
 * Convention (docs/conventions.md, "Materials").  A plane wave with unit propagation direction
 * k_i meets a surface with unit outward normal n (n . k_i < 0); cos t_i = -n . k_i in (0, 1].
 * s = unit(k_i x n) is the TE (perpendicular) unit vector, p_i = s x k_i the incident TM
 * (parallel) one, and the reflected wave (direction k_r = k_i - 2 (n . k_i) n) is
 *     E_r = Gamma_TE (E_i . s) s + Gamma_TM (E_i . p_i) M(p_i),
 * M(v) = v - 2 (n . v) n the mirror image in the tangent plane.  In this convention a perfect
 * conductor has Gamma_TE = Gamma_TM = -1 (E_r = -M(E_i): the tangential field cancels), and at
 * normal incidence Gamma_TE = Gamma_TM, so the choice of s there does not matter.  Time
 * convention e^{+j w t} (a lossy impedance has Re(eta) > 0).
 *   PEC:                      Gamma_TE = Gamma_TM = -1
 *   impedance (Leontovich, eta = Z_s / eta_0):
 *                             Gamma_TE = (eta cos t - 1) / (eta cos t + 1)
 *                             Gamma_TM = (eta - cos t) / (eta + cos t)
 *   resistive sheet (R = R_s / eta_0, in free space on both sides):
 *                             Gamma_TE = -1 / (2 R cos t + 1)
 *                             Gamma_TM = -cos t / (2 R + cos t)
 */
#ifndef GRECOSIM_MATERIAL_H
#define GRECOSIM_MATERIAL_H

#include <complex.h>

#include "grecosim/common.h"

typedef enum gs_mat_kind { GS_MAT_PEC = 0, GS_MAT_IMPEDANCE = 1, GS_MAT_RESISTIVE = 2 } gs_mat_kind;

typedef struct gs_material {
    gs_mat_kind kind;
    double complex eta;  /* GS_MAT_IMPEDANCE: normalised surface impedance Z_s / eta_0 */
    double rs;           /* GS_MAT_RESISTIVE: normalised sheet resistance R_s / eta_0, >= 0 */
} gs_material;

/* Gamma_TE and Gamma_TM at local incidence cos t_i (clamped to [0, 1]). */
void gs_material_reflection(const gs_material *m, double cos_ti, double complex *g_te,
                            double complex *g_tm);

#endif
