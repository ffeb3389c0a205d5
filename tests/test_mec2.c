/*
 * Second-order (double) edge diffraction across flat faces (src/greco/mec2.c) through the whole
 * chain (gs_rcs_run, --edges mec) against references computed here:
 *   1. a long strip (a = 2 and 4 lambda wide, b = 24 lambda long) in its principal plane, E
 *      perpendicular to the long edges (VV, the hard case for them): PO + MEC against the
 *      first + second-order GTD of the strip written here from Keller's half-plane coefficient
 *      (cot form for the first order, the sec form at grazing with the 1/2 factor and the
 *      cylindrical spreading e^{-jka}/sqrt(a) for the second; Ross 1966), times b; and the
 *      second-order part alone (full minus first-order-only run) against the closed form;
 *   2. the soft case (HH for the long edges) gets no second-order term from them: what the
 *      second order changes in HH is only the short edges' pair (hard for them), whose closed
 *      form is also written here; the coefficients of a pair have no soft part;
 *   3. a square plate 3 lambda at 3 GHz against openEMS FDTD (tools/fullwave/plate_fdtd_3GHz.csv,
 *      numbers copied below): the second order splits VV and HH at wide angles in the direction
 *      the FDTD shows, and the mean dB error against the FDTD over theta = 10..80 does not grow;
 *   4. reciprocity S_HV = S_VH with the second order on, at oblique aspects;
 *   5. no second-order term on a face that is not PEC (the coefficients are the PEC half-plane's).
 */
#include "grecosim/run.h"
#include "grecosim/mec.h"
#include "physics.h"
#include "testutil.h"

#include <complex.h>

static double cabs2(double complex z) { return creal(z) * creal(z) + cimag(z) * cimag(z); }

/* Keller's half-plane coefficient (n = 2), time e^{+j w t}, Kouyoumjian-Pathak:
 *   D(phi, phi') = -e^{-j pi/4} / (2 sqrt(2 pi k)) [sec((phi - phi')/2) -+ sec((phi + phi')/2)]
 * (- soft, + hard), angles from the face. */
static double complex half_plane_d(double phi, double phip, double k, int hard)
{
    double complex pre = -cexp(-I * PH_PI / 4) / (2 * sqrt(2 * PH_PI * k));
    double a = 1.0 / cos((phi - phip) / 2), b = 1.0 / cos((phi + phip) / 2);
    return pre * (hard ? a + b : a - b);
}

/* Two-dimensional coefficient -> S per unit length: sqrt(2k) e^{j pi/4}, with the sign flip of
 * the co-polar E in backscatter for the hard (H-scalar) case (as test_mec.c). */
static double complex to_s(double complex d, double k, int hard)
{
    return (hard ? -1.0 : 1.0) * sqrt(2 * k) * cexp(I * PH_PI / 4) * d;
}

/* The strip of width a (x from -a/2 to a/2) seen at theta in the xz-plane, per unit length.
 * First order: edge at x = -a/2 sees the radar at phi_1 = pi/2 - theta from its face, the edge at
 * +a/2 at phi_2 = pi/2 + theta; phases e^{j 2 k x sin theta}.  Second order: edge 1 launches
 * D(0, phi_1) along the face, the wave travels a (e^{-jka}/sqrt(a)), edge 2 sends
 * (1/2) D(phi_2, 0) to the radar (1/2: grazing incidence); plus the reverse path; phase
 * e^{j k (h_1 + h_2)} = 1. */
static void strip_ref(double a, double k, double th, int hard, double complex *first, double complex *second)
{
    double p1 = PH_PI / 2 - th, p2 = PH_PI / 2 + th, X = k * a * sin(th);
    double complex d12, d21;
    *first = to_s(half_plane_d(p1, p1, k, hard), k, hard) * cexp(-I * X) +
             to_s(half_plane_d(p2, p2, k, hard), k, hard) * cexp(I * X);
    d12 = half_plane_d(0, p1, k, hard) * 0.5 * half_plane_d(p2, 0, k, hard);
    d21 = half_plane_d(0, p2, k, hard) * 0.5 * half_plane_d(p1, 0, k, hard);
    *second = to_s((d12 + d21) * cexp(-I * k * a) / sqrt(a), k, hard);
}

static const gs_material *g_mats; /* the jobs' materials (NULL: PEC) */

static int run(const gs_mesh *m, const char *th, const char *ph, const char *fr, int first_only, gs_rcs_row **rows,
               size_t *n)
{
    gs_rcs_job job;
    gs_machine mach;
    gs_machine_default(&mach);
    if (ph_job(&job, m, &mach, 2, th, ph, fr))
        return -1;
    job.terms.edge_currents.mode = GS_EDGES_MEC;
    job.terms.edge_currents.first_order = first_only;
    job.terms.materials.mats = g_mats;
    return ph_run(&job, rows, n, NULL);
}

