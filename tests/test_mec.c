/*
 * Edge diffraction by equivalent edge currents (src/greco/mec.c) against references computed
 * here independently:
 *   1. the fringe coefficients on the Keller cone against Keller's wedge diffraction coefficient
 *      in the Kouyoumjian-Pathak cot form minus the PO end-point term of each lit face, both
 *      derived below from their textbook forms; the knife edge sigma = L^2/pi;
 *   2. one straight edge of a plate through the chain (view, render, z-buffer visibility,
 *      pieces, sinc) against a numerical integral along the edge of the equivalent currents,
 *      at oblique aspects and three frequencies, all four polarisations;
 *   3. visibility: a plate half hidden behind another;
 *   4. reciprocity S_HV = S_VH through gs_rcs_run on a plate and a dihedral at oblique aspects
 *      (and cross-polarisation really present there);
 *   5. a long strip in its principal plane, where PO fails at wide angles: PO + MEC against the
 *      first-order GTD of the strip (Keller's coefficients at both long edges, the form Ross
 *      used for plates), both polarisations, and at PO's nulls the level first-order GTD fills
 *      them to (the knife-edge b^2/pi), no more;
 *   6. a long square bar (90-degree wedges, n = 1.5), where first-order diffraction separates
 *      H and V: PO + MEC against the first-order GTD of its three visible edges;
 *   7. the CLI flag --edges: default on for a target with edges, bad values exit 2.
 */
#include "grecosim/run.h"
#include "grecosim/mec.h"
#include "physics.h"
#include "testutil.h"

#include <complex.h>

/* ---- references ---- */

/* Keller's coefficient for a wedge of exterior angle n pi, backscatter (phi = phi'), time
 * e^{+j w t}, in the Kouyoumjian-Pathak form:
 *   D = -e^{-j pi/4} / (2 n sqrt(2 pi k)) [cot((pi + (phi - phi'))/2n) + cot((pi - (phi - phi'))/2n)
 *                                          -+ (cot((pi + (phi + phi'))/2n) + cot((pi - (phi + phi'))/2n))]
 * (- soft, + hard). */
static double complex keller(double n, double phi, double k, int hard)
{
    double complex pre = -cexp(-I * PH_PI / 4) / (2 * n * sqrt(2 * PH_PI * k));
    double a = 2.0 / tan(PH_PI / (2 * n));
    double b = 1.0 / tan((PH_PI + 2 * phi) / (2 * n)) + 1.0 / tan((PH_PI - 2 * phi) / (2 * n));
    return pre * (hard ? a + b : a - b);
}

/* A long edge of length L seen broadside radiates sigma = (2 L^2 / lambda) sigma_2D with
 * sigma_2D = 2 pi |D|^2, so |S| / L = |D| sqrt(2k).  The phase e^{j pi/4} makes Keller's pole at a
 * face's specular direction equal PO's (both are that face's flash); for hard polarisation the
 * scalar is H, and in backscatter E_s = -eta H_s x k_i flips the sign of the co-polar E. */
static double complex keller_s(double n, double phi, double k, int hard)
{
    return (hard ? -1.0 : 1.0) * sqrt(2 * k) * cexp(I * PH_PI / 4) * keller(n, phi, k, hard);
}

/* PO end-point term per unit length of a lit face at angle psi from it (REFERENCES section 2,
 * S = -j (2 sqrt(pi)/lambda) Int (n.r) e^{j 2 k r.x} dS over the half-plane v >= 0 of the face:
 * the v = 0 end of Int e^{j 2 k v cos(psi) sin(beta)} dv is -1 / (j 2 k cos(psi) sin(beta)), and
 * n.r = sin(beta) sin(psi)): S/L = tan(psi) / (2 sqrt(pi)), any beta, any k. */
static double po_end(double psi) { return tan(psi) / (2 * sqrt(PH_PI)); }

/* Fringe coefficients (co-polar, per unit length): Keller minus the lit faces' PO. */
static void ref_fringe(double n, double phi, double *cs, double *ch, double *imag_max)
{
    double k = 2 * PH_PI / 0.1, po = 0;
    double complex s = keller_s(n, phi, k, 0), h = keller_s(n, phi, k, 1);
    if (phi < PH_PI)
        po += po_end(phi);
    if (n * PH_PI - phi < PH_PI)
        po += po_end(n * PH_PI - phi);
    *cs = creal(s) - po;
    *ch = creal(h) - po;
    if (imag_max) {
        double m = fabs(cimag(s)) > fabs(cimag(h)) ? fabs(cimag(s)) : fabs(cimag(h));
        if (m > *imag_max)
            *imag_max = m;
    }
}

