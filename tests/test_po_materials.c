/* PO with impedance and resistive materials through the whole chain (fast renderer, decode,
 * polarimetric sum) against references computed here from REFERENCES section 2's reflection
 * coefficients, written independently of src/greco/material.c:
 *   - plates: PO closed form times the local coefficient (VV = TM, HH = TE for a plate in the
 *     principal planes), normal and oblique incidence, phi = 0 and 90, several eta (real,
 *     complex, reactive) and sheet resistances; within 0.5 dB wherever the reference is no more
 *     than 25 dB below its peak (the PEC plate test's criterion), phase within 0.1 rad near the peak;
 *     and from 0 to 60 deg every 5 deg, sidelobes included, S / S_PEC of the same frame against
 *     -Gamma_TM (VV) and -Gamma_TE (HH) within 0.01;
 *   - a tilted plate seen off its principal planes: S_HV / S_VV and S_HH / S_VV against the ratios
 *     of the polarimetric weight W = -(Gamma_TE s s^T + Gamma_TM p p^T) built here from world vectors;
 *   - spheres: a direct numerical PO surface integral over the lit hemisphere with the local
 *     coefficients, I = -pi a^2 integral_0^1 c (Gamma_TE(c) + Gamma_TM(c)) e^{j 2 k a c} dc, over a
 *     frequency sweep (the ripple comes from the silhouette end of the integral), within 0.05 dB.
 *     Measured when this was written: 0.020 dB at worst; weighting the silhouette term by W at
 *     grazing incidence (c = 0) instead of its endpoint mean gives up to 0.074 dB on these cases
 *     (eta = 0.05, 0.02+0.02j), leaving it unweighted (PEC) up to 0.42 dB;
 *   - a cylinder half PEC, half impedance or resistive (the material ID pass on a curved target)
 *     against the direct PO integral with each point's material, within 0.1 dB.  Measured when
 *     written: 0.060 dB at worst; with the material boundary left on the pixel grid 0.62 dB
 *     (phi 20), with it placed but not carried through the silhouette band 0.49 dB. */
#include <complex.h>

#include "grecosim/run.h"
#include "physics.h"
#include "testutil.h"

typedef struct tmat {
    const char *label;
    int resistive;
    double complex eta; /* impedance */
    double rs;          /* resistive */
} tmat;

/* REFERENCES section 2, in the sign convention of docs/conventions.md (PEC = -1, -1). */
static double complex ref_te(const tmat *m, double c)
{
    if (m->resistive)
        return -1.0 / (2 * m->rs * c + 1);
    return (m->eta * c - 1) / (m->eta * c + 1);
}
static double complex ref_tm(const tmat *m, double c)
{
    if (m->resistive)
        return -c / (2 * m->rs + c);
    return (m->eta - c) / (m->eta + c);
}

static gs_material to_material(const tmat *m)
{
    gs_material g;
    memset(&g, 0, sizeof g);
    g.kind = m->resistive ? GS_MAT_RESISTIVE : GS_MAT_IMPEDANCE;
    g.eta = m->eta;
    g.rs = m->rs;
    return g;
}

/* One aspect over a frequency sweep text with every face of mesh in material mat. */
static gs_rcs_row *run(const gs_mesh *m, const gs_material *mats, double th, double ph, const char *freqs, size_t *n)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    gs_machine mach;
    gs_machine_default(&mach);
    if (ph_job(&job, m, &mach, 1, NULL, NULL, freqs))
        return NULL;
    job.theta_deg = ph_point(th);
    job.phi_deg = ph_point(ph);
    job.terms.materials.mats = mats;
    if (ph_run(&job, &rows, n, NULL)) {
        free(rows);
        return NULL;
    }
    return rows;
}

static double p2(double complex s) { return creal(s) * creal(s) + cimag(s) * cimag(s); }

