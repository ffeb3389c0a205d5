/* Bistatic PO (include/grecosim/bistatic.h) through gs_rcs_run against references computed here
 * (REFERENCES section 9), the polarisation factors derived in this file from J = 2 n x H_inc
 * with cross products:
 *   - a 1 m plate lit from theta 30 deg at 3 GHz, 16 px/lambda: the closed form
 *     a b sinc(k a q_x/2) sinc(k b q_y/2), q = t + r, around the specular direction (+-14 deg) in
 *     the plane of incidence and across it, within 0.5 dB wherever it is no more than 25 dB below
 *     its peak;
 *   - the plate's forward scattering: 4 pi A_shadow^2 / lambda^2 within 0.5 dB;
 *   - a sphere at ka = 60 (16 px/lambda), bistatic angles 0..150 deg: a numerical PO integral over the lit and
 *     seen cap (Gauss-Legendre), within 0.5 dB, VV and HH;
 *   - bistatic angle 0: the rows equal the monostatic rows bit for bit; at 0.02 deg the bistatic
 *     sum is within 0.01 dB of the monostatic one. */
#include "grecosim/bistatic.h"
#include "physics.h"
#include "testutil.h"

#include <complex.h>

typedef struct v3 {
    double x, y, z;
} v3;
static v3 mk(double x, double y, double z)
{
    v3 v = {x, y, z};
    return v;
}
static double dot(v3 a, v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static v3 cross(v3 a, v3 b) { return mk(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x); }
static v3 add(v3 a, v3 b) { return mk(a.x + b.x, a.y + b.y, a.z + b.z); }
static v3 scl(v3 a, double s) { return mk(a.x * s, a.y * s, a.z * s); }
static v3 unit(v3 a) { return scl(a, 1.0 / sqrt(dot(a, a))); }

/* direction (degrees) and its V = theta-hat, H = phi-hat */
static void dirs(double th, double ph, v3 *r, v3 *V, v3 *H)
{
    double t = th * PH_PI / 180, p = ph * PH_PI / 180;
    *r = mk(sin(t) * cos(p), sin(t) * sin(p), cos(t));
    *V = mk(cos(t) * cos(p), cos(t) * sin(p), -sin(t));
    *H = mk(-sin(p), cos(p), 0);
}

/* e_p . (n x H_inc) with H_inc = k_i x e_q, k_i = -t: the PO current's far field along e_p (half
 * of J = 2 n x H_inc), the amplitude factor of the bistatic PO integrand */
static double pol_factor(v3 n, v3 t, v3 eq, v3 ep)
{
    v3 hinc = cross(scl(t, -1), eq);
    return dot(ep, cross(n, hinc));
}

/* sigma_pq (m^2) of the a x b plate (xy-plane, normal +z) by the closed form */
static void plate_ref(double a, double b, double f, double tt, double tp, double rt, double rp, double sig[2])
{
    double k = 2 * PH_PI * f / PH_C0, lambda = PH_C0 / f;
    v3 t, Vt, Ht, r, Vr, Hr, q, n = mk(0, 0, 1);
    double A;
    dirs(tt, tp, &t, &Vt, &Ht);
    dirs(rt, rp, &r, &Vr, &Hr);
    q = add(t, r);
    A = a * b * ph_sinc(k * a * q.x / 2) * ph_sinc(k * b * q.y / 2);
    sig[0] = 4 * PH_PI / (lambda * lambda) * pow(A * pol_factor(n, t, Vt, Vr), 2);
    sig[1] = 4 * PH_PI / (lambda * lambda) * pow(A * pol_factor(n, t, Ht, Hr), 2);
}

/* Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n) */
static void gauss(int n, double *x, double *w)
{
    int i, j;
    for (i = 0; i < n; i++) {
        double z = cos(PH_PI * (i + 0.75) / (n + 0.5)), pp = 1, dz;
        do {
            double p1 = 1, p2 = 0;
            for (j = 0; j < n; j++) {
                double p3 = p2;
                p2 = p1;
                p1 = ((2 * j + 1) * z * p2 - j * p3) / (j + 1);
            }
            pp = n * (z * p1 - p2) / (z * z - 1);
            dz = p1 / pp;
            z -= dz;
        } while (fabs(dz) > 1e-15);
        x[i] = z;
        w[i] = 2 / ((1 - z * z) * pp * pp);
    }
}

/* sigma_pq of a PEC sphere of radius a by PO over the cap lit by t and seen by r (bistatic angle
 * beta in the t-r plane): n = cos al b + sin al (cos ps e1 + sin ps e2) about the bisector b; both
 * n.t and n.r are positive for al < atan2(cos(beta/2), |cos ps| sin(beta/2)) */
#define GN 32
static void sphere_ref(double a, double f, v3 t, v3 r, v3 ep[2], v3 eq[2], double sig[2])
{
    double k = 2 * PH_PI * f / PH_C0, lambda = PH_C0 / f, gx[GN], gw[GN], beta = acos(fmax(-1, fmin(1, dot(t, r))));
    double cb = cos(beta / 2), sb = sin(beta / 2);
    v3 b = unit(add(t, r)), e1, e2;
    double complex acc[2] = {0, 0};
    int qs, ps_panel, pi, ai, al_panel, p;
    const int npsp = 16, nalp = 8; /* panels per quadrant of psi, panels of alpha */
    gauss(GN, gx, gw);
    if (sb < 1e-12) { /* any e1 normal to b */
        e1 = unit(cross(b, fabs(b.z) < 0.9 ? mk(0, 0, 1) : mk(1, 0, 0)));
    } else {
        e1 = unit(add(t, scl(b, -dot(t, b))));
    }
    e2 = cross(b, e1);
    for (qs = 0; qs < 4; qs++)
        for (ps_panel = 0; ps_panel < npsp; ps_panel++)
            for (pi = 0; pi < GN; pi++) {
                double w0 = PH_PI / 2 / npsp, ps = qs * PH_PI / 2 + (ps_panel + 0.5 * (gx[pi] + 1)) * w0;
                double wps = 0.5 * w0 * gw[pi], amax = atan2(cb, fabs(cos(ps)) * sb), wa = amax / nalp;
                for (al_panel = 0; al_panel < nalp; al_panel++)
                    for (ai = 0; ai < GN; ai++) {
                        double al = (al_panel + 0.5 * (gx[ai] + 1)) * wa, w = wps * 0.5 * wa * gw[ai];
                        v3 n = add(scl(b, cos(al)), scl(add(scl(e1, cos(ps)), scl(e2, sin(ps))), sin(al)));
                        double complex ph = cexp(I * k * a * dot(add(t, r), n)) * a * a * sin(al) * w;
                        for (p = 0; p < 2; p++)
                            acc[p] += pol_factor(n, t, eq[p], ep[p]) * ph;
                    }
            }
    for (p = 0; p < 2; p++)
        sig[p] = 4 * PH_PI / (lambda * lambda) * (creal(acc[p]) * creal(acc[p]) + cimag(acc[p]) * cimag(acc[p]));
}

/* The plate's pixels per wavelength (the command's default).  With the sub-pixel edge term off
 * the plate's edges sit on the pixel grid: at 16 the plane-of-incidence cut measured 0.565 dB at
 * -13.5 deg (a sidelobe 20 dB down), at 32 0.35 dB; with it (gs_aspect_opts_bistatic keeps it)
 * 0.03 dB at either. */
#ifndef PLATE_PPW
#define PLATE_PPW 16
#endif
static double sig_of(const gs_rcs_row *r, int p)
{
    double complex s = r->S.s[p];
    return creal(s) * creal(s) + cimag(s) * cimag(s);
}

/* One bistatic aspect (absolute directions) through gs_rcs_run: VV and HH into sig. */
static int run_bi(const gs_mesh *m, const gs_machine *mach, double f, double ppw, double tt, double tp, double rt,
                  double rp, double sig[2])
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n;
    if (ph_job(&job, m, mach, 2, NULL, NULL, NULL))
        return -1;
    gs_aspect_opts_bistatic(&job.terms);
    job.bistatic = 1;
    job.theta_deg = ph_point(tt);
    job.phi_deg = ph_point(tp);
    job.rx_theta_deg = ph_point(rt);
    job.rx_phi_deg = ph_point(rp);
    job.freq_hz = ph_point(f);
    job.req.ppw = ppw;
    if (ph_run(&job, &rows, &n, NULL))
        return -1;
    sig[0] = sig_of(&rows[0], GS_POL_VV);
    sig[1] = sig_of(&rows[0], GS_POL_HH);
    free(rows);
    return 0;
}

