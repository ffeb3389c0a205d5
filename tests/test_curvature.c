/*
 * Curvature from the pixel image and the GO check (src/greco/curvature.c) against closed forms
 * computed here: the ellipsoid's specular point and principal curvatures from its implicit form
 * (second fundamental form of x^2/a^2 + y^2/b^2 + z^2/c^2 = 1 in the screen basis), its GO
 * pi a^2 b^2 c^2 / (...)^2 (REFERENCES section 3), a sphere (R1 = R2 = r), a cylinder at broadside
 * (one radius infinite: GO undefined), a plate facing the radar (flat: GO undefined) and tilted
 * (no specular point), and the per-pixel radii map on a sphere.
 */
#include "grecosim/run.h"
#include "grecosim/curvature.h"
#include "physics.h"
#include "testutil.h"

#define FREQ_HZ 5e9
#define PPW 16.0
/* Limits: the GO estimate within 0.5 dB of the closed form (the figure); the radii within
 * 5%.  The worst measured case is the r = 0.12 m sphere at 5 GHz, 16 px/lambda (+3.5% on both
 * radii, +0.30 dB): there the normal field changes by almost exactly 4 colour codes per pixel and
 * the specular point sits on a pixel centre, where n = 0 is a rounding tie of the colour code, so
 * the rounding error is -0.5 code on one side and +0.5 on the other for a dozen pixels, a step that
 * the fit reads as a smaller slope (docs/validation.md). */
#define GO_TOL_DB 0.5
#define RADIUS_TOL 0.05

/* Render mesh m at (theta, phi) degrees, 16 pixels per wavelength at freq. */
static int render_view(const gs_mesh *m, const gs_machine *mach, double th_deg, double ph_deg, double freq,
                       gs_view *v, gs_frame *fb)
{
    gs_view_req req;
    gs_render_stats rs;
    gs_err err;
    int capped = 0;
    memset(&req, 0, sizeof req);
    req.freq_hz = freq;
    req.ppw = PPW;
    req.max_res = 4096;
    req.margin_px = 2;
    if (gs_view_fit(v, m, th_deg * PH_PI / 180, ph_deg * PH_PI / 180, &req, &capped, &err) ||
        gs_render_fast(mach, m, v, fb, &rs, &err)) {
        printf("render failed: %s\n", err.msg);
        return -1;
    }
    return 0;
}

/* The ellipsoid's principal curvatures (1/m, positive: convex) at its specular point for radar
 * direction r, in the tangent basis e1, e2 (the screen axes). */
static void ellipsoid_curvatures(double a, double b, double c, double th, double ph, double *k1, double *k2)
{
    double r[3] = {sin(th) * cos(ph), sin(th) * sin(ph), cos(th)};
    double e1[3] = {-sin(ph), cos(ph), 0}, e2[3] = {-cos(th) * cos(ph), -cos(th) * sin(ph), sin(th)};
    double ax2[3] = {a * a, b * b, c * c}, s = 0, g = 0, x[3], m11 = 0, m12 = 0, m22 = 0, tr, det, d;
    int i;
    for (i = 0; i < 3; i++)
        s += ax2[i] * r[i] * r[i];
    s = sqrt(s);
    for (i = 0; i < 3; i++) {
        x[i] = ax2[i] * r[i] / s;
        g += x[i] * x[i] / (ax2[i] * ax2[i]);
    }
    g = sqrt(g); /* |grad F| / 2 */
    for (i = 0; i < 3; i++) {
        m11 += e1[i] * e1[i] / ax2[i];
        m12 += e1[i] * e2[i] / ax2[i];
        m22 += e2[i] * e2[i] / ax2[i];
    }
    m11 /= g;
    m12 /= g;
    m22 /= g;
    tr = m11 + m22;
    det = m11 * m22 - m12 * m12;
    d = sqrt(fmax(0, tr * tr / 4 - det));
    *k1 = tr / 2 + d; /* both positive: the larger first */
    *k2 = tr / 2 - d;
}