/* The monostatic scattering matrix per unit length of an edge (t along it, d0 into face 0,
 * n0 the normal of face 0 into the wedge's exterior sector of angle n pi) radiated by the
 * equivalent currents: an electric current I ~ (E_i . t) c_s / sin^2 beta seen through (e_p . t),
 * a magnetic current M ~ (H_i . t) c_h / sin^2 beta seen through (h_p . t), H_i = r x E_i the
 * (unit) incident magnetic field's direction for each transmit basis vector. */
static void ref_edge_smatrix(gs_vec3 t, gs_vec3 d0, gs_vec3 n0, double n, double th, double ph, double complex s[4])
{
    gs_vec3 r = gs_radar_dir(th, ph), e[2] = {gs_theta_hat(th, ph), gs_phi_hat(th, ph)}, hh[2];
    double sb2 = 1.0 - gs_v3_dot(r, t) * gs_v3_dot(r, t), psi, cs, ch;
    int p, q;
    hh[0] = gs_v3_cross(r, e[0]);
    hh[1] = gs_v3_cross(r, e[1]);
    psi = atan2(gs_v3_dot(r, n0), gs_v3_dot(r, d0));
    if (psi < 0)
        psi += 2 * PH_PI;
    /* near a face's specular direction: the mean of the two sides (the pole cancels) */
    if (fabs(cos(psi)) < 1e-4 || fabs(cos(n * PH_PI - psi)) < 1e-4) {
        double a1, b1, a2, b2;
        ref_fringe(n, psi - 3e-4, &a1, &b1, NULL);
        ref_fringe(n, psi + 3e-4, &a2, &b2, NULL);
        cs = 0.5 * (a1 + a2), ch = 0.5 * (b1 + b2);
    } else {
        ref_fringe(n, psi, &cs, &ch, NULL);
    }
    for (p = 0; p < 2; p++)
        for (q = 0; q < 2; q++) {
            double v = (gs_v3_dot(e[p], t) * gs_v3_dot(e[q], t) * cs + gs_v3_dot(hh[p], t) * gs_v3_dot(hh[q], t) * ch) / sb2;
            /* index: VV 0, HH 1, HV 2 (p = H, q = V), VH 3 */
            s[p == 0 ? (q == 0 ? 0 : 3) : (q == 0 ? 2 : 1)] = v;
        }
}

static double cabs2(double complex z) { return creal(z) * creal(z) + cimag(z) * cimag(z); }

/* ---- 1. coefficients ---- */

