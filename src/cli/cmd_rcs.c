/* grecosim rcs: monostatic RCS sweeps over aspect and frequency. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "grecosim/run.h"
#include "cli.h"
#include "grecosim/bistatic.h"
#include "grecosim/curvature.h"
#include "grecosim/exr.h"
#include "grecosim/h5.h"
#include "grecosim/journal.h"
#include "grecosim/po_cl.h"
#include "grecosim/io.h"
#include "grecosim/sbr.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"

static cli_opt rcs_opts[] = {
    {"target", "SPEC", "built-in target, e.g. sphere:r=1 (see 'grecosim targets')", NULL, NULL},
    {"model", "FILE", "model file: .stl (ASCII or binary) or .obj (metres, or --unit), or .igs/.iges (IGES NURBS, its units)", NULL, NULL},
    CLI_UNIT_OPTS,
    {"freq", "F", "frequency sweep, Hz: START:STOP:STEP (inclusive) or one value, each a number in Hz or with a unit kHz, MHz, GHz (9.92GHz) (required)", NULL, NULL},
    {"theta", "A", "theta sweep of the radar direction, degrees (default 0)", NULL, NULL},
    {"phi", "A", "phi sweep of the radar direction, degrees (default 0)", NULL, NULL},
    {"pol", "P", "VV, HH, HV, VH, a comma list of them, or all, any case (default VV)", NULL, NULL},
    /* ---- bistatic ---- */
    {"bistatic", NULL, "bistatic RCS: the transmitter at --tx-theta/--tx-phi (= --theta/--phi), the receiver swept by --rx-theta/--rx-phi; physical optics with sub-pixel edges (the other terms are monostatic-only); CSV columns rx_theta_deg,rx_phi_deg after phi_deg (docs/conventions.md, Bistatic)", NULL, NULL},
    {"tx-theta", "A", "with --bistatic: the transmitter's theta sweep, degrees (the same as --theta)", NULL, NULL},
    {"tx-phi", "A", "with --bistatic: the transmitter's phi sweep, degrees (the same as --phi)", NULL, NULL},
    {"rx-theta", "A", "with --bistatic: the receiver's theta sweep, degrees, or its offset with --rx specular|forward (default 0)", NULL, NULL},
    {"rx-phi", "A", "with --bistatic: the receiver's phi sweep, degrees, or its offset with --rx specular|forward (default 0)", NULL, NULL},
    {"rx", "abs|specular|forward", "with --bistatic: --rx-theta/--rx-phi are the receiver's direction (abs, default), or offsets from the specular direction (theta, phi + 180) or the forward direction (180 - theta, phi + 180)", NULL, NULL},
    /* ---- end bistatic ---- */
    {"ppw", "P", "pixels per wavelength at the highest frequency (default 16)", NULL, NULL},
    {"res", "N", "pixels across the larger projected extent instead of --ppw", NULL, NULL},
    {"max-res", "N", "largest image width or height, pixels (default 4096, at most 8192)", NULL, NULL},
    CLI_TERM_OPTS,
    {"chord", "M", "chordal error of built-in targets and IGES models, m (default wavelength/300)", NULL, NULL},
    {"machine", "NAME|FILE", "accelerator description: a name (vgx: machines/vgx.ini in the data folders) or a file (default hw/machines/default.ini, built in)", NULL, NULL},
    {"renderer", "R", "fast (the functional path, default), sim (the cycle-level model) or osmesa (Mesa OpenGL)", NULL, NULL},
    {"compute", "c|opencl", "where the pixel sums run: c (default) or opencl (the first GPU, else the first device; GS_CL_PLATFORM, GS_CL_DEVICE pick one)", NULL, NULL},
    {"sweep-method", "fast|direct", "frequency sweeps: fast (phase recurrences over the uniform steps, within 1e-10 dB, default) or direct (every frequency summed anew)", NULL, NULL},
    {"threads", "N", "aspects rendered and summed in parallel, and with fewer aspects than N the spare threads in each aspect's pixel sum (default: the number of cores; the rows are the same for any N)", NULL, NULL},
    /* ---- multiple reflections ---- */
    {"bounces", "N", "reflections traced: 1 = physical optics only (default), 2..16 adds rays bounced from the lit pixels (SBR, PO at every bounce from the second)", NULL, NULL},
    {"tracer", "T", "ray tracer for --bounces >= 2: auto (Embree where the build has it, default), bvh (the own BVH) or embree", NULL, NULL},
    {"ray-density", "R", "with --bounces >= 2: rays per wavelength along each screen axis at the highest frequency (default 10; each pixel launches ceil(R D/lambda)^2 rays, at most 16 x 16)", NULL, NULL},
    /* ---- end multiple reflections ---- */
    {"out", "FILE.csv|FILE.h5", "write the table here (default standard output): CSV, or HDF5 (.h5, .hdf5; docs/formats.md); the finished aspects are kept in FILE.part as a monostatic sweep runs", NULL, NULL},
    {"resume", NULL, "with --out: continue from the aspects already in FILE.part (a killed run's), refused when the settings differ (the job hash in its first line)", NULL, NULL},
    {"plot", "FILE.svg", "plot dBsm against the longest sweep (angle or frequency), one line per value of the other swept variables; two angle sweeps at one frequency as an image; a single row as one point, said so", NULL, NULL},
    {"polar", NULL, "with --plot: a polar plot (the angle around, dBsm out from the centre)", NULL, NULL},
    {"title", "TEXT", "with --plot: the plot's title", NULL, NULL},
    {"xlim", "MIN:MAX", "with --plot: the x axis' limits (degrees or GHz)", NULL, NULL},
    {"ylim", "MIN:MAX", "with --plot: the dBsm axis' limits (polar: the centre and the rim; image: the colour bar's span)", NULL, NULL},
    {"exr", "FILE.exr", "one aspect only: its frame as float OpenEXR (N.x N.y N.z Z A) with re, im the per-pixel PO term (m^2) at the first frequency (the PEC term: materials are not applied)", NULL, NULL},
    {"json", "FILE.json", "also write the run as JSON: the settings, the warnings, the timing and the CSV's rows (the same numbers)", NULL, NULL},
    {"quiet", NULL, "no progress, and with --out no summary: print nothing but errors and warnings", NULL, NULL},
    /* ---- materials (issue 8 section 1) ---- */
    {"material", "NAME=KIND...", "material of the model's faces named NAME (OBJ usemtl; 'default': faces without one), repeatable; KIND: pec, impedance:eta=RE[+IMj] (Z_s/eta_0) or resistive:rs=R (R_s/eta_0); other faces PEC (docs/conventions.md, Materials)", NULL, NULL},
    {"materials", "FILE", "material file: one 'NAME = KIND' per line, # comments; --material entries override it", NULL, NULL},
    /* ---- end materials ---- */
    /* ---- GO check (src/greco/curvature.c) ---- */
    {"go-check", NULL, "also estimate GO, pi |R1 R2| at the specular points from the image's curvature, and print it beside PO (CSV columns go_m2,go_dbsm,go_kind)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_rcs = {"rcs",
                       "(--target SPEC | --model FILE) --freq F [--theta A] [--phi A] [--pol P] [--bistatic [--rx abs|specular|forward] --rx-theta A --rx-phi A] [options]",
                       "monostatic and bistatic RCS sweeps over aspect, frequency and polarisation (CSV, SVG)",
                       "Monostatic radar cross section by GRECO: one accelerator frame per aspect, physical\n"
                       "optics summed over its pixels for every frequency, plus edge diffraction by\n"
                       "equivalent edge currents on the model's edges (--edges).  CSV columns:\n"
                       "theta_deg,phi_deg,freq_hz,pol,rcs_m2,rcs_dbsm,re,im (re, im: the scattering\n"
                       "amplitude S_pq in metres, sigma = |S|^2; see docs/conventions.md).  With --go-check\n"
                       "also go_m2,go_dbsm,go_kind: the GO estimate pi |R1 R2| summed over the aspect's\n"
                       "specular points, and point, none (no specular point resolved), singly (one radius\n"
                       "beyond the image's resolution: a cylinder's line) or flat (a plate); go_m2 and\n"
                       "go_dbsm are empty unless point.  Numbers: frequencies as integers in Hz, rcs_m2, re,\n"
                       "im as %.10e, dBsm as %.4f; a zero cross-section's dBsm is an empty field (missing\n"
                       "to csv/pandas, MATLAB readtable and spreadsheets; docs/conventions.md).  --out FILE.h5\n"
                       "writes the table as HDF5 (S[aspect][freq][pol][re, im], docs/formats.md); with --out\n"
                       "the finished aspects are kept in FILE.part, which --resume continues from.  Under\n"
                       "mpirun (a WITH_MPI build) the aspects are split across the ranks, --threads within\n"
                       "each, rank 0 writing (docs/scaling.md).  --bistatic:\n"
                       "the receiver apart from the transmitter (one frame rendered from each), PO with\n"
                       "sub-pixel edges, the full S in the two antennas' own bases; CSV columns\n"
                       "rx_theta_deg,rx_phi_deg after phi_deg.",
                       rcs_opts,
                       cmd_rcs};