static void ellipsoid_cases(const gs_machine *mach, double *worst_db, double *worst_r)
{
    static const double axes[][3] = {{1.0, 0.5, 0.25}, {0.6, 0.6, 0.3}, {0.4, 0.3, 0.5}};
    static const double asp[][2] = {{0, 0}, {90, 0}, {90, 90}, {60, 30}, {37, 121}, {143, -70}, {75, 200}};
    size_t ax, k;
    for (ax = 0; ax < sizeof axes / sizeof *axes; ax++) {
        char spec[96];
        gs_mesh m;
        double a = axes[ax][0], b = axes[ax][1], c = axes[ax][2];
        snprintf(spec, sizeof spec, "ellipsoid:a=%g,b=%g,c=%g", a, b, c);
        if (ph_target(spec, FREQ_HZ, &m)) {
            gt_check(0, "build %s", spec);
            continue;
        }
        for (k = 0; k < sizeof asp / sizeof *asp; k++) {
            double th = asp[k][0] * PH_PI / 180, ph = asp[k][1] * PH_PI / 180, k1, k2, ref, e, e1, e2;
            gs_view v;
            gs_frame fb = {0};
            gs_go_est go;
            gs_err err;
            ellipsoid_curvatures(a, b, c, th, ph, &k1, &k2);
            ref = ph_ellipsoid_go(a, b, c, th, ph);
            if (render_view(&m, mach, asp[k][0], asp[k][1], FREQ_HZ, &v, &fb) ||
                gs_go_estimate(&fb, &v, &go, &err)) {
                gt_check(0, "%s th=%g ph=%g: render or estimate failed", spec, asp[k][0], asp[k][1]);
                gs_frame_release(&fb);
                continue;
            }
            e = ph_db(go.go_m2) - ph_db(ref);
            if (!(fabs(e) <= *worst_db))
                *worst_db = fabs(e);
            gt_check(go.kind == GS_GO_POINT && go.n == 1 && fabs(e) <= GO_TOL_DB,
                     "%s th=%g ph=%g: GO %.4f dBsm vs closed form %.4f dBsm, err %+.3f dB (<= 0.5), %zu point(s), %s",
                     spec, asp[k][0], asp[k][1], ph_db(go.go_m2), ph_db(ref), e, go.n, gs_go_kind_name(go.kind));
            /* the closed forms agree with each other: pi / (k1 k2) is the GO formula */
            gt_check(fabs(ph_db(PH_PI / (k1 * k2)) - ph_db(ref)) < 1e-9,
                     "%s th=%g ph=%g: pi/(k1 k2) = %.6f dBsm equals the GO formula %.6f dBsm", spec, asp[k][0],
                     asp[k][1], ph_db(PH_PI / (k1 * k2)), ph_db(ref));
            if (go.n >= 1) {
                const gs_curv_point *p = &go.pt[0];
                e1 = p->R1_m * k1 - 1;
                e2 = p->R2_m * k2 - 1;
                if (fabs(e1) > *worst_r)
                    *worst_r = fabs(e1);
                if (fabs(e2) > *worst_r)
                    *worst_r = fabs(e2);
                gt_check(fabs(e1) <= RADIUS_TOL && fabs(e2) <= RADIUS_TOL,
                         "%s th=%g ph=%g: R1 %.4f m vs %.4f m (%+.2f%%), R2 %.4f m vs %.4f m (%+.2f%%) (<= 5%%); "
                         "depth fit R1 %.4f R2 %.4f m; window %.3f m, %zu px",
                         spec, asp[k][0], asp[k][1], p->R1_m, 1 / k1, 100 * e1, p->R2_m, 1 / k2, 100 * e2,
                         1 / p->k1_depth, 1 / p->k2_depth, p->window_m, p->npix);
            }
            gs_frame_release(&fb);
        }
        gs_mesh_release(&m);
    }
}

