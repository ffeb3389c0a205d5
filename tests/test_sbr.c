/* Multiple reflections (src/greco/sbr.c) against closed forms computed here (REFERENCES section 3):
 * - 90 deg dihedral a x b (a = b = 1.5 m, 3 GHz, radar in the plane normal to the edge): the
 *   double-bounce term (rows with --bounces 2 less rows with 1) within 0.5 dB of
 *   8 pi a^2 b^2 / lambda^2 at 45 deg and within 1 dB of 16 pi a^2 b^2 / lambda^2 sin^2(phi)
 *   (cos^2 past 45) wherever that is at most 10 dB below the peak, both polarisations; its phase
 *   from image theory (two mirrors through the z axis: zero path, E_r = R_z(pi) E_i: +90 deg VV,
 *   -90 deg HH); the total (PO + double bounce) against the coherent sum of the two plates' PO
 *   closed forms (with their phases) and the double bounce at small phi, where both matter;
 * - a 0.3 x 1 m dihedral off the plane normal to its edge (theta 72..108, phi 20..50), where the
 *   double bounce leaves off the retro direction: against PO on each face lit by the GO
 *   reflection from the other, integrated here (within 0.5 dB and 5 deg where within 20 dB of the
 *   strongest), and its cross-polar terms (within 1.5 dB where within 10 dB of their strongest);
 * - the same dihedral with impedance and resistive faces: the double-bounce term is the PEC one
 *   times Gamma(t1) Gamma(t2) (TE for VV, TM for HH; formulas of REFERENCES section 2 written here);
 * - triangular and square trihedrals (a = 1.5 m, 3 GHz) at boresight with 3 bounces within 0.5 dB
 *   of 4 pi a^4 / (3 lambda^2) and 12 pi a^4 / lambda^2, triple-bounce phase +90 deg;
 * - the triangular trihedral's angular law within 1 dB over +-15 deg of boresight in theta and phi,
 *   and on the ring 15 deg from boresight;
 * - a plate alone: 3 bounces give the rows of 1 bit for bit, and no ray contributes;
 * - the ray density rule: at 4 pixels per wavelength each pixel launches ceil(10/4)^2 = 9 rays
 *   and the dihedral peak still holds. */
#include "grecosim/run.h"
#include "physics.h"
#include "sbrtest.h"
#include "testutil.h"

#include "grecosim/sbr.h"

#define F_HZ 3e9

static double lambda_m(void) { return PH_C0 / F_HZ; }

/* Dihedral double-bounce closed form (m^2), phi in degrees from face y = 0. */
static double dihedral_law(double a, double b, double phi_deg)
{
    double p = phi_deg * PH_PI / 180, l = lambda_m();
    double s = phi_deg <= 45 ? sin(p) : cos(p);
    return 16 * PH_PI * a * a * b * b / (l * l) * s * s;
}

/* Triangular trihedral, radar direction cosines c[3] in the first octant (m^2). */
static double trihedral_law(double a, double t_deg, double p_deg)
{
    double t = t_deg * PH_PI / 180, p = p_deg * PH_PI / 180, c[3] = {sin(t) * cos(p), sin(t) * sin(p), cos(t)};
    double l = lambda_m(), s, x, k0 = 4 * PH_PI * pow(a, 4) / (l * l);
    int i, j;
    for (i = 0; i < 3; i++) /* sort ascending */
        for (j = i + 1; j < 3; j++)
            if (c[j] < c[i]) {
                x = c[i];
                c[i] = c[j];
                c[j] = x;
            }
    s = c[0] + c[1] + c[2];
    if (c[0] + c[1] <= c[2])
        x = 4 * c[0] * c[1] / s;
    else
        x = s - 2 / s;
    return k0 * x * x;
}