/* --pol: VV, HH, HV, VH or all (any case), comma separated; an empty element ("VV,", "VV,,HH")
 * is an error. */
static int parse_pols(const char *s, int sel[GS_NPOL])
{
    const char *tok, *next;
    int p;
    memset(sel, 0, GS_NPOL * sizeof *sel);
    if (!s)
        s = "VV";
    if (strlen(s) >= 64)
        return cli_usage_error("--pol: '%s' is too long", s);
    for (tok = s;; tok = next + 1) {
        size_t n;
        next = strchr(tok, ',');
        n = next ? (size_t)(next - tok) : strlen(tok);
        if (n == 0)
            return cli_usage_error("--pol: '%s' has an empty element", s);
        if (n == 3 && strncasecmp(tok, "all", 3) == 0) {
            for (p = 0; p < GS_NPOL; p++)
                sel[p] = 1;
        } else {
            for (p = 0; p < GS_NPOL; p++)
                if (n == 2 && strncasecmp(tok, gs_pol_name((gs_pol)p), 2) == 0)
                    break;
            if (p == GS_NPOL)
                return cli_usage_error("--pol: unknown polarisation '%.*s' (VV, HH, HV, VH or all, any case)", (int)n, tok);
            sel[p] = 1;
        }
        if (!next)
            break;
    }
    return 0;
}

static void fmt_db(char *buf, size_t n, double db)
{
    if (isinf(db))
        snprintf(buf, n, "-inf");
    else
        snprintf(buf, n, "%.4f", db);
}

/* The GO estimate of a row as dBsm text: "nan" where undefined. */
static void fmt_go(char *buf, size_t n, const gs_rcs_row *r)
{
    if (r->go_kind != GS_GO_POINT || !(r->go_m2 > 0))
        snprintf(buf, n, "nan");
    else
        snprintf(buf, n, "%.4f", gs_dbsm(r->go_m2));
}

/* CSV numbers, one format per column (docs/conventions.md, CSV): angles %.10g; frequencies as
 * integers in Hz where exact (else fixed-point to the mHz); cross-sections and amplitudes %.10e;
 * dBsm %.4f; a value that does not exist (the dBsm of a zero cross-section, the GO estimate where
 * there is none) an empty field, which csv/pandas, MATLAB readtable and spreadsheets all read as
 * missing (NaN, or an empty cell). */
static void csv_freq(char *buf, size_t n, double hz)
{
    if (hz == floor(hz) && fabs(hz) < 1e15)
        snprintf(buf, n, "%.0f", hz);
    else
        snprintf(buf, n, "%.3f", hz);
}

static void csv_db(char *buf, size_t n, double sigma_m2)
{
    if (sigma_m2 > 0)
        snprintf(buf, n, "%.4f", gs_dbsm(sigma_m2));
    else
        buf[0] = 0;
}

/* One CSV row's fields, as text: the one formatting of the CSV and of --json. */
typedef struct row_text {
    char th[32], ph[32], rt[32], rp[32], fq[48], sig[32], db[32], re[32], im[32], go_m2[32], go_db[32], w[128];
    const char *pol, *go_kind;
} row_text;

static void row_fields(const gs_rcs_row *r, int p, row_text *t)
{
    double complex s = r->S.s[p];
    double sig = creal(s) * creal(s) + cimag(s) * cimag(s);
    snprintf(t->th, sizeof t->th, "%.10g", r->theta_deg);
    snprintf(t->ph, sizeof t->ph, "%.10g", r->phi_deg);
    snprintf(t->rt, sizeof t->rt, "%.10g", r->rx_theta_deg); /* bistatic runs' columns */
    snprintf(t->rp, sizeof t->rp, "%.10g", r->rx_phi_deg);
    csv_freq(t->fq, sizeof t->fq, r->freq_hz);
    t->pol = gs_pol_name((gs_pol)p);
    snprintf(t->sig, sizeof t->sig, "%.10e", sig);
    csv_db(t->db, sizeof t->db, sig);
    snprintf(t->re, sizeof t->re, "%.10e", creal(s));
    snprintf(t->im, sizeof t->im, "%.10e", cimag(s));
    t->go_m2[0] = t->go_db[0] = 0;
    if (r->go_kind == GS_GO_POINT && r->go_m2 > 0) {
        snprintf(t->go_m2, sizeof t->go_m2, "%.10e", r->go_m2);
        csv_db(t->go_db, sizeof t->go_db, r->go_m2);
    }
    t->go_kind = gs_go_kind_name((gs_go_kind)r->go_kind);
    gs_warn_join(r->warnings, ";", t->w, sizeof t->w);
}

static void write_csv(FILE *f, const gs_rcs_row *rows, size_t nrows, const int sel[GS_NPOL], int go, int bi)
{
    size_t r;
    int p;
    fprintf(f, "theta_deg,phi_deg,%sfreq_hz,pol,rcs_m2,rcs_dbsm,re,im%s,warnings\n", bi ? "rx_theta_deg,rx_phi_deg," : "",
            go ? ",go_m2,go_dbsm,go_kind" : "");
    for (r = 0; r < nrows; r++)
        for (p = 0; p < GS_NPOL; p++) {
            row_text t;
            if (!sel[p])
                continue;
            row_fields(&rows[r], p, &t);
            fprintf(f, "%s,%s,", t.th, t.ph);
            if (bi)
                fprintf(f, "%s,%s,", t.rt, t.rp);
            fprintf(f, "%s,%s,%s,%s,%s,%s", t.fq, t.pol, t.sig, t.db, t.re, t.im);
            if (go)
                fprintf(f, ",%s,%s,%s", t.go_m2, t.go_db, t.go_kind);
            fprintf(f, ",%s\n", t.w);
        }
}

