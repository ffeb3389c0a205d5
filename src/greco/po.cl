/*
 * grecosim: the GRECO physical-optics pixel sum on an OpenCL device (see src/greco/po_cl.c and
 * docs/performance.md).  Compiled at run time with -DGS_FP64=1 (cl_khr_fp64: everything in
 * double, like src/greco/po.c) or -DGS_FP64=0 (float, compensated sums, heights relative to a
 * reference height that the host multiplies back in double).
 *
 * gs_po_partial, the direct sum: work-item (lane, fc) sums the pixels lane, lane + nlanes, ... (on
 * a double device the groups of 8 pixels lane, lane + nlanes, ...) in that order at frequency fc
 * of the chunk and writes its partial (re, im) to part[2 (fc nlanes + lane)].  gs_po_sweep, the
 * uniform-sweep recurrence (double only): below.  The partitions depend only on n and the host's
 * constants (and, for the sweep, whether the device is a CPU), never on the work-group size, and
 * the host adds the partials in a fixed order, so repeated runs are bit-identical.
 */
#pragma OPENCL FP_CONTRACT OFF

#if GS_FP64
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
typedef double real;
#define R(x) x
#else
typedef float real;
#define R(x) x##f
#endif

#if GS_FP64
typedef double8 vd;

/*
 * sin and cos of 8 doubles at once, in plain arithmetic that vectorises (PoCL's double sincos,
 * rint and convert_long8 are scalar library calls: with them the direct kernel was slower than
 * glibc on a CPU device).  Cody-Waite reduction x = n pi/2 + r, |r| <= pi/4 (pi/2 split in
 * 33 + 33 + 53 bits, so n P1 and n P2 are exact and x - n P1 is exact for |n| < 2^20; n is
 * rounded by adding and subtracting 1.5 2^52, whose low mantissa bits are then n mod 4), then the
 * Taylor series of sin r to r^17 and of cos r to r^18 (truncation below 3e-19 at |r| = pi/4) and
 * the quadrant.  Absolute error a few 1e-17 for |x| <= GS_TRIG_MAX (measured against libm by
 * tests/test_po_cl.c through the gs_trig_check kernel); beyond that the built-in sincos.
 */
#define GS_TRIG_MAX 1.0e6
#define GS_PIO2_1 1.5707963267341256     /* the first 33 bits of pi/2 */
#define GS_PIO2_2 6.077100506303966e-11  /* the next 33 */
#define GS_PIO2_3 2.0222662487959506e-21 /* the rest, rounded */
#define GS_2_PI 0.6366197723675814
#define GS_ROUND_MAGIC 0x1.8p52

/* sin r / r - 1 = r^2 (-1/3! + r^2/5! - ... + r^14/17!) for |r| <= pi/4 */
static vd gs_sin_poly(vd r2)
{
    vd ps = fma(r2, (vd)(1.0 / 355687428096000.0), (vd)(-1.0 / 1307674368000.0));
    ps = fma(r2, ps, (vd)(1.0 / 6227020800.0));
    ps = fma(r2, ps, (vd)(-1.0 / 39916800.0));
    ps = fma(r2, ps, (vd)(1.0 / 362880.0));
    ps = fma(r2, ps, (vd)(-1.0 / 5040.0));
    ps = fma(r2, ps, (vd)(1.0 / 120.0));
    ps = fma(r2, ps, (vd)(-1.0 / 6.0));
    return r2 * ps;
}

static vd gs_sincos8(vd x, vd *cosval)
{
    vd t, n, r, r2, pc, s, c, s1, c1;
    long8 q;
    if (any(!(fabs(x) <= GS_TRIG_MAX)))
        return sincos(x, cosval);
    t = x * GS_2_PI + GS_ROUND_MAGIC;
    q = as_long8(t);
    n = t - GS_ROUND_MAGIC;
    r = ((x - n * GS_PIO2_1) - n * GS_PIO2_2) - n * GS_PIO2_3;
    r2 = r * r;
    s = fma(r, gs_sin_poly(r2), r);
    /* cos r = 1 + r^2 (-1/2! + r^2/4! - ... + r^16/18!) */
    pc = fma(r2, (vd)(-1.0 / 6402373705728000.0), (vd)(1.0 / 20922789888000.0));
    pc = fma(r2, pc, (vd)(-1.0 / 87178291200.0));
    pc = fma(r2, pc, (vd)(1.0 / 479001600.0));
    pc = fma(r2, pc, (vd)(-1.0 / 3628800.0));
    pc = fma(r2, pc, (vd)(1.0 / 40320.0));
    pc = fma(r2, pc, (vd)(-1.0 / 720.0));
    pc = fma(r2, pc, (vd)(1.0 / 24.0));
    pc = fma(r2, pc, (vd)(-0.5));
    c = fma(r2, pc, (vd)(1.0));
    /* x = n pi/2 + r: the quadrant q = n mod 4 turns (s, c) by q quarter turns */
    s1 = select(s, c, (q & 1) != 0);
    c1 = select(c, s, (q & 1) != 0);
    *cosval = select(c1, -c1, ((q + 1) & 2) != 0);
    return select(s1, -s1, (q & 2) != 0);
}