static void dihedral_tests(const gs_machine *mach)
{
    const double a = 1.5, b = 1.5, l = lambda_m(), peak = 8 * PH_PI * a * a * b * b / (l * l);
    gs_mesh m;
    gs_rcs_row *r2, *r1;
    size_t n2 = 0, n1 = 0, i;
    int pol;
    if (ph_target("dihedral:a=1.5,b=1.5", F_HZ, &m))
        return;
    gt_check(fabs(ph_db(peak) - 41.05) < 0.02, "dihedral 1.5 x 1.5 m at 3 GHz: closed-form peak %.3f dBsm (REFERENCES 41.05)",
             ph_db(peak));
    r2 = sbrt_run(&m, mach, "90", "0:90:2", F_HZ, 2, GS_TRACER_BVH, NULL, &n2);
    r1 = sbrt_run(&m, mach, "90", "0:90:2", F_HZ, 1, GS_TRACER_BVH, NULL, &n1);
    if (!gt_check(r2 && r1 && n1 == 46 && n2 == 46, "dihedral sweeps ran (46 aspects each)"))
        goto done;
    for (pol = 0; pol < 2; pol++) {
        const char *pn = pol == GS_POL_VV ? "VV" : "HH";
        double worst = 0, worst_phi = 0;
        int cnt = 0, bad = 0;
        for (i = 0; i < n2; i++) {
            double phi = r2[i].phi_deg, law = dihedral_law(a, b, phi);
            double complex db = r2[i].S.s[pol] - r1[i].S.s[pol];
            double e;
            if (ph_db(law) < ph_db(peak) - 10)
                continue;
            e = sbrt_db(db) - ph_db(law);
            printf("     dihedral %s phi %4.0f: double bounce %8.3f dBsm, law %8.3f, err %+.3f dB; total %8.3f, PO %8.3f\n", pn,
                   phi, sbrt_db(db), ph_db(law), e, sbrt_db(r2[i].S.s[pol]), sbrt_db(r1[i].S.s[pol]));
            cnt++;
            if (fabs(e) > 1)
                bad++;
            if (fabs(e) > fabs(worst))
                worst = e, worst_phi = phi;
        }
        gt_check(cnt >= 30 && bad == 0,
                 "dihedral %s angular law: %d angles within 10 dB of the peak, worst %+.3f dB at phi %g (|err| <= 1)", pn, cnt,
                 worst, worst_phi);
    }
    free(r2);
    free(r1);
    /* the peak and the phase at 45 deg */
    r2 = sbrt_run(&m, mach, "90", "45", F_HZ, 2, GS_TRACER_BVH, NULL, &n2);
    r1 = sbrt_run(&m, mach, "90", "45", F_HZ, 1, GS_TRACER_BVH, NULL, &n1);
    if (gt_check(r2 && r1 && n2 == 1 && n1 == 1, "dihedral at phi 45 ran")) {
        for (pol = 0; pol < 2; pol++) {
            double complex db = r2[0].S.s[pol] - r1[0].S.s[pol];
            double want_deg = pol == GS_POL_VV ? 90 : -90, dph = sbrt_deg(db) - want_deg;
            gt_check(fabs(sbrt_db(db) - ph_db(peak)) <= 0.5,
                     "dihedral %s peak: double bounce %.3f dBsm vs 8 pi a^2 b^2/lambda^2 = %.3f, err %+.3f dB (<= 0.5)",
                     pol ? "HH" : "VV", sbrt_db(db), ph_db(peak), sbrt_db(db) - ph_db(peak));
            gt_check(fabs(sbrt_db(r2[0].S.s[pol]) - ph_db(peak)) <= 0.5,
                     "dihedral %s peak: total (PO + double bounce) %.3f dBsm vs %.3f, err %+.3f dB (<= 0.5)", pol ? "HH" : "VV",
                     sbrt_db(r2[0].S.s[pol]), ph_db(peak), sbrt_db(r2[0].S.s[pol]) - ph_db(peak));
            gt_check(fabs(dph) <= 5, "dihedral %s double-bounce phase %.2f deg vs image theory %+.0f deg (zero path), |err| %.2f <= 5",
                     pol ? "HH" : "VV", sbrt_deg(db), want_deg, fabs(dph));
        }
        gt_check(sbrt_db(r2[0].S.s[GS_POL_HV]) < ph_db(peak) - 40 && sbrt_db(r2[0].S.s[GS_POL_VH]) < ph_db(peak) - 40,
                 "dihedral cross-polar at 45: HV %.1f, VH %.1f dBsm, over 40 dB below the peak", sbrt_db(r2[0].S.s[GS_POL_HV]),
                 sbrt_db(r2[0].S.s[GS_POL_VH]));
    }
    free(r2);
    free(r1);
    /* small phi: the single bounce of the face at near-normal incidence and the double bounce are
     * both significant; the closed form is their coherent sum: PO of face x=0 (width b along y) and
     * of face y=0 (along x), I = cos(t) a b e^{j k b sin t'} sinc(k b sin t'), S_PO = -j 2 sqrt(pi)/lambda I;
     * double bounce S = +-j 2 sqrt(pi)/lambda 2 a b sin(phi) (+ VV, - HH) */
    r2 = sbrt_run(&m, mach, "90", "1:12:1", F_HZ, 2, GS_TRACER_BVH, NULL, &n2);
    if (gt_check(r2 && n2 == 12, "dihedral phi 1..12 ran")) {
        for (pol = 0; pol < 2; pol++) {
            double worst = 0, worst_phi = 0;
            int bad = 0;
            for (i = 0; i < n2; i++) {
                double phi = r2[i].phi_deg * PH_PI / 180, k = 2 * PH_PI / l, c = 2 * sqrt(PH_PI) / l;
                double complex i2 = cos(phi) * a * b * cexp(I * k * b * sin(phi)) * ph_sinc(k * b * sin(phi));
                double complex i1 = sin(phi) * a * b * cexp(I * k * b * cos(phi)) * ph_sinc(k * b * cos(phi));
                double complex s_po = -I * c * (i1 + i2), s_db = (pol == GS_POL_VV ? 1 : -1) * I * c * 2 * a * b * sin(phi);
                double e = sbrt_db(r2[i].S.s[pol]) - sbrt_db(s_po + s_db);
                printf("     dihedral %s phi %4.1f: total %8.3f dBsm, closed form PO + double bounce %8.3f (PO %7.3f, DB %7.3f), err %+.3f\n",
                       pol ? "HH" : "VV", r2[i].phi_deg, sbrt_db(r2[i].S.s[pol]), sbrt_db(s_po + s_db), sbrt_db(s_po),
                       sbrt_db(s_db), e);
                if (fabs(e) > 1)
                    bad++;
                if (fabs(e) > fabs(worst))
                    worst = e, worst_phi = r2[i].phi_deg;
            }
            gt_check(bad == 0, "dihedral %s phi 1..12: PO and double bounce add coherently, worst %+.3f dB at %g (|err| <= 1)",
                     pol ? "HH" : "VV", worst, worst_phi);
        }
    }
    free(r2);
done:
    gs_mesh_release(&m);
}