/* ---- plots ----
 * The rows' sweeps, slowest first: theta, phi, (bistatic) rx_theta, rx_phi, then frequency.  x is
 * the longest (ties: rx_phi, rx_theta, phi, theta, frequency), one line per value of the other
 * swept variables and polarisation; two angle sweeps and one frequency are an image (the first
 * selected polarisation); a single row is one point, and the plot says so. */
typedef struct plot_look {
    int polar;
    const char *title;
    double xlim[2], ylim[2];   /* NAN: automatic */
} plot_look;

#define PLOT_DIMS 5
#define PLOT_MAX_LINES 64
static const char *const dim_name[PLOT_DIMS] = {"theta", "phi", "rx_theta", "rx_phi", "f"};
static const char *const dim_label[PLOT_DIMS] = {"theta (deg)", "phi (deg)", "rx theta (deg)", "rx phi (deg)",
                                                 "frequency (GHz)"};

static double dim_value(const gs_rcs_row *r, int d)
{
    switch (d) {
    case 0: return r->theta_deg;
    case 1: return r->phi_deg;
    case 2: return r->rx_theta_deg;
    case 3: return r->rx_phi_deg;
    default: return r->freq_hz / 1e9;
    }
}

static double row_db(const gs_rcs_row *r, int p)
{
    double complex s = r->S.s[p];
    return gs_dbsm(creal(s) * creal(s) + cimag(s) * cimag(s));
}

static gs_status write_plot(const char *path, const gs_rcs_job *job, const gs_rcs_row *rows, size_t nrows,
                            const int sel[GS_NPOL], const plot_look *look, gs_err *err)
{
    size_t n[PLOT_DIMS], stride[PLOT_DIMS], nx, nlines, l, i, k;
    static const int pref[PLOT_DIMS] = {3, 2, 1, 0, 4};
    int xvar, d, p, npol = 0, swept = 0, first_pol = -1;
    double *xs = NULL, *ys = NULL;
    char(*labels)[128] = NULL;
    gs_plot_series *ser = NULL;
    gs_plot_opts o;
    gs_status st;
    char note[160], title[160];

    n[0] = job->theta_deg.n;
    n[1] = job->phi_deg.n;
    n[2] = job->bistatic ? job->rx_theta_deg.n : 1;
    n[3] = job->bistatic ? job->rx_phi_deg.n : 1;
    n[4] = job->freq_hz.n;
    stride[4] = 1;
    for (d = PLOT_DIMS - 2; d >= 0; d--)
        stride[d] = stride[d + 1] * n[d + 1];
    for (d = 0; d < PLOT_DIMS; d++)
        swept += n[d] > 1;
    for (p = 0; p < GS_NPOL; p++)
        if (sel[p]) {
            npol++;
            if (first_pol < 0)
                first_pol = p;
        }
    snprintf(title, sizeof title, "%s", look->title ? look->title
                                        : job->bistatic ? "Bistatic RCS (grecosim)" : "Monostatic RCS (grecosim)");
    /* two angle sweeps, one frequency: an image */
    if (swept == 2 && n[4] == 1 && !look->polar) {
        int dy = -1, dx = -1;
        gs_plot_image im;
        double *v = malloc(nrows * sizeof *v), vmax = -INFINITY;
        for (d = 0; d < 4; d++)
            if (n[d] > 1) {
                if (dy < 0)
                    dy = d;
                else
                    dx = d;
            }
        if (!v)
            return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        for (i = 0; i < n[dy]; i++)
            for (k = 0; k < n[dx]; k++) {
                double db = row_db(&rows[i * stride[dy] + k * stride[dx]], first_pol);
                v[i * n[dx] + k] = db;
                if (db > vmax)
                    vmax = db;
            }
        im.nx = (int)n[dx];
        im.ny = (int)n[dy];
        im.x0 = dim_value(&rows[0], dx);
        im.dx = dim_value(&rows[stride[dx]], dx) - im.x0;
        im.y0 = dim_value(&rows[0], dy);
        im.dy = dim_value(&rows[stride[dy]], dy) - im.y0;
        im.v = v;
        im.vmax = isfinite(look->ylim[1]) ? look->ylim[1] : isfinite(vmax) ? ceil(vmax) : 0;
        im.vrange = isfinite(look->ylim[0]) && look->ylim[0] < im.vmax ? im.vmax - look->ylim[0] : 40;
        im.vlabel = "dBsm";
        {
            size_t len = strlen(title);
            snprintf(title + len, sizeof title - len, ", %s at %g GHz", gs_pol_name((gs_pol)first_pol),
                     rows[0].freq_hz / 1e9);
        }
        st = gs_plot_svg_image(path, title, dim_label[dx], dim_label[dy], &im, err);
        free(v);
        return st;
    }
    xvar = pref[0];
    for (d = 1; d < PLOT_DIMS; d++)
        if (n[pref[d]] > n[xvar])
            xvar = pref[d];
    if (swept == 0)
        xvar = 4;
    if (look->polar && xvar == 4 && n[4] > 1)
        return gs_err_set(err, GS_ERR_ARG, "--polar: the plot's x is the frequency; polar plots are of angle sweeps");
    nx = n[xvar];
    nlines = (nrows / nx) * (size_t)npol;
    if (nlines > PLOT_MAX_LINES)
        return gs_err_set(err, GS_ERR_ARG, "--plot: %zu lines (at most %d): sweep fewer values beside %s or plot fewer "
                                           "polarisations",
                          nlines, PLOT_MAX_LINES, dim_name[xvar]);
    xs = malloc(nrows * (size_t)npol * sizeof *xs);
    ys = malloc(nrows * (size_t)npol * sizeof *ys);
    labels = malloc(nlines * sizeof *labels);
    ser = malloc(nlines * sizeof *ser);
    if (!xs || !ys || !labels || !ser) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    l = 0;
    for (i = 0; i < nrows; i++) {
        const gs_rcs_row *r0 = &rows[i];
        /* a line starts at every row whose x index is 0 */
        if ((i / stride[xvar]) % nx != 0)
            continue;
        for (p = 0; p < GS_NPOL; p++) {
            double *x = xs + l * nx, *y = ys + l * nx;
            size_t len = 0;
            if (!sel[p])
                continue;
            for (k = 0; k < nx; k++) {
                x[k] = dim_value(&r0[k * stride[xvar]], xvar);
                y[k] = row_db(&r0[k * stride[xvar]], p);
            }
            len += (size_t)snprintf(labels[l], sizeof labels[l], "%s", gs_pol_name((gs_pol)p));
            for (d = 0; d < PLOT_DIMS && len < sizeof labels[l]; d++)
                if (d != xvar && n[d] > 1)
                    len += (size_t)snprintf(labels[l] + len, sizeof labels[l] - len, " %s %g", dim_name[d],
                                            dim_value(r0, d));
            ser[l].label = labels[l];
            ser[l].n = nx;
            ser[l].x = x;
            ser[l].y = y;
            l++;
        }
    }
    gs_plot_opts_init(&o);
    o.title = title;
    o.xlabel = dim_label[xvar];
    o.ylabel = "RCS (dBsm)";
    o.polar = look->polar;
    o.xmin = look->xlim[0];
    o.xmax = look->xlim[1];
    o.ymin = look->ylim[0];
    o.ymax = look->ylim[1];
    if (nrows == 1) {
        /* one row: the plot says so (a point, and its value in the note) */
        char db[32];
        fmt_db(db, sizeof db, row_db(&rows[0], first_pol));
        snprintf(note, sizeof note, "a single point: theta %g, phi %g, %g GHz: %s %s dBsm (sweep an angle or the "
                                    "frequency for a curve)",
                 rows[0].theta_deg, rows[0].phi_deg, rows[0].freq_hz / 1e9, gs_pol_name((gs_pol)first_pol), db);
        o.note = note;
    } else {
        /* the fixed values of the unswept variables */
        size_t len = (size_t)snprintf(note, sizeof note, "at");
        for (d = 0; d < PLOT_DIMS && len < sizeof note; d++)
            if (n[d] == 1 && (d < 2 || d == 4 || job->bistatic))
                len += (size_t)snprintf(note + len, sizeof note - len, " %s %g%s", dim_name[d], dim_value(&rows[0], d),
                                        d == 4 ? " GHz" : "");
        o.note = len > 3 ? note : NULL;
    }
    st = gs_plot_svg_opts(path, &o, ser, l, err);
done:
    free(xs);
    free(ys);
    free(labels);
    free(ser);
    return st;
}

