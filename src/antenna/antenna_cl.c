/*
 * The radiation integral on an OpenCL device: the pixel arrays of gs_antenna_field handed to
 * gs_po_radiate_cl (src/greco/po_cl.c, kernel gs_po_radiate in po.cl: one work-item per
 * direction, 8 pixels at a time), on a context opened for the call.
 */
#include "grecosim/antenna.h"
#include "grecosim/po_cl.h"

#include <stdlib.h>

gs_status gs_ant_field_cl(const gs_antenna *a, const gs_vec3 *dir, size_t ndir, const double *wt, double complex *N,
                          gs_err *err);

/* N (3 ndir complex values, before the j k / 4 pi and the transverse part) on the device. */
gs_status gs_ant_field_cl(const gs_antenna *a, const gs_vec3 *dir, size_t ndir, const double *wt, double complex *N,
                          gs_err *err)
{
    const gs_ant_pixels *p = &a->px;
    const size_t n8 = (p->n + 7) / 8 * 8; /* the arrays are padded with zeros to whole blocks */
    const double *arr[11];
    double *kd = malloc((3 * ndir + 1) * sizeof *kd), *out = malloc((6 * ndir + 1) * sizeof *out);
    gs_cl *cl = NULL;
    gs_status st;
    size_t d;
    int c;
    if (!kd || !out) {
        free(kd);
        free(out);
        return gs_err_set(err, GS_ERR_NOMEM, "antenna: out of memory");
    }
    arr[0] = p->x, arr[1] = p->y, arr[2] = p->z, arr[3] = p->kr, arr[4] = wt;
    for (c = 0; c < 3; c++)
        arr[5 + 2 * c] = p->ar[c], arr[6 + 2 * c] = p->ai[c];
    for (d = 0; d < ndir; d++) {
        kd[3 * d] = a->feed->k * dir[d].x;
        kd[3 * d + 1] = a->feed->k * dir[d].y;
        kd[3 * d + 2] = a->feed->k * dir[d].z;
    }
    if (!(st = gs_cl_open(&cl, err)))
        st = gs_po_radiate_cl(cl, arr, n8, kd, ndir, out, err);
    gs_cl_close(cl);
    if (!st)
        for (d = 0; d < 3 * ndir; d++)
            N[d] = out[2 * d] + I * out[2 * d + 1];
    free(kd);
    free(out);
    return st;
}