static void plate_case(const gs_mesh *m, const tmat *tm, double f, double a, double b, double phi, double *worst)
{
    gs_material mats[1];
    double lambda = PH_C0 / f, k = 2 * PH_PI / lambda, t;
    double peak[2] = {0, 0};
    int pol, n[2] = {0, 0}, bad = 0, badph = 0;
    double wdb[2] = {0, 0}, wt[2] = {0, 0}, wph = 0;
    /* along = the plate's side in the plane of incidence */
    double along = phi == 0 ? a : b, across = phi == 0 ? b : a;
    mats[0] = to_material(tm);
    for (t = 0; t <= 60 + 1e-9; t += 0.5) {
        double tr = t * PH_PI / 180, c = cos(tr);
        double complex g[2] = {ref_tm(tm, c), ref_te(tm, c)}; /* VV: TM, HH: TE */
        for (pol = 0; pol < 2; pol++) {
            double s = ph_plate(along, across, lambda, tr) * p2(g[pol]);
            if (s > peak[pol])
                peak[pol] = s;
        }
    }
    for (t = 0; t <= 60 + 1e-9; t += 1.0) {
        double tr = t * PH_PI / 180, c = cos(tr);
        double complex g[2] = {ref_tm(tm, c), ref_te(tm, c)};
        /* S = -j (2 sqrt(pi)/lambda) (-Gamma) I, I = a b cos t sinc(k along sin t) (centred plate) */
        double complex iref = along * across * c * ph_sinc(k * along * sin(tr));
        size_t nr = 0;
        char fs[32];
        gs_rcs_row *rows;
        snprintf(fs, sizeof fs, "%.10g", f);
        {
            /* only where some polarisation's reference is within 25 dB of its peak */
            int need = 0;
            for (pol = 0; pol < 2; pol++)
                need |= ph_db(p2((2 * sqrt(PH_PI) / lambda) * g[pol] * iref)) >= ph_db(peak[pol]) - 25;
            if (!need)
                continue;
        }
        rows = run(m, mats, t, phi, fs, &nr);
        if (!rows || nr != 1) {
            gt_check(0, "plate %s: chain failed", tm->label);
            free(rows);
            return;
        }
        for (pol = 0; pol < 2; pol++) {
            double complex sref = -I * (2 * sqrt(PH_PI) / lambda) * (-g[pol]) * iref;
            double complex s = rows[0].S.s[pol == 0 ? GS_POL_VV : GS_POL_HH];
            double e;
            if (ph_db(p2(sref)) < ph_db(peak[pol]) - 25)
                continue;
            n[pol]++;
            e = ph_db(p2(s)) - ph_db(p2(sref));
            if (fabs(e) > 0.5)
                bad++;
            if (fabs(e) > wdb[pol])
                wdb[pol] = fabs(e), wt[pol] = t;
            if (ph_db(p2(sref)) >= ph_db(peak[pol]) - 10) {
                double dph = fabs(carg(s / sref));
                if (dph > wph)
                    wph = dph;
                if (dph > 0.1)
                    badph++;
            }
        }
        if (rows[0].S.s[GS_POL_HV] != rows[0].S.s[GS_POL_VH])
            bad++;
        free(rows);
    }
    {
        /* oblique incidence out to 60 deg, sidelobes and all: on a flat plate every pixel has
         * the same weight, so S(material) / S(PEC) from one frame is -Gamma at the plate's
         * incidence (VV: TM, HH: TE) whatever the PO integral's own error */
        double wr = 0, wr_t = 0;
        int nrat = 0, badr = 0;
        for (t = 0; t <= 60 + 1e-9; t += 5) {
            double tr = t * PH_PI / 180, c = cos(tr);
            double complex g[2] = {ref_tm(tm, c), ref_te(tm, c)};
            size_t n1 = 0, n2 = 0;
            char fs[32];
            gs_rcs_row *rm, *rp;
            snprintf(fs, sizeof fs, "%.10g", f);
            rm = run(m, mats, t, phi, fs, &n1);
            rp = run(m, NULL, t, phi, fs, &n2);
            if (rm && rp && n1 == 1 && n2 == 1)
                for (pol = 0; pol < 2; pol++) {
                    gs_pol q = pol == 0 ? GS_POL_VV : GS_POL_HH;
                    double e;
                    if (cabs(rp[0].S.s[q]) == 0)
                        continue;
                    e = cabs(rm[0].S.s[q] / rp[0].S.s[q] + g[pol]);
                    nrat++;
                    if (e > 0.01)
                        badr++;
                    if (e > wr)
                        wr = e, wr_t = t;
                }
            else
                badr++;
            free(rm);
            free(rp);
        }
        gt_check(nrat >= 24 && badr == 0,
                 "plate %gx%g f=%g GHz phi=%g %s, theta 0..60 every 5 deg, VV and HH: S/S_PEC against -Gamma_TM, -Gamma_TE "
                 "worst |err| %.4f at th=%g (<= 0.01)",
                 a, b, f / 1e9, phi, tm->label, wr, wr_t);
    }
    if (wdb[0] > *worst)
        *worst = wdb[0];
    if (wdb[1] > *worst)
        *worst = wdb[1];
    gt_check(n[0] > 3 && n[1] > 3 && bad == 0 && badph == 0,
             "plate %gx%g f=%g GHz phi=%g %s: VV (TM) %d angles worst %.3f dB at th=%g, HH (TE) %d angles worst %.3f dB at "
             "th=%g (<= 0.5, within 25 dB of the peaks %.2f / %.2f dBsm); phase within 10 dB of the peak worst %.4f rad (<= 0.1)",
             a, b, f / 1e9, phi, tm->label, n[0], wdb[0], wt[0], n[1], wdb[1], wt[1], ph_db(peak[0]), ph_db(peak[1]), wph);
}