/* --polar, --title, --xlim A:B, --ylim A:B (dB) */
static int plot_flags(const cli_cmd *cmd, plot_look *look)
{
    static const char *const lim[2] = {"xlim", "ylim"};
    int k;
    look->polar = cli_get(cmd, "polar") != NULL;
    look->title = cli_get(cmd, "title");
    look->xlim[0] = look->xlim[1] = look->ylim[0] = look->ylim[1] = NAN;
    for (k = 0; k < 2; k++) {
        const char *v = cli_get(cmd, lim[k]);
        char buf[128], *c;
        double *out = k ? look->ylim : look->xlim;
        if (!v)
            continue;
        if (strlen(v) >= sizeof buf || !(c = strchr(strcpy(buf, v), ':')))
            return cli_usage_error("--%s: '%s' must be MIN:MAX", lim[k], v);
        *c = 0;
        if (gs_parse_double(buf, &out[0]) || gs_parse_double(c + 1, &out[1]) || !(out[1] > out[0]))
            return cli_usage_error("--%s: '%s' must be MIN:MAX with MIN < MAX", lim[k], v);
    }
    if ((look->polar || look->title || cli_get(cmd, "xlim") || cli_get(cmd, "ylim")) && !cli_get(cmd, "plot"))
        return cli_usage_error("--polar, --title, --xlim and --ylim shape the --plot: give --plot FILE.svg");
    return 0;
}
/* ---- end plots ---- */

/* The EXR of the job's single aspect: the frame and chain of gs_rcs_run again, through the
 * one-aspect evaluator (the same view, frames and re-render), with each covered pixel's PO term at
 * the first frequency (the pixel sum: the silhouette and sub-pixel edge terms are not per pixel). */
static gs_status write_exr(const char *path, const gs_rcs_job *job, gs_err *err)
{
    gs_eval *e = NULL;
    gs_rcs_row *rows = malloc(job->freq_hz.n * sizeof *rows);
    double complex *po = NULL;
    const gs_frame *fb;
    gs_status st;

    if (!rows)
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
    if ((st = gs_eval_open(&e, job, err)) ||
        (st = gs_eval_aspect(e, gs_sweep_value(&job->theta_deg, 0), gs_sweep_value(&job->phi_deg, 0), NULL, rows, NULL,
                             err)))
        goto done;
    fb = gs_eval_frame(e);
    po = calloc((size_t)fb->width * (size_t)fb->height, sizeof *po);
    if (!po) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    gs_aspect_pixel_terms(gs_eval_chain(e), gs_sweep_value(&job->freq_hz, 0), po);
    st = gs_exr_write_frame(path, fb, gs_eval_view(e), po, err);
done:
    free(po);
    free(rows);
    gs_eval_close(e);
    return st;
}

/* ---- the signature database: HDF5 output, the journal (--resume) ---- */
static gs_status journal_emit(size_t aspect, const gs_rcs_row *rows, size_t n, void *ud, gs_err *err)
{
    return gs_journal_append(ud, aspect, rows, n, err);
}

/* The flags that do not change the rows: left out of the job's settings (and its hash). */
static const char *const rcs_not_settings[] = {"out", "plot", "exr", "json", "quiet", "resume", "threads", "pol", NULL};
static const char *const rcs_files[] = {"model", "materials", "machine", NULL};

static gs_status write_h5(const char *path, const gs_rcs_job *job, const gs_rcs_row *rows, size_t nrows,
                          const int sel[GS_NPOL], const char *settings, const char *target, gs_err *err)
{
    size_t nf = job->freq_hz.n, na = nrows / nf, a, k;
    double *th = malloc(na * sizeof *th), *ph = malloc(na * sizeof *ph), *fr = malloc(nf * sizeof *fr);
    double *rt = job->bistatic ? malloc(na * sizeof *rt) : NULL, *rp = job->bistatic ? malloc(na * sizeof *rp) : NULL;
    char *cmdline = cli_command_line(), bits[256] = "", kinds[128] = "", hash[32];
    gs_h5_attr at[8];
    gs_h5_rcs d;
    gs_status st;
    int p, i;
    memset(&d, 0, sizeof d);
    if (!th || !ph || !fr || !cmdline || (job->bistatic && (!rt || !rp))) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    for (a = 0; a < na; a++) {
        th[a] = rows[a * nf].theta_deg;
        ph[a] = rows[a * nf].phi_deg;
        if (job->bistatic) { /* the receiver's directions: /rx_theta_deg, /rx_phi_deg */
            rt[a] = rows[a * nf].rx_theta_deg;
            rp[a] = rows[a * nf].rx_phi_deg;
        }
    }
    for (k = 0; k < nf; k++)
        fr[k] = rows[k].freq_hz;
    for (p = 0; p < GS_NPOL; p++)
        if (sel[p]) {
            d.pol[d.npol] = p;
            d.pol_name[d.npol++] = gs_pol_name((gs_pol)p);
        }
    for (i = 0; i < GS_WARN_COUNT; i++) {
        size_t l = strlen(bits);
        snprintf(bits + l, sizeof bits - l, "%s%u=%s", i ? "," : "", 1u << i, gs_warn_name(i));
    }
    for (i = 0; i <= GS_GO_FLAT; i++) {
        size_t l = strlen(kinds);
        snprintf(kinds + l, sizeof kinds - l, "%s%d=%s", i ? "," : "", i, gs_go_kind_name((gs_go_kind)i));
    }
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)gs_fnv64(GS_FNV64_INIT, settings, strlen(settings)));
    at[0].name = "grecosim_version";
    at[0].value = cli_version();
    at[1].name = "command_line";
    at[1].value = cmdline;
    at[2].name = "settings";
    at[2].value = settings;
    at[3].name = "job_hash";
    at[3].value = hash;
    at[4].name = "units";
    at[4].value = "theta_deg, phi_deg: degrees; freq_hz: Hz; S: metres (sigma = |S|^2 in m^2)";
    at[5].name = "conventions";
    at[5].value = "monostatic; (theta, phi) the direction from the target to the radar; V = theta-hat, "
                  "H = phi-hat; S_pq p receive, q transmit; time e^{+j w t}; docs/conventions.md";
    at[6].name = "row_order";
    at[6].value = "aspects theta-major, then phi; grid_ntheta x grid_nphi";
    at[7].name = "target";
    at[7].value = target;
    d.naspect = na;
    d.nfreq = nf;
    d.theta_deg = th;
    d.phi_deg = ph;
    d.rx_theta_deg = rt;
    d.rx_phi_deg = rp;
    d.ntheta = job->theta_deg.n;
    d.nphi = job->phi_deg.n;
    d.freq_hz = fr;
    d.rows = rows;
    d.warning_bits = bits;
    d.go = job->terms.go_check.on;
    d.go_kinds = kinds;
    d.attrs = at;
    d.nattrs = 8;
    st = gs_h5_write_rcs(path, &d, err);