static void test_coefficients(void)
{
    static const double ns[] = {2.0, 1.5, 1.75};
    double worst = 0, imag_max = 0, worst_geo = 0;
    int i, j, cnt = 0;
    for (i = 0; i < 3; i++)
        for (j = 1; j < 40; j++) {
            double n = ns[i], phi = n * PH_PI * j / 40.0, cs, ch, rs, rh;
            if (fabs(cos(phi)) < 1e-3 || fabs(cos(n * PH_PI - phi)) < 1e-3)
                continue;
            gs_mec_fringe(n, phi, phi < PH_PI, n * PH_PI - phi < PH_PI, &cs, &ch);
            ref_fringe(n, phi, &rs, &rh, &imag_max);
            if (fabs(cs - rs) > worst)
                worst = fabs(cs - rs);
            if (fabs(ch - rh) > worst)
                worst = fabs(ch - rh);
            cnt++;
        }
    gt_check(cnt > 90 && worst < 1e-12 && imag_max < 1e-12,
             "fringe coefficients = Keller (cot form) - PO end points at %d angles, n = 2, 1.5, 1.75: worst |diff| %.2e "
             "(<= 1e-12), largest imaginary part of the reference %.1e (real, <= 1e-12)",
             cnt, worst, imag_max);
    /* finite at the specular direction of face 0 (the poles cancel): continuous across it */
    {
        double a, b, c, d, e, f;
        gs_mec_fringe(2, PH_PI / 2, 1, 0, &a, &b);
        gs_mec_fringe(2, PH_PI / 2 - 0.01, 1, 0, &c, &d);
        gs_mec_fringe(2, PH_PI / 2 + 0.01, 1, 0, &e, &f);
        printf("  half-plane at its face's normal: c_s %.6f c_h %.6f; at +-0.01 rad: %.6f %.6f / %.6f %.6f; "
               "-+1/(2 sqrt(pi)) = %.6f\n",
               a, b, c, d, e, f, 1 / (2 * sqrt(PH_PI)));
        gt_check(isfinite(a) && fabs(a + 1 / (2 * sqrt(PH_PI))) < 1e-6 && fabs(b - 1 / (2 * sqrt(PH_PI))) < 1e-6 &&
                     fabs(a - 0.5 * (c + e)) < 1e-4 && fabs(b - 0.5 * (d + f)) < 1e-4,
                 "half-plane at normal incidence: c_s = -1/(2 sqrt pi), c_h = +1/(2 sqrt pi) (Keller's 1 of "
                 "sec((phi-phi')/2)), finite and continuous across the pole");
    }
    /* knife edge: a half-plane seen edge-on from its free side, E along the edge: sigma = L^2/pi */
    {
        double cs, ch, L = 2.0;
        gs_mec_fringe(2, PH_PI - 1e-9, 1, 0, &cs, &ch);
        printf("  knife edge L = %g m edge-on, E along the edge: sigma %.6f m^2, L^2/pi %.6f m^2; H along it %.2e\n", L,
               L * L * cs * cs, L * L / PH_PI, L * L * ch * ch);
        gt_check(fabs(L * L * cs * cs - L * L / PH_PI) < 1e-6 && L * L * ch * ch < 1e-12,
                 "knife edge seen edge-on: sigma = L^2/pi with E along the edge (soft), 0 with H along it (hard)");
    }
    /* the geometry: a plate edge along y at x = +a/2 (face toward -x), radar in the xz-plane at
     * theta: the face is seen at phi = pi/2 + theta, VV is hard, HH soft, no cross-pol */
    for (j = 0; j <= 8; j++) {
        double th = (5 + 10 * j) * PH_PI / 180, w[3], rs, rh;
        gs_vec3 d0 = gs_v3(-1, 0, 0);
        int ok = gs_mec_edge_coeffs(gs_v3(0, 1, 0), d0, NULL, th, 0.0, w);
        ref_fringe(2, PH_PI / 2 + th, &rs, &rh, NULL);
        if (!ok || fabs(w[0] - rh) > worst_geo)
            worst_geo = ok ? fabs(w[0] - rh) : 1;
        if (fabs(w[1] - rs) > worst_geo)
            worst_geo = fabs(w[1] - rs);
        if (fabs(w[2]) > worst_geo)
            worst_geo = fabs(w[2]);
    }
    gt_check(worst_geo < 1e-9, "plate edge on the Keller cone: VV = hard, HH = soft coefficient, HV = 0 (worst %.1e)",
             worst_geo);
    /* a crease between faces 90 degrees apart seen from inside is re-entrant: no term */
    {
        double w[3];
        int ok = gs_mec_edge_coeffs(gs_v3(0, 0, 1), gs_v3(1, 0, 0), &(gs_vec3){0, 1, 0}, 60 * PH_PI / 180,
                                    45 * PH_PI / 180, w);
        gt_check(!ok && w[0] == 0 && w[1] == 0 && w[2] == 0, "inside of a 90-degree dihedral (n = 0.5): left out");
    }
}

/* ---- chain helpers ---- */

typedef struct chain {
    gs_machine mach;
    gs_view v;
    gs_frame fb;
    gs_mec mec;
} chain;

static int chain_run(chain *c, const gs_mesh *m, double th_deg, double ph_deg, double fmax, double ppw)
{
    gs_view_req req = {fmax, ppw, 0, 4096, 2};
    gs_err err;
    int capped = 0;
    if (gs_view_fit(&c->v, m, th_deg * PH_PI / 180, ph_deg * PH_PI / 180, &req, &capped, &err) ||
        gs_render_fast(&c->mach, m, &c->v, &c->fb, NULL, &err) || gs_mec_extract(&c->mec, m, &c->v, &c->fb, fmax, &err)) {
        printf("chain: %s\n", err.msg);
        return -1;
    }
    return 0;
}

/* ---- 2. one straight edge ---- */