/* An independent double-bounce reference for the PEC 90 deg dihedral at any aspect: physical
 * optics on each face illuminated by the geometrical-optics reflection of the incident wave from
 * the other face (the image plane wave, only where its ray comes through the other face's finite
 * extent), integrated over the face: the width coordinate u by the midpoint rule (nu samples),
 * the lit interval in z in closed form.  S_pq (m), co- or cross-polar (recv p, transmit q). */
static double complex dihedral_db_ref(double a, double b, double theta_deg, double phi_deg, int recv_h, int send_h, int nu)
{
    double t = theta_deg * PH_PI / 180, p = phi_deg * PH_PI / 180, k = 2 * PH_PI / lambda_m();
    gs_vec3 r = gs_v3(sin(t) * cos(p), sin(t) * sin(p), cos(t));
    gs_vec3 V = gs_v3(cos(t) * cos(p), cos(t) * sin(p), -sin(t)), H = gs_v3(-sin(p), cos(p), 0);
    gs_vec3 q = send_h ? H : V, pr = recv_h ? H : V;
    double complex sum = 0;
    int path, i;
    for (path = 0; path < 2; path++) {
        /* first face's normal n1, second face's n2; the second face spans u along n1 */
        gs_vec3 n1 = path ? gs_v3(1, 0, 0) : gs_v3(0, 1, 0), n2 = path ? gs_v3(0, 1, 0) : gs_v3(1, 0, 0);
        double c1 = gs_v3_dot(n1, r), c2 = gs_v3_dot(n2, r), umax, du;
        gs_vec3 rp, d1, A, vec;
        if (c1 <= 0 || c2 <= 0)
            continue;
        rp = gs_v3_sub(r, gs_v3_scale(n1, 2 * c1));                /* the image wave comes from rp */
        d1 = gs_v3_scale(rp, -1);                                  /* and travels along d1 */
        A = gs_v3_scale(gs_v3_sub(q, gs_v3_scale(n1, 2 * gs_v3_dot(n1, q))), -1); /* E = -M1(q) */
        /* PEC: eta J = 2 n2 x (d1 x A) = 2 [d1 (n2.A) - A (n2.d1)] */
        vec = gs_v3_scale(gs_v3_sub(gs_v3_scale(d1, gs_v3_dot(n2, A)), gs_v3_scale(A, gs_v3_dot(n2, d1))), 2);
        /* a point u n1 + z ez of face 2 traces back along rp to face 1 at distance t = u / c1,
         * at width t c2 (<= b) and height z + t rp_z (within +-a/2) */
        umax = b * c1 / c2;
        if (umax > b)
            umax = b;
        du = umax / nu;
        for (i = 0; i < nu; i++) {
            double u = (i + 0.5) * du, tt = u / c1, zlo = -a / 2, zhi = a / 2, kz = k * (rp.z + r.z);
            double complex zint;
            if (zlo < -a / 2 - tt * rp.z)
                zlo = -a / 2 - tt * rp.z;
            if (zhi > a / 2 - tt * rp.z)
                zhi = a / 2 - tt * rp.z;
            if (zhi <= zlo)
                continue;
            /* the phase e^{j k (rp + r).x}, x = u n1 + z ez */
            zint = fabs(kz) < 1e-12 ? (zhi - zlo) : (cexp(I * kz * zhi) - cexp(I * kz * zlo)) / (I * kz);
            sum += gs_v3_dot(pr, vec) * cexp(I * k * gs_v3_dot(gs_v3_add(rp, r), gs_v3_scale(n1, u))) * zint * du;
        }
    }
    return -I * k / (2 * sqrt(PH_PI)) * sum;
}

/* The double-bounce term of a small-edged dihedral over elevation and azimuth (where the exit
 * ray is not sent straight back and the footprint factor and the path phase do the work)
 * against dihedral_db_ref. */
