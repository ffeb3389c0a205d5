/*
 * Local reflection coefficients of the surface materials (include/grecosim/material.h).
 */
#include "grecosim/material.h"

void gs_material_reflection(const gs_material *m, double cos_ti, double complex *g_te, double complex *g_tm)
{
    double c = cos_ti < 0 ? 0 : cos_ti > 1 ? 1 : cos_ti;
    switch (m->kind) {
    case GS_MAT_IMPEDANCE:
        *g_te = (m->eta * c - 1) / (m->eta * c + 1);
        *g_tm = (m->eta - c) / (m->eta + c);
        return;
    case GS_MAT_RESISTIVE:
        *g_te = -1.0 / (2 * m->rs * c + 1);
        *g_tm = -c / (2 * m->rs + c);
        return;
    case GS_MAT_PEC:
    default:
        *g_te = -1;
        *g_tm = -1;
        return;
    }
}