static int dcmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* A sphere: R1 = R2 = r, GO = pi r^2, at the specular point and in the per-pixel map. */
static void sphere_case(const gs_machine *mach)
{
    static const double radii[] = {0.5, 0.12};
    size_t k;
    for (k = 0; k < sizeof radii / sizeof *radii; k++) {
        char spec[64];
        gs_mesh m;
        gs_view v;
        gs_frame fb = {0};
        gs_go_est go;
        gs_err err;
        double r = radii[k];
        snprintf(spec, sizeof spec, "sphere:r=%g", r);
        if (ph_target(spec, FREQ_HZ, &m) || render_view(&m, mach, 40, 75, FREQ_HZ, &v, &fb) ||
            gs_go_estimate(&fb, &v, &go, &err)) {
            gt_check(0, "%s: build, render or estimate failed", spec);
            gs_mesh_release(&m);
            continue;
        }
        if (gt_check(go.n == 1 && go.kind == GS_GO_POINT, "%s: %zu specular point(s), %s", spec, go.n,
                     gs_go_kind_name(go.kind))) {
            const gs_curv_point *p = &go.pt[0];
            double ex = p->x_m, ey = p->y_m; /* the sphere's centre projects to screen (0, 0) */
            gt_check(fabs(p->R1_m / r - 1) <= RADIUS_TOL && fabs(p->R2_m / r - 1) <= RADIUS_TOL,
                     "%s: R1 %.4f m (%+.2f%%), R2 %.4f m (%+.2f%%) vs r = %g m (<= 5%%)", spec, p->R1_m,
                     100 * (p->R1_m / r - 1), p->R2_m, 100 * (p->R2_m / r - 1), r);
            gt_check(fabs(ph_db(go.go_m2) - ph_db(PH_PI * r * r)) <= GO_TOL_DB,
                     "%s: GO %.4f dBsm vs pi r^2 %.4f dBsm, err %+.3f dB (<= 0.5 dB)", spec, ph_db(go.go_m2),
                     ph_db(PH_PI * r * r), ph_db(go.go_m2) - ph_db(PH_PI * r * r));
            gt_check(sqrt(ex * ex + ey * ey) <= v.pixel_m, "%s: specular point at screen (%.5f, %.5f) m, centre (0, 0) (<= D = %.5f m)",
                     spec, ex, ey, v.pixel_m);
        }
        /* away from the specular point (slopes p, q not 0: the full K and H of REFERENCES
         * section 2): the fit at pixels 20 and 40 deg off, along screen x and diagonally */
        {
            static const double off_deg[][2] = {{20, 0}, {40, 0}, {28.28, 28.28}};
            size_t q;
            for (q = 0; q < 3; q++) {
                double ox = r * sin(off_deg[q][0] * PH_PI / 180), oy = r * sin(off_deg[q][1] * PH_PI / 180);
                int pi = (int)floor((ox - v.x0_m) / v.pixel_m), pj = (int)floor((oy - v.y0_m) / v.pixel_m);
                gs_curv_point cp;
                if (gt_check(gs_curv_at(&fb, &v, pi, pj, &cp), "%s: a fit at pixel (%d, %d)", spec, pi, pj))
                    gt_check(fabs(cp.R1_m / r - 1) <= RADIUS_TOL && fabs(cp.R2_m / r - 1) <= RADIUS_TOL,
                             "%s: at screen (%.3f, %.3f) m, off the specular point: R1 %.4f m (%+.2f%%), R2 %.4f m "
                             "(%+.2f%%) vs r (<= 5%%); %zu px, order %d",
                             spec, ox, oy, cp.R1_m, 100 * (cp.R1_m / r - 1), cp.R2_m, 100 * (cp.R2_m / r - 1), cp.npix,
                             cp.fit_order);
            }
        }
        /* the per-pixel map: the median of the radii over the pixels within 30 deg of the radar */
        {
            size_t np = (size_t)fb.width * fb.height, p, n = 0;
            float *R1 = malloc(np * sizeof *R1), *R2 = malloc(np * sizeof *R2);
            double *vals = malloc(2 * np * sizeof *vals);
            /* half window h = 0.27 r / D (at most 32): the codes the normal changes by across it,
             * N = 0.27 x 127.5 = 34, bound the aliasing bias (about 1/N) and the linear fit's
             * own bias (about (h D / r)^2 / 3) is as large (curvature.h) */
            int hw = (int)lround(0.27 * r / v.pixel_m);
            if (hw > 32)
                hw = 32;
            if (R1 && R2 && vals && !gs_curv_radii_map(&fb, &v, hw, R1, R2, &err)) {
                for (p = 0; p < np; p++) {
                    double n3[3];
                    if (!gs_frame_covered(&fb, p))
                        continue;
                    gs_hw_decode_normal(&fb, p, n3);
                    if (n3[2] < cos(30 * PH_PI / 180) || isnan(R1[p]))
                        continue;
                    vals[n++] = R1[p];
                    vals[n++] = R2[p];
                }
                qsort(vals, n, sizeof *vals, dcmp);
                gt_check(n > 100 && fabs(vals[n / 2] / r - 1) <= RADIUS_TOL,
                         "%s: per-pixel radii (half window %d px) median %.4f m over %zu values vs r = %g m (<= 5%%); "
                         "10%%..90%%: %.4f..%.4f m",
                         spec, hw, n ? vals[n / 2] : NAN, n, r, n ? vals[n / 10] : NAN, n ? vals[9 * n / 10] : NAN);
            } else {
                gt_check(0, "%s: radii map failed", spec);
            }
            free(R1);
            free(R2);
            free(vals);
        }
        gs_frame_release(&fb);
        gs_mesh_release(&m);
    }
}