static void dihedral_aspect_test(const gs_machine *mach)
{
    const double a = 0.3, b = 1.0;
    gs_mesh m;
    gs_rcs_row *r2, *r1;
    size_t n2 = 0, n1 = 0, i;
    int pol, bad = 0, cnt = 0;
    double worst = 0, worst_ph = 0, wt = 0, wp = 0, top = -INFINITY;
    if (ph_target("dihedral:a=0.3,b=1", F_HZ, &m))
        return;
    r2 = sbrt_run(&m, mach, "72:108:4", "20:50:15", F_HZ, 2, GS_TRACER_BVH, NULL, &n2);
    r1 = sbrt_run(&m, mach, "72:108:4", "20:50:15", F_HZ, 1, GS_TRACER_BVH, NULL, &n1);
    if (!gt_check(r2 && r1 && n2 == 30 && n1 == 30, "dihedral 0.3 x 1 m: 30 aspects ran"))
        goto done;
    for (i = 0; i < n2; i++)
        for (pol = 0; pol < 2; pol++) {
            double d = sbrt_db(dihedral_db_ref(a, b, r2[i].theta_deg, r2[i].phi_deg, pol, pol, 4000));
            if (d > top)
                top = d;
        }
    for (i = 0; i < n2; i++)
        for (pol = 0; pol < 2; pol++) {
            double complex ref = dihedral_db_ref(a, b, r2[i].theta_deg, r2[i].phi_deg, pol, pol, 4000);
            double complex got = r2[i].S.s[pol] - r1[i].S.s[pol];
            double e = sbrt_db(got) - sbrt_db(ref), eph = remainder(sbrt_deg(got) - sbrt_deg(ref), 360);
            if (sbrt_db(ref) < top - 20)
                continue;
            cnt++;
            printf("     dihedral 0.3 x 1 %s theta %5.1f phi %4.1f: double bounce %8.3f dBsm %7.2f deg, PO-GO reference %8.3f dBsm %7.2f deg, "
                   "err %+.3f dB %+.2f deg\n",
                   pol ? "HH" : "VV", r2[i].theta_deg, r2[i].phi_deg, sbrt_db(got), sbrt_deg(got), sbrt_db(ref), sbrt_deg(ref), e,
                   eph);
            if (fabs(e) > 0.5 || fabs(eph) > 5)
                bad++;
            if (fabs(e) > fabs(worst))
                worst = e, wt = r2[i].theta_deg, wp = r2[i].phi_deg;
            if (fabs(eph) > fabs(worst_ph))
                worst_ph = eph;
        }
    {
        /* cross-polar: GO through the two mirrors gives none (E_out = R_z(pi) E_in); PO on the
         * second face gives some off the retro direction, from the current along d1, about 26 dB
         * under the co-polar term here and not reciprocal (VH strong, HV weak, in the reference
         * as in the rays).  The launch direction errs by up to 2 x 0.0039 rad (8-bit normals)
         * against the 0.035 rad of the aspect's 2 deg off the edge's normal plane that makes the
         * term, about 15 % of its amplitude (1.3 dB): hence 1.5 dB here, not 0.5 (measured:
         * 0.71 dB at 8 colour bits, 0.078 dB with the machine at 12) */
        double cworst = 0, ctop = -INFINITY;
        int ccnt = 0, cbad = 0, hv;
        for (i = 0; i < n2; i++)
            for (hv = 0; hv < 2; hv++) {
                double d = sbrt_db(dihedral_db_ref(a, b, r2[i].theta_deg, r2[i].phi_deg, hv == 0, hv == 1, 4000));
                if (d > ctop)
                    ctop = d;
            }
        for (i = 0; i < n2; i++)
            for (hv = 0; hv < 2; hv++) {
                double complex ref = dihedral_db_ref(a, b, r2[i].theta_deg, r2[i].phi_deg, hv == 0, hv == 1, 4000);
                double complex got = r2[i].S.s[hv == 0 ? GS_POL_HV : GS_POL_VH] - r1[i].S.s[hv == 0 ? GS_POL_HV : GS_POL_VH];
                double e = sbrt_db(got) - sbrt_db(ref);
                if (sbrt_db(ref) < ctop - 10)
                    continue;
                ccnt++;
                printf("     dihedral 0.3 x 1 %s theta %5.1f phi %4.1f: double bounce %8.3f dBsm, reference %8.3f dBsm, err %+.3f dB\n",
                       hv == 0 ? "HV" : "VH", r2[i].theta_deg, r2[i].phi_deg, sbrt_db(got), sbrt_db(ref), e);
                if (fabs(e) > 1.5)
                    cbad++;
                if (fabs(e) > fabs(cworst))
                    cworst = e;
            }
        gt_check(ccnt >= 8 && cbad == 0,
                 "dihedral 0.3 x 1 m cross-polar double bounce (HV, VH): %d values within 10 dB of the strongest, %.2f dBsm "
                 "(co-polar %.2f), worst %+.3f dB (<= 1.5)",
                 ccnt, ctop, top, cworst);
    }
    gt_check(cnt >= 20 && bad == 0,
             "dihedral 0.3 x 1 m double bounce at theta 72..108, phi 20..50 (%d values within 20 dB of %.2f dBsm) against "
             "PO on GO-lit faces: worst %+.3f dB at (%g, %g) (<= 0.5), phase %+.2f deg (<= 5)",
             cnt, top, worst, wt, wp, worst_ph);
done:
    free(r2);
    free(r1);
    gs_mesh_release(&m);
}

