/*
 * The GRECO PO integral (gs_po_integral, greco.h) on an OpenCL device.
 *
 * One kernel over (pixel lanes) x (frequencies): each work-item sums a fixed, strided share of
 * the covered pixels (8 consecutive pixels at a time in a double8, with the kernel's own
 * vectorised sin/cos) in double where the device has cl_khr_fp64 (float with compensated sums
 * otherwise, or with GS_CL_FP32=1), the host adds the partials in a fixed order, so repeated
 * calls give bit-identical results.  The results agree with gs_po_integral to rounding (a
 * different summation order and sin/cos), not bit for bit; see docs/performance.md.
 *
 * Device choice: GS_CL_PLATFORM and GS_CL_DEVICE (0-based indices; the device index counts all
 * devices of the platform), else the first GPU of any platform, else the first device of the
 * first platform.  Kernel source: $GRECOSIM_KERNELS/po.cl, else GS_KERNEL_DIR/po.cl (compiled
 * in; "src/greco" relative to the working directory by default).  Program binaries are cached in
 * $GS_CL_CACHE, else GS_CL_CACHE_DIR (compiled in; "build/cl-cache" by default), keyed by the
 * device, its driver and the source; a cache that cannot be read or written is ignored.
 *
 * A context is not thread-safe: use one per thread, or serialise calls on it.  Its device
 * buffers are kept between calls and only grow.  In a build without OpenCL (no GS_HAVE_OPENCL)
 * every function exists and gs_cl_open fails with GS_ERR_ARG.
 */
#ifndef GRECOSIM_PO_CL_H
#define GRECOSIM_PO_CL_H

#include <complex.h>

#include "grecosim/greco.h"

typedef struct gs_cl gs_cl;

/* Open a context on the chosen device (see above) and build the kernel.  *ctx is NULL on error. */
gs_status gs_cl_open(gs_cl **ctx, gs_err *err);
/* Release everything; ctx may be NULL. */
void gs_cl_close(gs_cl *ctx);
/* "platform / device" of the context ("" for NULL). */
const char *gs_cl_device_name(const gs_cl *ctx);
/* 1 if the context sums in double (cl_khr_fp64), 0 for float with compensated sums. */
int gs_cl_fp64(const gs_cl *ctx);

/* gs_po_integral on the device: I_out[i] for freq_hz[i], i < nfreq. */
gs_status gs_po_integral_cl(gs_cl *ctx, const gs_po_frame *pf, gs_quad quad, const double *freq_hz, size_t nfreq,
                            double complex *I_out, gs_err *err);

/* gs_po_integral_sweep on the device: I_out[i] at f0_hz + i df_hz, i < nfreq, by the phase and
 * sinc recurrences of src/greco/po_sweep.c (states re-seeded every GS_PO_SWEEP_RESEED frequencies).
 * Each work-item takes a fixed block of pixels and all the frequencies of a launch; its
 * per-frequency partials are added on the host in a fixed order (bit-identical repeats).  Within
 * ~1e-12 of gs_po_integral, not bit for bit (recurrence, order, the device's sincos).  On a device
 * without cl_khr_fp64 (or GS_CL_FP32=1) it falls back to gs_po_integral_cl at those frequencies
 * (a float recurrence would drift).  GS_ERR_ARG as gs_po_integral_sweep. */
gs_status gs_po_integral_sweep_cl(gs_cl *ctx, const gs_po_frame *pf, gs_quad quad, double f0_hz, double df_hz,
                                  size_t nfreq, double complex *I_out, gs_err *err);

/* The radiation sum of PO currents over n pixels (n a multiple of 8) toward ndir directions:
 * out[6 d + 2 c + {0,1}] = re, im of sum_p w_p a_cp e^{j (kdir_d . r_p - kr_p)}, c = 0, 1, 2, with
 * kdir_d = k times the unit direction (3 ndir values) and arrays[] = x, y, z (m), kr (rad), w,
 * re a_0, im a_0, re a_1, im a_1, re a_2, im a_2 (each n values).  Each work-item takes one
 * direction and its pixels in a fixed order (bit-identical repeats); within rounding of the C sum
 * of src/antenna (different sin/cos and order).  Double devices only (GS_ERR_ARG otherwise). */
gs_status gs_po_radiate_cl(gs_cl *ctx, const double *const arrays[11], size_t n, const double *kdir, size_t ndir,
                           double *out, gs_err *err);

/* The kernels' sin and cos (gs_sincos8 in po.cl) on the device, for validation: s[i], c[i] for
 * x[i], i < n.  GS_ERR_ARG on a float device. */
gs_status gs_cl_trig_check(gs_cl *ctx, const double *x, size_t n, double *s, double *c, gs_err *err);

#endif
