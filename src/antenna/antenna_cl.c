/* The radiation integral on an OpenCL device: see antenna.h (filled in below). */
#include "grecosim/antenna.h"

gs_status gs_ant_field_cl(const gs_antenna *a, const gs_vec3 *dir, size_t ndir, const double *wt, double complex *N,
                          gs_err *err);
gs_status gs_ant_field_cl(const gs_antenna *a, const gs_vec3 *dir, size_t ndir, const double *wt, double complex *N,
                          gs_err *err)
{
    (void)a, (void)dir, (void)ndir, (void)wt, (void)N;
    return gs_err_set(err, GS_ERR_ARG, "antenna: OpenCL back end: TODO");
}