/* The plate's cut: rx = cos(u) s + sin(u) w for u in [-umax, umax] about the specular s, w the
 * cut's other axis; errors against the closed form where it is within 25 dB of its peak. */
static void plate_cut(const gs_mesh *m, const gs_machine *mach, const char *name, v3 w)
{
    double f = 3e9, tt = 30, peak[2], u, worst = 0, worst_u = 0;
    v3 s = mk(-sin(tt * PH_PI / 180), 0, cos(tt * PH_PI / 180));
    int n = 0, bad = 0, p;
    plate_ref(1, 1, f, tt, 0, tt, 180, peak);
    for (u = -14; u <= 14 + 1e-9; u += 0.5) {
        v3 r = add(scl(s, cos(u * PH_PI / 180)), scl(w, sin(u * PH_PI / 180)));
        double rt = acos(r.z) * 180 / PH_PI, rp = atan2(r.y, r.x) * 180 / PH_PI, ref[2], got[2];
        plate_ref(1, 1, f, tt, 0, rt, rp, ref);
        if (ph_db(ref[0]) < ph_db(peak[0]) - 25 && ph_db(ref[1]) < ph_db(peak[1]) - 25)
            continue;
        if (run_bi(m, mach, f, PLATE_PPW, tt, 0, rt, rp, got)) {
            bad++;
            continue;
        }
        for (p = 0; p < 2; p++) {
            double e;
            if (ph_db(ref[p]) < ph_db(peak[p]) - 25)
                continue;
            e = ph_db(got[p]) - ph_db(ref[p]);
            n++;
            if (fabs(e) > 0.5)
                bad++;
            if (fabs(e) > worst)
                worst = fabs(e), worst_u = u;
        }
    }
    gt_check(n > 20 && bad == 0,
             "plate 1x1 m, 3 GHz, tx theta 30: %s cut about specular: %d values (VV, HH) within 25 dB of the %.2f dBsm "
             "peak, worst |err| %.3f dB at %+.2f deg (<= 0.5), %d over",
             name, n, ph_db(peak[0]), worst, worst_u, bad);
}