static gs_vec3 rot(gs_vec3 v, double ry, double rz)
{
    /* Rz(rz) Ry(ry) v */
    gs_vec3 a = gs_v3(cos(ry) * v.x + sin(ry) * v.z, v.y, -sin(ry) * v.x + cos(ry) * v.z);
    return gs_v3(cos(rz) * a.x - sin(rz) * a.y, sin(rz) * a.x + cos(rz) * a.y, a.z);
}

/* W_pq built from world vectors: s = unit(n x r), p = r x s. */
static void ref_weight(const tmat *tm, gs_vec3 n, gs_vec3 r, gs_vec3 V, gs_vec3 H, double complex W[3])
{
    double c = gs_v3_dot(n, r);
    gs_vec3 s, p;
    double complex gte, gtm;
    if (c < 0) {
        n = gs_v3_scale(n, -1);
        c = -c;
    }
    s = gs_v3_unit(gs_v3_cross(n, r));
    p = gs_v3_cross(r, s);
    gte = ref_te(tm, c);
    gtm = ref_tm(tm, c);
    W[0] = -(gte * gs_v3_dot(V, s) * gs_v3_dot(V, s) + gtm * gs_v3_dot(V, p) * gs_v3_dot(V, p));
    W[1] = -(gte * gs_v3_dot(H, s) * gs_v3_dot(H, s) + gtm * gs_v3_dot(H, p) * gs_v3_dot(H, p));
    W[2] = -(gte * gs_v3_dot(H, s) * gs_v3_dot(V, s) + gtm * gs_v3_dot(H, p) * gs_v3_dot(V, p));
}

