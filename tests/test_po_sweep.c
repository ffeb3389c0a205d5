/* gs_po_integral_sweep (the uniform-sweep recurrence) against the direct sum gs_po_integral at
 * every frequency: rendered targets (almond, sphere, tilted plate) over narrow and wide bands,
 * both quadratures, and a synthetic frame with zero, tiny and clamped slopes over more
 * frequencies than one reseed block.  Criterion: |dB difference| <= 0.01 where the RCS is within
 * 60 dB of the sweep's peak; below that floor the amplitude error must be within what 0.01 dB
 * is at the floor, |dI| <= 1.16e-3 * 1e-3 * max |I|. */
#include "physics.h"
#include "testutil.h"

#define DB_TOL 0.01
#define REL_TOL 1.16e-3 /* 0.01 dB in amplitude: 10^(0.01/20) - 1 */
#define FLOOR 1e-3      /* amplitude floor relative to the peak: -60 dB */

static int frame_of(const gs_mesh *m, double th, double ph, double fmax, int window, gs_po_frame *pf)
{
    gs_view_req req = {fmax, 8, 0, 4096, 2};
    gs_machine mach;
    gs_view v;
    gs_frame fb = {0};
    gs_err err;
    int capped;
    gs_machine_default(&mach);
    if (gs_view_fit(&v, m, th * PH_PI / 180, ph * PH_PI / 180, &req, &capped, &err) ||
        gs_render_fast(&mach, m, &v, &fb, NULL, &err) || gs_po_frame_decode(pf, &fb, &v, window, &err)) {
        printf("frame: %s\n", err.msg);
        gs_frame_release(&fb);
        return -1;
    }
    gs_frame_release(&fb);
    return 0;
}

/* Compare over f0 + i df, i < n; returns the worst |dB| above the floor in *worst_db and the worst
 * amplitude error below it, relative to the peak, in *worst_floor; 1 if within the criterion. */
static int compare(const gs_po_frame *pf, gs_quad quad, double f0, double df, size_t n, double *worst_db,
                   double *worst_floor)
{
    double *fr, peak = 0;
    double complex *a, *b;
    gs_err err;
    size_t i;
    int ok = 1;
    *worst_db = *worst_floor = 0;
    fr = calloc(n, sizeof *fr);
    a = malloc(n * sizeof *a);
    b = malloc(n * sizeof *b);
    if (!fr || !a || !b) {
        free(fr), free(a), free(b);
        return 0;
    }
    for (i = 0; i < n; i++)
        fr[i] = f0 + (double)i * df;
    gs_po_integral(pf, quad, fr, n, a);
    if (gs_po_integral_sweep(pf, quad, f0, df, n, b, &err)) {
        printf("sweep: %s\n", err.msg);
        ok = 0;
    }
    for (i = 0; i < n && ok; i++)
        if (cabs(a[i]) > peak)
            peak = cabs(a[i]);
    for (i = 0; i < n && ok; i++) {
        double d = cabs(b[i] - a[i]);
        if (cabs(a[i]) >= FLOOR * peak) {
            double db = fabs(20 * log10(cabs(b[i]) / cabs(a[i])));
            if (!(db <= DB_TOL))
                ok = 0;
            if (db > *worst_db || db != db)
                *worst_db = db;
        } else {
            if (!(d <= REL_TOL * FLOOR * peak))
                ok = 0;
            if (d / peak > *worst_floor)
                *worst_floor = d / peak;
        }
    }
    free(fr), free(a), free(b);
    return ok;
}

