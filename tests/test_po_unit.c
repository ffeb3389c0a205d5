/* The PO back-end on a hand-made frame: a tilted plane whose exact integral is known in closed
 * form.  Checks the depth/normal decoding and both quadratures, independent of the renderer. */
#include <complex.h>
#include <stdlib.h>

#include "physics.h"
#include "testutil.h"

/* gs_sincos_n (the C pixel sums' sines and cosines) against libm: random arguments over the
 * ranges the sums meet (phases 2 k h to 1e5 rad, sinc arguments, tiny ones, quadrant edges), any
 * block position, and the libm fallback beyond GS_SINCOS_FAST_MAX. */
static void check_sincos(void)
{
    enum { N = 200000 };
    static double x[N], s[N], c[N];
    uint64_t rs = 0x51c05u;
    double worst = 0, worst_x = 0;
    size_t i;
    int same = 1;
    for (i = 0; i < N; i++) {
        double r = gt_urand(&rs), mag = i % 4 == 0 ? 1e-6 : i % 4 == 1 ? 10 : i % 4 == 2 ? 1e5 : 2e6;
        x[i] = (2 * r - 1) * mag;
        if (i % 97 == 0)
            x[i] = (double)(i % 13) * (PH_PI / 4); /* quadrant edges */
    }
    gs_sincos_n(x, N, s, c);
    for (i = 0; i < N; i++) {
        double e = fmax(fabs(s[i] - sin(x[i])), fabs(c[i] - cos(x[i])));
        if (e > worst)
            worst = e, worst_x = x[i];
    }
    for (i = 0; i + 7 < N && same; i += 1001) { /* the same bits one at a time */
        double s1, c1;
        gs_sincos_n(x + i + 7, 1, &s1, &c1);
        same = s1 == s[i + 7] && c1 == c[i + 7];
    }
    gt_check(worst <= 4.5e-16 && same,
             "gs_sincos_n against libm sin/cos, %d arguments to +-2e6: worst |difference| %.2e at x = %.6g "
             "(<= 4.5e-16 = 2^-51); one at a time the same bits: %d", N, worst, worst_x, same);
}