static void tilted_plate(const tmat *tm)
{
    static const double asp[][2] = {{50, 30}, {40, 120}, {65, -40}, {25, 200}};
    const double ry = -30 * PH_PI / 180, rz = 15 * PH_PI / 180, f = 3e9;
    gs_mesh m;
    gs_material mats[1];
    size_t i, a;
    if (ph_target("plate:a=1,b=0.8", f, &m))
        return;
    for (i = 0; i < m.nverts; i++) {
        m.pos[i] = rot(m.pos[i], ry, rz);
        if (m.nrm)
            m.nrm[i] = rot(m.nrm[i], ry, rz);
    }
    if (gs_mesh_find_edges(&m, 30 * PH_PI / 180)) {
        gt_check(0, "tilted plate: edges");
        return;
    }
    mats[0] = to_material(tm);
    for (a = 0; a < sizeof asp / sizeof *asp; a++) {
        double th = asp[a][0] * PH_PI / 180, ph = asp[a][1] * PH_PI / 180;
        gs_vec3 r = gs_radar_dir(th, ph), V = gs_theta_hat(th, ph), H = gs_phi_hat(th, ph);
        gs_vec3 n = rot(gs_v3(0, 0, 1), ry, rz);
        double complex W[3], rhv, rhh, chv, chh;
        size_t nr = 0;
        gs_rcs_row *rows = run(&m, mats, asp[a][0], asp[a][1], "3e9", &nr);
        double ehv, ehh;
        if (!rows || nr != 1) {
            gt_check(0, "tilted plate: chain failed");
            free(rows);
            continue;
        }
        ref_weight(tm, n, r, V, H, W);
        rhv = W[2] / W[0];
        rhh = W[1] / W[0];
        chv = rows[0].S.s[GS_POL_HV] / rows[0].S.s[GS_POL_VV];
        chh = rows[0].S.s[GS_POL_HH] / rows[0].S.s[GS_POL_VV];
        ehv = cabs(chv - rhv);
        ehh = cabs(chh - rhh);
        gt_check(ehv <= 0.03 * cabs(rhv) + 0.003 && ehh <= 0.03 * cabs(rhh) + 0.003 &&
                     rows[0].S.s[GS_POL_HV] == rows[0].S.s[GS_POL_VH],
                 "tilted plate %s th=%g ph=%g (incidence %.1f deg): S_HV/S_VV %.4f%+.4fj vs W_HV/W_VV %.4f%+.4fj (|err| %.4f), "
                 "S_HH/S_VV %.4f%+.4fj vs %.4f%+.4fj (|err| %.4f), limit 3%% + 0.003; S_HV == S_VH",
                 tm->label, asp[a][0], asp[a][1], acos(fabs(gs_v3_dot(n, r))) * 180 / PH_PI, creal(chv), cimag(chv),
                 creal(rhv), cimag(rhv), ehv, creal(chh), cimag(chh), creal(rhh), cimag(rhh), ehh);
        free(rows);
    }
    gs_mesh_release(&m);
}

/* Exact PO of a sphere radius a with the local coefficients: I_VV = I_HH (m^2). */
static double complex sphere_ref(const tmat *tm, double a, double k)
{
    const int n = 20000; /* Simpson intervals over c in [0, 1] */
    double complex sum = 0;
    int i;
    for (i = 0; i <= n; i++) {
        double c = (double)i / n, wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        if (i > 0) /* the integrand is 0 at c = 0 (where eta = 0 would read 0/0) */
            sum += wgt * c * (ref_te(tm, c) + ref_tm(tm, c)) * cexp(I * 2 * k * a * c);
    }
    return -PH_PI * a * a * sum / (3.0 * n);
}