/* sin(u) / u: the series where every |u| <= pi/4 (no reduction, no division), else sin(u) / u
 * with 1 - u^2/6 for |u| < 1e-4 (as src/greco/po.c) */
static vd gs_sinc8(vd u)
{
    vd c, s;
    if (all(fabs(u) <= 0.78539816339744828))
        return 1.0 + gs_sin_poly(u * u);
    s = gs_sincos8(u, &c);
    return select(s / u, 1.0 - u * u / 6.0, fabs(u) < 1e-4);
}

/*
 * The radiation sum of PO currents (gs_po_radiate_cl, po_cl.h), double only: work-item d takes
 * direction d (k times the unit vector in kdir[3 d..]) and sums, 8 pixels at a time in order,
 * N_c = sum_p w_p a_cp e^{j (k d . r_p - kr_p)} for c = 0, 1, 2; out[6 d ..] = (re, im) x 3.
 * p[] holds the arrays x, y, z, kr, w, ar0, ai0, ar1, ai1, ar2, ai2, each n long (n a multiple
 * of 8), one after the other.
 */
__kernel void gs_po_radiate(__global const double *p, ulong n, __global const double *kdir, __global double *out)
{
    size_t d = get_global_id(0), g;
    double kx = kdir[3 * d], ky = kdir[3 * d + 1], kz = kdir[3 * d + 2];
    vd sr0 = 0, si0 = 0, sr1 = 0, si1 = 0, sr2 = 0, si2 = 0;
    for (g = 0; g < n / 8; g++) {
        vd x = vload8(g, p), y = vload8(g, p + n), z = vload8(g, p + 2 * n), kr = vload8(g, p + 3 * n);
        vd w = vload8(g, p + 4 * n), c, s, ar, ai;
        s = gs_sincos8(kx * x + ky * y + kz * z - kr, &c);
        s *= w;
        c *= w;
        ar = vload8(g, p + 5 * n), ai = vload8(g, p + 6 * n);
        sr0 += ar * c - ai * s, si0 += ar * s + ai * c;
        ar = vload8(g, p + 7 * n), ai = vload8(g, p + 8 * n);
        sr1 += ar * c - ai * s, si1 += ar * s + ai * c;
        ar = vload8(g, p + 9 * n), ai = vload8(g, p + 10 * n);
        sr2 += ar * c - ai * s, si2 += ar * s + ai * c;
    }
    out[6 * d] = (((sr0.s0 + sr0.s1) + (sr0.s2 + sr0.s3)) + ((sr0.s4 + sr0.s5) + (sr0.s6 + sr0.s7)));
    out[6 * d + 1] = (((si0.s0 + si0.s1) + (si0.s2 + si0.s3)) + ((si0.s4 + si0.s5) + (si0.s6 + si0.s7)));
    out[6 * d + 2] = (((sr1.s0 + sr1.s1) + (sr1.s2 + sr1.s3)) + ((sr1.s4 + sr1.s5) + (sr1.s6 + sr1.s7)));
    out[6 * d + 3] = (((si1.s0 + si1.s1) + (si1.s2 + si1.s3)) + ((si1.s4 + si1.s5) + (si1.s6 + si1.s7)));
    out[6 * d + 4] = (((sr2.s0 + sr2.s1) + (sr2.s2 + sr2.s3)) + ((sr2.s4 + sr2.s5) + (sr2.s6 + sr2.s7)));
    out[6 * d + 5] = (((si2.s0 + si2.s1) + (si2.s2 + si2.s3)) + ((si2.s4 + si2.s5) + (si2.s6 + si2.s7)));
}

/* Test hook: s[i], c[i] = gs_sincos8 of x[i], 8 per work-item (n a multiple of 8). */
__kernel void gs_trig_check(__global const double *x, __global double *s, __global double *c)
{
    size_t g = get_global_id(0);
    vd cv, sv = gs_sincos8(vload8(g, x), &cv);
    vstore8(sv, g, s);
    vstore8(cv, g, c);
}

/*
 * The direct sum, 8 pixels at a time.  Work-item (lane, fc) takes the groups of 8 consecutive
 * pixels g = lane, lane + nlanes, lane + 2 nlanes, ... (the last group padded with weight 0) at
 * frequency fc of the chunk, adds the terms into vector accumulators, and at the end adds the 8
 * slots in a fixed order (halves, quarters, the last pair) into part[2 (fc nlanes + lane)].
 */
