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
#include "grecosim/mesh.h"

typedef enum gs_mat_kind { GS_MAT_PEC = 0, GS_MAT_IMPEDANCE = 1, GS_MAT_RESISTIVE = 2 } gs_mat_kind;

typedef struct gs_material {
    gs_mat_kind kind;
    double complex eta;  /* GS_MAT_IMPEDANCE: normalised surface impedance Z_s / eta_0 */
    double rs;           /* GS_MAT_RESISTIVE: normalised sheet resistance R_s / eta_0, >= 0 */
} gs_material;

/* Gamma_TE and Gamma_TM at local incidence cos t_i (clamped to [0, 1]).  Where a formula is 0/0
 * (eta = 0 or R = 0 at grazing incidence) the coefficient is the PEC limit, -1. */
void gs_material_reflection(const gs_material *m, double cos_ti, double complex *g_te,
                            double complex *g_tm);

/* ---- beyond the reflection coefficients (issue 8 section 1) ---- */

/* The same formulas continued analytically to a complex cos t_i (not clamped): used by the
 * silhouette term, whose endpoint integral is taken along an imaginary incidence cosine
 * (docs/conventions.md, "Materials"). */
void gs_material_reflection_c(const gs_material *m, double complex cos_ti, double complex *g_te,
                              double complex *g_tm);

/* 1 if m is a perfect conductor (kind GS_MAT_PEC). */
int gs_material_is_pec(const gs_material *m);

/* The polarimetric PO weight of a surface element whose unit normal in screen axes is n
 * (x = H, y = -V, z = r toward the radar; n[2] = cos t_i, > 0 for a lit element):
 *   W = -(Gamma_TE s s^T + Gamma_TM p p^T) in the (V, H) basis, s = unit(n x r), p = r x s,
 * so that S_pq = -j (2 sqrt(pi) / lambda) sum over the surface of W_pq (n . r) e^{j 2 k h} dS.
 * W[0] = W_VV, W[1] = W_HH, W[2] = W_HV = W_VH (symmetric: reciprocity).  PEC: exactly 1, 1, 0;
 * at normal incidence (n_x = n_y = 0) -Gamma, -Gamma, 0.  cos_ti is n[2] unless it is given
 * separately (complex, the silhouette term): see gs_material_po_weight_c. */
void gs_material_po_weight(const gs_material *m, const double n[3], double complex W[3]);
/* The same with a complex incidence cosine c and the in-plane direction (ux, uy) of the normal
 * (unit or zero; zero: normal incidence, W diagonal). */
void gs_material_po_weight_c(const gs_material *m, double complex c, double ux, double uy, double complex W[3]);

/* Parse a material kind: "pec", "impedance:eta=RE[+IMj]" (also RE-IMj, IMj; Re(eta) >= 0) or
 * "resistive:rs=R" (R >= 0, normalised to eta_0).  GS_ERR_ARG "why" (no prefix) on error. */
gs_status gs_material_parse(const char *text, gs_material *m, gs_err *err);
/* Format m as the text gs_material_parse reads (at most 80 characters). */
void gs_material_format(const gs_material *m, char *buf, size_t n);

/* Named material assignments, from --material NAME=KIND[...] flags and material files. */
typedef struct gs_mat_spec {
    char *name;        /* the model's material name ("default": faces without one) */
    gs_material mat;
    char *origin;      /* "FILE:LINE" for a file entry, NULL for a flag */
    int used;          /* set by gs_mat_specs_resolve: the model has this material */
} gs_mat_spec;

typedef struct gs_mat_specs {
    size_t n, cap;
    gs_mat_spec *v;
} gs_mat_specs;

void gs_mat_specs_init(gs_mat_specs *t);
void gs_mat_specs_release(gs_mat_specs *t);
/* Add "NAME=KIND[:key=value,...]" (a flag).  A flag replaces a file's entry of the same name;
 * the same name twice among the flags is GS_ERR_ARG.  Errors: GS_ERR_ARG "--material 'SPEC': why". */
gs_status gs_mat_specs_add(gs_mat_specs *t, const char *spec, gs_err *err);
/* Read a material file: one "NAME = KIND[:key=value,...]" per line, '#' starts a comment, blank
 * lines ignored, names may hold spaces (not '=').  Errors: GS_ERR_IO "FILE: why", GS_ERR_PARSE
 * "FILE:LINE: why" (a bad kind or value, a missing '=', a name twice in the file). */
gs_status gs_mat_specs_load(gs_mat_specs *t, const char *path, gs_err *err);
/* Index of the entry named name, or -1. */
long gs_mat_specs_find(const gs_mat_specs *t, const char *name);
/* The material of each of mesh's material ids (mesh->nmats entries, malloc'd into *mats, the
 * caller frees; PEC where no entry names it) and each entry's `used`.  A flag entry whose name
 * the model lacks is GS_ERR_ARG "--material 'NAME': the model has no material of that name
 * (it has: ...)"; an unused file entry is left to the caller (a file may serve several models). */
gs_status gs_mat_specs_resolve(gs_mat_specs *t, const gs_mesh *mesh, gs_material **mats, gs_err *err);
/* 1 if some face of mesh has a non-PEC material in mats (NULL: none). */
int gs_materials_active(const gs_mesh *mesh, const gs_material *mats);

#endif