done:
    free(rt);
    free(rp);
    free(th);
    free(ph);
    free(fr);
    free(cmdline);
    return st;
}
/* The target attribute: the spec, or the model file with the hash of its contents. */
static const char *target_attr(const cli_cmd *cmd, char *buf, size_t n)
{
    const char *spec = cli_get(cmd, "target"), *model = cli_get(cmd, "model");
    char *data = NULL;
    size_t size = 0;
    gs_err e = {{0}};
    if (spec)
        snprintf(buf, n, "%s", spec);
    else {
        unsigned long long h = 0;
        if (gs_read_file(model, &data, &size, &e) == GS_OK)
            h = (unsigned long long)gs_fnv64(GS_FNV64_INIT, data, size);
        free(data);
        snprintf(buf, n, "model %s (fnv64 %016llx, %zu bytes)", model, h, size);
    }
    return buf;
}
/* ---- end signature database ---- */

static void print_summary(const gs_rcs_row *rows, size_t nrows, const int sel[GS_NPOL], int go, int bi)
{
    size_t step = nrows > 12 ? (nrows + 11) / 12 : 1, r;
    int p;
    printf("%9s %9s ", "theta", "phi");
    if (bi)
        printf("%9s %9s ", "rx_theta", "rx_phi");
    printf("%12s", "freq_GHz");
    for (p = 0; p < GS_NPOL; p++)
        if (sel[p])
            printf(" %9s", gs_pol_name((gs_pol)p));
    if (go)
        printf(" %9s %6s", "GO", "kind");
    printf("   (dBsm)\n");
    for (r = 0; r < nrows; r += step) {
        printf("%9.3f %9.3f ", rows[r].theta_deg, rows[r].phi_deg);
        if (bi)
            printf("%9.3f %9.3f ", rows[r].rx_theta_deg, rows[r].rx_phi_deg);
        printf("%12.6g", rows[r].freq_hz / 1e9);
        for (p = 0; p < GS_NPOL; p++)
            if (sel[p]) {
                double complex s = rows[r].S.s[p];
                char db[32];
                fmt_db(db, sizeof db, gs_dbsm(creal(s) * creal(s) + cimag(s) * cimag(s)));
                printf(" %9s", db);
            }
        if (go) {
            char gdb[32];
            fmt_go(gdb, sizeof gdb, &rows[r]);
            printf(" %9s %6s", gdb, gs_go_kind_name((gs_go_kind)rows[r].go_kind));
        }
        printf("\n");
    }
    if (step > 1)
        printf("(every %zu-th of %zu rows)\n", step, nrows);
}

/* ---- materials ----
 * --materials FILE, then every --material (which override the file's entries), resolved against
 * the model's material names: a --material NAME the model lacks is an error (a typo would
 * silently leave those faces PEC); a file's entry the model lacks is a warning (one file may
 * describe the materials of several models); a named material of the model with no entry is PEC,
 * with a warning when any material was given. *mats stays NULL when no material is given. */
static int load_materials(const cli_cmd *cmd, const gs_mesh *mesh, gs_material **mats)
{
    gs_mat_specs specs;
    gs_err err = {{0}};
    gs_status st;
    const char *vals[256], *file = cli_get(cmd, "materials");
    int n = cli_get_all(cmd, "material", vals, 256), i;
    size_t k;
    *mats = NULL;
    if (n == 0 && !file)
        return 0;
    if (n > 256)
        return cli_usage_error("--material: given %d times (at most 256)", n);
    gs_mat_specs_init(&specs);
    for (i = 0; i < n; i++)
        if ((st = gs_mat_specs_add(&specs, vals[i], &err)))
            goto fail;
    if (file && (st = gs_mat_specs_load(&specs, file, &err)))
        goto fail;
    if ((st = gs_mat_specs_resolve(&specs, mesh, mats, &err)))
        goto fail;
    for (k = 0; k < specs.n; k++)
        if (!specs.v[k].used)
            cli_warn("%s: material '%s' is not in the model (ignored)", specs.v[k].origin, specs.v[k].name);
    for (k = 1; k < mesh->nmats; k++)
        if (gs_mat_specs_find(&specs, mesh->mat_names[k]) < 0)
            cli_warn("material '%s' of the model has no --material or --materials entry: PEC", mesh->mat_names[k]);
    gs_mat_specs_release(&specs);
    return 0;
fail:
    gs_mat_specs_release(&specs);
    return cli_fail(st, &err);
}
/* ---- end materials ---- */

/* ---- bistatic ----
 * --tx-theta/--tx-phi are --theta/--phi (one or the other); the rx sweeps and --rx need
 * --bistatic. */
static int bistatic_flags(cli_cmd *cmd, gs_rcs_job *job)
{
    static const char *const alias[2][2] = {{"tx-theta", "theta"}, {"tx-phi", "phi"}};
    static const char *const rx_only[] = {"rx-theta", "rx-phi", "rx", "tx-theta", "tx-phi"};
    gs_err err = {{0}};
    gs_status st;
    const char *ref = cli_get(cmd, "rx");
    size_t i;
    int k;
    job->bistatic = cli_get(cmd, "bistatic") != NULL;
    for (i = 0; i < sizeof rx_only / sizeof *rx_only; i++)
        if (!job->bistatic && cli_get(cmd, rx_only[i]))
            return cli_usage_error("--%s: needs --bistatic", rx_only[i]);
    if (!job->bistatic)
        return 0;
    for (k = 0; k < 2; k++) {
        cli_opt *o;
        if (!cli_get(cmd, alias[k][0]))
            continue;
        if (cli_get(cmd, alias[k][1]))
            return cli_usage_error("--%s and --%s are the same sweep: give one", alias[k][0], alias[k][1]);
        for (o = cmd->opts; o->name; o++)
            if (strcmp(o->name, alias[k][1]) == 0)
                o->value = cli_get(cmd, alias[k][0]);
    }
    if (!ref || strcmp(ref, "abs") == 0)
        job->rx_ref = GS_RX_ABSOLUTE;
    else if (strcmp(ref, "specular") == 0)
        job->rx_ref = GS_RX_SPECULAR;
    else if (strcmp(ref, "forward") == 0)
        job->rx_ref = GS_RX_FORWARD;
    else
        return cli_usage_error("--rx: '%s' must be abs, specular or forward", ref);
    if ((st = gs_sweep_parse(cli_get(cmd, "rx-theta") ? cli_get(cmd, "rx-theta") : "0", "--rx-theta",
                             &job->rx_theta_deg, &err)) ||
        (st = gs_sweep_parse(cli_get(cmd, "rx-phi") ? cli_get(cmd, "rx-phi") : "0", "--rx-phi", &job->rx_phi_deg, &err)))
        return cli_fail(st, &err);
    return 0;
}