int main(void)
{
    static const struct {
        const char *spec;
        double th, ph;
        int window;
    } targets[] = {{"almond", 90, 30, 1}, {"sphere:r=0.1", 30, 40, 1}, {"plate:a=0.2,b=0.12", 25, 10, 0}};
    static const struct {
        double f0, f1;
        size_t n;
    } sweeps[] = {{6e9, 10e9, 2}, {6e9, 10e9, 17}, {6e9, 10e9, 256}, {6e9, 10e9, 1000},
                  {1e9, 18e9, 17}, {1e9, 18e9, 256}, {1e9, 18e9, 1000}};
    double all_db = 0, all_floor = 0;
    gs_err err;
    size_t t, s;
    int q;
    for (t = 0; t < sizeof targets / sizeof *targets; t++) {
        gs_mesh m;
        gs_po_frame pf;
        gs_po_frame_init(&pf);
        if (ph_target(targets[t].spec, 18e9, &m) || frame_of(&m, targets[t].th, targets[t].ph, 18e9, targets[t].window, &pf))
            return 1;
        for (s = 0; s < sizeof sweeps / sizeof *sweeps; s++)
            for (q = 0; q < 2; q++) {
                double df = (sweeps[s].f1 - sweeps[s].f0) / (double)(sweeps[s].n - 1), wdb, wfl;
                int ok = compare(&pf, q ? GS_QUAD_PLAIN : GS_QUAD_SINC, sweeps[s].f0, df, sweeps[s].n, &wdb, &wfl);
                gt_check(ok, "%s (%zu px) %g-%g GHz x %zu, %s: worst |dB diff| %.3e above the -60 dB floor, "
                             "worst |dI|/peak %.3e below it",
                         targets[t].spec, pf.n, sweeps[s].f0 / 1e9, sweeps[s].f1 / 1e9, sweeps[s].n, q ? "plain" : "sinc", wdb,
                         wfl);
                if (wdb > all_db)
                    all_db = wdb;
                if (wfl > all_floor)
                    all_floor = wfl;
            }
        gs_po_frame_release(&pf);
        gs_mesh_release(&m);
    }
    printf("worst over all rendered cases: |dB diff| %.3e, |dI|/peak below the floor %.3e\n", all_db, all_floor);
    /* a frame of several pixel blocks (GS_PO_SWEEP_BLOCK): against the direct sum, and the same bits
     * on 1, 2, 3 and 7 threads (gs_po_integral_sweep_mt), as gs_po_integral_mt is to gs_po_integral */
    {
        gs_mesh m;
        gs_po_frame pf;
        enum { NFM = 40 };
        double complex r1[NFM], rt[NFM], d1[NFM], dt[NFM];
        double frm[NFM], wdb, wfl;
        static const int thr[] = {2, 3, 7};
        size_t ti, f;
        gs_po_frame_init(&pf);
        if (ph_target("sphere:r=1", 10e9, &m) || frame_of(&m, 30, 40, 10e9, 1, &pf)) {
            gt_check(0, "large frame");
        } else {
            int ok = compare(&pf, GS_QUAD_SINC, 6e9, 4e9 / (NFM - 1), NFM, &wdb, &wfl);
            gt_check(ok && pf.n > 3 * GS_PO_SWEEP_BLOCK, "sphere r=1 m (%zu px, %zu blocks of %d), 6-10 GHz x %d: worst |dB diff| %.3e",
                     pf.n, (pf.n + GS_PO_SWEEP_BLOCK - 1) / GS_PO_SWEEP_BLOCK, GS_PO_SWEEP_BLOCK, NFM, wdb);
            for (f = 0; f < NFM; f++)
                frm[f] = 6e9 + 4e9 / (NFM - 1) * (double)f;
            gs_po_integral_sweep_mt(&pf, GS_QUAD_SINC, 6e9, 4e9 / (NFM - 1), NFM, r1, 1, &err);
            gs_po_integral(&pf, GS_QUAD_SINC, frm, NFM, d1);
            for (ti = 0; ti < sizeof thr / sizeof *thr; ti++) {
                gs_status st = gs_po_integral_sweep_mt(&pf, GS_QUAD_SINC, 6e9, 4e9 / (NFM - 1), NFM, rt, thr[ti], &err);
                gs_po_integral_mt(&pf, GS_QUAD_SINC, frm, NFM, dt, thr[ti]);
                gt_check(st == GS_OK && memcmp(r1, rt, sizeof r1) == 0, "sweep on %d threads: the bits of one thread", thr[ti]);
                gt_check(memcmp(d1, dt, sizeof d1) == 0, "direct sum on %d threads: the bits of gs_po_integral", thr[ti]);
            }
        }
        gs_po_frame_release(&pf);
        gs_mesh_release(&m);
    }
    /* synthetic frame: zero, tiny, ordinary and clamped slopes, heights to 5 m, weights, and more
     * frequencies than one reseed block (several seeds, a short last block) */
    {
        enum { N = 37 };
        double h[N], sx[N], sy[N], w[N], wdb, wfl;
        size_t pix[N], i, n = 2 * GS_PO_SWEEP_RESEED + 77;
        uint64_t rs = 12345;
        gs_po_frame pf;
        for (i = 0; i < N; i++) {
            static const double slopes[] = {0, 1e-300, 1e-12, 1e-5, 0.3, -2, 40, 1000, -1000};
            h[i] = gt_urange(&rs, -5, 5);
            sx[i] = slopes[i % 9];
            sy[i] = i % 4 ? slopes[(i * 7) % 9] : gt_urange(&rs, -3, 3);
            w[i] = gt_urange(&rs, 0.2, 1);
            pix[i] = i;
        }
        pf.n = N;
        pf.pixel_m = 1.5e-3;
        pf.h_m = h, pf.sx = sx, pf.sy = sy, pf.w = w, pf.pix = pix, pf.cap = N, pf.has_w = 1;
        for (q = 0; q < 2; q++) {
            int ok = compare(&pf, q ? GS_QUAD_PLAIN : GS_QUAD_SINC, 1e9, 17e9 / (double)(n - 1), n, &wdb, &wfl);
            gt_check(ok, "synthetic %d px, 1-18 GHz x %zu (> %d per seed), %s: worst |dB diff| %.3e, below floor %.3e", N, n,
                     GS_PO_SWEEP_RESEED, q ? "plain" : "sinc", wdb, wfl);
        }
        /* one frequency is the direct sum to rounding; a descending sweep works too */
        {
            double f = 9.3e9;
            double complex a, b = 0;
            gs_status st;
            gs_po_integral(&pf, GS_QUAD_SINC, &f, 1, &a);
            st = gs_po_integral_sweep(&pf, GS_QUAD_SINC, f, 0, 1, &b, &err);
            gt_check(st == GS_OK && cabs(a - b) <= 1e-12 * cabs(a),
                     "one frequency: sweep %.12e%+.12ej vs direct %.12e%+.12ej", creal(b), cimag(b), creal(a), cimag(a));
            {
                int ok = compare(&pf, GS_QUAD_SINC, 18e9, -17e9 / 299, 300, &wdb, &wfl);
                gt_check(ok, "descending 18-1 GHz x 300: worst |dB diff| %.3e", wdb);
            }
        }
        /* wide steps: t = dk D s from 0 through pi/2, pi (where the sinc recurrence's 2 cos t is
         * near -2) to 5 pi, 1-1100 GHz x 1100 (a second seed block) */
        {
            enum { NW = 24 };
            double hw[NW], sxw[NW], syw[NW], ww[NW];
            size_t pixw[NW];
            gs_po_frame pw = pf;
            double dkd = 2 * GS_PI * 1e9 / GS_C0 * pf.pixel_m; /* t per unit slope */
            for (i = 0; i < NW; i++) {
                static const double turns[] = {0, 0.01, 0.25, 0.4999, 0.5, 0.5001, 0.75, 0.999, 1.0, 1.0001, 1.37, 5.0};
                hw[i] = gt_urange(&rs, -2, 2);
                sxw[i] = (i % 2 ? -1 : 1) * turns[i % 12] * GS_PI / dkd;
                syw[i] = turns[(i * 5) % 12] * GS_PI / dkd;
                ww[i] = gt_urange(&rs, 0.2, 1);
                pixw[i] = i;
            }
            pw.n = NW, pw.h_m = hw, pw.sx = sxw, pw.sy = syw, pw.w = ww, pw.pix = pixw, pw.cap = NW;
            {
                int ok = compare(&pw, GS_QUAD_SINC, 1e9, 1e9, 1100, &wdb, &wfl);
                gt_check(ok, "t = dk D s up to 5 pi (near pi/2 and pi too), 1-1100 GHz x 1100: worst |dB diff| %.3e, "
                             "below floor %.3e", wdb, wfl);
            }
        }
        /* arguments */
        {
            double complex out[4];
            gt_check(gs_po_integral_sweep(&pf, GS_QUAD_SINC, 1e9, 1e9, 0, NULL, &err) == GS_OK, "nfreq = 0: nothing to do");
            gt_check(gs_po_integral_sweep(&pf, GS_QUAD_SINC, 0, 1e9, 4, out, &err) == GS_ERR_ARG, "f0 = 0 refused: %s", err.msg);
            gt_check(gs_po_integral_sweep(&pf, GS_QUAD_SINC, 2e9, -1e9, 4, out, &err) == GS_ERR_ARG,
                     "a sweep through 0 Hz refused: %s", err.msg);
            gt_check(gs_po_integral_sweep(&pf, GS_QUAD_SINC, NAN, 1e9, 4, out, &err) == GS_ERR_ARG, "NaN refused: %s", err.msg);
            gt_check(gs_po_integral_sweep(&pf, (gs_quad)7, 1e9, 1e9, 4, out, &err) == GS_ERR_ARG, "bad quad refused: %s", err.msg);
            gt_check(gs_po_integral_sweep(NULL, GS_QUAD_SINC, 1e9, 1e9, 4, out, &err) == GS_ERR_ARG, "no frame refused: %s",
                     err.msg);
        }
        /* an empty frame gives zeros */
        {
            gs_po_frame e;
            double complex out[3] = {1, 1, 1};
            gs_po_frame_init(&e);
            gt_check(gs_po_integral_sweep(&e, GS_QUAD_SINC, 1e9, 1e9, 3, out, &err) == GS_OK && out[0] == 0 && out[2] == 0,
                     "empty frame: zeros");
        }
    }
    return gt_finish("test_po_sweep");
}