/* ---- 1 and 2: the strip ---- */

static void test_strip(double a_lambda)
{
    double f = 3e9, lambda = PH_C0 / f, k = 2 * PH_PI / lambda, a = a_lambda * lambda, b = 24 * lambda;
    char spec[96];
    gs_mesh m;
    gs_rcs_row *full = NULL, *fo = NULL;
    size_t n = 0, n2 = 0, i;
    double worst = 0, worst2 = 0, worst_h = 0, peak = 0, dmax = 0;
    snprintf(spec, sizeof spec, "plate:a=%.10g,b=%.10g", a, b);
    if (ph_target(spec, f, &m))
        return;
    if (run(&m, "10:80:10", "0", "3e9", 0, &full, &n) || run(&m, "10:80:10", "0", "3e9", 1, &fo, &n2) || n != n2) {
        gt_check(0, "strip sweeps ran");
        goto done;
    }
    for (i = 0; i < n; i++) {
        double complex r1, r2;
        strip_ref(a, k, full[i].theta_deg * PH_PI / 180, 1, &r1, &r2);
        peak = fmax(peak, b * sqrt(cabs2(r1 + r2)));
    }
    printf("  strip %g x 24 lambda, phi = 0, 3 GHz; VV is hard for the long edges (dBsm):\n"
           "  theta  VV full  ref 1+2   VV 1st  ref 1st | dVV: |2nd| ref  err(rel) | dHH: got  short-edge ref\n",
           a_lambda);
    for (i = 0; i < n; i++) {
        double th = full[i].theta_deg * PH_PI / 180, e1, e2, eh;
        double complex r1, r2, dv, dh, sh;
        double X = k * a * sin(th), kb = k * b * cos(th);
        strip_ref(a, k, th, 1, &r1, &r2);
        r1 *= b;
        r2 *= b;
        dv = full[i].S.s[GS_POL_VV] - fo[i].S.s[GS_POL_VV];
        dh = full[i].S.s[GS_POL_HH] - fo[i].S.s[GS_POL_HH];
        /* the short edges (along x at y = +-b/2) are a pair across y: in this plane their radar
         * angle from the face is 90 deg, sin beta = cos theta, E (along V) has t.V = cos theta:
         * hard for them, in HH; mec.h's c_2 with k_t = k cos theta over the length a, phase
         * e^{j 2 k x sin theta} (a sinc) */
        sh = sqrt(2.0) / PH_PI * cexp(I * (0.75 * PH_PI - kb)) / sqrt(kb) * a * (fabs(X) < 1e-9 ? 1.0 : sin(X) / X);
        e1 = sqrt(cabs2(full[i].S.s[GS_POL_VV] - (r1 + r2))) / fmax(sqrt(cabs2(r1 + r2)), 0.1 * peak);
        e2 = sqrt(cabs2(dv - r2)) / sqrt(cabs2(r2));
        eh = sqrt(cabs2(dh - sh)) / fmax(sqrt(cabs2(r2)), 1e-30);
        worst = fmax(worst, e1);
        worst2 = fmax(worst2, e2);
        worst_h = fmax(worst_h, eh);
        dmax = fmax(dmax, fabs(gt_db(cabs2(full[i].S.s[GS_POL_VV])) - gt_db(cabs2(fo[i].S.s[GS_POL_VV]))));
        printf("  %5.1f %8.2f %8.2f  %8.2f %8.2f | %8.2f %8.2f  %.1e | %8.2f %8.2f\n", full[i].theta_deg,
               gt_db(cabs2(full[i].S.s[GS_POL_VV])), gt_db(cabs2(r1 + r2)), gt_db(cabs2(fo[i].S.s[GS_POL_VV])),
               gt_db(cabs2(r1)), gt_db(cabs2(dv)), gt_db(cabs2(r2)), e2, gt_db(cabs2(dh)), gt_db(cabs2(sh)));
    }
    gt_check(worst < 0.06,
             "strip %g lambda, VV (hard), theta 10..80: PO + MEC with the second order within %.3f (amplitude, of "
             "max(|ref|, peak/10)) of first + second-order GTD (<= 0.06, as test_mec's first-order strip check)",
             a_lambda, worst);
    gt_check(worst2 < 0.02,
             "strip %g lambda: the second-order part (full - first-order run, VV) within %.4f (relative) of the closed form "
             "b D_2 (<= 0.02)",
             a_lambda, worst2);
    gt_check(dmax > 0.5, "strip %g lambda: the second order changes VV by up to %.2f dB (> 0.5: it is there)", a_lambda,
             dmax);
    gt_check(worst_h < 0.02,
             "strip %g lambda, HH (soft for the long edges): what the second order changes is the short edges' pair only, "
             "within %.4f of |long-edge D_2| (<= 0.02)",
             a_lambda, worst_h);
done:
    free(full);
    free(fo);
    gs_mesh_release(&m);
}