/* A cylinder at broadside: the specular region is a line, GO undefined (singly curved), the
 * resolved radius is r.  A plate facing the radar: flat.  A tilted plate: no specular point. */
static void undefined_cases(const gs_machine *mach)
{
    gs_mesh m;
    gs_view v;
    gs_frame fb = {0};
    gs_go_est go;
    gs_err err;
    static const double cyl_phi[] = {0, 33};
    size_t k;
    if (!ph_target("cylinder:r=0.3,l=1", FREQ_HZ, &m)) {
        for (k = 0; k < sizeof cyl_phi / sizeof *cyl_phi; k++) {
            if (render_view(&m, mach, 90, cyl_phi[k], FREQ_HZ, &v, &fb) || gs_go_estimate(&fb, &v, &go, &err)) {
                gt_check(0, "cylinder: render or estimate failed");
                continue;
            }
            gt_check(go.kind == GS_GO_SINGLY && isnan(go.go_m2) && go.n >= 1,
                     "cylinder r=0.3 l=1 th=90 ph=%g: %s (singly), GO %g (NaN), %zu point(s)", cyl_phi[k],
                     gs_go_kind_name(go.kind), go.go_m2, go.n);
            if (go.n >= 1)
                gt_check(fabs(go.pt[0].R1_m / 0.3 - 1) <= 0.05 && isinf(go.pt[0].R2_m),
                         "cylinder th=90 ph=%g: R1 %.4f m vs r = 0.3 m (<= 5%%), R2 %g (inf; |k2| %.3g < kres %.3g /m)",
                         cyl_phi[k], go.pt[0].R1_m, go.pt[0].R2_m, fabs(go.pt[0].k2), go.pt[0].kres);
        }
        /* the axis turned 30 deg about y and the radar on +y: still broadside, the axis now runs
         * obliquely across the pixel lattice, so both decoded normal components vary along it
         * with the rounding */
        {
            double ca = cos(30 * PH_PI / 180), sa = sin(30 * PH_PI / 180);
            size_t vi;
            gs_mesh r;
            gs_mesh_init(&r);
            if (!gs_mesh_append(&r, &m)) {
                for (vi = 0; vi < r.nverts; vi++) {
                    gs_vec3 p = r.pos[vi], n = r.nrm[vi];
                    r.pos[vi] = gs_v3(ca * p.x + sa * p.z, p.y, -sa * p.x + ca * p.z);
                    r.nrm[vi] = gs_v3(ca * n.x + sa * n.z, n.y, -sa * n.x + ca * n.z);
                }
                if (!render_view(&r, mach, 90, 90, FREQ_HZ, &v, &fb) && !gs_go_estimate(&fb, &v, &go, &err))
                    gt_check(go.kind == GS_GO_SINGLY && isnan(go.go_m2) && go.n >= 1 &&
                                 fabs(go.pt[0].R1_m / 0.3 - 1) <= RADIUS_TOL && isinf(go.pt[0].R2_m),
                             "cylinder axis 30 deg across the screen, broadside: %s (singly), R1 %.4f m vs 0.3 m "
                             "(<= 5%%), R2 %g (inf; |k2| %.3g < kres %.3g /m)",
                             gs_go_kind_name(go.kind), go.n ? go.pt[0].R1_m : NAN, go.n ? go.pt[0].R2_m : NAN,
                             go.n ? fabs(go.pt[0].k2) : NAN, go.n ? go.pt[0].kres : NAN);
            }
            gs_mesh_release(&r);
        }
        /* off broadside: the side has no specular point; the end cap faces away or is tilted */
        if (!render_view(&m, mach, 60, 10, FREQ_HZ, &v, &fb) && !gs_go_estimate(&fb, &v, &go, &err))
            gt_check(go.kind == GS_GO_NONE && go.n == 0 && isnan(go.go_m2),
                     "cylinder th=60: %s (none), %zu points", gs_go_kind_name(go.kind), go.n);
        gs_mesh_release(&m);
    }
    if (!ph_target("plate:a=0.5,b=0.4", FREQ_HZ, &m)) {
        if (!render_view(&m, mach, 0, 0, FREQ_HZ, &v, &fb) && !gs_go_estimate(&fb, &v, &go, &err))
            gt_check(go.kind == GS_GO_FLAT && isnan(go.go_m2),
                     "plate facing the radar: %s (flat), GO %g (NaN), %zu point(s)", gs_go_kind_name(go.kind), go.go_m2,
                     go.n);
        if (!render_view(&m, mach, 20, 30, FREQ_HZ, &v, &fb) && !gs_go_estimate(&fb, &v, &go, &err))
            gt_check(go.kind == GS_GO_NONE && go.n == 0 && isnan(go.go_m2),
                     "plate tilted 20 deg: %s (none), %zu point(s)", gs_go_kind_name(go.kind), go.n);
        gs_mesh_release(&m);
    }
    gs_frame_release(&fb);
}