/* Gamma_TE, Gamma_TM of REFERENCES section 2 in the sign convention of material.h (PEC -1, -1). */
static void ref_gamma(const gs_material *mt, double c, double complex *te, double complex *tm)
{
    if (mt->kind == GS_MAT_IMPEDANCE) {
        *te = (mt->eta * c - 1) / (mt->eta * c + 1);
        *tm = (mt->eta - c) / (mt->eta + c);
    } else {
        *te = -1 / (2 * mt->rs * c + 1);
        *tm = -c / (2 * mt->rs + c);
    }
}

static void material_tests(const gs_machine *mach)
{
    gs_mesh m;
    gs_material mats[2];
    size_t n = 0, k;
    gs_rcs_row *pec2, *pec1, *mat2, *mat1;
    const char *names[2] = {"impedance eta 0.4+0.3j", "resistive R 0.7"};
    if (ph_target("dihedral:a=1.5,b=1.5", F_HZ, &m))
        return;
    memset(mats, 0, sizeof mats);
    mats[0].kind = GS_MAT_IMPEDANCE;
    mats[0].eta = 0.4 + 0.3 * I;
    mats[1].kind = GS_MAT_RESISTIVE;
    mats[1].rs = 0.7;
    pec2 = sbrt_run(&m, mach, "90", "20:40:10", F_HZ, 2, GS_TRACER_BVH, NULL, &n);
    pec1 = sbrt_run(&m, mach, "90", "20:40:10", F_HZ, 1, GS_TRACER_BVH, NULL, &n);
    for (k = 0; k < 2; k++) {
        size_t i;
        int pol;
        mat2 = sbrt_run(&m, mach, "90", "20:40:10", F_HZ, 2, GS_TRACER_BVH, &mats[k], &n);
        mat1 = sbrt_run(&m, mach, "90", "20:40:10", F_HZ, 1, GS_TRACER_BVH, &mats[k], &n);
        if (!gt_check(pec2 && pec1 && mat2 && mat1 && n == 3, "%s dihedral sweeps ran", names[k]))
            goto next;
        for (pol = 0; pol < 2; pol++) {
            double wdb = 0, wdeg = 0;
            for (i = 0; i < n; i++) {
                double phi = pec2[i].phi_deg * PH_PI / 180;
                double complex te1, tm1, te2, tm2, want, got;
                /* face y = 0 sees the radar at cos t = sin(phi), face x = 0 at cos t = cos(phi); the
                 * double-bounce ray meets both faces at those incidences (in either order) */
                ref_gamma(&mats[k], sin(phi), &te1, &tm1);
                ref_gamma(&mats[k], cos(phi), &te2, &tm2);
                want = pol == GS_POL_VV ? te1 * te2 : tm1 * tm2;
                got = (mat2[i].S.s[pol] - mat1[i].S.s[pol]) / (pec2[i].S.s[pol] - pec1[i].S.s[pol]);
                printf("     %s %s phi %g: double bounce / PEC double bounce = %.4f%+.4fj, Gamma1 Gamma2 = %.4f%+.4fj\n",
                       names[k], pol ? "HH" : "VV", pec2[i].phi_deg, creal(got), cimag(got), creal(want), cimag(want));
                if (fabs(sbrt_db(got) - sbrt_db(want)) > fabs(wdb))
                    wdb = sbrt_db(got) - sbrt_db(want);
                if (fabs(remainder(sbrt_deg(got) - sbrt_deg(want), 360)) > fabs(wdeg))
                    wdeg = remainder(sbrt_deg(got) - sbrt_deg(want), 360);
            }
            gt_check(fabs(wdb) <= 0.1 && fabs(wdeg) <= 2,
                     "%s %s: double bounce = PEC double bounce x Gamma(t1) Gamma(t2) at phi 20, 30, 40: worst %+.3f dB (<= 0.1), "
                     "%+.2f deg (<= 2)",
                     names[k], pol ? "HH (TM)" : "VV (TE)", wdb, wdeg);
        }
    next:
        free(mat2);
        free(mat1);
    }
    free(pec2);
    free(pec1);
    gs_mesh_release(&m);
}