__kernel void gs_po_partial(__global const double *h, __global const double *sx, __global const double *sy,
                            __global const double *w, __global const double *k2, __global const double *kd,
                            const uint n, const uint nlanes, const int sinc_quad, const int has_w,
                            __global double *part)
{
    uint lane = (uint)get_global_id(0), fc = (uint)get_global_id(1), j;
    uint ngroups = (n + 7u) / 8u, g;
    double two_k, k_d;
    vd re = (vd)(0.0), im = (vd)(0.0);
    if (lane >= nlanes)
        return;
    two_k = k2[fc];
    k_d = kd[fc];
    for (g = lane; g < ngroups; g += nlanes) {
        vd hh, q, c, s;
        ulong p = (ulong)g * 8u;
        if (p + 8u <= n) {
            hh = vload8(g, h);
            if (sinc_quad)
                q = gs_sinc8(k_d * vload8(g, sx)) * gs_sinc8(k_d * vload8(g, sy));
            else
                q = (vd)(1.0);
            if (has_w)
                q *= vload8(g, w);
        } else {
            /* the last, partial group: lanes past n get weight 0 */
            double th[8], tq[8];
            for (j = 0; j < 8u; j++) {
                ulong pp = p + j < n ? p + j : (ulong)n - 1u;
                double qq = 1.0;
                th[j] = h[pp];
                if (sinc_quad) {
                    double ux = k_d * sx[pp], uy = k_d * sy[pp];
                    qq = (fabs(ux) < 1e-4 ? 1.0 - ux * ux / 6.0 : sin(ux) / ux) *
                         (fabs(uy) < 1e-4 ? 1.0 - uy * uy / 6.0 : sin(uy) / uy);
                }
                if (has_w)
                    qq *= w[pp];
                tq[j] = p + j < n ? qq : 0.0;
            }
            hh = vload8(0, th);
            q = vload8(0, tq);
        }
        s = gs_sincos8(two_k * hh, &c);
        re = fma(q, c, re);
        im = fma(q, s, im);
    }
    {
        double4 a4 = re.lo + re.hi, b4 = im.lo + im.hi;
        double2 a2 = a4.lo + a4.hi, b2 = b4.lo + b4.hi;
        part[2 * ((size_t)fc * nlanes + lane)] = a2.x + a2.y;
        part[2 * ((size_t)fc * nlanes + lane) + 1] = b2.x + b2.y;
    }
}
#else
static real gs_sinc(real u)
{
    if (fabs(u) < R(1e-4))
        return R(1.0) - u * u / R(6.0);
    return sin(u) / u;
}

/* Float devices: k2[fc] = 2 k, kd[fc] = k D for the frequencies of this chunk. */
__kernel void gs_po_partial(__global const real *h, __global const real *sx, __global const real *sy,
                            __global const real *w, __global const real *k2, __global const real *kd,
                            const uint n, const uint nlanes, const int sinc_quad, const int has_w,
                            __global real *part)
{
    uint lane = (uint)get_global_id(0), fc = (uint)get_global_id(1), p;
    real two_k, k_d, re = 0, im = 0;
    real cre = 0, cim = 0; /* Kahan compensations */
    if (lane >= nlanes)
        return;
    two_k = k2[fc];
    k_d = kd[fc];
    for (p = lane; p < n; p += nlanes) {
        real ph = two_k * h[p], c, s;
        real q = sinc_quad ? gs_sinc(k_d * sx[p]) * gs_sinc(k_d * sy[p]) : R(1.0);
        if (has_w)
            q *= w[p];
        s = sincos(ph, &c);
        {
            real y = q * c - cre, t = re + y;
            cre = (t - re) - y;
            re = t;
            y = q * s - cim;
            t = im + y;
            cim = (t - im) - y;
            im = t;
        }
    }
    part[2 * ((size_t)fc * nlanes + lane)] = re;
    part[2 * ((size_t)fc * nlanes + lane) + 1] = im;
}

#endif

#if GS_FP64
/*
 * The uniform-sweep sum (gs_po_integral_sweep_cl): the recurrences of src/greco/po_sweep.c.
 * Work-item lane takes the pixels [lane ppl, min((lane + 1) ppl, n)), GS_SWEEP_VW at a time in a
 * vector (the last group padded with weight 0), seeds each group's states at k0 (gs_sincos8), then
 * runs the nb frequencies k0 + m dk of this launch, adding each group's terms into its own
 * accumulators part[(lane nb + m) 2 + {0: re, 1: im}] (one vector per pixel slot, fma in the
 * recurrences).  At the end it adds the 8 slots in a fixed order into out[lane nb + m]; the host
 * adds the lanes in order; a launch covers at most GS_PO_SWEEP_RESEED
 * frequencies, so the states are re-seeded as often as in the C sweep.
 */