/* Through gs_rcs_run: the rows carry the estimate when go_check is set, NAN when not. */
static void sweep_case(const gs_machine *mach)
{
    gs_mesh m;
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0, r;
    gs_err err;
    int ok = 1;
    if (ph_target("ellipsoid", FREQ_HZ, &m))
        return;
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = &m;
    job.machine = mach;
    gs_sweep_parse("60", "--theta", &job.theta_deg, &err);
    gs_sweep_parse("0:60:30", "--phi", &job.phi_deg, &err);
    gs_sweep_parse("4e9:5e9:1e9", "--freq", &job.freq_hz, &err);
    job.req.ppw = PPW;
    job.req.max_res = 4096;
    job.req.margin_px = 2;
    job.terms.po.quad = GS_QUAD_SINC;
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 1;
    job.terms.go_check.on = 1;
    job.threads = 2;
    if (gs_rcs_run(&job, &rows, &n, NULL, &err)) {
        gt_check(0, "sweep with go_check: %s", err.msg);
        gs_mesh_release(&m);
        return;
    }
    for (r = 0; r < n; r++) {
        double ref = ph_ellipsoid_go(1, 0.5, 0.25, rows[r].theta_deg * PH_PI / 180, rows[r].phi_deg * PH_PI / 180);
        double s = creal(rows[r].S.s[GS_POL_VV]) * creal(rows[r].S.s[GS_POL_VV]) +
                   cimag(rows[r].S.s[GS_POL_VV]) * cimag(rows[r].S.s[GS_POL_VV]);
        printf("info row th=%g ph=%g f=%g GHz: PO %.3f dBsm, GO estimate %.3f dBsm, GO closed form %.3f dBsm\n",
               rows[r].theta_deg, rows[r].phi_deg, rows[r].freq_hz / 1e9, ph_db(s), ph_db(rows[r].go_m2), ph_db(ref));
        ok &= rows[r].go_kind == GS_GO_POINT && fabs(ph_db(rows[r].go_m2) - ph_db(ref)) <= GO_TOL_DB;
    }
    gt_check(ok && n == 6, "sweep with go_check: %zu rows, each GO within 0.5 dB of the closed form", n);
    free(rows);
    job.terms.go_check.on = 0;
    job.phi_deg.n = 1;
    if (!gs_rcs_run(&job, &rows, &n, NULL, &err))
        gt_check(n == 2 && isnan(rows[0].go_m2) && isnan(rows[1].go_m2), "sweep without go_check: go_m2 NaN");
    free(rows);
    gs_mesh_release(&m);
}