static void trihedral_tests(const gs_machine *mach)
{
    const double a = 1.5, l = lambda_m(), t0 = acos(1 / sqrt(3.0)) * 180 / PH_PI;
    static const char *shapes[2] = {"trihedral:a=1.5", "trihedral:a=1.5,shape=square"};
    double peaks[2] = {4 * PH_PI * pow(a, 4) / (3 * l * l), 12 * PH_PI * pow(a, 4) / (l * l)};
    double refdb[2] = {33.26, 42.81};
    char th[64];
    int s;
    snprintf(th, sizeof th, "%.12g", t0);
    for (s = 0; s < 2; s++) {
        gs_mesh m;
        gs_rcs_row *r3, *r1, *r2;
        size_t n3 = 0, n1 = 0, n2 = 0;
        int pol;
        if (ph_target(shapes[s], F_HZ, &m))
            continue;
        gt_check(fabs(ph_db(peaks[s]) - refdb[s]) < 0.02, "%s closed-form peak %.3f dBsm (REFERENCES %.2f)", shapes[s],
                 ph_db(peaks[s]), refdb[s]);
        r3 = sbrt_run(&m, mach, th, "45", F_HZ, 3, GS_TRACER_BVH, NULL, &n3);
        r2 = sbrt_run(&m, mach, th, "45", F_HZ, 2, GS_TRACER_BVH, NULL, &n2);
        r1 = sbrt_run(&m, mach, th, "45", F_HZ, 1, GS_TRACER_BVH, NULL, &n1);
        if (gt_check(r3 && r2 && r1, "%s at boresight ran", shapes[s])) {
            for (pol = 0; pol < 2; pol++) {
                double complex tb = r3[0].S.s[pol] - r2[0].S.s[pol];
                double e = sbrt_db(r3[0].S.s[pol]) - ph_db(peaks[s]);
                gt_check(fabs(e) <= 0.5,
                         "%s %s boresight, 3 bounces: %.3f dBsm vs closed form %.3f, err %+.3f dB (<= 0.5) [PO %.2f, 2 bounces %.2f]",
                         shapes[s], pol ? "HH" : "VV", sbrt_db(r3[0].S.s[pol]), ph_db(peaks[s]), e, sbrt_db(r1[0].S.s[pol]),
                         sbrt_db(r2[0].S.s[pol]));
                /* three mirrors through the corner: zero path, E_r = -M3 M2 M1 ... = +E_i: +90 deg */
                gt_check(fabs(sbrt_deg(tb) - 90) <= 5, "%s %s triple-bounce phase %.2f deg vs +90 (zero path through the corner)",
                         shapes[s], pol ? "HH" : "VV", sbrt_deg(tb));
            }
        }
        free(r3);
        free(r2);
        free(r1);
        if (s == 0) {
            /* the angular law over +-15 deg of boresight: a theta cut at phi 45 and a phi cut at
             * boresight theta */
            char cut[64];
            int c;
            for (c = 0; c < 2; c++) {
                double worst = 0, worst_t = 0, worst_p = 0;
                int bad = 0;
                size_t i;
                if (c == 0)
                    snprintf(cut, sizeof cut, "%.12g:%.12g:3", t0 - 15, t0 + 15);
                r3 = sbrt_run(&m, mach, c == 0 ? cut : th, c == 0 ? "45" : "30:60:3", F_HZ, 3, GS_TRACER_BVH, NULL, &n3);
                if (!gt_check(r3 && n3 == 11, "triangular trihedral %s cut ran (11 aspects)", c == 0 ? "theta" : "phi"))
                    continue;
                for (i = 0; i < n3; i++)
                    for (pol = 0; pol < 2; pol++) {
                        double law = trihedral_law(a, r3[i].theta_deg, r3[i].phi_deg);
                        double e = sbrt_db(r3[i].S.s[pol]) - ph_db(law);
                        printf("     triangular trihedral %s theta %7.3f phi %5.1f: %8.3f dBsm, law %8.3f, err %+.3f\n",
                               pol ? "HH" : "VV", r3[i].theta_deg, r3[i].phi_deg, sbrt_db(r3[i].S.s[pol]), ph_db(law), e);
                        if (fabs(e) > 1)
                            bad++;
                        if (fabs(e) > fabs(worst))
                            worst = e, worst_t = r3[i].theta_deg, worst_p = r3[i].phi_deg;
                    }
                gt_check(bad == 0,
                         "triangular trihedral angular law, %s cut +-15 deg (VV, HH): worst %+.3f dB at (%.2f, %.1f) (|err| <= 1)",
                         c == 0 ? "theta" : "phi", worst, worst_t, worst_p);
                free(r3);
            }
        }
        if (s == 0) {
            /* and a ring 15 deg from boresight in 8 directions around it */
            double worst = 0, wt = 0, wp = 0;
            int k, bad = 0, ran = 0;
            gs_vec3 b0 = gs_v3_unit(gs_v3(1, 1, 1)), u = gs_v3_unit(gs_v3(-1, 1, 0)), w = gs_v3_cross(b0, u);
            for (k = 0; k < 8; k++) {
                double ang = k * PH_PI / 4, c15 = cos(15 * PH_PI / 180), s15 = sin(15 * PH_PI / 180);
                gs_vec3 d = gs_v3_add(gs_v3_scale(b0, c15),
                                      gs_v3_scale(gs_v3_add(gs_v3_scale(u, cos(ang)), gs_v3_scale(w, sin(ang))), s15));
                double td = acos(d.z) * 180 / PH_PI, pd = atan2(d.y, d.x) * 180 / PH_PI;
                char ts[32], ps[32];
                snprintf(ts, sizeof ts, "%.10g", td);
                snprintf(ps, sizeof ps, "%.10g", pd);
                r3 = sbrt_run(&m, mach, ts, ps, F_HZ, 3, GS_TRACER_BVH, NULL, &n3);
                if (!r3)
                    continue;
                ran++;
                for (pol = 0; pol < 2; pol++) {
                    double law = trihedral_law(a, td, pd), e = sbrt_db(r3[0].S.s[pol]) - ph_db(law);
                    printf("     triangular trihedral %s 15 deg off boresight at (%.3f, %.3f): %8.3f dBsm, law %8.3f, err %+.3f\n",
                           pol ? "HH" : "VV", td, pd, sbrt_db(r3[0].S.s[pol]), ph_db(law), e);
                    if (fabs(e) > 1)
                        bad++;
                    if (fabs(e) > fabs(worst))
                        worst = e, wt = td, wp = pd;
                }
                free(r3);
            }
            gt_check(ran == 8 && bad == 0,
                     "triangular trihedral angular law on the ring 15 deg from boresight (8 directions, VV, HH): worst %+.3f dB at "
                     "(%.2f, %.2f) (|err| <= 1)",
                     worst, wt, wp);
        }
        gs_mesh_release(&m);
    }
}

