/* ISAR images and range profiles (include/grecosim/radar.h) against what is known of them
 * (REFERENCES section 9):
 *   - synthetic point scatterers, S = e^{j 2 k r . x} computed here: a point at the centre gives
 *     3-dB widths within 10 % of w c / (2 B) down range and w lambda_c / (2 dtheta) cross range
 *     (w the window's 3-dB width in bins: rect 0.886, Hann 1.44, Hamming 1.30) and peak
 *     sidelobes within 1 dB of the windows' designed levels (rect -13.26, Hann -31.5, Hamming
 *     -42.7, Taylor nbar 4 at -35 dB); four points off the centre image within half a cell;
 *   - the full chain (gs_rcs_run): four small spheres at known positions give peaks at their
 *     specular points within half a resolution cell; the range profile of two spheres peaks at
 *     their ranges;
 *   - a trihedral (three bounces) peaks at its apex. */
#include "grecosim/radar.h"
#include "physics.h"
#include "testutil.h"

#include <complex.h>

static double sq(double x) { return x * x; }

/* down, cross (m) of point x for the image of theta, phi_c about centre c (the convention of
 * include/grecosim/radar.h, written out here) */
static void expect(double th, double phc, const double c[3], const double x[3], double *down, double *cross)
{
    double t = th * PH_PI / 180, p = phc * PH_PI / 180, d[3] = {x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    *down = -(d[0] * cos(p) + d[1] * sin(p) + d[2] * cos(t) / sin(t));
    *cross = -d[0] * sin(p) + d[1] * cos(p);
}

/* S(f_i, phi_j) of point scatterers of unit amplitude */
static void synth(size_t nf, const double *f, size_t np, const double *ph, double th, const double (*pts)[3], int npts,
                  double complex *S)
{
    size_t i, j;
    int q;
    for (j = 0; j < np; j++)
        for (i = 0; i < nf; i++) {
            double t = th * PH_PI / 180, p = ph[j] * PH_PI / 180, k = 2 * PH_PI * f[i] / PH_C0;
            double r[3] = {sin(t) * cos(p), sin(t) * sin(p), cos(t)};
            double complex s = 0;
            for (q = 0; q < npts; q++)
                s += cexp(I * 2 * k * (r[0] * pts[q][0] + r[1] * pts[q][1] + r[2] * pts[q][2]));
            S[j * nf + i] = s;
        }
}

/* The image's largest value and its cell. */
static double peak_of(const gs_radar_image *im, int *px, int *py)
{
    double best = -1;
    int x, y;
    for (y = 0; y < im->ny; y++)
        for (x = 0; x < im->nx; x++)
            if (im->value[(size_t)y * im->nx + x] > best) {
                best = im->value[(size_t)y * im->nx + x];
                *px = x;
                *py = y;
            }
    return best;
}

/* The largest value within r cells of (x, y), its cell in *bx, *by. */
static double local_peak(const gs_radar_image *im, int x, int y, int r, int *bx, int *by)
{
    double best = -1;
    int i, j;
    for (j = y - r; j <= y + r; j++)
        for (i = x - r; i <= x + r; i++)
            if (i >= 0 && j >= 0 && i < im->nx && j < im->ny && im->value[(size_t)j * im->nx + i] > best) {
                best = im->value[(size_t)j * im->nx + i];
                *bx = i;
                *by = j;
            }
    return best;
}

/* The cut through (x, y) along x (axis 0) or y (axis 1): its 3-dB width (axis units, linear
 * interpolation of power) and the peak sidelobe beyond the first nulls, dB. */
static void cut(const gs_radar_image *im, int x, int y, int axis, double *width, double *psl_db)
{
    int n = axis ? im->ny : im->nx, c = axis ? y : x, i, lo, hi;
    double step = axis ? im->dy : im->dx, pk, side = 0, a, b;
#define V(k) (axis ? im->value[(size_t)(k) * im->nx + x] : im->value[(size_t)y * im->nx + (k)])
    pk = V(c);
    for (hi = c; hi + 1 < n && sq(V(hi + 1)) > 0.5 * pk * pk; hi++)
        ;
    for (lo = c; lo - 1 >= 0 && sq(V(lo - 1)) > 0.5 * pk * pk; lo--)
        ;
    a = hi + 1 < n ? (sq(V(hi)) - 0.5 * pk * pk) / (sq(V(hi)) - sq(V(hi + 1))) : 0;
    b = lo - 1 >= 0 ? (sq(V(lo)) - 0.5 * pk * pk) / (sq(V(lo)) - sq(V(lo - 1))) : 0;
    *width = (hi - lo + a + b) * step;
    for (hi = c; hi + 1 < n && V(hi + 1) < V(hi); hi++)
        ;
    for (lo = c; lo - 1 >= 0 && V(lo - 1) < V(lo); lo--)
        ;
    for (i = 0; i < n; i++)
        if ((i > hi || i < lo) && V(i) > side)
            side = V(i);
    *psl_db = 20 * log10(side / pk);
#undef V
}

static void grid(double f0, double f1, size_t nf, double p0, double p1, size_t np, double *f, double *ph)
{
    size_t i;
    for (i = 0; i < nf; i++)
        f[i] = f0 + (f1 - f0) * (double)i / (double)(nf - 1);
    for (i = 0; i < np; i++)
        ph[i] = p0 + (p1 - p0) * (double)i / (double)(np - 1);
}

#define NF 65
#define NP 61

static void synthetic_windows(void)
{
    static const struct {
        const char *spec;
        double width_bins, psl_db;
    } wins[] = {{"rect", 0.886, -13.26}, {"hann", 1.44, -31.5}, {"hamming", 1.30, -42.7}, {"taylor:nbar=4,sll=35", 0, -35}};
    double f[NF], ph[NP], c[3] = {0, 0, 0};
    static const double zero[1][3] = {{0, 0, 0}};
    double complex *S = malloc(NF * NP * sizeof *S);
    gs_radar_data d;
    gs_radar_image im;
    gs_err err;
    size_t w;
    grid(9e9, 11e9, NF, -3, 3, NP, f, ph);
    synth(NF, f, NP, ph, 90, zero, 1, S);
    memset(&d, 0, sizeof d);
    d.nf = NF, d.nphi = NP, d.freq_hz = f, d.phi_deg = ph, d.theta_deg = 90, d.S = S;
    d.centre = gs_v3(c[0], c[1], c[2]);
    gs_radar_image_init(&im);
    for (w = 0; w < sizeof wins / sizeof *wins; w++) {
        gs_window win;
        int px = 0, py = 0;
        double wd, wc, pd, pc, B = NF * (f[1] - f[0]), dth = NP * (ph[1] - ph[0]) * PH_PI / 180;
        double lc = PH_C0 / 10e9, rd = PH_C0 / (2 * B), rc = lc / (2 * dth);
        if (gs_window_parse(wins[w].spec, "--window", &win, &err) || gs_isar_form(&d, &win, 8, &im, &err)) {
            gt_check(0, "%s: %s", wins[w].spec, err.msg);
            continue;
        }
        peak_of(&im, &px, &py);
        cut(&im, px, py, 0, &wd, &pd);
        cut(&im, px, py, 1, &wc, &pc);
        gt_check(fabs(pd - wins[w].psl_db) <= 1 && fabs(pc - wins[w].psl_db) <= 1,
                 "window %s: peak sidelobe %.2f dB down range, %.2f dB cross range, designed %.2f (within 1 dB)",
                 wins[w].spec, pd, pc, wins[w].psl_db);
        if (wins[w].width_bins > 0)
            gt_check(fabs(wd / (wins[w].width_bins * rd) - 1) <= 0.1 && fabs(wc / (wins[w].width_bins * rc) - 1) <= 0.1,
                     "window %s: 3-dB widths %.4f m down (%.3f x c/2B = %.4f m), %.4f m cross (%.3f x lambda_c/2dtheta = "
                     "%.4f m): within 10 %%",
                     wins[w].spec, wd, wins[w].width_bins, wins[w].width_bins * rd, wc, wins[w].width_bins,
                     wins[w].width_bins * rc);
        if (w == 0)
            gt_check(fabs(im.res_x_m - rd) < 1e-9 && fabs(im.res_y_m - rc) < 1e-9,
                     "the image's nominal resolutions %.4f, %.4f m are c/2B and lambda_c/2dtheta", im.res_x_m,
                     im.res_y_m);
    }
    /* four points off the centre, Hann */
    {
        static const double pts[4][3] = {{0.5, 0.2, 0}, {-0.4, 0.6, 0}, {0.1, -0.7, 0}, {-0.3, -0.2, 0}};
        gs_window win;
        int q, ok = 0;
        double worst = 0;
        synth(NF, f, NP, ph, 90, pts, 4, S);
        gs_window_parse("hann", "--window", &win, &err);
        d.centre = gs_v3(0.05, -0.05, 0);
        if (!gs_isar_form(&d, &win, 8, &im, &err)) {
            double cc[3] = {0.05, -0.05, 0};
            for (q = 0; q < 4; q++) {
                double dn, cr, gx, gy, e;
                int ex, ey, bx = 0, by = 0;
                expect(90, 0, cc, pts[q], &dn, &cr);
                ex = (int)lround((dn - im.x0) / im.dx);
                ey = (int)lround((cr - im.y0) / im.dy);
                local_peak(&im, ex, ey, 12, &bx, &by);
                gx = im.x0 + bx * im.dx;
                gy = im.y0 + by * im.dy;
                e = fmax(fabs(gx - dn) / im.res_x_m, fabs(gy - cr) / im.res_y_m);
                worst = fmax(worst, e);
                ok += e <= 0.5;
            }
        }
        gt_check(ok == 4, "four synthetic points (Hann, centre 0.05,-0.05,0): peaks within %.3f cells of their positions "
                          "(<= 0.5)", worst);
    }
    gs_radar_image_release(&im);
    free(S);
}

/* the spheres through the chain */
static int spheres_mesh(gs_mesh *m, const double (*pos)[3], int n, double r, double f)
{
    char spec[64];
    int q;
    gs_mesh_init(m);
    snprintf(spec, sizeof spec, "sphere:r=%g", r);
    for (q = 0; q < n; q++) {
        gs_mesh s;
        size_t v;
        if (ph_target(spec, f, &s))
            return -1;
        for (v = 0; v < s.nverts; v++)
            s.pos[v] = gs_v3(s.pos[v].x + pos[q][0], s.pos[v].y + pos[q][1], s.pos[v].z + pos[q][2]);
        if (gs_mesh_append(m, &s)) {
            gs_mesh_release(&s);
            return -1;
        }
        m->chord_m = s.chord_m;
        gs_mesh_release(&s);
    }
    return 0;
}

/* S over the job's phi x freq sweep at one theta, VV, into d (S malloc'd: the caller frees). */
static int run_data(gs_rcs_job *job, gs_radar_data *d, double *f, double *ph)
{
    gs_rcs_row *rows = NULL;
    size_t n, i;
    double complex *S;
    if (ph_run(job, &rows, &n, NULL))
        return -1;
    S = malloc(n * sizeof *S);
    for (i = 0; i < n; i++)
        S[i] = rows[i].S.s[GS_POL_VV];
    for (i = 0; i < job->freq_hz.n; i++)
        f[i] = gs_sweep_value(&job->freq_hz, i);
    for (i = 0; i < job->phi_deg.n; i++)
        ph[i] = gs_sweep_value(&job->phi_deg, i);
    memset(d, 0, sizeof *d);
    d->nf = job->freq_hz.n;
    d->nphi = job->phi_deg.n;
    d->freq_hz = f;
    d->phi_deg = ph;
    d->theta_deg = gs_sweep_value(&job->theta_deg, 0);
    d->S = S;
    free(rows);
    return 0;
}

static void rendered_spheres(const gs_machine *mach)
{
    static const double pos[4][3] = {{0.5, 0.2, 0}, {-0.4, 0.6, 0}, {0.1, -0.7, 0}, {-0.3, -0.2, 0.1}};
    const double a = 0.05;
    gs_mesh m;
    gs_rcs_job job;
    gs_radar_data d;
    gs_radar_image im;
    gs_window win;
    gs_err err;
    double f[NF], ph[NP], c[3] = {0, 0, 0};
    int q, ok = 0;
    double worst = 0;
    if (spheres_mesh(&m, pos, 4, a, 11e9) || ph_job(&job, &m, mach, 2, "90", "-3:3:0.1", "9e9:11e9:31.25e6")) {
        gt_check(0, "four spheres built");
        return;
    }
    job.req.ppw = 8;
    if (run_data(&job, &d, f, ph)) {
        gt_check(0, "four spheres ran");
        gs_mesh_release(&m);
        return;
    }
    gs_radar_image_init(&im);
    gs_window_parse("hann", "--window", &win, &err);
    d.centre = gs_v3(0, 0, 0);
    if (!gs_isar_form(&d, &win, 8, &im, &err)) {
        int px = 0, py = 0;
        double top = peak_of(&im, &px, &py);
        for (q = 0; q < 4; q++) {
            /* the specular point: the sphere's front, a towards the radar (phi_c = 0) */
            double spec[3] = {pos[q][0] + a, pos[q][1], pos[q][2]}, dn, cr, gx, gy, e, v;
            int ex, ey, bx = 0, by = 0;
            expect(90, 0, c, spec, &dn, &cr);
            ex = (int)lround((dn - im.x0) / im.dx);
            ey = (int)lround((cr - im.y0) / im.dy);
            v = local_peak(&im, ex, ey, 12, &bx, &by);
            gx = im.x0 + bx * im.dx;
            gy = im.y0 + by * im.dy;
            e = fmax(fabs(gx - dn) / im.res_x_m, fabs(gy - cr) / im.res_y_m);
            printf("  sphere %d at (%g, %g, %g): expected down %.4f cross %.4f m, peak at %.4f, %.4f (%.3f cells, "
                   "%.1f dB under the image's peak)\n",
                   q, pos[q][0], pos[q][1], pos[q][2], dn, cr, gx, gy, e, 20 * log10(top / v));
            worst = fmax(worst, e);
            ok += e <= 0.5 && 20 * log10(top / v) < 6;
        }
        /* the measured resolution at the first sphere's peak */
        {
            double spec[3] = {pos[0][0] + a, pos[0][1], pos[0][2]}, dn, cr, wd, wc, pd, pc;
            int bx = 0, by = 0;
            expect(90, 0, c, spec, &dn, &cr);
            local_peak(&im, (int)lround((dn - im.x0) / im.dx), (int)lround((cr - im.y0) / im.dy), 12, &bx, &by);
            cut(&im, bx, by, 0, &wd, &pd);
            cut(&im, bx, by, 1, &wc, &pc);
            gt_check(fabs(wd / (1.44 * im.res_x_m) - 1) <= 0.1 && fabs(wc / (1.44 * im.res_y_m) - 1) <= 0.1,
                     "spheres (Hann): 3-dB widths %.4f m down, %.4f m cross at sphere 0; 1.44 c/2B = %.4f, "
                     "1.44 lambda_c/2dtheta = %.4f (within 10 %%)",
                     wd, wc, 1.44 * im.res_x_m, 1.44 * im.res_y_m);
        }
    }
    gt_check(ok == 4, "four spheres r %g m through gs_rcs_run (9-11 GHz, phi -3..3, Hann): peaks within %.3f resolution "
                      "cells of their specular points (<= 0.5), each within 6 dB of the image's peak",
             a, worst);
    /* the range profiles of the same data: at phi 0 the spheres' ranges */
    {
        gs_radar_image hr;
        gs_radar_image_init(&hr);
        if (!gs_hrrp_form(&d, &win, 8, &hr, &err)) {
            int j = NP / 2, nok = 0;
            double w2 = 0;
            for (q = 0; q < 4; q++) {
                double spec[3] = {pos[q][0] + a, pos[q][1], pos[q][2]}, dn, cr, best = -1, bxm = 0;
                int i;
                expect(90, 0, c, spec, &dn, &cr);
                for (i = 0; i < hr.nx; i++) {
                    double x = hr.x0 + i * hr.dx;
                    if (fabs(x - dn) < hr.res_x_m && hr.value[(size_t)j * hr.nx + i] > best)
                        best = hr.value[(size_t)j * hr.nx + i], bxm = x;
                }
                w2 = fmax(w2, fabs(bxm - dn) / hr.res_x_m);
                nok += fabs(bxm - dn) <= 0.5 * hr.res_x_m;
            }
            gt_check(nok == 4 && fabs(hr.y0 + j * hr.dy) < 1e-9,
                     "range profile at phi 0: the four spheres' ranges within %.3f cells (<= 0.5)", w2);
        } else {
            gt_check(0, "range profile: %s", err.msg);
        }
        gs_radar_image_release(&hr);
    }
    gs_radar_image_release(&im);
    free((void *)d.S);
    gs_mesh_release(&m);
}

static void trihedral(const gs_machine *mach)
{
    gs_mesh m;
    gs_rcs_job job;
    gs_radar_data d;
    gs_radar_image im;
    gs_window win;
    gs_err err;
    double f[21], ph[21], lo[3], hi[3], c[3], apex[3] = {0, 0, 0}, th = 54.7356103172;
    char thb[32];
    gs_vec3 l, h;
    if (ph_target("trihedral:a=0.3", 5e9, &m))
        return;
    snprintf(thb, sizeof thb, "%.10g", th);
    if (ph_job(&job, &m, mach, 2, thb, "40:50:0.5", "4e9:6e9:0.1e9"))
        return;
    job.terms.sbr.bounces = 3;
    job.terms.sbr.rays_per_wavelength = 4;
    job.req.ppw = 8;
    if (run_data(&job, &d, f, ph)) {
        gt_check(0, "trihedral ran");
        gs_mesh_release(&m);
        return;
    }
    gs_mesh_bounds(&m, &l, &h);
    lo[0] = l.x, lo[1] = l.y, lo[2] = l.z, hi[0] = h.x, hi[1] = h.y, hi[2] = h.z;
    c[0] = 0.5 * (lo[0] + hi[0]), c[1] = 0.5 * (lo[1] + hi[1]), c[2] = 0.5 * (lo[2] + hi[2]);
    d.centre = gs_v3(c[0], c[1], c[2]);
    gs_window_parse("hann", "--window", &win, &err);
    gs_radar_image_init(&im);
    if (!gs_isar_form(&d, &win, 8, &im, &err)) {
        int px = 0, py = 0;
        double dn, cr, gx, gy, e;
        peak_of(&im, &px, &py);
        expect(th, 45, c, apex, &dn, &cr);
        gx = im.x0 + px * im.dx;
        gy = im.y0 + py * im.dy;
        e = fmax(fabs(gx - dn) / im.res_x_m, fabs(gy - cr) / im.res_y_m);
        gt_check(e <= 0.5,
                 "trihedral a 0.3 m, 3 bounces, 4-6 GHz, theta 54.74, phi 40..50 (Hann, centre the model's): peak at "
                 "down %.4f cross %.4f m, apex at %.4f, %.4f: %.3f cells (<= 0.5; cells %.3f x %.3f m)",
                 gx, gy, dn, cr, e, im.res_x_m, im.res_y_m);
    } else {
        gt_check(0, "trihedral image: %s", err.msg);
    }
    gs_radar_image_release(&im);
    free((void *)d.S);
    gs_mesh_release(&m);
}

int main(void)
{
    gs_machine mach;
    if (!gs_radar_available())
        return gt_skip("this build has no FFTW (install libfftw3-dev): no range profiles or ISAR images");
    gs_machine_default(&mach);
    synthetic_windows();
    rendered_spheres(&mach);
    trihedral(&mach);
    return gt_finish("test_isar");
}