static void test_coeffs(void)
{
    double w[3], wt, k = 2 * PH_PI / 0.1, a = 0.3, th, worst = 0;
    int i;
    /* the strip's long edges (t = y) in the xz-plane: V = theta-hat is normal to t, H = y along it */
    for (i = 1; i <= 8; i++) {
        double complex r1, r2, c;
        th = i * 10 * PH_PI / 180;
        gs_mec2_pair_coeffs(gs_v3(0, 1, 0), gs_v3(0, 0, 1), a, th, 0, w, &wt);
        strip_ref(a, k, th, 1, &r1, &r2);
        c = w[0] * cexp(I * (0.75 * PH_PI - k * wt)) / sqrt(k * wt);
        worst = fmax(worst, sqrt(cabs2(c - r2)) / sqrt(cabs2(r2)));
        if (w[1] != 0 || w[2] != 0)
            worst = INFINITY;
    }
    gt_check(worst < 1e-12,
             "pair coefficients of the strip's long edges, theta 10..80: VV against the closed form within %.1e (<= 1e-12); "
             "no soft (HH) and no cross term",
             worst);
    {
        double complex r1, r2;
        strip_ref(a, k, 0.5, 0, &r1, &r2);
        gt_check(sqrt(cabs2(r2)) < 1e-15 * sqrt(cabs2(r1)),
                 "the soft half-plane coefficient launches nothing along the face: |D_2 soft| / |first| = %.1e",
                 sqrt(cabs2(r2)) / sqrt(cabs2(r1)));
    }
    gt_check(!gs_mec2_pair_coeffs(gs_v3(0, 1, 0), gs_v3(0, 0, 1), a, 89 * PH_PI / 180, 0, w, &wt) && w[0] == 0,
             "no term within sin(phi_1) < %.2f of grazing (theta 89)", GS_MEC2_MIN_SINPHI);
}

/* ---- 3. the 3-lambda plate against FDTD ---- */

static void test_plate_fdtd(void)
{
    /* openEMS FDTD, plate 0.3 x 0.3 m, 3 GHz, phi = 0, dBsm: tools/fullwave/plate_fdtd_3GHz.csv
     * (column 7), theta = 10, 20, ..., 80 */
    static const double fd_vv[8] = {-10.108, -17.475, -12.296, -14.472, -16.301, -8.488, -10.793, -21.868};
    static const double fd_hh[8] = {-13.068, -13.879, -14.127, -16.401, -13.709, -13.209, -17.684, -18.489};
    gs_mesh m;
    gs_rcs_row *full = NULL, *fo = NULL;
    size_t n = 0, n2 = 0, i;
    double ev1 = 0, ev2 = 0, eh1 = 0, eh2 = 0, split = 0, split_t = 0;
    int agree = 0, judged = 0;
    if (ph_target("plate:a=0.3,b=0.3", 3e9, &m))
        return;
    if (run(&m, "10:80:10", "0", "3e9", 0, &full, &n) || run(&m, "10:80:10", "0", "3e9", 1, &fo, &n2) || n != 8 ||
        n2 != 8) {
        gt_check(0, "plate sweeps ran");
        goto done;
    }
    printf("  plate 3 x 3 lambda, 3 GHz, phi = 0 (dBsm):\n"
           "  theta  FDTD VV  FDTD HH |  1st VV   1st HH |  2nd VV   2nd HH | split FDTD  split 2nd\n");
    for (i = 0; i < 8; i++) {
        double v1 = gt_db(cabs2(fo[i].S.s[GS_POL_VV])), h1 = gt_db(cabs2(fo[i].S.s[GS_POL_HH]));
        double v2 = gt_db(cabs2(full[i].S.s[GS_POL_VV])), h2 = gt_db(cabs2(full[i].S.s[GS_POL_HH]));
        double sf = fd_vv[i] - fd_hh[i], sm = v2 - h2;
        ev1 += fabs(v1 - fd_vv[i]) / 8;
        ev2 += fabs(v2 - fd_vv[i]) / 8;
        eh1 += fabs(h1 - fd_hh[i]) / 8;
        eh2 += fabs(h2 - fd_hh[i]) / 8;
        if (fabs(sf) > 1 && fabs(sm) > 0.5) {
            judged++;
            agree += (sf > 0) == (sm > 0);
        }
        if (sm * (sf > 0 ? 1 : -1) > split)
            split = sm * (sf > 0 ? 1 : -1), split_t = full[i].theta_deg;
        printf("  %5.1f %8.2f %8.2f | %8.2f %8.2f | %8.2f %8.2f | %9.2f %9.2f\n", full[i].theta_deg, fd_vv[i], fd_hh[i], v1,
               h1, v2, h2, sf, sm);
    }
    printf("  mean |dB error| against FDTD, theta 10..80: VV first order %.2f, with second %.2f; HH %.2f, %.2f\n", ev1, ev2,
           eh1, eh2);
    gt_check(split > 1, "plate: VV and HH split by up to %.2f dB (> 1) in the direction FDTD shows, at theta %g", split,
             split_t);
    gt_check(judged >= 4 && agree >= judged - 1,
             "plate: the sign of VV - HH agrees with FDTD at %d of the %d angles where both split (FDTD > 1 dB, model > "
             "0.5 dB; at most one disagreement)",
             agree, judged);
    gt_check(eh2 <= eh1 + 1e-9, "plate: HH mean error against FDTD %.2f dB with the second order, %.2f without (not worse)",
             eh2, eh1);
    gt_check(ev2 < ev1, "plate: VV mean error against FDTD %.2f dB with the second order, %.2f without (smaller)", ev2,
             ev1);
done:
    free(full);
    free(fo);
    gs_mesh_release(&m);
}