static void test_single_edge(chain *c)
{
    gs_mesh m;
    gs_edge keep[64];
    size_t e, nk = 0;
    double a = 0.4, b = 0.3, worst = 0;
    static const double asp[][2] = {{35, 20}, {60, -40}, {20, 75}, {75, 10}, {110, 30}};
    double freqs[3] = {2.5e9, 3e9, 3.7e9};
    int i, f, p, nvis_ok = 1;
    if (ph_target("plate:a=0.4,b=0.3", 3e9, &m))
        return;
    /* keep only the edge along y at x = +a/2 (however the plate's rim is split into segments) */
    for (e = 0; e < m.nedges && nk < 64; e++)
        if (fabs(m.pos[m.edges[e].v[0]].x - a / 2) < 1e-9 && fabs(m.pos[m.edges[e].v[1]].x - a / 2) < 1e-9)
            keep[nk++] = m.edges[e];
    memcpy(m.edges, keep, nk * sizeof *keep);
    m.nedges = nk;
    for (i = 0; i < 5; i++) {
        double complex acc[9] = {0}, ref[3][4];
        double th = asp[i][0] * PH_PI / 180, ph = asp[i][1] * PH_PI / 180;
        if (chain_run(c, &m, asp[i][0], asp[i][1], freqs[2], 16))
            break;
        if (c->mec.hidden != 0)
            nvis_ok = 0;
        gs_mec_integral(&c->mec, freqs, 3, acc);
        /* reference: midpoint rule with 4000 points along y in [-b/2, b/2] */
        for (f = 0; f < 3; f++) {
            double k = 2 * PH_PI * freqs[f] / PH_C0;
            gs_vec3 r = gs_radar_dir(th, ph);
            int s, np = 4000;
            double complex unit[4];
            /* the face is z = 0 toward -x; its normal on the radar's side */
            ref_edge_smatrix(gs_v3(0, 1, 0), gs_v3(-1, 0, 0), gs_v3(0, 0, r.z >= 0 ? 1 : -1), 2, th, ph, unit);
            for (p = 0; p < 4; p++)
                ref[f][p] = 0;
            for (s = 0; s < np; s++) {
                double y = -b / 2 + b * (s + 0.5) / np;
                double complex ph2 = cexp(I * 2 * k * (r.x * a / 2 + r.y * y)) * (b / np);
                for (p = 0; p < 4; p++)
                    ref[f][p] += unit[p] * ph2;
            }
            for (p = 0; p < 4; p++) {
                double complex got = p < 3 ? acc[3 * f + p] : acc[3 * f + 2];
                double err = sqrt(cabs2(got - ref[f][p])), scale = sqrt(cabs2(ref[f][0]) + cabs2(ref[f][1]));
                if (err / scale > worst)
                    worst = err / scale;
            }
            if (f == 1)
                printf("  edge x=a/2, theta %g phi %g, 3 GHz: VV %.5f%+.5fj ref %.5f%+.5fj  HH %.5f%+.5fj ref %.5f%+.5fj  "
                       "HV %.5f%+.5fj ref %.5f%+.5fj\n",
                       asp[i][0], asp[i][1], creal(acc[3]), cimag(acc[3]), creal(ref[1][0]), cimag(ref[1][0]),
                       creal(acc[4]), cimag(acc[4]), creal(ref[1][1]), cimag(ref[1][1]), creal(acc[5]), cimag(acc[5]),
                       creal(ref[1][2]), cimag(ref[1][2]));
        }
    }
    gt_check(worst < 1e-5 && nvis_ok,
             "one straight edge, 5 oblique aspects (front and back) x 3 frequencies x VV HH HV VH: worst |S - S_ref| / |S_ref| "
             "%.2e (<= 1e-5), no sample hidden",
             worst);
    gs_mesh_release(&m);
}

/* ---- 3. visibility ---- */

static int add_quad(gs_mesh *m, gs_vec3 a, gs_vec3 b, gs_vec3 cc, gs_vec3 d)
{
    uint32_t i0, i1, i2, i3;
    gs_vec3 z = gs_v3(0, 0, 1);
    if (gs_mesh_add_vertex(m, a, z, &i0) || gs_mesh_add_vertex(m, b, z, &i1) || gs_mesh_add_vertex(m, cc, z, &i2) ||
        gs_mesh_add_vertex(m, d, z, &i3) || gs_mesh_add_face(m, i0, i1, i2, 0) || gs_mesh_add_face(m, i0, i2, i3, 0))
        return -1;
    return 0;
}

static void test_visibility(chain *c)
{
    gs_mesh m;
    double frac, expect;
    gs_mesh_init(&m);
    /* plate A: 1 x 1 at z = 0; plate B: 0.6 x 1.4 at z = 0.3 over x in [-0.6, 0] */
    if (add_quad(&m, gs_v3(-0.5, -0.5, 0), gs_v3(0.5, -0.5, 0), gs_v3(0.5, 0.5, 0), gs_v3(-0.5, 0.5, 0)) ||
        add_quad(&m, gs_v3(-0.6, -0.7, 0.3), gs_v3(0, -0.7, 0.3), gs_v3(0, 0.7, 0.3), gs_v3(-0.6, 0.7, 0.3)) ||
        gs_mesh_find_edges(&m, 30 * PH_PI / 180) || chain_run(c, &m, 3, 0, 3e9, 16)) {
        gt_check(0, "visibility scene built");
        gs_mesh_release(&m);
        return;
    }
    /* from theta = 3 deg (toward +x) a point (x, 0) of A is behind B when x + 0.3 tan(3 deg) lies in
     * [-0.6, 0]: hidden are A's edge at x = -0.5 (1 m) and the parts x < -0.3 tan(3 deg) of its two
     * edges along x (0.484 m each), of 4 m of A's rim and 4 m of B's */
    expect = (1.0 + 2 * (0.5 - 0.3 * tan(3 * PH_PI / 180))) / 8.0;
    frac = (double)c->mec.hidden / (double)c->mec.samples;
    printf("  %zu edges, %zu samples, %zu hidden: fraction %.4f, expected %.4f\n", m.nedges, c->mec.samples,
           c->mec.hidden, frac, expect);
    gt_check(m.nedges == 8 && fabs(frac - expect) < 0.005,
             "z-buffer visibility: hidden fraction of edge samples %.4f within 0.005 of the %.4f hidden by the nearer plate",
             frac, expect);
    gs_mesh_release(&m);
}