int main(void)
{
    const double f = 10e9, lambda = PH_C0 / f, k = 2 * PH_PI / lambda;
    const int W = 200, H = 120, zbits = 24, cbits = 8;
    const double slopes[] = {0.0, 0.3, 1.0, 2.5};
    size_t si;
    check_sincos();
    for (si = 0; si < sizeof slopes / sizeof *slopes; si++) {
        double s = slopes[si], D = lambda / 16, h0 = 0.02;
        gs_frame fb;
        gs_view v = {0};
        gs_machine mach;
        gs_po_frame pf;
        gs_err err;
        double complex Isinc, Iplain, ref, refplain = 0;
        double nx = -s / sqrt(1 + s * s), nz = 1 / sqrt(1 + s * s);
        uint32_t zmax = (1u << zbits) - 1;
        int i, j;

        gs_machine_default(&mach);
        mach.z_bits = zbits;
        mach.colour_bits = cbits;
        if (gs_frame_alloc(&fb, W, H, &mach)) {
            printf("alloc failed\n");
            return 1;
        }
        gs_frame_clear(&fb);
        v.pixel_m = D;
        v.width = W;
        v.height = H;
        v.x0_m = 0;
        v.y0_m = 0;
        v.hmin_m = h0 - 0.01;
        v.hmax_m = h0 + s * W * D + 0.01;
        /* pixels 10..W-11 x 5..H-6 covered: the plane h = h0 + s x at the pixel centres */
        for (j = 5; j < H - 5; j++)
            for (i = 10; i < W - 10; i++) {
                size_t p = (size_t)j * W + i;
                double x = (i + 0.5) * D, h = h0 + s * x;
                double d = (v.hmax_m - h) / (v.hmax_m - v.hmin_m);
                fb.z[p] = (uint32_t)llround(d * zmax);
                fb.rgb[3 * p + 0] = (uint16_t)lround((0.5 + 0.5 * nx) * 255);
                fb.rgb[3 * p + 1] = (uint16_t)lround(0.5 * 255);
                fb.rgb[3 * p + 2] = (uint16_t)lround((0.5 + 0.5 * nz) * 255);
                refplain += D * D * cexp(I * 2 * k * h);
            }
        gs_po_frame_init(&pf);
        if (gs_po_frame_decode(&pf, &fb, &v, 0, &err)) {
            printf("decode: %s\n", err.msg);
            return 1;
        }
        gt_check(pf.n == (size_t)(W - 20) * (H - 10), "slope %.1f: %zu covered pixels decoded (expect %d)", s, pf.n, (W - 20) * (H - 10));
        gs_po_integral(&pf, GS_QUAD_SINC, &f, 1, &Isinc);
        gs_po_integral(&pf, GS_QUAD_PLAIN, &f, 1, &Iplain);
        /* exact integral of e^{j2k(h0 + s x)} over x in [10D, (W-10)D], y over (H-10) D */
        {
            double xa = 10 * D, xb = (W - 10) * D, ly = (H - 10) * D;
            if (s == 0)
                ref = ly * (xb - xa) * cexp(I * 2 * k * h0);
            else
                ref = ly * cexp(I * 2 * k * h0) * (cexp(I * 2 * k * s * xb) - cexp(I * 2 * k * s * xa)) / (I * 2 * k * s);
        }
        gt_check(cabs(Isinc - ref) <= 2e-3 * cabs(ref) + 1e-12,
                 "slope %.1f: tangent-plane sum |I| %.6e vs exact plane integral %.6e, rel diff %.2e (<= 2e-3)", s,
                 cabs(Isinc), cabs(ref), cabs(Isinc - ref) / cabs(ref));
        {
            /* each pixel's depth is rounded to half a code step: its phase is off by at most
             * 2 k (range / (2^b - 1)) / 2, so |dI| <= N D^2 times that (plus 1e-12 N D^2 for the
             * two sums' own floating-point rounding: a flat plane sits on that bound exactly) */
            double step = (v.hmax_m - v.hmin_m) / zmax, bound = pf.n * D * D * (2 * k * step / 2 + 1e-12);
            gt_check(cabs(Iplain - refplain) <= bound,
                     "slope %.1f: plain sum %.6e vs pixel-centre sum computed here %.6e: |diff| %.6e <= depth-rounding bound %.6e",
                     s, cabs(Iplain), cabs(refplain), cabs(Iplain - refplain), bound);
        }
        printf("     slope %.1f: plain sum / exact = %.5f (the pixel-lattice error the sinc form removes)\n", s,
               cabs(Iplain) / cabs(ref));
        gs_po_frame_release(&pf);
        gs_frame_release(&fb);
    }
    /* sigma and the S matrix: sigma = 4 pi |I|^2 / lambda^2 = |S_VV|^2 = |S_HH|^2, HV = VH = 0 */
    {
        gs_smatrix S;
        double complex Ipo = 0.3 - 0.1 * I;
        double sig = 4 * PH_PI * (0.09 + 0.01) / (lambda * lambda);
        gs_po_smatrix_pec(Ipo, f, &S);
        gt_check(fabs(cabs(S.s[GS_POL_VV]) * cabs(S.s[GS_POL_VV]) - sig) < 1e-9 * sig &&
                     S.s[GS_POL_VV] == S.s[GS_POL_HH] && S.s[GS_POL_HV] == 0 && S.s[GS_POL_VH] == 0,
                 "PEC S matrix: |S_VV|^2 = |S_HH|^2 = 4 pi |I|^2/lambda^2 = %.6g, cross-pol 0", sig);
        gt_check(isinf(gs_dbsm(0)) && gs_dbsm(0) < 0 && fabs(gs_dbsm(10) - 10) < 1e-12, "dBsm of 0 is -inf, of 10 m^2 is 10");
    }
    return gt_finish("test_po_unit");
}