/* ---- 4. reciprocity ---- */

static void test_reciprocity(void)
{
    gs_mesh m;
    gs_rcs_row *full = NULL, *fo = NULL;
    size_t n = 0, n2 = 0, i;
    double worst = 0, dx = 0;
    if (ph_target("plate:a=0.5,b=0.4", 6e9, &m))
        return;
    if (run(&m, "25:75:25", "20:80:30", "4e9:6e9:1e9", 0, &full, &n) ||
        run(&m, "25:75:25", "20:80:30", "4e9:6e9:1e9", 1, &fo, &n2) || n != n2) {
        gt_check(0, "reciprocity sweeps ran");
        goto done;
    }
    for (i = 0; i < n; i++) {
        double co = sqrt(cabs2(full[i].S.s[GS_POL_VV]) + cabs2(full[i].S.s[GS_POL_HH]));
        worst = fmax(worst, sqrt(cabs2(full[i].S.s[GS_POL_HV] - full[i].S.s[GS_POL_VH])) / co);
        dx = fmax(dx, sqrt(cabs2(full[i].S.s[GS_POL_HV] - fo[i].S.s[GS_POL_HV])) / co);
    }
    gt_check(n == 27 && worst < 1e-12 && dx > 1e-4,
             "reciprocity with the second order, plate 0.5 x 0.4 m, 9 oblique aspects x 3 frequencies: max |S_HV - S_VH| / "
             "|S_co| = %.1e (<= 1e-12); the second order changes S_HV by up to %.1e of |S_co| (> 1e-4)",
             worst, dx);
done:
    free(full);
    free(fo);
    gs_mesh_release(&m);
}

/* ---- 5. the double diffraction is the PEC half-plane's: none on an impedance face ---- */

static void test_not_pec(void)
{
    gs_material imp = {GS_MAT_IMPEDANCE, 0.5, 0};
    gs_mesh m;
    gs_rcs_row *full = NULL, *fo = NULL;
    size_t n = 0, n2 = 0, i;
    double d = 0;
    if (ph_target("plate:a=0.3,b=0.3", 3e9, &m))
        return;
    g_mats = &imp;
    if (run(&m, "0:60:30", "0", "3e9", 0, &full, &n) || run(&m, "0:60:30", "0", "3e9", 1, &fo, &n2) || n != n2) {
        gt_check(0, "impedance plate sweeps ran");
    } else {
        for (i = 0; i < n; i++)
            d = fmax(d, sqrt(cabs2(full[i].S.s[GS_POL_VV] - fo[i].S.s[GS_POL_VV])));
        gt_check(d == 0, "impedance plate (eta 0.5): no second-order term, max |dS_VV| = %.1e m (0)", d);
    }
    g_mats = NULL;
    free(full);
    free(fo);
    gs_mesh_release(&m);
}

int main(void)
{
    test_coeffs();
    test_strip(2);
    test_strip(4);
    test_plate_fdtd();
    test_reciprocity();
    test_not_pec();
    return gt_finish("test_mec2");
}