/* ---- 4. reciprocity ---- */

static int run_job_sil(const gs_mesh *m, const gs_machine *mach, const char *th, const char *ph, const char *fr, int mode,
                       int silhouette, gs_rcs_row **rows, size_t *n)
{
    gs_rcs_job job;
    if (ph_job(&job, m, mach, 2, th, ph, fr))
        return -1;
    job.terms.silhouette.on = silhouette;
    job.terms.edge_currents.mode = mode;
    job.terms.edge_currents.first_order = 1; /* the references here are first-order; the double diffraction: test_mec2 */
    return ph_run(&job, rows, n, NULL);
}

static int run_job(const gs_mesh *m, const gs_machine *mach, const char *th, const char *ph, const char *fr, int mode,
                   gs_rcs_row **rows, size_t *n)
{
    return run_job_sil(m, mach, th, ph, fr, mode, 1, rows, n);
}

static void test_reciprocity(const gs_machine *mach)
{
    static const char *specs[] = {"plate:a=0.5,b=0.4", "dihedral:a=0.4,b=0.3"};
    int s, mode;
    for (s = 0; s < 2; s++)
        for (mode = GS_EDGES_MEC; mode <= GS_EDGES_BITMAP; mode++) {
            gs_mesh m;
            gs_rcs_row *rows = NULL;
            size_t n = 0, i;
            double worst = 0, xmin = INFINITY;
            if (ph_target(specs[s], 6e9, &m))
                continue;
            if (run_job(&m, mach, "25:75:25", "20:80:30", "4e9:6e9:1e9", mode, &rows, &n) == 0) {
                for (i = 0; i < n; i++) {
                    double co = sqrt(cabs2(rows[i].S.s[GS_POL_VV]) + cabs2(rows[i].S.s[GS_POL_HH]));
                    double d = sqrt(cabs2(rows[i].S.s[GS_POL_HV] - rows[i].S.s[GS_POL_VH])) / co;
                    double x = sqrt(cabs2(rows[i].S.s[GS_POL_HV])) / co;
                    if (d > worst)
                        worst = d;
                    if (x < xmin)
                        xmin = x;
                }
                gt_check(n == 27 && worst < 1e-12 && xmin > 1e-4,
                         "reciprocity, %s, --edges %s, 9 oblique aspects x 3 frequencies: max |S_HV - S_VH| / |S_co| = %.1e "
                         "(<= 1e-12); cross-pol present, smallest |S_HV| / |S_co| %.1e (> 1e-4)",
                         specs[s], mode == GS_EDGES_MEC ? "mec" : "bitmap", worst, xmin);
            }
            free(rows);
            gs_mesh_release(&m);
        }
}

/* ---- 5. long strip, principal plane ---- */

static void strip_ref(double a, double b, double k, double th, double complex *vv, double complex *hh)
{
    double X = k * a * sin(th);
    double complex sides[4], acc_v = 0, acc_h = 0;
    int side, s, np = 2000;
    /* the long edges (along y, length b): Keller at x = +a/2 (face toward -x, seen at pi/2 + theta) and
     * x = -a/2 (pi/2 - theta), the PO of the plate included (it is their end-point terms) */
    *hh = b * (keller_s(2, PH_PI / 2 + th, k, 0) * cexp(I * X) + keller_s(2, PH_PI / 2 - th, k, 0) * cexp(-I * X));
    *vv = b * (keller_s(2, PH_PI / 2 + th, k, 1) * cexp(I * X) + keller_s(2, PH_PI / 2 - th, k, 1) * cexp(-I * X));
    /* the short edges (along x at y = +-b/2): their fringe only (PO has no end point there) */
    for (side = -1; side <= 1; side += 2) {
        ref_edge_smatrix(gs_v3(1, 0, 0), gs_v3(0, -side, 0), gs_v3(0, 0, 1), 2, th, 0, sides);
        for (s = 0; s < np; s++) {
            double x = -a / 2 + a * (s + 0.5) / np;
            double complex e = cexp(I * 2 * k * x * sin(th)) * (a / np);
            acc_v += sides[0] * e;
            acc_h += sides[1] * e;
        }
    }
    *vv += acc_v;
    *hh += acc_h;
}