static void sphere_case(const tmat *tm, double a, double f0, double th, double ph, double *worst)
{
    char spec[64], fs[64];
    gs_mesh m;
    gs_material mats[1];
    gs_rcs_row *rows;
    size_t nr = 0, i;
    double wdb = 0, wf = 0, f1 = f0 * 1.1, df = (f1 - f0) / 8;
    int bad = 0;
    snprintf(spec, sizeof spec, "sphere:r=%g", a);
    if (ph_target(spec, f1, &m))
        return;
    mats[0] = to_material(tm);
    snprintf(fs, sizeof fs, "%.10g:%.10g:%.10g", f0, f1, df);
    rows = run(&m, mats, th, ph, fs, &nr);
    if (!rows) {
        gt_check(0, "sphere %s: chain failed", tm->label);
        gs_mesh_release(&m);
        return;
    }
    for (i = 0; i < nr; i++) {
        double f = rows[i].freq_hz, k = 2 * PH_PI * f / PH_C0, lambda = PH_C0 / f;
        double complex sref = -I * (2 * sqrt(PH_PI) / lambda) * sphere_ref(tm, a, k);
        double e_vv = ph_db(p2(rows[i].S.s[GS_POL_VV])) - ph_db(p2(sref));
        double e_hh = ph_db(p2(rows[i].S.s[GS_POL_HH])) - ph_db(p2(sref));
        double xp = p2(rows[i].S.s[GS_POL_HV]) / p2(sref);
        if (fabs(e_vv) > wdb)
            wdb = fabs(e_vv), wf = f;
        if (fabs(e_hh) > wdb)
            wdb = fabs(e_hh), wf = f;
        if (fabs(e_vv) > 0.05 || fabs(e_hh) > 0.05 || xp > 1e-3)
            bad++;
        if (i == 0 || i + 1 == nr)
            printf("info sphere r=%g %s th=%g ph=%g f=%.4g GHz ka=%.1f: VV %.4f HH %.4f HV %.2f dBsm, reference %.4f dBsm\n", a,
                   tm->label, th, ph, f / 1e9, k * a, ph_db(p2(rows[i].S.s[GS_POL_VV])), ph_db(p2(rows[i].S.s[GS_POL_HH])),
                   ph_db(p2(rows[i].S.s[GS_POL_HV])), ph_db(p2(sref)));
    }
    if (wdb > *worst)
        *worst = wdb;
    gt_check(nr == 9 && bad == 0,
             "sphere r=%g %s th=%g ph=%g, %zu frequencies %.3g..%.3g GHz: worst |err| %.3f dB at %.4g GHz (<= 0.05) against the "
             "numerical PO integral with the local coefficients, cross-pol below -30 dB of it",
             a, tm->label, th, ph, nr, f0 / 1e9, f1 / 1e9, wdb, wf / 1e9);
    free(rows);
    gs_mesh_release(&m);
}

/* A cylinder (axis z, radius a, length l) with its x > 0 faces in material tm and the others
 * PEC (the tessellation has generators in x = 0, so the material boundary is straight), seen
 * broadside from phi: against the direct numerical PO integral over the lit side with each
 * point's own material, I_pq = l integral a (n . r) W_pq e^{j 2 k h} dalpha (the end caps are
 * edge-on).  Runs the ID pass on a curved target, with silhouette segments on both materials. */