int main(void)
{
    gs_machine mach;
    gs_mesh m;
    gs_machine_default(&mach);

    /* ---- the plate ---- */
    if (ph_target("plate:a=1,b=1", 3e9, &m))
        return 1;
    {
        double ref[2], got[2];
        plate_ref(1, 1, 3e9, 30, 0, 30, 180, ref);
        gt_check(fabs(ph_db(ref[0]) - ph_db(4 * PH_PI * 0.75 / pow(PH_C0 / 3e9, 2))) < 1e-9,
                 "closed form at specular: %.4f dBsm = 4 pi A^2 cos^2(30) / lambda^2", ph_db(ref[0]));
        plate_cut(&m, &mach, "plane of incidence", mk(cos(30 * PH_PI / 180), 0, sin(30 * PH_PI / 180)));
        plate_cut(&m, &mach, "across the plane of incidence", mk(0, 1, 0));
        /* forward: rx = -t = (150, 180) */
        if (!run_bi(&m, &mach, 3e9, 16, 30, 0, 150, 180, got)) {
            double lambda = PH_C0 / 3e9, A = cos(30 * PH_PI / 180), fw = 4 * PH_PI * A * A / (lambda * lambda);
            gt_check(fabs(ph_db(got[0]) - ph_db(fw)) <= 0.5 && fabs(ph_db(got[1]) - ph_db(fw)) <= 0.5,
                     "plate forward scattering (tx 30,0; rx 150,180): VV %.3f, HH %.3f dBsm, 4 pi A_shadow^2/lambda^2 = "
                     "%.3f dBsm (<= 0.5 dB)",
                     ph_db(got[0]), ph_db(got[1]), ph_db(fw));
        } else {
            gt_check(0, "plate forward scattering ran");
        }
    }
    gs_mesh_release(&m);

    /* ---- the sphere: ka = 60 ---- */
    {
        double a = 0.5, f = 60.0 / a * PH_C0 / (2 * PH_PI), beta, worst = 0, worst_b = 0;
        int bad = 0, n = 0, p;
        if (ph_target("sphere:r=0.5", f, &m))
            return 1;
        for (beta = 0; beta <= 150 + 1e-9; beta += 10) {
            v3 t, Vt, Ht, r, Vr, Hr, ep[2], eq[2];
            double ref[2], got[2];
            dirs(90, 0, &t, &Vt, &Ht);
            dirs(90, beta, &r, &Vr, &Hr);
            ep[0] = Vr, ep[1] = Hr, eq[0] = Vt, eq[1] = Ht;
            sphere_ref(a, f, t, r, ep, eq, ref);
            if (run_bi(&m, &mach, f, 16, 90, 0, 90, beta, got)) {
                bad++;
                continue;
            }
            for (p = 0; p < 2; p++) {
                double e = ph_db(got[p]) - ph_db(ref[p]);
                printf("  sphere ka 60 beta %5.1f %s: grecosim %.3f dBsm, PO integral %.3f dBsm, err %+.3f dB\n", beta,
                       p ? "HH" : "VV", ph_db(got[p]), ph_db(ref[p]), e);
                n++;
                if (fabs(e) > 0.5)
                    bad++;
                if (fabs(e) > worst)
                    worst = fabs(e), worst_b = beta;
            }
        }
        gt_check(n == 32 && bad == 0,
                 "sphere r 0.5 m, ka 60, tx (90,0), rx (90,beta) for beta 0..150: %d values, worst |err| %.3f dB at beta "
                 "%g (<= 0.5) against the lit-and-seen PO integral",
                 n, worst, worst_b);
        /* the integral's own check: beta = 0 gives the exact monostatic PO of the sphere */
        {
            v3 t, Vt, Ht, ep[2], eq[2];
            double ref[2], ka = 60, exact = PH_PI * a * a * ph_sphere_po(ka);
            dirs(90, 0, &t, &Vt, &Ht);
            ep[0] = eq[0] = Vt, ep[1] = eq[1] = Ht;
            sphere_ref(a, f, t, t, ep, eq, ref);
            gt_check(fabs(ph_db(ref[0]) - ph_db(exact)) < 0.01,
                     "the test's cap integral at beta 0: %.4f dBsm, exact PO pi a^2 (1 - sin 2ka/ka + ...) %.4f dBsm",
                     ph_db(ref[0]), ph_db(exact));
        }

        /* ---- bistatic angle 0: the monostatic rows bit for bit; 0.02 deg: continuity ---- */
        {
            gs_rcs_job mono, bi;
            gs_rcs_row *rm = NULL, *rb = NULL;
            size_t nm, nb, i, same = 0, want = 0;
            if (ph_job(&mono, &m, &mach, 2, "0:60:30", "0:90:45", "5.0e9:5.8e9:0.2e9") ||
                ph_job(&bi, &m, &mach, 2, "0:60:30", "0:90:45", "5.0e9:5.8e9:0.2e9"))
                return 1;
            gs_aspect_opts_bistatic(&mono.terms);
            gs_aspect_opts_bistatic(&bi.terms);
            bi.bistatic = 1;
            bi.rx_theta_deg = bi.theta_deg;
            bi.rx_phi_deg = bi.phi_deg;
            if (ph_run(&mono, &rm, &nm, NULL) || ph_run(&bi, &rb, &nb, NULL))
                return 1;
            /* bistatic rows: theta, phi, rx_theta, rx_phi, freq; the receiver at the transmitter where
             * the rx indices equal the tx ones */
            for (i = 0; i < nb; i++) {
                size_t nf = 5, a_ = i / nf, f_ = i % nf, nr = 9, at = a_ / nr, ar = a_ % nr;
                if (at != ar)
                    continue;
                want++;
                same += rb[i].theta_deg == rb[i].rx_theta_deg && rb[i].phi_deg == rb[i].rx_phi_deg &&
                        memcmp(&rb[i].S, &rm[at * nf + f_].S, sizeof rb[i].S) == 0;
            }
            gt_check(want == nm && same == want,
                     "bistatic angle 0: %zu of %zu rows' S equal the monostatic rows' bit for bit (%zu bistatic rows)",
                     same, want, nb);
            free(rm);
            free(rb);
        }
        {
            double got[2], mono_s[2];
            if (!run_bi(&m, &mach, f, 16, 60, 20, 60.02, 20, got) && !run_bi(&m, &mach, f, 16, 60, 20, 60, 20, mono_s))
                gt_check(fabs(ph_db(got[0]) - ph_db(mono_s[0])) < 0.01 && fabs(ph_db(got[1]) - ph_db(mono_s[1])) < 0.01,
                         "bistatic angle 0.02 deg (the bistatic sum) %.4f / %.4f dBsm against the monostatic %.4f / %.4f "
                         "(VV / HH, < 0.01 dB)",
                         ph_db(got[0]), ph_db(got[1]), ph_db(mono_s[0]), ph_db(mono_s[1]));
        }
        gs_mesh_release(&m);
    }
    return gt_finish("test_bistatic");
}