static void test_strip(const gs_machine *mach)
{
    double f = 3e9, lambda = PH_C0 / f, k = 2 * PH_PI / lambda, a = 4 * lambda, b = 24 * lambda;
    char spec[96];
    gs_mesh m;
    gs_rcs_row *mec = NULL, *po = NULL;
    size_t n = 0, n2 = 0, i;
    double worst = 0, worst_t = 0, po_worst = 0, peak = 0;
    snprintf(spec, sizeof spec, "plate:a=%.10g,b=%.10g", a, b);
    if (ph_target(spec, f, &m))
        return;
    if (run_job(&m, mach, "10:85:5", "0", "3e9", GS_EDGES_MEC, &mec, &n) ||
        run_job(&m, mach, "10:85:5", "0", "3e9", GS_EDGES_NONE, &po, &n2)) {
        gt_check(0, "strip sweep ran");
        goto done;
    }
    for (i = 0; i < n; i++) {
        double complex rv, rh;
        strip_ref(a, b, k, mec[i].theta_deg * PH_PI / 180, &rv, &rh);
        if (sqrt(cabs2(rv)) > peak)
            peak = sqrt(cabs2(rv));
    }
    printf("  strip %g x %g lambda, phi = 0, 3 GHz (dBsm):\n  theta   VV mec   VV ref    HH mec   HH ref    PO    |HV|/|VV|\n",
           a / lambda, b / lambda);
    for (i = 0; i < n; i++) {
        double th = mec[i].theta_deg * PH_PI / 180, e1, e2, ep;
        double complex rv, rh;
        strip_ref(a, b, k, th, &rv, &rh);
        /* amplitude error relative to the larger of the reference and a tenth of the sweep's peak */
        e1 = sqrt(cabs2(mec[i].S.s[GS_POL_VV] - rv)) / fmax(sqrt(cabs2(rv)), 0.1 * peak);
        e2 = sqrt(cabs2(mec[i].S.s[GS_POL_HH] - rh)) / fmax(sqrt(cabs2(rh)), 0.1 * peak);
        ep = sqrt(cabs2(po[i].S.s[GS_POL_VV] - rv)) / fmax(sqrt(cabs2(rv)), 0.1 * peak);
        if (fmax(e1, e2) > worst)
            worst = fmax(e1, e2), worst_t = mec[i].theta_deg;
        if (mec[i].theta_deg >= 40 && ep > po_worst)
            po_worst = ep;
        printf("  %5.1f %8.2f %8.2f  %8.2f %8.2f  %8.2f  %.1e\n", mec[i].theta_deg, gt_db(cabs2(mec[i].S.s[GS_POL_VV])),
               gt_db(cabs2(rv)), gt_db(cabs2(mec[i].S.s[GS_POL_HH])), gt_db(cabs2(rh)), gt_db(cabs2(po[i].S.s[GS_POL_VV])),
               sqrt(cabs2(mec[i].S.s[GS_POL_HV]) / cabs2(mec[i].S.s[GS_POL_VV])));
    }
    gt_check(worst < 0.06,
             "strip, principal plane, theta 10..85: PO + MEC within %.3f (amplitude, relative to max(|ref|, peak/10)) of "
             "first-order GTD for VV and HH, worst at theta %g (<= 0.06, about 0.5 dB)",
             worst, worst_t);
    gt_check(po_worst > 0.5, "PO alone is off first-order GTD by up to %.2f (amplitude) at theta >= 40 (PO fails there)",
             po_worst);
    free(mec);
    free(po);
    mec = po = NULL;
    /* PO's nulls, k a sin(theta) = m pi: filled to the first-order level, which is b/sqrt(pi) (the
     * knife edge's) since there the short edges' terms vanish too */
    {
        int mm, bad = 0;
        double wdb = 0, pomax = -INFINITY;
        for (mm = 2; mm <= 6; mm++) {
            double th = asin(mm * PH_PI / (k * a)) * 180 / PH_PI, lvl = gt_db(b * b / PH_PI);
            char ts[32];
            double complex rv, rh;
            snprintf(ts, sizeof ts, "%.12g", th);
            if (run_job(&m, mach, ts, "0", "3e9", GS_EDGES_MEC, &mec, &n) ||
                run_job(&m, mach, ts, "0", "3e9", GS_EDGES_NONE, &po, &n2)) {
                bad++;
                break;
            }
            strip_ref(a, b, k, th * PH_PI / 180, &rv, &rh);
            {
                double dv = gt_db(cabs2(mec[0].S.s[GS_POL_VV])) - lvl, dh = gt_db(cabs2(mec[0].S.s[GS_POL_HH])) - lvl;
                double dp = gt_db(cabs2(po[0].S.s[GS_POL_VV])) - lvl;
                printf("  null m=%d theta %.3f: PO %.2f dBsm; PO+MEC VV %.2f HH %.2f; first-order %.2f (ref VV %.2f HH %.2f); "
                       "b^2/pi %.2f dBsm\n",
                       mm, th, gt_db(cabs2(po[0].S.s[GS_POL_VV])), gt_db(cabs2(mec[0].S.s[GS_POL_VV])),
                       gt_db(cabs2(mec[0].S.s[GS_POL_HH])), lvl, gt_db(cabs2(rv)), gt_db(cabs2(rh)), lvl);
                if (fabs(dv) > 0.3 || fabs(dh) > 0.3)
                    bad++;
                if (fmax(fabs(dv), fabs(dh)) > wdb)
                    wdb = fmax(fabs(dv), fabs(dh));
                if (dp > pomax)
                    pomax = dp;
            }
            free(mec);
            free(po);
            mec = po = NULL;
        }
        gt_check(bad == 0 && pomax < -15,
                 "at PO's nulls m = 2..6 PO + MEC is at the first-order level b^2/pi within %.2f dB (<= 0.3) in both "
                 "polarisations, where PO alone is at least %.1f dB below it (>= 15)",
                 wdb, -pomax);
    }
done:
    free(mec);
    free(po);
    gs_mesh_release(&m);
}