/* The terms of a bistatic run: physical optics and the sub-pixel edges.  A monostatic-only term asked for by name is
 * an error; the ones on by default are turned off, said once. */
static int bistatic_terms(cli_cmd *cmd, gs_rcs_job *job)
{
    static const char *const mono[] = {"facets", "silhouette", "edges", "bounces", "go-check", "material", "materials",
                                       "exr"};
    size_t i;
    if (!job->bistatic)
        return 0;
    for (i = 0; i < sizeof mono / sizeof *mono; i++) {
        const char *v = cli_get(cmd, mono[i]);
        if (!v)
            continue;
        if (strcmp(mono[i], "silhouette") == 0 && strcmp(v, "off") == 0)
            continue;
        if (strcmp(mono[i], "facets") == 0 && strcmp(v, "pixels") == 0)
            continue;
        if (strcmp(mono[i], "edges") == 0 && strcmp(v, "none") == 0)
            continue;
        if (strcmp(mono[i], "bounces") == 0 && strcmp(v, "1") == 0)
            continue;
        return cli_usage_error("--%s: monostatic only; --bistatic sums physical optics and sub-pixel edges alone "
                               "(docs/conventions.md, Bistatic)",
                               mono[i]);
    }
    if (cli_get(cmd, "compute") && strcmp(cli_get(cmd, "compute"), "c") != 0)
        return cli_usage_error("--compute: --bistatic sums in C only");
    if (!cli_get(cmd, "quiet"))
        cli_warn("bistatic: physical optics with sub-pixel edges only (the facet, silhouette and edge-current terms "
                 "are monostatic-only and off)");
    gs_aspect_opts_bistatic(&job->terms);
    return 0;
}
/* ---- end bistatic ---- */
/* The run's warnings, for stderr and for --json. */
typedef struct warn_list {
    char text[16][256];
    int n;
} warn_list;

static void say_warning(const char *text, void *ud)
{
    warn_list *w = ud;
    cli_warn("%s", text);
    if (w && w->n < 16)
        snprintf(w->text[w->n++], sizeof w->text[0], "%s", text);
}

/* s as a JSON string. */
static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; s && *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

static void json_sweep(FILE *f, const char *key, const gs_sweep *sw)
{
    fprintf(f, "    \"%s\": {\"start\": %.17g, \"stop\": %.17g, \"step\": %.17g, \"n\": %zu},\n", key, sw->start,
            sw->stop, sw->step, sw->n);
}

/* --json: settings, warnings, timing, then every CSV row with the CSV's numbers (the same
 * formats; an empty CSV field is null). */
static void write_json(FILE *f, const cli_cmd *cmd, const gs_rcs_job *job, const gs_machine *mach, const gs_mesh *mesh,
                       const gs_rcs_row *rows, size_t nrows, const int sel[GS_NPOL], const gs_rcs_times *tm,
                       const warn_list *wl, double wall_s)
{
    static const char *flags[] = {"target", "model", "unit", "scale", "quad", "silhouette", "subpixel-edges", "edges",
                                  "chord", "renderer", "compute", "sweep-method", "tracer", "materials"};
    size_t r, k;
    int p, first = 1, go = job->terms.go_check.on;
    fprintf(f, "{\n  \"command\": \"rcs\",\n  \"settings\": {\n");
    for (k = 0; k < sizeof flags / sizeof *flags; k++)
        if (cli_get(cmd, flags[k])) {
            fprintf(f, "    ");
            json_str(f, flags[k]);
            fprintf(f, ": ");
            json_str(f, cli_get(cmd, flags[k]));
            fprintf(f, ",\n");
        }
    json_sweep(f, "freq_hz", &job->freq_hz);
    json_sweep(f, "theta_deg", &job->theta_deg);
    json_sweep(f, "phi_deg", &job->phi_deg);
    fprintf(f, "    \"pol\": [");
    for (p = 0; p < GS_NPOL; p++)
        if (sel[p]) {
            fprintf(f, "%s\"%s\"", first ? "" : ", ", gs_pol_name((gs_pol)p));
            first = 0;
        }
    fprintf(f, "],\n    \"ppw\": %.17g,\n    \"res\": %d,\n    \"max_res\": %d,\n    \"machine\": ", job->req.ppw,
            job->req.res, job->req.max_res);
    json_str(f, mach->name);
    fprintf(f, ",\n    \"threads\": %d,\n    \"bounces\": %d,\n    \"go_check\": %s,\n    \"triangles\": %zu\n  },\n",
            job->threads, job->terms.sbr.bounces, go ? "true" : "false", mesh->nfaces);
    fprintf(f, "  \"warnings\": [");
    for (k = 0; k < (size_t)wl->n; k++) {
        fprintf(f, "%s", k ? ", " : "");
        json_str(f, wl->text[k]);
    }
    fprintf(f, "],\n  \"timing\": {\"wall_s\": %.6g, \"render_s\": %.6g, \"decode_s\": %.6g, \"sum_s\": %.6g, "
               "\"trace_s\": %.6g, \"sim_cycles\": %llu, \"sim_frame_s\": %.6g, \"max_width\": %d, \"max_height\": %d, "
               "\"min_ppw\": %.6g, \"capped\": %s, \"rerendered\": %zu},\n  \"rows\": [\n",
            wall_s, tm->render_s, tm->decode_s, tm->sum_s, tm->trace_s, (unsigned long long)tm->sim_cycles, tm->sim_frame_s,
            tm->max_width, tm->max_height, tm->min_ppw, tm->capped ? "true" : "false", tm->rerendered);
    first = 1;
    for (r = 0; r < nrows; r++)
        for (p = 0; p < GS_NPOL; p++) {
            row_text t;
            if (!sel[p])
                continue;
            row_fields(&rows[r], p, &t);
            /* the CSV's text; an empty field is null */
            fprintf(f, "%s    {\"theta_deg\": %s, \"phi_deg\": %s, \"freq_hz\": %s, \"pol\": \"%s\", \"rcs_m2\": %s, "
                       "\"rcs_dbsm\": %s, \"re\": %s, \"im\": %s",
                    first ? "" : ",\n", t.th, t.ph, t.fq, t.pol, t.sig, t.db[0] ? t.db : "null", t.re, t.im);
            first = 0;
            if (job->bistatic)
                fprintf(f, ", \"rx_theta_deg\": %s, \"rx_phi_deg\": %s", t.rt, t.rp);
            if (go)
                fprintf(f, ", \"go_m2\": %s, \"go_dbsm\": %s, \"go_kind\": \"%s\"", t.go_m2[0] ? t.go_m2 : "null",
                        t.go_db[0] ? t.go_db : "null", t.go_kind);
            fprintf(f, ", \"warnings\": ");
            json_str(f, t.w);
            fprintf(f, "}");
        }
    fprintf(f, "\n  ]\n}\n");
}