/* Two spheres side by side: two specular points, their GO summed incoherently. */
static void two_spheres_case(const gs_machine *mach)
{
    gs_mesh a, b;
    gs_view v;
    gs_frame fb = {0};
    gs_go_est go;
    gs_err err;
    size_t i;
    double ref = PH_PI * (0.3 * 0.3 + 0.2 * 0.2);
    if (ph_target("sphere:r=0.3", FREQ_HZ, &a) || ph_target("sphere:r=0.2", FREQ_HZ, &b))
        return;
    for (i = 0; i < b.nverts; i++)
        b.pos[i].x += 0.8;
    if (gs_mesh_append(&a, &b) || render_view(&a, mach, 20, 0, FREQ_HZ, &v, &fb) || gs_go_estimate(&fb, &v, &go, &err)) {
        gt_check(0, "two spheres: build, render or estimate failed");
    } else {
        gt_check(go.n == 2 && go.kind == GS_GO_POINT && fabs(ph_db(go.go_m2) - ph_db(ref)) <= GO_TOL_DB,
                 "two spheres r=0.3, 0.2 m: %zu points (2), GO sum %.4f dBsm vs pi (0.3^2 + 0.2^2) %.4f dBsm, err %+.3f dB "
                 "(<= 0.5); points %.4f and %.4f m^2 (pi r^2: %.4f, %.4f)",
                 go.n, ph_db(go.go_m2), ph_db(ref), ph_db(go.go_m2) - ph_db(ref), go.n > 0 ? go.pt[0].go_m2 : NAN,
                 go.n > 1 ? go.pt[1].go_m2 : NAN, PH_PI * 0.09, PH_PI * 0.04);
    }
    gs_frame_release(&fb);
    gs_mesh_release(&a);
    gs_mesh_release(&b);
}

/* GO of one view of a built-in target through gs_rcs_run (default chain, ppw px/lambda). */
static double go_of(const gs_mesh *m, const gs_machine *mach, double th, double ph, double f, double ppw, int *kind)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_err err;
    double go = NAN;
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.silhouette.on = job.terms.subpixel_edges.on = 0; /* set below where wanted */
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = m;
    job.machine = mach;
    job.theta_deg.start = job.theta_deg.stop = th;
    job.phi_deg.start = job.phi_deg.stop = ph;
    job.freq_hz.start = job.freq_hz.stop = f;
    job.theta_deg.n = job.phi_deg.n = job.freq_hz.n = 1;
    job.req.ppw = ppw;
    job.req.max_res = 4096;
    job.req.margin_px = 2;
    job.terms.po.quad = GS_QUAD_SINC;
    job.terms.go_check.on = 1;
    *kind = -1;
    if (!gs_rcs_run(&job, &rows, &n, NULL, &err) && n == 1) {
        go = rows[0].go_m2;
        *kind = rows[0].go_kind;
    }
    free(rows);
    return go;
}

