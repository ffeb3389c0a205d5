/* Vectors and the radar basis (common.h). */
#include "grecosim/common.h"

#include <math.h>

double gs_v3_norm(gs_vec3 a) { return sqrt(gs_v3_dot(a, a)); }

gs_vec3 gs_v3_unit(gs_vec3 a)
{
    double n = gs_v3_norm(a);
    if (n == 0.0)
        return gs_v3(0, 0, 0);
    return gs_v3_scale(a, 1.0 / n);
}

gs_vec3 gs_radar_dir(double t, double p) { return gs_v3(sin(t) * cos(p), sin(t) * sin(p), cos(t)); }
gs_vec3 gs_theta_hat(double t, double p) { return gs_v3(cos(t) * cos(p), cos(t) * sin(p), -sin(t)); }
gs_vec3 gs_phi_hat(double t, double p) { (void)t; return gs_v3(-sin(p), cos(p), 0.0); }

/* ---- gs_sincos_n ---- */

/* pi/2 in three parts: the first two with their low bits zero, so n * part is exact for |n| < 2^20
 * (fdlibm's pio2_1, pio2_2, pio2_3 with pio2_2t's tail folded into the third) */
#define SC_INVPIO2 6.36619772367581382433e-01
#define SC_PIO2_1 1.57079632673412561417e+00
#define SC_PIO2_2 6.07710050630396597660e-11
#define SC_PIO2_3 2.02226624879595063154e-21
#define SC_ROUND 6755399441055744.0 /* 1.5 2^52: x + it - it rounds to an integer */

static inline void sc_one(double x, double *so, double *co)
{
    double fn = (x * SC_INVPIO2 + SC_ROUND) - SC_ROUND;
    double r = ((x - fn * SC_PIO2_1) - fn * SC_PIO2_2) - fn * SC_PIO2_3;
    double z = r * r;
    double sr = r + r * z * (-1.66666666666666324348e-01 +
                         z * (8.33333333332248946124e-03 +
                              z * (-1.98412698298579493134e-04 +
                                   z * (2.75573137070700676789e-06 +
                                        z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)))));
    double cr = 1.0 - 0.5 * z +
                z * z * (4.16666666666666019037e-02 +
                         z * (-1.38888888888741095749e-03 +
                              z * (2.48015872894767294178e-05 +
                                   z * (-2.75573143513906633035e-07 +
                                        z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
    long q = (long)fn & 3;
    double sv = (q & 1) ? cr : sr, cv = (q & 1) ? sr : cr;
    *so = (q & 2) ? -sv : sv;
    *co = ((q + 1) & 2) ? -cv : cv;
}

void gs_sincos_n(const double *x, size_t n, double *s, double *c)
{
    size_t i;
    int fast = 1;
    for (i = 0; i < n; i++)
        fast &= fabs(x[i]) < GS_SINCOS_FAST_MAX; /* false for NaN */
    if (fast && s && c) {
        /* the common case, without a branch per element */
        for (i = 0; i < n; i++)
            sc_one(x[i], &s[i], &c[i]);
        return;
    }
    for (i = 0; i < n; i++) {
        double sv, cv;
        if (!(fabs(x[i]) < GS_SINCOS_FAST_MAX)) {
            sv = sin(x[i]);
            cv = cos(x[i]);
        } else {
            sc_one(x[i], &sv, &cv);
        }
        if (s)
            s[i] = sv;
        if (c)
            c[i] = cv;
    }
}