static void half_cylinder_case(const tmat *tm, double a, double l, double f0, double ph_deg, double tol_db, double *worst)
{
    char spec[64], fs[64];
    gs_mesh m;
    gs_material *mats;
    gs_rcs_row *rows;
    uint16_t id;
    tmat pec = {"pec", 0, 0, 0};
    size_t nr = 0, i, f;
    double wdb = 0, wf = 0, f1 = f0 * 1.1, df = (f1 - f0) / 8, ph = ph_deg * PH_PI / 180;
    int bad = 0;
    gs_vec3 r = gs_radar_dir(PH_PI / 2, ph), V = gs_theta_hat(PH_PI / 2, ph), H = gs_phi_hat(PH_PI / 2, ph);
    snprintf(spec, sizeof spec, "cylinder:r=%g,l=%g", a, l);
    if (ph_target(spec, f1, &m))
        return;
    gs_mesh_material(&m, "half", &id);
    for (f = 0; f < m.nfaces; f++)
        if (m.pos[m.tri[f][0]].x + m.pos[m.tri[f][1]].x + m.pos[m.tri[f][2]].x > 0)
            m.mat[f] = id;
    mats = calloc(m.nmats, sizeof *mats);
    mats[id] = to_material(tm);
    snprintf(fs, sizeof fs, "%.10g:%.10g:%.10g", f0, f1, df);
    rows = run(&m, mats, 90, ph_deg, fs, &nr);
    for (i = 0; rows && i < nr; i++) {
        double fr = rows[i].freq_hz, k = 2 * PH_PI * fr / PH_C0, lambda = PH_C0 / fr;
        double complex Iq[3] = {0, 0, 0}, sref[3];
        int p, seg;
        /* lit: sin(alpha + phi) > 0, alpha from the +y axis toward +x (x = a sin alpha); the
         * material changes at alpha = 0, so Simpson on each side of it */
        for (seg = 0; seg < 2; seg++) {
            double lo = seg == 0 ? -ph : 0, hi = seg == 0 ? 0 : PH_PI - ph;
            const int n = 8000;
            int j;
            if (hi <= lo)
                continue;
            for (j = 0; j <= n; j++) {
                double al = lo + (hi - lo) * j / n, wgt = (j == 0 || j == n) ? 1 : (j % 2 ? 4 : 2);
                gs_vec3 nn = gs_v3(sin(al), cos(al), 0);
                double c = gs_v3_dot(nn, r);
                double complex W[3];
                if (c <= 0)
                    continue;
                ref_weight(seg == 1 ? tm : &pec, nn, r, V, H, W);
                for (p = 0; p < 3; p++)
                    Iq[p] += wgt * (hi - lo) / (3.0 * n) * l * a * c * W[p] * cexp(I * 2 * k * a * c);
            }
        }
        for (p = 0; p < 3; p++)
            sref[p] = -I * (2 * sqrt(PH_PI) / lambda) * Iq[p];
        for (p = 0; p < 2; p++) {
            double e = ph_db(p2(rows[i].S.s[p])) - ph_db(p2(sref[p]));
            if (fabs(e) > wdb)
                wdb = fabs(e), wf = fr;
            if (fabs(e) > tol_db)
                bad++;
        }
        if (p2(rows[i].S.s[GS_POL_HV]) > 1e-3 * p2(sref[0]))
            bad++;
        if (i == 0)
            printf("info half cylinder %s phi=%g f=%.4g GHz: VV %.4f (ref %.4f), HH %.4f (ref %.4f) dBsm\n", tm->label, ph_deg,
                   fr / 1e9, ph_db(p2(rows[i].S.s[0])), ph_db(p2(sref[0])), ph_db(p2(rows[i].S.s[1])),
                   ph_db(p2(sref[1])));
    }
    if (wdb > *worst && tol_db > 0)
        *worst = wdb;
    if (tol_db > 0)
        gt_check(rows && nr == 9 && bad == 0,
                 "cylinder r=%g l=%g half PEC, half (x > 0) %s, theta 90 phi %g (boundary at %.0f deg incidence), %.3g..%.3g "
                 "GHz: VV and HH worst |err| %.3f dB at %.4g GHz against the numerical PO integral with each point's material "
                 "(<= %g), cross-pol below -30 dB",
                 a, l, tm->label, ph_deg, 90 - ph_deg < 0 ? ph_deg - 90 : 90 - ph_deg, f0 / 1e9, f1 / 1e9, wdb, wf / 1e9,
                 tol_db);
    else
        printf("info cylinder r=%g l=%g half PEC, half %s, theta 90 phi %g (boundary at %.0f deg incidence, closer to the "
               "silhouette than n.r = %g: not corrected): worst |err| %.3f dB\n",
               a, l, tm->label, ph_deg, 90 - ph_deg < 0 ? ph_deg - 90 : 90 - ph_deg, GS_PO_WIN_NZ0, wdb);
    free(rows);
    free(mats);
    gs_mesh_release(&m);
}