/* Rows with bounces are the same bit for bit on 1 and 2 threads (each aspect traces its own rays). */
static void threads_test(const gs_machine *mach)
{
    gs_mesh m;
    gs_rcs_row *a, *b;
    size_t na = 0, nb = 0;
    if (ph_target("trihedral:a=0.3", 10e9, &m))
        return;
    a = sbrt_run_threads(&m, mach, "45:65:10", "30:60:15", 10e9, 3, GS_TRACER_BVH, NULL, 1, &na);
    b = sbrt_run_threads(&m, mach, "45:65:10", "30:60:15", 10e9, 3, GS_TRACER_BVH, NULL, 2, &nb);
    gt_check(a && b && na == 9 && nb == 9 && memcmp(a, b, na * sizeof *a) == 0,
             "trihedral, 3 bounces, 9 aspects: the rows of 1 and 2 threads are bit-identical");
    free(a);
    free(b);
    gs_mesh_release(&m);
}

static void plate_test(const gs_machine *mach)
{
    gs_mesh m;
    gs_rcs_row *r3, *r1;
    size_t n3 = 0, n1 = 0, i, same = 0;
    if (ph_target("plate:a=1,b=1", F_HZ, &m))
        return;
    r3 = sbrt_run(&m, mach, "0:60:20", "0:90:30", F_HZ, 3, GS_TRACER_BVH, NULL, &n3);
    r1 = sbrt_run(&m, mach, "0:60:20", "0:90:30", F_HZ, 1, GS_TRACER_BVH, NULL, &n1);
    if (gt_check(r3 && r1 && n3 == n1 && n3 == 16, "plate sweeps ran")) {
        for (i = 0; i < n3; i++)
            same += memcmp(&r3[i].S, &r1[i].S, sizeof r3[i].S) == 0;
        gt_check(same == n3, "plate alone: 3 bounces give the rows of PO alone bit for bit at %zu of %zu aspects", same, n3);
    }
    free(r3);
    free(r1);
    /* and directly: rays launched, none comes back to the plate */
    {
        gs_view v;
        gs_view_req req = {F_HZ, 16, 0, 4096, 2};
        gs_frame fb = {0};
        gs_err err;
        gs_tracer *tr = NULL;
        gs_sbr sb;
        gs_sbr_init(&sb);
        if (gt_check(gs_view_fit(&v, &m, 0.3, 0.2, &req, NULL, &err) == GS_OK &&
                         gs_render_fast(mach, &m, &v, &fb, NULL, &err) == GS_OK &&
                         gs_tracer_open(&tr, &m, GS_TRACER_BVH, &err) == GS_OK &&
                         gs_sbr_trace(&sb, tr, &m, NULL, &fb, &v, 3, lambda_m(), 0, &err) == GS_OK,
                     "plate: frame and trace"))
            gt_check(sb.rays > 20000 && sb.n == 0 && sb.reached[2] == 0,
                     "plate: %zu rays launched, %zu reached a second bounce, %zu contributions (0)", sb.rays, sb.reached[2], sb.n);
        gs_sbr_release(&sb);
        gs_tracer_close(tr);
        gs_frame_release(&fb);
    }
    gs_mesh_release(&m);
}