/* ---- 6. square bar: 90-degree wedges ---- */

static void test_bar(const gs_machine *mach)
{
    double f = 3e9, lambda = PH_C0 / f, k = 2 * PH_PI / lambda, w = 2 * lambda, L = 20 * lambda;
    gs_mesh m;
    gs_rcs_row *rows = NULL, *po = NULL;
    size_t n = 0, n2 = 0, i;
    double worst = 0, worst_t = 0, split = 0, split_t = 0, peak = 0, outward = 0;
    if (gt_box_mesh(&m, w, L)) {
        gt_check(0, "bar mesh built");
        gs_mesh_release(&m);
        return;
    }
    {
        size_t f0;
        for (f0 = 0; f0 < m.nfaces; f0++) {
            gs_vec3 c = gs_v3_scale(gs_v3_add(gs_v3_add(m.pos[m.tri[f0][0]], m.pos[m.tri[f0][1]]), m.pos[m.tri[f0][2]]), 1.0 / 3);
            outward += gs_v3_dot(gs_mesh_face_normal(&m, f0), c) > 0;
        }
    }
    /* a flat-faceted body: no silhouette term (its window once tapered the steep face next to
     * each crease, see the report in docs/validation.md) */
    if (run_job_sil(&m, mach, "12:78:3", "0", "3e9", GS_EDGES_MEC, 0, &rows, &n) ||
        run_job_sil(&m, mach, "12:78:3", "0", "3e9", GS_EDGES_NONE, 0, &po, &n2)) {
        gt_check(0, "bar sweep ran");
        goto done;
    }
    for (i = 0; i < n; i++) {
        double th = rows[i].theta_deg * PH_PI / 180, s = sin(th), c = cos(th);
        /* visible long edges: top-right (seen at pi/2 + theta from the top face, both faces lit),
         * top-left (pi/2 - theta from the top), bottom-right (theta from the right face) */
        double phis[3] = {PH_PI / 2 + th, PH_PI / 2 - th, th}, hs[3] = {w / 2 * (s + c), w / 2 * (c - s), w / 2 * (s - c)};
        double complex rv = 0, rh = 0;
        int e;
        double ev, eh;
        for (e = 0; e < 3; e++) {
            double complex ph2 = L * cexp(I * 2 * k * hs[e]);
            rh += keller_s(1.5, phis[e], k, 0) * ph2;
            rv += keller_s(1.5, phis[e], k, 1) * ph2;
        }
        /* the visible edges of the two ends (the end faces are edge-on, so they only add fringe):
         * along x at z = w/2 (top face, d0 = -+y) and along z at x = w/2 (right face, d0 = -+y) */
        for (e = 0; e < 4; e++) {
            double yend = e & 1 ? L / 2 : -L / 2, sg = e & 1 ? -1 : 1;
            gs_vec3 t = e & 2 ? gs_v3(0, 0, 1) : gs_v3(1, 0, 0), n0 = e & 2 ? gs_v3(1, 0, 0) : gs_v3(0, 0, 1);
            gs_vec3 r = gs_radar_dir(th, 0), x0 = e & 2 ? gs_v3(w / 2, yend, -w / 2) : gs_v3(-w / 2, yend, w / 2);
            double complex u[4];
            int q, np = 2000;
            ref_edge_smatrix(t, gs_v3(0, sg, 0), n0, 1.5, th, 0, u);
            for (q = 0; q < np; q++) {
                gs_vec3 x = gs_v3_add(x0, gs_v3_scale(t, w * (q + 0.5) / np));
                double complex ph2 = cexp(I * 2 * k * gs_v3_dot(r, x)) * (w / np);
                rv += u[0] * ph2;
                rh += u[1] * ph2;
            }
        }
        if (sqrt(cabs2(rv)) > peak)
            peak = sqrt(cabs2(rv));
        if (sqrt(cabs2(rh)) > peak)
            peak = sqrt(cabs2(rh));
        ev = sqrt(cabs2(rows[i].S.s[GS_POL_VV] - rv)) / fmax(sqrt(cabs2(rv)), 0.1 * peak);
        eh = sqrt(cabs2(rows[i].S.s[GS_POL_HH] - rh)) / fmax(sqrt(cabs2(rh)), 0.1 * peak);
        if (fmax(ev, eh) > worst)
            worst = fmax(ev, eh), worst_t = rows[i].theta_deg;
        if (fabs(gt_db(cabs2(rows[i].S.s[GS_POL_VV])) - gt_db(cabs2(rows[i].S.s[GS_POL_HH]))) > split)
            split = fabs(gt_db(cabs2(rows[i].S.s[GS_POL_VV])) - gt_db(cabs2(rows[i].S.s[GS_POL_HH]))), split_t = rows[i].theta_deg;
        if (i % 2 == 0)
            printf("  bar theta %5.1f: VV %7.2f (GTD %7.2f)  HH %7.2f (GTD %7.2f)  PO %7.2f dBsm\n", rows[i].theta_deg,
                   gt_db(cabs2(rows[i].S.s[GS_POL_VV])), gt_db(cabs2(rv)), gt_db(cabs2(rows[i].S.s[GS_POL_HH])),
                   gt_db(cabs2(rh)), gt_db(cabs2(po[i].S.s[GS_POL_VV])));
    }
    gt_check(outward == 12, "bar mesh: 12 faces wound about outward normals (%g)", outward);
    gt_check(worst < 0.05,
             "square bar %g x %g lambda (n = 1.5 edges), theta 12..78: PO + MEC within %.3f (amplitude) of the first-order "
             "GTD of its visible edges, worst at theta %g (<= 0.05, about 0.4 dB)",
             w / lambda, L / lambda, worst, worst_t);
    gt_check(split > 3, "H and V separate: |VV - HH| up to %.1f dB (at theta %g), where PO gives them equal", split, split_t);
done:
    free(rows);
    free(po);
    gs_mesh_release(&m);
}