/* The EMCC bodies (REFERENCES section 4), GO by hand from their definitions: the ogive at
 * broadside and off it in the xy-plane (profile arc of radius 13 in about (0, -12 in): the
 * specular point is at x = 13 cos(phi) in, radii rho(x) / sin(phi) and 13 in), the almond's top
 * (theta = 0) and side (theta = 90, phi = 90) at x = 0, where the cross-section ellipse
 * (0.193333 d, 0.064444 d) and the profiles (both halves: -0.371198 / d and -1.11362 / d of second
 * derivative) give the radii.  Limits: 1 dB (the ogive where its circumferential radius is at
 * least 8 pixels, the almond where its smaller radius is), looser than the ellipsoids' 0.5 dB: a
 * radius of 8 to 15 pixels that changes fast along the other direction is the hardest case the
 * fit meets; the small-radius cases are printed for the record. */
static void emcc_cases(const gs_machine *mach)
{
    const double in = 0.0254, d = 0.252374, f10 = 10e9, f7 = 7e9;
    gs_mesh m;
    int kind, ph;
    if (!ph_target("ogive", f10, &m)) {
        for (ph = 68; ph <= 112; ph += 4) {
            double p = ph * PH_PI / 180, x = 13 * cos(p), rho = sqrt(169 - x * x) - 12, r1 = rho / sin(p) * in;
            double ref = PH_PI * r1 * 13 * in, go = go_of(&m, mach, 90, ph, f10, PPW, &kind);
            double px = r1 / (PH_C0 / f10 / PPW), e = ph_db(go) - ph_db(ref);
            if (px >= 8)
                gt_check(kind == GS_GO_POINT && fabs(e) <= 1.0,
                         "ogive 10 GHz th=90 ph=%d: GO %.3f dBsm vs by hand %.3f dBsm (R1 %.1f mm = %.1f px, R2 330 mm), "
                         "err %+.3f dB (<= 1)",
                         ph, ph_db(go), ph_db(ref), 1e3 * r1, px, e);
            else
                printf("info ogive 10 GHz th=90 ph=%d: GO %.3f dBsm (%s) vs by hand %.3f dBsm (R1 %.1f mm = %.1f px)\n", ph,
                       ph_db(go), gs_go_kind_name((gs_go_kind)kind), ph_db(ref), 1e3 * r1, px);
        }
        gs_mesh_release(&m);
    }
    if (!ph_target("almond", f7, &m)) {
        double top = PH_PI * (0.193333 * 0.193333 / 0.064444 * d) * (d / 0.371198);
        double side = PH_PI * (0.064444 * 0.064444 / 0.193333 * d) * (d / 1.11362), go;
        go = go_of(&m, mach, 0, 0, f7, PPW, &kind);
        gt_check(kind == GS_GO_POINT && fabs(ph_db(go) - ph_db(top)) <= 1.0,
                 "almond 7 GHz top (th=0): GO %.3f dBsm vs by hand %.3f dBsm (R 146 mm, 680 mm), err %+.3f dB (<= 1)",
                 ph_db(go), ph_db(top), ph_db(go) - ph_db(top));
        go = go_of(&m, mach, 90, 90, f7, 64, &kind);
        gt_check(kind == GS_GO_POINT && fabs(ph_db(go) - ph_db(side)) <= 1.0,
                 "almond 7 GHz side (th=90 ph=90) at 64 px/lambda: GO %.3f dBsm vs by hand %.3f dBsm (R 5.4 mm = 8 px, "
                 "227 mm), err %+.3f dB (<= 1)",
                 ph_db(go), ph_db(side), ph_db(go) - ph_db(side));
        go = go_of(&m, mach, 90, 90, f7, PPW, &kind);
        printf("info almond 7 GHz side at 16 px/lambda (R 5.4 mm = 2 px): GO %.3f dBsm (%s), by hand %.3f dBsm\n",
               ph_db(go), gs_go_kind_name((gs_go_kind)kind), ph_db(side));
        gs_mesh_release(&m);
    }
}