static void density_test(const gs_machine *mach)
{
    gs_mesh m;
    gs_view v;
    gs_view_req req = {F_HZ, 4, 0, 4096, 2};
    gs_frame fb = {0};
    gs_err err;
    gs_tracer *tr = NULL;
    gs_sbr sb;
    gs_smatrix S;
    const double l = lambda_m(), peak = 8 * PH_PI * 1.5 * 1.5 * 1.5 * 1.5 / (l * l);
    size_t lit = 0, p;
    if (ph_target("dihedral:a=1.5,b=1.5", F_HZ, &m))
        return;
    gs_sbr_init(&sb);
    memset(&S, 0, sizeof S);
    if (gt_check(gs_view_fit(&v, &m, PH_PI / 2, PH_PI / 4, &req, NULL, &err) == GS_OK &&
                     gs_render_fast(mach, &m, &v, &fb, NULL, &err) == GS_OK &&
                     gs_tracer_open(&tr, &m, GS_TRACER_BVH, &err) == GS_OK &&
                     gs_sbr_trace(&sb, tr, &m, NULL, &fb, &v, 2, l, 0, &err) == GS_OK,
                 "dihedral at 4 pixels per wavelength: frame and trace")) {
        for (p = 0; p < (size_t)fb.width * fb.height; p++)
            lit += gs_frame_covered(&fb, p);
        gt_check(sb.sub == 3 && sb.rays == 9 * lit,
                 "ray density: D = lambda/4 gives %d x %d rays per pixel (ceil(10/4) = 3), %zu rays for %zu lit pixels", sb.sub,
                 sb.sub, sb.rays, lit);
        gs_sbr_add(&sb, F_HZ, &S);
        gt_check(fabs(sbrt_db(S.s[GS_POL_VV]) - ph_db(peak)) <= 0.5 && fabs(sbrt_db(S.s[GS_POL_HH]) - ph_db(peak)) <= 0.5,
                 "dihedral peak from 9 rays per pixel: VV %.3f, HH %.3f dBsm vs %.3f (<= 0.5 dB)", sbrt_db(S.s[GS_POL_VV]),
                 sbrt_db(S.s[GS_POL_HH]), ph_db(peak));
    }
    {
        gs_status st = gs_sbr_trace(&sb, tr, &m, NULL, &fb, &v, 1, l, 0, &err);
        gt_check(st == GS_ERR_ARG, "gs_sbr_trace with 1 bounce: GS_ERR_ARG (%s)", err.msg);
    }
    gs_sbr_release(&sb);
    gs_tracer_close(tr);
    gs_frame_release(&fb);
    gs_mesh_release(&m);
}

/* gs_sbr_add_sweep (recurrences) against gs_sbr_add (libm at every frequency) on a trihedral's
 * contributions, 600 frequencies from 6 to 12 GHz (two reseeds of the recurrence). */
static void sweep_test(const gs_machine *mach)
{
    gs_mesh m;
    gs_view v;
    gs_view_req req = {12e9, 16, 0, 4096, 2};
    gs_frame fb = {0};
    gs_err err;
    gs_tracer *tr = NULL;
    gs_sbr sb;
    enum { NF = 600 };
    static gs_rcs_row rows[NF];
    size_t f, nonflat = 0, i;
    double worst = 0, scale = 0, df = 6e9 / (NF - 1);
    int p;
    if (ph_target("trihedral:a=0.3", 12e9, &m))
        return;
    gs_sbr_init(&sb);
    memset(rows, 0, sizeof rows);
    if (gt_check(gs_view_fit(&v, &m, 1.0, 0.6, &req, NULL, &err) == GS_OK &&
                     gs_render_fast(mach, &m, &v, &fb, NULL, &err) == GS_OK &&
                     gs_tracer_open(&tr, &m, GS_TRACER_BVH, &err) == GS_OK &&
                     gs_sbr_trace(&sb, tr, &m, NULL, &fb, &v, 3, PH_C0 / 12e9, 0, &err) == GS_OK &&
                     gs_sbr_add_sweep(&sb, 6e9, df, NF, rows, &err) == GS_OK,
                 "trihedral a=0.3 at (57.3, 34.4) deg: trace and sweep sum")) {
        for (i = 0; i < sb.n; i++) {
            /* the ones whose footprint factor the recurrence takes by sines, not the series */
            nonflat += fabs(2 * PH_PI * 12e9 / PH_C0 * sb.fx_m[i]) > 0.05 || fabs(2 * PH_PI * 12e9 / PH_C0 * sb.fy_m[i]) > 0.05;
            for (p = 0; p < GS_NPOL; p++)
                scale += cabs(sb.amp[4 * i + p]);
        }
        for (f = 0; f < NF; f++) {
            gs_smatrix S;
            double freq = 6e9 + f * df;
            memset(&S, 0, sizeof S);
            gs_sbr_add(&sb, freq, &S);
            for (p = 0; p < GS_NPOL; p++) {
                double e = cabs(rows[f].S.s[p] - S.s[p]) / (2 * PH_PI * freq / PH_C0 / (2 * sqrt(PH_PI)) * scale);
                if (e > worst)
                    worst = e;
            }
        }
        gt_check(worst < 1e-12 && nonflat > 0,
                 "sweep recurrence vs libm per frequency: %zu contributions (%zu with |k f| > 0.05, by sines), 600 frequencies, "
                 "worst |dS| %.2e of the sum of |terms| (< 1e-12)",
                 sb.n, nonflat, worst);
    }
    gs_sbr_release(&sb);
    gs_tracer_close(tr);
    gs_frame_release(&fb);
    gs_mesh_release(&m);
}

int main(void)
{
    gs_machine mach;
    gs_machine_default(&mach);
    dihedral_tests(&mach);
    dihedral_aspect_test(&mach);
    material_tests(&mach);
    trihedral_tests(&mach);
    plate_test(&mach);
    threads_test(&mach);
    density_test(&mach);
    sweep_test(&mach);
    return gt_finish("test_sbr");
}