#define GS_SWEEP_VW 8

/* The Reinsch form of s_m = w sin(k_m a) / a at k_m = k0 + m dk (as po_sweep.c's seed_axis):
 * d_{m+1} = d_m + l s_m, s_{m+1} = s_m + d_{m+1}, d_0 = w dk cos(k0 a - t/2) sinc(t/2),
 * l = -(t sinc(t/2))^2, t = dk a. */
static void gs_seed_axis(vd a, vd w, double k0, double dk, vd *s, vd *d, vd *l)
{
    vd u = k0 * a, t = dk * a, cu, ch2, su = gs_sincos8(u, &cu), sh2 = gs_sincos8(0.5 * t, &ch2);
    vd sh = select(sh2 / (0.5 * t), 1.0 - t * t / 24.0, fabs(0.5 * t) < 1e-4);
    /* cos(k0 a - t/2) by the angle sum: two sincos per axis */
    *s = w * k0 * select(su / u, 1.0 - u * u / 6.0, fabs(u) < 1e-4);
    *d = w * dk * (cu * ch2 + su * sh2) * sh;
    *l = -(t * sh) * (t * sh);
}

__kernel void gs_po_sweep(__global const double *h, __global const double *sx, __global const double *sy,
                          __global const double *w, const uint n, const uint nlanes, const uint ppl,
                          const double k0, const double dk, const double pixel_m, const uint nb,
                          const int sinc_quad, const int has_w, __global vd *part,
                          __global double2 *out)
{
    uint lane = (uint)get_global_id(0), m, j;
    ulong p, p0, p1;
    __global vd *acc;
    if (lane >= nlanes)
        return;
    acc = part + (size_t)lane * nb * 2;
    for (m = 0; m < 2 * nb; m++)
        acc[m] = (vd)(0.0);
    p0 = (ulong)lane * ppl;
    p1 = p0 + ppl < n ? p0 + ppl : n;
    for (p = p0; p < p1; p += GS_SWEEP_VW) {
        double th[GS_SWEEP_VW], tw[GS_SWEEP_VW], tx[GS_SWEEP_VW], ty[GS_SWEEP_VW], tv[GS_SWEEP_VW];
        vd hh, ww, valid, zr, zi, rr, ri, wz;
        for (j = 0; j < GS_SWEEP_VW; j++) {
            ulong q = p + j < p1 ? p + j : p1 - 1;
            th[j] = h[q];
            tw[j] = has_w ? w[q] : 1.0;
            tx[j] = sinc_quad ? pixel_m * sx[q] : 0.0;
            ty[j] = sinc_quad ? pixel_m * sy[q] : 0.0;
            tv[j] = p + j < p1 ? 1.0 : 0.0;
        }
        hh = vload8(0, th);
        ww = vload8(0, tw);
        valid = vload8(0, tv);
        wz = sinc_quad ? valid : valid * ww;
        zi = gs_sincos8(2.0 * k0 * hh, &zr);
        zr *= wz;
        zi *= wz;
        ri = gs_sincos8(2.0 * dk * hh, &rr);
        if (sinc_quad) {
            vd sxs, dxs, lx, sys, dys, ly;
            gs_seed_axis(vload8(0, tx), ww, k0, dk, &sxs, &dxs, &lx);
            gs_seed_axis(vload8(0, ty), (vd)(1.0), k0, dk, &sys, &dys, &ly);
            for (m = 0; m < nb; m++) {
                vd t = sxs * sys, nzr;
                acc[2 * m] = fma(t, zr, acc[2 * m]);
                acc[2 * m + 1] = fma(t, zi, acc[2 * m + 1]);
                nzr = fma(zr, rr, -(zi * ri));
                zi = fma(zr, ri, zi * rr);
                zr = nzr;
                dxs = fma(lx, sxs, dxs);
                sxs += dxs;
                dys = fma(ly, sys, dys);
                sys += dys;
            }
        } else {
            for (m = 0; m < nb; m++) {
                vd nzr;
                acc[2 * m] += zr;
                acc[2 * m + 1] += zi;
                nzr = fma(zr, rr, -(zi * ri));
                zi = fma(zr, ri, zi * rr);
                zr = nzr;
            }
        }
    }
    /* the vector slots of each frequency in a fixed order: out[lane nb + m] = (re, im) */
    for (m = 0; m < nb; m++) {
        vd a = acc[2 * m], b = acc[2 * m + 1];
        double4 a4 = a.lo + a.hi, b4 = b.lo + b.hi;
        double2 a2 = a4.lo + a4.hi, b2 = b4.lo + b4.hi;
        out[(size_t)lane * nb + m] = (double2)(a2.x + a2.y, b2.x + b2.y);
    }
}
#endif