int cmd_rcs(cli_cmd *cmd)
{
    gs_rcs_job job;
    gs_mesh mesh;
    gs_machine mach;
    gs_err err = {{0}};
    gs_status st;
    gs_rcs_row *rows = NULL;
    size_t nrows = 0;
    gs_rcs_times tm;
    int sel[GS_NPOL], rc;
    long res, maxres;
    double ppw;
    const char *out = cli_get(cmd, "out"), *plot = cli_get(cmd, "plot");
    const char *exr = cli_get(cmd, "exr"), *json = cli_get(cmd, "json");
    warn_list wl;
    double t0, wall_s;
    gs_outfile jf;
    int wrote_exr = 0, wrote_json = 0;
    cli_progress prog;
    gs_outfile of;
    gs_material *mats = NULL;
    gs_journal jn = {-1, "", 0, 0, 0, 0, 0}; /* --out: the finished aspects (rank 0) */
    char *settings = NULL, target_buf[4200];
    plot_look look;

    wl.n = 0;
    gs_mesh_init(&mesh);
    gs_rcs_job_init(&job, &mesh, &mach); /* the library's defaults are the command's */
    if (!cli_get(cmd, "freq"))
        return cli_usage_error("rcs: --freq is required (Hz)");
    if ((rc = bistatic_flags(cmd, &job)))
        return rc;
    if ((st = gs_sweep_parse_freq(cli_get(cmd, "freq"), "--freq", &job.freq_hz, &err)) ||
        (st = gs_sweep_parse(cli_get(cmd, "theta") ? cli_get(cmd, "theta") : "0", "--theta", &job.theta_deg, &err)) ||
        (st = gs_sweep_parse(cli_get(cmd, "phi") ? cli_get(cmd, "phi") : "0", "--phi", &job.phi_deg, &err)))
        return cli_fail(st, &err);
    {
        size_t f;
        for (f = 0; f < job.freq_hz.n; f++)
            if (!(gs_sweep_value(&job.freq_hz, f) > 0))
                return cli_usage_error("--freq: %g Hz is not a positive frequency", gs_sweep_value(&job.freq_hz, f));
    }
    if ((rc = parse_pols(cli_get(cmd, "pol"), sel)) || (rc = cli_double(cmd, "ppw", 16, 1, &ppw)) ||
        (rc = cli_long(cmd, "res", 0, 1, 65536, &res)) ||
        (rc = cli_long(cmd, "max-res", 4096, 8, GS_HW_MAX_VIEWPORT, &maxres)) || (rc = cli_renderer(cmd, &job.render)))
        return rc;
    if (cli_get(cmd, "ppw") && cli_get(cmd, "res"))
        return cli_usage_error("rcs: give --ppw or --res, not both");
    if ((rc = cli_terms(cmd, &job.terms)) || (rc = bistatic_terms(cmd, &job)) || (rc = plot_flags(cmd, &look)))
        return rc;
    if (out && !gs_path_has_ext(out, ".csv") && !gs_path_has_ext(out, ".h5") && !gs_path_has_ext(out, ".hdf5"))
        return cli_usage_error("--out: '%s' must end in .csv, .h5 or .hdf5", out);
    if (out && !gs_path_has_ext(out, ".csv") && !gs_h5_available())
        return cli_usage_error("--out: '%s': this build has no HDF5 (install libhdf5-dev and rebuild)", out);
    if (cli_get(cmd, "resume") && !out)
        return cli_usage_error("--resume: needs --out FILE (the rows so far are in FILE.part)");
    if (cli_get(cmd, "resume") && job.bistatic)
        return cli_usage_error("--resume: not with --bistatic (the journal's records hold monostatic aspects)");
    if (plot && !gs_path_has_ext(plot, ".svg"))
        return cli_usage_error("--plot: '%s' must end in .svg", plot);
    if (json && !gs_path_has_ext(json, ".json"))
        return cli_usage_error("--json: '%s' must end in .json", json);
    if (exr && !gs_path_has_ext(exr, ".exr"))
        return cli_usage_error("--exr: '%s' must end in .exr", exr);
    if (exr && !gs_exr_available())
        return cli_usage_error("--exr: this build has no OpenEXR (install libopenexr-dev)");
    if (exr && job.theta_deg.n * job.phi_deg.n != 1)
        return cli_usage_error("--exr: writes the frame of one aspect, but the sweep has %zu (%zu theta x %zu phi)",
                               job.theta_deg.n * job.phi_deg.n, job.theta_deg.n, job.phi_deg.n);
    if ((st = cli_load_machine(cmd, &mach, &err)))
        return cli_fail(st, &err);
    if ((st = cli_load_target(cmd, gs_sweep_max(&job.freq_hz), &mesh, &err)))
        return cli_fail(st, &err);

    {
        long nthr;
        if ((rc = cli_long(cmd, "threads", gs_default_threads(), 1, GS_MAX_THREADS, &nthr))) {
            gs_mesh_release(&mesh);
            return rc;
        }
        job.threads = (int)nthr;
        /* an OSMesa context is current per thread and the renderer is not made for sharing */
        if (cli_get(cmd, "renderer") && strcmp(cli_get(cmd, "renderer"), "osmesa") == 0 && !cli_get(cmd, "threads"))
            job.threads = 1;
    }
    {
        const char *cs = cli_get(cmd, "compute");
        if (!cs || strcmp(cs, "c") == 0)
            job.terms.po.compute = GS_COMPUTE_C;
        else if (strcmp(cs, "opencl") == 0)
            job.terms.po.compute = GS_COMPUTE_OPENCL;
        else {
            gs_mesh_release(&mesh);
            return cli_usage_error("--compute: '%s' must be c or opencl", cs);
        }
    }
    {
        const char *sm = cli_get(cmd, "sweep-method");
        if (!sm || strcmp(sm, "fast") == 0)
            job.terms.po.sweep_direct = 0;
        else if (strcmp(sm, "direct") == 0)
            job.terms.po.sweep_direct = 1;
        else {
            gs_mesh_release(&mesh);
            return cli_usage_error("--sweep-method: '%s' must be fast or direct", sm);
        }
    }
    /* ---- multiple reflections ---- */
    {
        long nb;
        double rd;
        const char *ts = cli_get(cmd, "tracer");
        if ((rc = cli_long(cmd, "bounces", 1, 1, GS_SBR_MAX_BOUNCES, &nb)) ||
            (rc = cli_double(cmd, "ray-density", GS_SBR_RAYS_PER_WAVELENGTH, 1, &rd))) {
            gs_mesh_release(&mesh);
            return rc;
        }
        if (rd > 1000) {
            gs_mesh_release(&mesh);
            return cli_usage_error("--ray-density: %g is more than 1000 rays per wavelength", rd);
        }
        job.terms.sbr.bounces = (int)nb;
        job.terms.sbr.rays_per_wavelength = rd;
        if (!ts || strcmp(ts, "auto") == 0) {
            job.terms.sbr.tracer = GS_TRACER_AUTO;
        } else if (strcmp(ts, "bvh") == 0) {
            job.terms.sbr.tracer = GS_TRACER_BVH;
        } else if (strcmp(ts, "embree") == 0) {
            job.terms.sbr.tracer = GS_TRACER_EMBREE;
            if (!gs_tracer_have_embree()) {
                gs_mesh_release(&mesh);
                return cli_usage_error("--tracer: this build has no Embree (install libembree-dev and rebuild)");
            }
        } else {
            gs_mesh_release(&mesh);
            return cli_usage_error("--tracer: '%s' must be auto, bvh or embree", ts);
        }
    }
    /* ---- end multiple reflections ---- */
    /* ---- materials ---- */
    if ((rc = load_materials(cmd, &mesh, &mats))) {
        gs_mesh_release(&mesh);
        return rc;
    }
    job.terms.materials.mats = mats;
    /* ---- end materials ---- */
    job.terms.go_check.on = cli_get(cmd, "go-check") != NULL; /* GO check */
    job.req.ppw = ppw;
    job.req.res = (int)res;
    job.req.max_res = (int)maxres;
    job.req.margin_px = 2;
    /* ---- signature database: the journal of the finished aspects (rank 0 writes) ---- */
    if (out && (st = cli_settings(cmd, rcs_not_settings, rcs_files, &settings, &err))) {
        free(mats);
        gs_mesh_release(&mesh);
        return cli_fail(st, &err);
    }
    if (out && gs_rank() == 0 && !job.bistatic) { /* bistatic runs keep no journal (monostatic records) */
        st = gs_journal_open(&jn, out, settings, job.theta_deg.n * job.phi_deg.n, job.freq_hz.n,
                             cli_get(cmd, "resume") != NULL, &err);
        if (st) {
            rc = cli_fail(st, &err);
            gs_ranks_start(st, err.msg, &err);
            goto done;
        }
        job.aspect_first = jn.done;
        job.emit = journal_emit;
        job.emit_ud = &jn;
    }
    if ((st = gs_ranks_start(GS_OK, NULL, &err))) { /* another rank failed in its set-up */
        rc = gs_rank() == 0 ? cli_fail(st, &err) : CLI_EXIT_USAGE;
        if (job.aspect_first == 0)
            gs_journal_remove(&jn); /* nothing in it yet */
        goto done;
    }
    cli_progress_start(&prog, "rcs");
    if (!cli_get(cmd, "quiet")) { /* --quiet: no progress either */
        job.progress = cli_progress_cb;
        job.progress_ud = &prog;
    }

    t0 = cli_now();
    st = gs_rcs_run_ranks(&job, &rows, &nrows, &tm, &err);
    cli_progress_end(&prog);
    if (st) {
        rc = cli_fail(st, &err);
        if (jn.fd >= 0 && jn.done == 0)
            gs_journal_remove(&jn); /* nothing finished: nothing to resume */
        gs_journal_close(&jn);      /* else the finished aspects stay there for --resume */
        if (gs_nranks() > 1 && gs_rank() == 0)
            gs_ranks_abort(rc);
        goto done;
    }
    if (gs_rank() != 0) { /* rank 0 has the rows */
        rc = CLI_EXIT_OK;
        goto done;
    }
    if (out && job.aspect_first > 0) { /* a resumed run: every row from the journal */
        free(rows);
        rows = NULL;
        if ((st = gs_journal_read(&jn, &rows, &nrows, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
    }
    /* ---- end signature database ---- */
    wall_s = cli_now() - t0;
    if (job.terms.po.compute == GS_COMPUTE_OPENCL) {
        /* the device the run's contexts picked (the same gs_cl_open, the kernel from the cache), named once */
        gs_cl *cl;
        if (gs_cl_open(&cl, &err) == GS_OK) {
            fprintf(stderr, "grecosim: OpenCL: %s (%s)\n", gs_cl_device_name(cl), gs_cl_fp64(cl) ? "double" : "float");
            gs_cl_close(cl);
        }
    }
    gs_rcs_warnings(&tm.meas, say_warning, &wl);
    if (tm.capped) {
        char cap[256];
        snprintf(cap, sizeof cap,
                 "image capped at %ld pixels (--max-res): %.2f pixels per wavelength instead of %g; "
                 "PO accuracy degrades below about 8 (docs/validation.md)",
                 maxres, tm.min_ppw, res ? tm.min_ppw : ppw);
        say_warning(cap, &wl);
    }
    rc = CLI_EXIT_OK;
    if (exr) {
        if ((st = write_exr(exr, &job, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
        wrote_exr = 1;
    }
    if (plot && (st = write_plot(plot, &job, rows, nrows, sel, &look, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    if (json) {
        if ((st = gs_outfile_open(&jf, json, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
        write_json(jf.f, cmd, &job, &mach, &mesh, rows, nrows, sel, &tm, &wl, wall_s);
        if ((st = gs_outfile_commit(&jf, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
        wrote_json = 1;
    }
    if (out) {
        if (!gs_path_has_ext(out, ".csv")) {
            if ((st = write_h5(out, &job, rows, nrows, sel, settings, target_attr(cmd, target_buf, sizeof target_buf),
                               &err))) {
                if (plot)
                    remove(plot);
                rc = cli_fail(st, &err);
                goto done;
            }
        } else {
        if ((st = gs_outfile_open(&of, out, &err))) {
            if (plot)
                remove(plot);
            rc = cli_fail(st, &err);
            goto done;
        }
        write_csv(of.f, rows, nrows, sel, job.terms.go_check.on, job.bistatic);
        if ((st = gs_outfile_commit(&of, &err))) {
            if (plot)
                remove(plot);
            rc = cli_fail(st, &err);
            goto done;
        }
        }
        gs_journal_remove(&jn); /* the output is complete: the journal has done its work */
        if (!cli_get(cmd, "quiet")) {
            print_summary(rows, nrows, sel, job.terms.go_check.on, job.bistatic);
            printf("%zu aspects x %zu frequencies; image up to %d x %d px; %zu triangles\n",
                   nrows / job.freq_hz.n, job.freq_hz.n, tm.max_width, tm.max_height, mesh.nfaces);
            if (job.terms.sbr.bounces >= 2) /* ---- multiple reflections ---- */
                printf("multiple reflections: up to %d bounces, tracer %s, %.3g s of ray tracing\n", job.terms.sbr.bounces,
                       gs_tracer_kind_name(job.terms.sbr.tracer != GS_TRACER_AUTO ? (gs_tracer_kind)job.terms.sbr.tracer
                                           : gs_tracer_have_embree() ? GS_TRACER_EMBREE : GS_TRACER_BVH),
                       tm.trace_s);
            if (job.render == gs_render_sim)
                printf("simulated on %s: %.6g s of frame time per aspect on average (%llu cycles in all)\n", mach.name,
                       tm.sim_frame_s / (double)(job.theta_deg.n * job.phi_deg.n), (unsigned long long)tm.sim_cycles);
            printf("wrote %s\n", out);
            if (plot)
                printf("wrote %s\n", plot);
            if (exr)
                printf("wrote %s\n", exr);
        }
    } else {
        write_csv(stdout, rows, nrows, sel, job.terms.go_check.on, job.bistatic);
        if (fflush(stdout) != 0)
            rc = cli_usage_error("standard output: write failed");
    }
done:
    if (rc != CLI_EXIT_OK && wrote_exr)
        remove(exr);
    if (rc != CLI_EXIT_OK && wrote_json)
        remove(json);
    gs_journal_close(&jn);
    free(settings);
    free(rows);
    free(mats);
    gs_mesh_release(&mesh);
    return rc;
}