int main(void)
{
    static const tmat plate_mats[] = {
        {"impedance eta=0.5", 0, 0.5, 0},         {"impedance eta=0.3+0.4j", 0, 0.3 + 0.4 * I, 0},
        {"impedance eta=2-1j", 0, 2.0 - 1.0 * I, 0}, {"impedance eta=0.2j", 0, 0.2 * I, 0},
        {"resistive rs=0.25", 1, 0, 0.25},         {"resistive rs=1", 1, 0, 1.0}};
    static const tmat sphere_mats[] = {{"impedance eta=0.5", 0, 0.5, 0},
                                       {"impedance eta=0.3+0.3j", 0, 0.3 + 0.3 * I, 0},
                                       {"impedance eta=2", 0, 2.0, 0},
                                       {"resistive rs=0.5", 1, 0, 0.5},
                                       {"impedance eta=0.05", 0, 0.05, 0},
                                       {"impedance eta=0.02+0.02j", 0, 0.02 + 0.02 * I, 0},
                                       {"resistive rs=0.05", 1, 0, 0.05}};
    gs_mesh m;
    size_t i;
    double worst_plate = 0, worst_sphere = 0, worst_half = 0;

    /* the reference integral reproduces the exact PO of a PEC sphere (REFERENCES section 3) */
    {
        tmat pec = {"eta=0", 0, 0, 0};
        double a = 0.5, k = 2 * PH_PI * 3e9 / PH_C0, lambda = PH_C0 / 3e9;
        double s = 4 * PH_PI / (lambda * lambda) * p2(sphere_ref(&pec, a, k)), ex = PH_PI * a * a * ph_sphere_po(k * a);
        gt_check(fabs(ph_db(s) - ph_db(ex)) < 1e-6, "numerical sphere integral with eta = 0: %.8f dBsm vs exact PO %.8f dBsm",
                 ph_db(s), ph_db(ex));
    }
    if (ph_target("plate:a=1,b=1", 3e9, &m))
        return 1;
    for (i = 0; i < sizeof plate_mats / sizeof *plate_mats; i++) {
        plate_case(&m, &plate_mats[i], 3e9, 1, 1, 0, &worst_plate);
        plate_case(&m, &plate_mats[i], 3e9, 1, 1, 90, &worst_plate);
    }
    gs_mesh_release(&m);
    if (ph_target("plate:a=0.6,b=0.35", 10e9, &m))
        return 1;
    plate_case(&m, &plate_mats[1], 10e9, 0.6, 0.35, 0, &worst_plate);
    plate_case(&m, &plate_mats[5], 10e9, 0.6, 0.35, 90, &worst_plate);
    gs_mesh_release(&m);
    tilted_plate(&plate_mats[0]);
    tilted_plate(&plate_mats[2]);
    tilted_plate(&plate_mats[5]);
    for (i = 0; i < sizeof sphere_mats / sizeof *sphere_mats; i++)
        sphere_case(&sphere_mats[i], 0.5, 3e9, 0, 0, &worst_sphere);
    sphere_case(&sphere_mats[1], 0.3, 10e9, 37, 121, &worst_sphere);
    sphere_case(&sphere_mats[3], 0.3, 10e9, 143, -70, &worst_sphere);
    half_cylinder_case(&sphere_mats[1], 0.3, 0.8, 3e9, 90, 0.1, &worst_half);
    half_cylinder_case(&sphere_mats[3], 0.3, 0.8, 3e9, 60, 0.1, &worst_half);
    half_cylinder_case(&plate_mats[2], 0.3, 0.8, 3e9, 20, 0.1, &worst_half);
    half_cylinder_case(&plate_mats[2], 0.3, 0.8, 3e9, 10, 0.1, &worst_half);
    half_cylinder_case(&sphere_mats[0], 0.3, 0.8, 3e9, 135, 0.1, &worst_half);
    half_cylinder_case(&plate_mats[2], 0.3, 0.8, 3e9, 5, 0, &worst_half);
    printf("worst plate error %.4f dB, worst sphere error %.4f dB, worst two-material cylinder error %.4f dB\n", worst_plate,
           worst_sphere, worst_half);
    return gt_finish("test_po_materials");
}