/* ---- 7. CLI ---- */

static void test_cli(void)
{
    char cmd[1024], out[8192], out2[8192];
    const char *cli = gt_build_path("grecosim");
    int rc, rc2;
    snprintf(cmd, sizeof cmd, "%s rcs --target plate --freq 3e9 --theta 40 --pol all --threads 1", cli);
    rc = gt_run(cmd, out, sizeof out);
    snprintf(cmd, sizeof cmd, "%s rcs --target plate --freq 3e9 --theta 40 --pol all --threads 1 --edges mec", cli);
    rc2 = gt_run(cmd, out2, sizeof out2);
    gt_check(rc == 0 && rc2 == 0 && strcmp(out, out2) == 0, "rcs: --edges mec is the default for a plate (exit %d %d)", rc, rc2);
    snprintf(cmd, sizeof cmd, "%s rcs --target plate --freq 3e9 --theta 40 --pol all --threads 1 --edges none", cli);
    rc2 = gt_run(cmd, out2, sizeof out2);
    gt_check(rc2 == 0 && strcmp(out, out2) != 0 && strstr(out2, ",HV,0.0000000000e+00,,"), "rcs --edges none: plain PO (no cross-pol)");
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.2 --freq 3e9 --theta 40 --threads 1", cli);
    rc = gt_run(cmd, out, sizeof out);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.2 --freq 3e9 --theta 40 --threads 1 --edges none", cli);
    rc2 = gt_run(cmd, out2, sizeof out2);
    gt_check(rc == 0 && rc2 == 0 && strcmp(out, out2) == 0, "rcs: a model without edges defaults to plain PO");
    snprintf(cmd, sizeof cmd, "%s rcs --target plate --freq 3e9 --edges gtd", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && strstr(out, "--edges") && strchr(out, '\n') == out + strlen(out) - 1,
             "rcs --edges gtd -> exit %d, one line: %.*s", rc, (int)strcspn(out, "\n"), out);
    snprintf(cmd, sizeof cmd, "%s rcs --help", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "--edges") && strstr(out, "bitmap"), "rcs --help describes --edges");
}

int main(void)
{
    chain c;
    memset(&c, 0, sizeof c);
    gs_machine_default(&c.mach);
    gs_mec_init(&c.mec);
    test_coefficients();
    test_single_edge(&c);
    test_visibility(&c);
    test_reciprocity(&c.mach);
    test_strip(&c.mach);
    test_bar(&c.mach);
    test_cli();
    gs_mec_release(&c.mec);
    gs_frame_release(&c.fb);
    return gt_finish("test_mec");
}