/* The CLI: --go-check prints the estimate beside PO, in the table and as CSV columns. */
static void cli_case(void)
{
    char cmd[1024], out[8192];
    const char *cli = gt_build_path("grecosim");
    double th = 60, ph = 30, ref = ph_ellipsoid_go(1, 0.5, 0.25, th * PH_PI / 180, ph * PH_PI / 180), go_db = NAN, po_db = NAN;
    int rc;
    if (!gt_exists(cli)) {
        gt_check(0, "%s exists (run make first)", cli);
        return;
    }
    snprintf(cmd, sizeof cmd, "%s rcs --target ellipsoid --freq 10e9 --theta %g --phi %g --go-check", cli, th, ph);
    rc = gt_run(cmd, out, sizeof out);
    {
        const char *hdr = "theta_deg,phi_deg,freq_hz,pol,rcs_m2,rcs_dbsm,re,im,go_m2,go_dbsm,go_kind,warnings\n";
        const char *row = strncmp(out, hdr, strlen(hdr)) == 0 ? out + strlen(hdr) : NULL;
        char kind[16] = "";
        double t, p, f, sig, re, im, gm;
        char pol[8];
        if (row && sscanf(row, "%lf,%lf,%lf,%7[^,],%lf,%lf,%lf,%lf,%lf,%lf,%15[^,\n]", &t, &p, &f, pol, &sig, &po_db, &re, &im,
                          &gm, &go_db, kind) == 11)
            gt_check(rc == 0 && strcmp(kind, "point") == 0 && fabs(go_db - ph_db(ref)) <= GO_TOL_DB,
                     "rcs --go-check ellipsoid 10 GHz th=60 ph=30: PO %.4f dBsm, GO %.4f dBsm (%s) vs closed form "
                     "%.4f dBsm, err %+.3f dB (<= 0.5)",
                     po_db, go_db, kind, ph_db(ref), go_db - ph_db(ref));
        else
            gt_check(0, "rcs --go-check: CSV header and row with go columns (rc %d): %s", rc, out);
    }
    snprintf(cmd, sizeof cmd, "%s rcs --target plate --freq 5e9 --theta 0:20:20 --go-check", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, ",,,flat,\n") && strstr(out, ",,,none,\n"),
             "rcs --go-check plate th=0 and 20: flat and none, GO empty (rc %d)", rc);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.3 --freq 5e9 --out %s/g.csv --go-check", cli, gt_tmpdir());
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "GO") && strstr(out, "point"), "rcs --go-check --out: the table has GO and its kind");
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 5e9 --go-check=yes", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && strstr(out, "go-check"), "rcs --go-check=yes: exit 2 naming the flag (rc %d: %s)", rc, out);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 5e9", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && !strstr(out, "go_m2"), "rcs without --go-check: no go columns");
}

int main(void)
{
    gs_machine mach;
    double worst_db = 0, worst_r = 0;
    gs_machine_default(&mach);
    ellipsoid_cases(&mach, &worst_db, &worst_r);
    printf("worst ellipsoid GO error %.3f dB, worst radius error %.2f%%\n", worst_db, 100 * worst_r);
    sphere_case(&mach);
    two_spheres_case(&mach);
    undefined_cases(&mach);
    sweep_case(&mach);
    emcc_cases(&mach);
    cli_case();
    gt_cleanup_tmpdir();
    return gt_finish("test_curvature");
}
