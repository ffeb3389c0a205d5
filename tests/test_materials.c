/* Materials: the reflection coefficients' sign convention against the boundary conditions, the
 * polarimetric PO weight against PO currents radiated in the test, material specs and files,
 * the Gauss-Laguerre rule, the reduction to the PEC chain, the material ID pass (every covered
 * pixel gets the material of the face it shows, with the fast, sim and OSMesa renderers, front
 * and back faces) and a two-material plate against the two halves' closed forms. */
#include <complex.h>

#include "grecosim/run.h"
#include "grecosim/idpass.h"
#include "grecosim/osmesa.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "physics.h"
#include "testutil.h"

/* LeakSanitizer (SANITIZE=address): Mesa 22.3's OSMesa keeps allocations past
 * OSMesaDestroyContext (as tests/test_osmesa.c says); suppress leaks whose stack runs through
 * libOSMesa and nothing else.  Unused in builds without the sanitizer. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\n"; }

/* ---- complex 3-vectors for the field computation ---- */
typedef struct cv3 {
    double complex x, y, z;
} cv3;
static cv3 cv(gs_vec3 a) { cv3 r = {a.x, a.y, a.z}; return r; }
static cv3 cadd(cv3 a, cv3 b) { cv3 r = {a.x + b.x, a.y + b.y, a.z + b.z}; return r; }
static cv3 csub(cv3 a, cv3 b) { cv3 r = {a.x - b.x, a.y - b.y, a.z - b.z}; return r; }
static cv3 cscale(cv3 a, double complex s) { cv3 r = {a.x * s, a.y * s, a.z * s}; return r; }
static double complex cdot(gs_vec3 a, cv3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static cv3 ccross(gs_vec3 a, cv3 b)
{
    cv3 r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    return r;
}
static double cnorm(cv3 a) { return sqrt(creal(a.x * conj(a.x) + a.y * conj(a.y) + a.z * conj(a.z))); }

/* REFERENCES section 2 (sign convention of docs/conventions.md). */
static void ref_gamma(int resistive, double complex eta, double rs, double c, double complex *te, double complex *tm)
{
    if (resistive) {
        *te = -1.0 / (2 * rs * c + 1);
        *tm = -c / (2 * rs + c);
    } else {
        *te = (eta * c - 1) / (eta * c + 1);
        *tm = (eta - c) / (eta + c);
    }
}

/*
 * The PO currents of the incident + reflected field on a surface element (unit normal n toward
 * the radar r) for an incident E = e_q, radiated back toward r and projected on e_p, normalised
 * by the PEC value 2 (n . r): W_pq.  Fields in units where eta_0 = 1 (H = k x E).  Also returns
 * the worst residual of the boundary condition (impedance: E_tan = eta n x H; sheet: E_tan =
 * rs J, with E continuous) over both incident polarisations.
 */
static void field_weight(int resistive, double complex eta, double rs, gs_vec3 n, gs_vec3 r, gs_vec3 V, gs_vec3 H,
                         double complex W[2][2], double *bc_resid)
{
    gs_vec3 ki = gs_v3_scale(r, -1), s, pi, kr, e[2] = {V, H};
    double c = gs_v3_dot(n, r);
    double complex te, tm;
    int p, q;
    s = gs_v3_unit(gs_v3_cross(ki, n));
    pi = gs_v3_cross(s, ki);
    kr = gs_v3_sub(ki, gs_v3_scale(n, 2 * gs_v3_dot(n, ki)));
    ref_gamma(resistive, eta, rs, c, &te, &tm);
    *bc_resid = 0;
    for (q = 0; q < 2; q++) {
        cv3 Ei = cv(e[q]), Er, Et, Hi, Hr, J, M, Etot, Etan;
        double complex as = cdot(s, Ei), ap = cdot(pi, Ei);
        gs_vec3 Mp = gs_v3_sub(pi, gs_v3_scale(n, 2 * gs_v3_dot(n, pi)));
        double resid;
        Er = cadd(cscale(cv(s), te * as), cscale(cv(Mp), tm * ap));
        Hi = ccross(ki, Ei);
        Hr = ccross(kr, Er);
        Etot = cadd(Ei, Er);
        Etan = csub(Etot, cscale(cv(n), cdot(n, Etot)));
        if (resistive) {
            cv3 Ht;
            Et = cadd(cscale(cv(s), (1 + te) * as), cscale(cv(pi), (1 + tm) * ap));
            Ht = ccross(ki, Et);
            J = ccross(n, csub(cadd(Hi, Hr), Ht));
            M.x = M.y = M.z = 0;
            /* E continuous across the sheet and E_tan = rs J */
            resid = cnorm(csub(Etan, cscale(J, rs)));
            {
                cv3 Ettan = csub(Et, cscale(cv(n), cdot(n, Et)));
                double r2 = cnorm(csub(Etan, Ettan));
                if (r2 > resid)
                    resid = r2;
            }
        } else {
            J = ccross(n, cadd(Hi, Hr));
            M = cscale(ccross(n, Etot), -1);
            /* Leontovich: E_tan = eta n x H */
            resid = cnorm(csub(Etan, cscale(J, eta)));
        }
        if (resid > *bc_resid)
            *bc_resid = resid;
        for (p = 0; p < 2; p++) {
            /* far field toward r: proportional to J_perp - r x M */
            double complex v = cdot(e[p], J) - cdot(e[p], ccross(r, M));
            W[p][q] = v / (2 * c);
        }
    }
}

static void check_weights(void)
{
    uint64_t rng = 0x9E3779B97F4A7C15ull;
    struct {
        int resistive;
        double complex eta;
        double rs;
    } mats[] = {{0, 0.5, 0}, {0, 0.3 + 0.4 * I, 0}, {0, 2.0 - 1.0 * I, 0}, {0, 0.7 * I, 0}, {1, 0, 0.25}, {1, 0, 2.0}};
    double worst_w = 0, worst_bc = 0, worst_rec = 0;
    size_t m;
    int t;
    for (m = 0; m < sizeof mats / sizeof *mats; m++)
        for (t = 0; t < 200; t++) {
            double th = gt_urange(&rng, 0, PH_PI), ph = gt_urange(&rng, -PH_PI, PH_PI);
            gs_vec3 r = gs_radar_dir(th, ph), V = gs_theta_hat(th, ph), H = gs_phi_hat(th, ph), n;
            double complex Wf[2][2], Wg[3];
            double bc, nn[3], e;
            gs_material gm;
            int k;
            /* a random lit normal, incidence up to 89 deg */
            do {
                n = gs_v3_unit(gs_v3(gt_urange(&rng, -1, 1), gt_urange(&rng, -1, 1), gt_urange(&rng, -1, 1)));
            } while (gs_v3_dot(n, r) < 0.02);
            field_weight(mats[m].resistive, mats[m].eta, mats[m].rs, n, r, V, H, Wf, &bc);
            memset(&gm, 0, sizeof gm);
            gm.kind = mats[m].resistive ? GS_MAT_RESISTIVE : GS_MAT_IMPEDANCE;
            gm.eta = mats[m].eta;
            gm.rs = mats[m].rs;
            /* the normal in screen axes: x = H, y = -V, z = r */
            nn[0] = gs_v3_dot(n, H);
            nn[1] = -gs_v3_dot(n, V);
            nn[2] = gs_v3_dot(n, r);
            gs_material_po_weight(&gm, nn, Wg);
            e = cabs(Wg[0] - Wf[0][0]);
            if (cabs(Wg[1] - Wf[1][1]) > e)
                e = cabs(Wg[1] - Wf[1][1]);
            for (k = 0; k < 2; k++)
                if (cabs(Wg[2] - Wf[k][1 - k]) > e)
                    e = cabs(Wg[2] - Wf[k][1 - k]);
            if (e > worst_w)
                worst_w = e;
            if (bc > worst_bc)
                worst_bc = bc;
            if (cabs(Wf[0][1] - Wf[1][0]) > worst_rec)
                worst_rec = cabs(Wf[0][1] - Wf[1][0]);
        }
    gt_check(worst_bc < 1e-12, "reflection coefficients (REFERENCES formulas) satisfy the boundary conditions in the documented "
                               "convention: worst residual %.2e over 1200 random incidences (< 1e-12)", worst_bc);
    gt_check(worst_w < 1e-12, "gs_material_po_weight = PO currents radiated here (J = n x H, M = -n x E; sheet J = n x dH): "
                              "worst |dW| %.2e (< 1e-12)", worst_w);
    gt_check(worst_rec < 1e-12, "reciprocity of the radiated currents: worst |W_HV - W_VH| %.2e (< 1e-12)", worst_rec);
    {
        gs_material pec = {GS_MAT_PEC, 0, 0}, z = {GS_MAT_IMPEDANCE, 0, 0}, rz = {GS_MAT_RESISTIVE, 0, 0};
        double nrm[3] = {0.3, -0.4, sqrt(1 - 0.25)}, nrm0[3] = {0, 0, 1};
        double complex W[3], W2[3], W3[3], g1, g2;
        gs_material_po_weight(&pec, nrm, W);
        gs_material_po_weight(&z, nrm, W2);
        gs_material_po_weight(&rz, nrm, W3);
        gt_check(W[0] == 1 && W[1] == 1 && W[2] == 0 && W2[0] == 1 && W2[1] == 1 && W2[2] == 0 && W3[0] == 1 &&
                     W3[1] == 1 && W3[2] == 0,
                 "PEC, eta = 0 and rs = 0 give W = (1, 1, 0) exactly");
        gs_material_reflection(&z, 0.0, &g1, &g2);
        gt_check(g1 == -1 && g2 == -1, "eta = 0 at grazing incidence: the PEC limit (%g, %g), not 0/0", creal(g1), creal(g2));
        {
            gs_material m5 = {GS_MAT_IMPEDANCE, 0.5 + 0.2 * I, 0};
            gs_material_po_weight(&m5, nrm0, W);
            gt_check(cabs(W[0] - W[1]) == 0 && W[2] == 0 && cabs(W[0] + (m5.eta - 1) / (m5.eta + 1)) < 1e-15,
                     "normal incidence: W = -Gamma I with Gamma = (eta-1)/(eta+1) = %.4f%+.4fj", creal(-W[0]), cimag(-W[0]));
        }
    }
}

static void check_parse(void)
{
    static const struct {
        const char *text;
        int kind;
        double re, im, rs;
    } good[] = {{"pec", GS_MAT_PEC, 0, 0, 0},
                {"impedance:eta=0.5", GS_MAT_IMPEDANCE, 0.5, 0, 0},
                {"impedance:eta=0.5+0.25j", GS_MAT_IMPEDANCE, 0.5, 0.25, 0},
                {"impedance:eta=1e-1-2e-1j", GS_MAT_IMPEDANCE, 0.1, -0.2, 0},
                {"impedance:eta=2.5E+0+1.5e-1j", GS_MAT_IMPEDANCE, 2.5, 0.15, 0},
                {"impedance:eta=0.3j", GS_MAT_IMPEDANCE, 0, 0.3, 0},
                {"impedance:eta=-0.3j", GS_MAT_IMPEDANCE, 0, -0.3, 0},
                {"impedance:eta=1+j", GS_MAT_IMPEDANCE, 1, 1, 0},
                {"resistive:rs=0.25", GS_MAT_RESISTIVE, 0, 0, 0.25},
                {"resistive:rs=0", GS_MAT_RESISTIVE, 0, 0, 0}};
    static const char *bad[] = {"metal",          "impedance",         "impedance:eta=",       "impedance:eta=abc",
                                "impedance:eta=-1", "impedance:eta=1+2", "impedance:eta=1+2i",  "resistive:rs=-1",
                                "resistive:eta=1", "pec:x=1",           "impedance:eta=1,eta=2", "resistive:rs=nan",
                                "impedance:eta=1e999", "resistive"};
    size_t i;
    int ok = 1;
    for (i = 0; i < sizeof good / sizeof *good; i++) {
        gs_material m;
        gs_err err;
        gs_status st = gs_material_parse(good[i].text, &m, &err);
        int fine = !st && (int)m.kind == good[i].kind && creal(m.eta) == good[i].re && cimag(m.eta) == good[i].im &&
                   m.rs == good[i].rs;
        if (!fine) {
            printf("  '%s' -> %s\n", good[i].text, st ? err.msg : "wrong value");
            ok = 0;
        }
    }
    gt_check(ok, "%zu good material kinds parse to the right values (RE, RE+IMj, RE-IMj, IMj, exponents)",
             sizeof good / sizeof *good);
    ok = 1;
    for (i = 0; i < sizeof bad / sizeof *bad; i++) {
        gs_material m;
        gs_err err;
        if (gs_material_parse(bad[i], &m, &err) != GS_ERR_ARG) {
            printf("  '%s' accepted\n", bad[i]);
            ok = 0;
        } else {
            printf("  '%s' -> %s\n", bad[i], err.msg);
        }
    }
    gt_check(ok, "%zu bad material kinds are refused with a message", sizeof bad / sizeof *bad);
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

static void check_specs(void)
{
    gs_mesh m;
    gs_mat_specs t;
    gs_err err;
    gs_material *mats = NULL;
    uint16_t id;
    char path[1024];
    gs_status st;
    gs_mesh_init(&m);
    gs_mesh_material(&m, "default", &id);
    gs_mesh_material(&m, "skin", &id);
    gs_mesh_material(&m, "radome", &id);
    snprintf(path, sizeof path, "%s/m.mat", gt_tmpdir());
    write_file(path, "# materials\n\nskin = impedance:eta=0.4+0.1j   # RAM\nradome=resistive:rs=0.5\nwing = pec\n");
    gs_mat_specs_init(&t);
    st = gs_mat_specs_add(&t, "radome=pec", &err);
    if (!st)
        st = gs_mat_specs_load(&t, path, &err);
    if (!st)
        st = gs_mat_specs_resolve(&t, &m, &mats, &err);
    gt_check(!st && mats && mats[0].kind == GS_MAT_PEC && mats[1].kind == GS_MAT_IMPEDANCE && mats[1].eta == 0.4 + 0.1 * I &&
                 mats[2].kind == GS_MAT_PEC && t.n == 3 && !t.v[gs_mat_specs_find(&t, "wing")].used &&
                 t.v[gs_mat_specs_find(&t, "skin")].used,
             "file + flag: skin from the file, radome from the flag (overrides the file), default PEC, 'wing' unused (%s)",
             st ? err.msg : "ok");
    free(mats);
    gs_mat_specs_release(&t);

    gs_mat_specs_init(&t);
    st = gs_mat_specs_add(&t, "wing=pec", &err);
    if (!st)
        st = gs_mat_specs_resolve(&t, &m, &mats, &err);
    gt_check(st == GS_ERR_ARG && strstr(err.msg, "'wing'") && strstr(err.msg, "skin"),
             "a --material NAME the model lacks is an error naming the model's materials: %s", err.msg);
    gs_mat_specs_release(&t);

    gs_mat_specs_init(&t);
    st = gs_mat_specs_add(&t, "skin=pec", &err);
    if (!st)
        st = gs_mat_specs_add(&t, "skin=resistive:rs=1", &err);
    gt_check(st == GS_ERR_ARG && strstr(err.msg, "twice"), "the same --material twice: %s", err.msg);
    gs_mat_specs_release(&t);

    {
        static const char *files[][2] = {{"skin = impedance:eta=0.5\nskin = pec\n", ":2:"},
                                         {"skin impedance:eta=0.5\n", ":1:"},
                                         {"# ok\nskin = impedance:eta=x\n", ":2:"},
                                         {"skin = foil\n", ":1:"},
                                         {" = pec\n", ":1:"}};
        size_t i;
        for (i = 0; i < sizeof files / sizeof *files; i++) {
            write_file(path, files[i][0]);
            gs_mat_specs_init(&t);
            st = gs_mat_specs_load(&t, path, &err);
            gt_check(st == GS_ERR_PARSE && strstr(err.msg, path) && strstr(err.msg, files[i][1]),
                     "bad material file %zu -> FILE%sLINE message: %s", i, files[i][1], err.msg);
            gs_mat_specs_release(&t);
        }
        gs_mat_specs_init(&t);
        st = gs_mat_specs_load(&t, "/nonexistent/dir/x.mat", &err);
        gt_check(st == GS_ERR_IO, "missing material file -> GS_ERR_IO: %s", err.msg);
        gs_mat_specs_release(&t);
    }
    gs_mesh_release(&m);
}

static void check_laguerre(void)
{
    double t[GS_PO_MAT_LAGUERRE], w[GS_PO_MAT_LAGUERRE], worst = 0, fact = 1;
    int k, i;
    gs_po_mat_laguerre(GS_PO_MAT_LAGUERRE, t, w);
    /* integral_0^inf t e^{-t} t^k dt = (k+1)!, exact for k <= 2n - 1 */
    for (k = 0; k <= 2 * GS_PO_MAT_LAGUERRE - 1; k++) {
        double s = 0;
        fact *= (k + 1);
        for (i = 0; i < GS_PO_MAT_LAGUERRE; i++)
            s += w[i] * pow(t[i], k);
        if (fabs(s / fact - 1) > worst)
            worst = fabs(s / fact - 1);
    }
    gt_check(worst < 1e-10, "%d-point Gauss-Laguerre (weight t e^-t): moments t^0..t^%d against (k+1)!, worst rel err %.2e",
             GS_PO_MAT_LAGUERRE, 2 * GS_PO_MAT_LAGUERRE - 1, worst);
}

/* One aspect, one frequency, through gs_rcs_run. */
static int run1(const gs_mesh *m, const gs_material *mats, gs_renderer_fn fn, double th, double ph, double f, int terms,
                gs_smatrix *S)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_machine mach;
    gs_machine_default(&mach);
    ph_job(&job, m, &mach, 1, NULL, NULL, NULL);
    job.render = fn;
    job.theta_deg = ph_point(th);
    job.phi_deg = ph_point(ph);
    job.freq_hz = ph_point(f);
    job.terms.silhouette.on = terms;
    job.terms.subpixel_edges.on = terms;
    /* terms 0: the pixel sum alone (flat faces too: the facet term adds its integrals in another
     * order with materials, equal to 1e-16, not bit for bit) */
    job.terms.facets.mode = terms ? GS_FACETS_AUTO : GS_FACETS_PIXELS;
    job.terms.materials.mats = mats;
    if (ph_run(&job, &rows, &n, NULL) || n != 1) {
        printf("chain failed (%zu rows)\n", n);
        free(rows);
        return -1;
    }
    *S = rows[0].S;
    free(rows);
    return 0;
}

static double rel(double complex a, double complex b) { return cabs(a - b) / (cabs(b) > 0 ? cabs(b) : 1); }

static void check_pec_reduction(void)
{
    static const char *specs[] = {"plate:a=1,b=0.7", "sphere:r=0.5", "cylinder:r=0.2,l=0.8"};
    static const double asp[][2] = {{0, 0}, {23, 40}, {61, -110}};
    gs_material z[2];
    size_t i, a;
    double worst = 0, worst2 = 0, worstx = 0;
    int bits = 1;
    memset(z, 0, sizeof z);
    z[0].kind = GS_MAT_IMPEDANCE; /* eta = 0: not the PEC kind, so the material chain runs */
    z[1].kind = GS_MAT_RESISTIVE; /* rs = 0 */
    for (i = 0; i < sizeof specs / sizeof *specs; i++) {
        gs_mesh m;
        gs_material *two;
        uint16_t id;
        size_t f;
        if (ph_target(specs[i], 3e9, &m))
            return;
        for (a = 0; a < sizeof asp / sizeof *asp; a++) {
            gs_smatrix sp, sm, s0, s1;
            if (run1(&m, NULL, NULL, asp[a][0], asp[a][1], 3e9, 1, &sp) || run1(&m, z, NULL, asp[a][0], asp[a][1], 3e9, 1, &sm) ||
                run1(&m, NULL, NULL, asp[a][0], asp[a][1], 3e9, 0, &s0) || run1(&m, z, NULL, asp[a][0], asp[a][1], 3e9, 0, &s1))
                return;
            if (rel(sm.s[GS_POL_VV], sp.s[GS_POL_VV]) > worst)
                worst = rel(sm.s[GS_POL_VV], sp.s[GS_POL_VV]);
            if (rel(sm.s[GS_POL_HH], sp.s[GS_POL_HH]) > worst)
                worst = rel(sm.s[GS_POL_HH], sp.s[GS_POL_HH]);
            if (cabs(sm.s[GS_POL_HV]) / cabs(sp.s[GS_POL_VV]) > worstx)
                worstx = cabs(sm.s[GS_POL_HV]) / cabs(sp.s[GS_POL_VV]);
            if (sp.s[GS_POL_HV] != 0 || sp.s[GS_POL_VH] != 0)
                bits = 0;
            /* the pixel sum alone: bit for bit */
            if (s1.s[GS_POL_VV] != s0.s[GS_POL_VV] || s1.s[GS_POL_HH] != s0.s[GS_POL_HH] || s1.s[GS_POL_HV] != 0)
                bits = 0;
        }
        /* two classes (eta = 0 and rs = 0) split by x: the ID pass runs, the answer is still PEC */
        gs_mesh_material(&m, "b", &id);
        for (f = 0; f < m.nfaces; f++)
            if (m.pos[m.tri[f][0]].x + m.pos[m.tri[f][1]].x + m.pos[m.tri[f][2]].x > 0)
                m.mat[f] = id;
        two = calloc(m.nmats, sizeof *two);
        two[0] = z[0];
        two[id] = z[1];
        for (a = 0; a < sizeof asp / sizeof *asp; a++) {
            gs_smatrix sp, sm;
            if (run1(&m, NULL, NULL, asp[a][0], asp[a][1], 3e9, 1, &sp) || run1(&m, two, NULL, asp[a][0], asp[a][1], 3e9, 1, &sm))
                break;
            if (rel(sm.s[GS_POL_VV], sp.s[GS_POL_VV]) > worst2)
                worst2 = rel(sm.s[GS_POL_VV], sp.s[GS_POL_VV]);
            if (rel(sm.s[GS_POL_HH], sp.s[GS_POL_HH]) > worst2)
                worst2 = rel(sm.s[GS_POL_HH], sp.s[GS_POL_HH]);
        }
        free(two);
        gs_mesh_release(&m);
    }
    gt_check(worst < 1e-12 && worstx < 1e-12,
             "eta = 0 through the material chain = the PEC chain (plate, sphere, cylinder, 3 aspects, with silhouette and "
             "edge terms): worst relative |dS| %.2e, |S_HV|/|S_VV| %.2e (< 1e-12)",
             worst, worstx);
    gt_check(worst2 < 1e-12, "two classes (eta = 0 | rs = 0, with the ID pass) = the PEC chain: worst relative |dS| %.2e (< 1e-12)",
             worst2);
    gt_check(bits, "PEC chain S_HV = S_VH = 0 exactly; material pixel sum with W = I bit for bit the PEC one");
}

/* ---- the ID pass ---- */

/* A plate a x b in z = 0 cut into nstrip strips along x, strip i in material id i+1 ("s<i>"). */
static void strip_plate(gs_mesh *m, double a, double b, int nstrip)
{
    int i;
    gs_mesh_init(m);
    for (i = 0; i < nstrip; i++) {
        double x0 = -a / 2 + a * i / nstrip, x1 = -a / 2 + a * (i + 1) / nstrip;
        uint32_t v[4];
        uint16_t id;
        char name[32];
        snprintf(name, sizeof name, "s%d", i);
        gs_mesh_material(m, name, &id);
        gs_mesh_add_vertex(m, gs_v3(x0, -b / 2, 0), gs_v3(0, 0, 1), &v[0]);
        gs_mesh_add_vertex(m, gs_v3(x1, -b / 2, 0), gs_v3(0, 0, 1), &v[1]);
        gs_mesh_add_vertex(m, gs_v3(x1, b / 2, 0), gs_v3(0, 0, 1), &v[2]);
        gs_mesh_add_vertex(m, gs_v3(x0, b / 2, 0), gs_v3(0, 0, 1), &v[3]);
        gs_mesh_add_face(m, v[0], v[1], v[2], id);
        gs_mesh_add_face(m, v[0], v[2], v[3], id);
    }
    gs_mesh_find_edges(m, 30 * PH_PI / 180);
}

static void check_idpass(const char *rname, gs_renderer_fn fn, int colour_bits)
{
    static const double asp[][2] = {{0, 0}, {30, 20}, {150, 45}, {100, 10}, {75, -60}};
    static const int strips[] = {2, 40, 300};
    gs_machine mach;
    size_t a, si;
    gs_machine_default(&mach);
    if (colour_bits)
        mach.colour_bits = colour_bits;
    for (si = 0; si < sizeof strips / sizeof *strips; si++) {
        int ns = strips[si];
        if (ns > gs_idpass_capacity(mach.colour_bits))
            continue;
        gs_mesh m;
        uint16_t *cls;
        size_t f, covered = 0, wrong = 0, zdiff = 0, skipped = 0;
        gs_idpass ip;
        gs_frame fb = {0};
        strip_plate(&m, 1.0, 0.6, ns);
        cls = malloc(m.nfaces * sizeof *cls);
        for (f = 0; f < m.nfaces; f++)
            cls[f] = (uint16_t)(m.mat[f] - 1); /* strip index */
        gs_idpass_init(&ip);
        for (a = 0; a < sizeof asp / sizeof *asp; a++) {
            gs_view v;
            gs_view_req req = {3e9, 16, 0, 4096, 2};
            gs_err err;
            int capped, i, j;
            if (gs_view_fit(&v, &m, asp[a][0] * PH_PI / 180, asp[a][1] * PH_PI / 180, &req, &capped, &err) ||
                fn(&mach, &m, &v, &fb, NULL, &err) || gs_idpass_render(&ip, &mach, &m, cls, ns, &v, fn, &err)) {
                gt_check(0, "ID pass %s: %s", rname, err.msg);
                break;
            }
            for (j = 0; j < fb.height; j++)
                for (i = 0; i < fb.width; i++) {
                    size_t p = (size_t)j * fb.width + i;
                    double x, y, h, wx;
                    int want, got;
                    if (fb.z[p] != ip.fb.z[p])
                        zdiff++;
                    if (!gs_frame_covered(&fb, p))
                        continue;
                    covered++;
                    /* the plate point under the pixel centre: world = x ex + y ey + h ez in z = 0 */
                    gs_view_pixel_xy(&v, i, j, &x, &y);
                    h = -(x * v.ex.z + y * v.ey.z) / v.ez.z;
                    wx = x * v.ex.x + y * v.ey.x + h * v.ez.x;
                    want = (int)floor((wx + 0.5) * ns / 1.0);
                    /* a pixel centre within 1/8 pixel of a seam in the image: the rasteriser snaps
                     * vertices to 1/2^subpixel_bits of a pixel, so either face may own it */
                    if (fabs((wx + 0.5) * ns - floor((wx + 0.5) * ns + 0.5)) / ns * hypot(v.ex.x, v.ey.x) <
                        v.pixel_m / 8) {
                        skipped++;
                        continue;
                    }
                    got = gs_idpass_class(&ip, p);
                    if (got != want)
                        wrong++;
                }
        }
        gt_check(covered > 1000 && wrong == 0 && zdiff == 0,
                 "ID pass (%s, %d colour bits, %d strips of distinct materials, 5 aspects incl. two from behind): %zu covered pixels, %zu with "
                 "the wrong material (0), %zu depth codes differing from the GRECO frame (0), %zu within 1/8 px of a seam not judged",
                 rname, mach.colour_bits, ns, covered, wrong, zdiff, skipped);
        gs_frame_release(&fb);
        gs_idpass_release(&ip);
        free(cls);
        gs_mesh_release(&m);
    }
}

static void check_capacity(void)
{
    int b, ok = 1;
    for (b = 4; b <= 12; b++) {
        int c = gs_idpass_capacity(b);
        printf("  colour_bits %d: %d materials\n", b, c);
        if (c < 100)
            ok = 0;
    }
    gt_check(ok && gs_idpass_capacity(8) > 2000, "ID pass capacity >= 100 materials at 4..12 colour bits, %d at 8",
             gs_idpass_capacity(8));
}

/* Two halves (x < 0 PEC, x > 0 resistive rs) against the halves' closed forms. */
static void check_two_halves(void)
{
    const double a = 1.0, b = 0.8, f = 3e9, lambda = PH_C0 / f, k = 2 * PH_PI / lambda, rs = 0.5;
    gs_mesh m;
    gs_material mats[3];
    double phis[2] = {0, 90}, worst = 0, peak = 0;
    int pi, bad = 0, n = 0;
    strip_plate(&m, a, b, 2);
    memset(mats, 0, sizeof mats);
    mats[0].kind = GS_MAT_PEC;
    mats[1].kind = GS_MAT_PEC;       /* s0: x < 0 */
    mats[2].kind = GS_MAT_RESISTIVE; /* s1: x > 0 */
    mats[2].rs = rs;
    peak = ph_plate(a, b, lambda, 0);
    for (pi = 0; pi < 2; pi++) {
        double t;
        for (t = 0; t <= 40 + 1e-9; t += 2) {
            double tr = t * PH_PI / 180, c = cos(tr);
            double complex gte = -1.0 / (2 * rs * c + 1), gtm = -c / (2 * rs + c), il, ir, ref[2];
            gs_smatrix S;
            int p;
            if (phis[pi] == 0) {
                /* radar in the xz-plane: the phase runs along x, across the seam */
                double beta = 2 * k * sin(tr);
                if (fabs(beta) < 1e-12)
                    il = ir = b * c * a / 2;
                else {
                    il = b * c * (1 - cexp(-I * beta * a / 2)) / (I * beta);
                    ir = b * c * (cexp(I * beta * a / 2) - 1) / (I * beta);
                }
            } else {
                il = ir = (a / 2) * b * c * ph_sinc(k * b * sin(tr));
            }
            /* VV = TM, HH = TE; the PEC half has -Gamma = 1 */
            ref[0] = -I * (2 * sqrt(PH_PI) / lambda) * (il - gtm * ir);
            ref[1] = -I * (2 * sqrt(PH_PI) / lambda) * (il - gte * ir);
            if (run1(&m, mats, NULL, t, phis[pi], f, 1, &S))
                return;
            for (p = 0; p < 2; p++) {
                double sref = creal(ref[p] * conj(ref[p])), s = creal(S.s[p] * conj(S.s[p])), e;
                if (ph_db(sref) < ph_db(peak) - 25)
                    continue;
                e = ph_db(s) - ph_db(sref);
                n++;
                if (fabs(e) > 0.5)
                    bad++;
                if (fabs(e) > worst)
                    worst = fabs(e);
            }
        }
    }
    {
        /* the cycle-level renderer gives the same buffers, hence the same S, ID pass included */
        gs_smatrix sf, ss;
        int same = !run1(&m, mats, NULL, 17, 0, f, 1, &sf) && !run1(&m, mats, gs_render_sim, 17, 0, f, 1, &ss);
        int p;
        for (p = 0; p < GS_NPOL && same; p++)
            same = sf.s[p] == ss.s[p];
        gt_check(same, "two-material plate at theta 17: --renderer sim gives S bit for bit as fast (VV %.4f dBsm)",
                 ph_db(creal(sf.s[0] * conj(sf.s[0]))));
    }
    gt_check(n > 20 && bad == 0,
             "plate 1x0.8 at 3 GHz, half PEC (x<0) half resistive rs=%g (ID pass): %d angle/pol points in the xz- and "
             "yz-planes within 25 dB of the peak, worst |err| %.3f dB against the two halves' closed forms (<= 0.5)",
             rs, n, worst);
    gs_mesh_release(&m);
}

/* Two materials over a sweep of aspects: the rows are the same, bit for bit, for 1 and 3 threads. */
static void check_threads(void)
{
    gs_mesh m;
    gs_material *mats;
    gs_rcs_row *rows[2] = {NULL, NULL};
    size_t n[2] = {0, 0}, f, i;
    uint16_t id;
    gs_machine mach;
    int t, same = 1;
    if (ph_target("sphere:r=0.3", 5e9, &m))
        return;
    gs_mesh_material(&m, "b", &id);
    for (f = 0; f < m.nfaces; f++)
        if (m.pos[m.tri[f][0]].z > 0.1)
            m.mat[f] = id;
    mats = calloc(m.nmats, sizeof *mats);
    mats[id].kind = GS_MAT_IMPEDANCE;
    mats[id].eta = 0.4 + 0.3 * I;
    gs_machine_default(&mach);
    for (t = 0; t < 2; t++) {
        gs_rcs_job job;
        gs_err err;
        gs_rcs_job_init(&job, NULL, NULL);
        job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
        job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
        job.threads = 1;
        job.mesh = &m;
        job.machine = &mach;
        gs_sweep_parse("0:150:30", "--theta", &job.theta_deg, &err);
        gs_sweep_parse("10:40:30", "--phi", &job.phi_deg, &err);
        gs_sweep_parse("4.5e9:5e9:0.1e9", "--freq", &job.freq_hz, &err);
        job.req.ppw = 16;
        job.req.max_res = 4096;
        job.req.margin_px = 2;
        job.terms.po.quad = GS_QUAD_SINC;
        job.terms.silhouette.on = job.terms.subpixel_edges.on = 1;
        job.terms.materials.mats = mats;
        job.threads = t ? 3 : 1;
        if (gs_rcs_run(&job, &rows[t], &n[t], NULL, &err)) {
            printf("chain failed: %s\n", err.msg);
            same = 0;
        }
    }
    for (i = 0; same && i < n[0]; i++) {
        int p;
        for (p = 0; p < GS_NPOL; p++)
            if (rows[0][i].S.s[p] != rows[1][i].S.s[p])
                same = 0;
    }
    gt_check(same && n[0] == n[1] && n[0] == 72, "two materials, 12 aspects x 6 frequencies: the rows of 1 and 3 threads are the "
                                                 "same bit for bit (%zu rows)", n[0]);
    free(rows[0]);
    free(rows[1]);
    free(mats);
    gs_mesh_release(&m);
}

int main(void)
{
    check_weights();
    check_threads();
    check_parse();
    check_specs();
    check_laguerre();
    check_capacity();
    check_pec_reduction();
    check_idpass("fast", gs_render_fast, 0);
    check_idpass("fast", gs_render_fast, 5);
    check_idpass("fast", gs_render_fast, 12);
    check_idpass("sim", gs_render_sim, 0);
    {
        gs_machine mach;
        gs_mesh m;
        gs_idpass ip;
        gs_view v;
        gs_view_req req = {3e9, 16, 0, 4096, 2};
        gs_err err;
        uint16_t *cls;
        size_t f;
        int capped;
        gs_status st;
        gs_machine_default(&mach);
        mach.colour_bits = 4;
        strip_plate(&m, 1, 0.6, 300);
        cls = malloc(m.nfaces * sizeof *cls);
        for (f = 0; f < m.nfaces; f++)
            cls[f] = (uint16_t)(m.mat[f] - 1);
        gs_idpass_init(&ip);
        gs_view_fit(&v, &m, 0, 0, &req, &capped, &err);
        st = gs_idpass_render(&ip, &mach, &m, cls, 300, &v, gs_render_fast, &err);
        gt_check(st == GS_ERR_RANGE, "300 materials at 4 colour bits: refused: %s", err.msg);
        gs_idpass_release(&ip);
        free(cls);
        gs_mesh_release(&m);
    }
#ifdef GS_HAVE_OSMESA
    if (gs_osmesa_version())
        check_idpass("osmesa", gs_render_osmesa, 0);
    else
        printf("skip: no OSMesa context could be created (ID pass with osmesa not checked)\n");
#else
    printf("skip: this build has no OSMesa (ID pass with osmesa not checked)\n");
#endif
    check_two_halves();
    gt_cleanup_tmpdir();
    return gt_finish("test_materials");
}
