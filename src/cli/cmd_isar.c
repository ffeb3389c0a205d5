/* grecosim isar, grecosim hrrp: ISAR images and range profiles from the complex S over frequency
 * and angle (gs_rcs_run, then include/grecosim/radar.h; docs/isar.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "figure.h"
#include "grecosim/io.h"
#include "grecosim/radar.h"
#include "grecosim/run.h"
#include "grecosim/sbr.h"

#define RADAR_OPTS(what)                                                                                               \
    {"target", "SPEC", "built-in target, e.g. almond (see 'grecosim targets')", NULL, NULL},                            \
        {"model", "FILE", "model file: .stl, .obj (metres) or .igs/.iges", NULL, NULL},                                \
        {"freq", "F0:F1:DF", "frequency sweep, Hz (at least 2 values; required)", NULL, NULL},                         \
        {"phi", "A:B:S", what, NULL, NULL},                                                                            \
        {"theta", "T", "theta of the radar, degrees (one value, default 90)", NULL, NULL},                             \
        {"pol", "P", "the polarisation imaged: VV (default), HH, HV or VH", NULL, NULL},                               \
        {"window", "W", "rect, hann (default), hamming or taylor[:nbar=N,sll=DB] (nbar default 4, sll 35 dB)", NULL,  \
         NULL},                                                                                                        \
        {"pad", "N", "zero padding in each direction, 1..16 (default 4): image cells N times finer than the "          \
                     "resolution cells",                                                                               \
         NULL, NULL},                                                                                                  \
        {"centre", "X,Y,Z", "the image's centre (phase reference), m (default the centre of the model's bounding box)", \
         NULL, NULL},                                                                                                  \
        {"dynamic-range", "DB", "dB below the peak that the image's colours span (default 40)", NULL, NULL},          \
        {"extent", "M", "keep only the cells within M/2 metres of the centre along the axes in metres (default: "    \
                        "the whole unambiguous window)",                                                              \
         NULL, NULL},                                                                                                  \
        {"title", "TEXT", "the figure's title", NULL, NULL},                                                           \
        {"out", "FILE", "the figure: .png (with axes in metres and a dB colour bar), .ppm, or .exr (one float "        \
                        "channel Y of dB); .h5 is not yet (the HDF5 writer)",                                          \
         NULL, NULL},                                                                                                  \
        {"csv", "FILE", "the image as CSV rows (0 dB at the image's peak)", NULL, NULL},                               \
        {"plot", "FILE.svg", "the figure as SVG (axes, colour bar)", NULL, NULL},                                      \
        {"ppw", "P", "pixels per wavelength at the highest frequency (default 16)", NULL, NULL},                       \
        {"max-res", "N", "largest frame width or height, pixels (default 4096)", NULL, NULL},                          \
        CLI_TERM_OPTS,                                                                                                 \
        {"bounces", "N", "reflections traced: 1 = PO only (default), 2..16 (SBR)", NULL, NULL},                        \
        {"ray-density", "R", "with --bounces >= 2: rays per wavelength along each screen axis (default 10)", NULL,     \
         NULL},                                                                                                        \
        {"chord", "M", "chordal error of built-in targets and IGES models, m (default wavelength/300)", NULL, NULL},  \
        {"machine", "FILE", "accelerator description (default built in)", NULL, NULL},                                 \
        {"renderer", "R", "fast (default), sim or osmesa", NULL, NULL},                                                \
        {"threads", "N", "aspects rendered in parallel (default: the cores)", NULL, NULL},                             \
        {"quiet", NULL, "print nothing but errors and warnings", NULL, NULL},                                         \
    {                                                                                                                  \
        NULL, NULL, NULL, NULL, NULL                                                                                   \
    }

static cli_opt isar_opts[] = {RADAR_OPTS("angle sweep of phi, degrees (at least 2 values; required)")};
static cli_opt hrrp_opts[] = {RADAR_OPTS("angle sweep of phi, degrees (one value or a sweep; required)")};

static int cmd_isar(cli_cmd *cmd);
static int cmd_hrrp(cli_cmd *cmd);

cli_cmd cli_cmd_isar = {"isar",
                        "(--target SPEC | --model FILE) --freq F0:F1:DF --phi A:B:S [--theta T] [--window W] "
                        "[--out image.png|image.exr] [--csv FILE] [options]",
                        "ISAR images: the complex S over frequency x angle, polar-reformatted, windowed, 2-D FFT",
                        "Inverse synthetic aperture radar image of the target turning in phi at one theta:\n"
                        "the complex scattering amplitude over the frequency x angle grid (gs_rcs_run, the\n"
                        "chain of rcs), referred to the centre, reformatted from the polar grid onto a\n"
                        "rectangular grid of spatial frequency (bilinear interpolation), windowed and\n"
                        "transformed by a 2-D FFT (FFTW).  Down range (positive away from the radar) and\n"
                        "cross range in metres; resolution c/(2B) by lambda_c/(2 dtheta) unwindowed.  CSV\n"
                        "rows down_m,cross_m,db (0 dB at the image's peak).  docs/isar.md.",
                        isar_opts,
                        cmd_isar};

cli_cmd cli_cmd_hrrp = {"hrrp",
                        "(--target SPEC | --model FILE) --freq F0:F1:DF --phi A[:B:S] [--theta T] [--window W] "
                        "[--out image.png|image.exr] [--csv FILE] [options]",
                        "high-resolution range profiles against angle: a waterfall image and CSV",
                        "Range profiles: for each phi the complex scattering amplitude over frequency\n"
                        "(gs_rcs_run), referred to the centre, windowed and transformed by an FFT (FFTW).\n"
                        "The waterfall image has range across (m, positive away from the radar) and phi up.\n"
                        "CSV rows phi_deg,range_m,db (0 dB at the largest value).  docs/isar.md.",
                        hrrp_opts,
                        cmd_hrrp};

static int parse_centre(const char *s, double c[3])
{
    char buf[128], *p, *tok, *save = NULL;
    int n = 0;
    if (strlen(s) >= sizeof buf)
        return cli_usage_error("--centre: '%s' is too long", s);
    strcpy(buf, s);
    for (p = buf; (tok = strtok_r(p, ",", &save)); p = NULL) {
        if (n == 3 || gs_parse_double(tok, &c[n]))
            return cli_usage_error("--centre: '%s' must be X,Y,Z in metres", s);
        n++;
    }
    return n == 3 ? 0 : cli_usage_error("--centre: '%s' must be X,Y,Z in metres", s);
}

/* What both commands share: the job, the run, the data. */
typedef struct radar_run {
    gs_mesh mesh;
    gs_machine mach;
    gs_rcs_job job;
    gs_window win;
    int pad, pol;
    double dr_db, extent_m;
    double *freq, *phi;
    double complex *S;
    gs_radar_data d;
} radar_run;

static void radar_release(radar_run *r)
{
    gs_mesh_release(&r->mesh);
    free(r->freq);
    free(r->phi);
    free(r->S);
}

static int radar_setup(cli_cmd *cmd, radar_run *r, size_t min_phi)
{
    gs_err err = {{0}};
    gs_status st;
    gs_rcs_row *rows = NULL;
    size_t nrows = 0, i;
    const char *out = cli_get(cmd, "out"), *csv = cli_get(cmd, "csv"), *plot = cli_get(cmd, "plot");
    const char *pol = cli_get(cmd, "pol") ? cli_get(cmd, "pol") : "VV";
    long pad, nthr, maxres, nb;
    double ppw, rd;
    int rc, p;
    cli_progress prog;

    memset(r, 0, sizeof *r);
    gs_mesh_init(&r->mesh);
    gs_rcs_job_init(&r->job, &r->mesh, &r->mach);
    if (!cli_get(cmd, "freq") || !cli_get(cmd, "phi"))
        return cli_usage_error("%s: --freq and --phi are required", cmd->name);
    if ((st = gs_sweep_parse(cli_get(cmd, "freq"), "--freq", &r->job.freq_hz, &err)) ||
        (st = gs_sweep_parse(cli_get(cmd, "phi"), "--phi", &r->job.phi_deg, &err)) ||
        (st = gs_sweep_parse(cli_get(cmd, "theta") ? cli_get(cmd, "theta") : "90", "--theta", &r->job.theta_deg, &err)) ||
        (st = gs_window_parse(cli_get(cmd, "window") ? cli_get(cmd, "window") : "hann", "--window", &r->win, &err)))
        return cli_fail(st, &err);
    if (r->job.freq_hz.n < 2)
        return cli_usage_error("--freq: '%s': a range profile needs a sweep of at least 2 frequencies",
                               cli_get(cmd, "freq"));
    if (r->job.phi_deg.n < min_phi)
        return cli_usage_error("--phi: '%s': an ISAR image needs a sweep of at least %zu angles", cli_get(cmd, "phi"),
                               min_phi);
    if (r->job.theta_deg.n != 1)
        return cli_usage_error("--theta: one value (the image plane's), not a sweep");
    for (p = 0; p < GS_NPOL; p++)
        if (strcmp(pol, gs_pol_name((gs_pol)p)) == 0)
            break;
    if (p == GS_NPOL)
        return cli_usage_error("--pol: '%s' must be one of VV, HH, HV, VH", pol);
    r->pol = p;
    if ((rc = cli_long(cmd, "pad", 4, 1, 16, &pad)) || (rc = cli_double(cmd, "dynamic-range", 40, 1, &r->dr_db)) ||
        (rc = cli_double(cmd, "extent", 0, 1, &r->extent_m)) ||
        (rc = cli_double(cmd, "ppw", 16, 1, &ppw)) || (rc = cli_long(cmd, "max-res", 4096, 8, GS_HW_MAX_VIEWPORT, &maxres)) ||
        (rc = cli_long(cmd, "threads", gs_default_threads(), 1, GS_MAX_THREADS, &nthr)) ||
        (rc = cli_long(cmd, "bounces", 1, 1, GS_SBR_MAX_BOUNCES, &nb)) ||
        (rc = cli_double(cmd, "ray-density", GS_SBR_RAYS_PER_WAVELENGTH, 1, &rd)) || (rc = cli_renderer(cmd, &r->job.render)) ||
        (rc = cli_terms(cmd, &r->job.terms)))
        return rc;
    r->pad = (int)pad;
    if (r->dr_db > 300)
        return cli_usage_error("--dynamic-range: %g dB is more than 300", r->dr_db);
    if (rd > 1000)
        return cli_usage_error("--ray-density: %g is more than 1000 rays per wavelength", rd);
    if (!out && !csv && !plot)
        return cli_usage_error("%s: nothing to write: give --out, --csv or --plot", cmd->name);
    if (out && gs_path_has_ext(out, ".h5"))
        return cli_usage_error("--out: '%s': HDF5 images are not yet written (the HDF5 writer of issue 18's database "
                               "half); use .png, .ppm or .exr",
                               out);
    if (out && !gs_path_has_ext(out, ".png") && !gs_path_has_ext(out, ".ppm") && !gs_path_has_ext(out, ".exr"))
        return cli_usage_error("--out: '%s' must end in .png, .ppm or .exr", out);
    if (out && gs_path_has_ext(out, ".png") && !gs_image_have_png())
        return cli_usage_error("--out: this build has no PNG (libpng); use .ppm or .exr");
    if (csv && !gs_path_has_ext(csv, ".csv"))
        return cli_usage_error("--csv: '%s' must end in .csv", csv);
    if (plot && !gs_path_has_ext(plot, ".svg"))
        return cli_usage_error("--plot: '%s' must end in .svg", plot);
    if (!gs_radar_available())
        return cli_usage_error("%s: this build has no FFTW (install libfftw3-dev and rebuild)", cmd->name);
    {
        size_t nf = r->job.freq_hz.n, np = r->job.phi_deg.n;
        if (nf * (size_t)pad * np * (size_t)pad > ((size_t)1 << 26))
            return cli_usage_error("%s: %zu x %zu samples padded %ld times is more than 2^26 image cells", cmd->name, nf,
                                   np, pad);
    }
    r->job.threads = (int)nthr;
    r->job.req.ppw = ppw;
    r->job.req.max_res = (int)maxres;
    r->job.terms.sbr.bounces = (int)nb;
    r->job.terms.sbr.rays_per_wavelength = rd;
    if ((st = cli_load_machine(cmd, &r->mach, &err)) ||
        (st = cli_load_target(cmd, gs_sweep_max(&r->job.freq_hz), &r->mesh, &err)))
        return cli_fail(st, &err);
    r->d.centre = gs_v3(0, 0, 0);
    if (cli_get(cmd, "centre")) {
        double c[3];
        if ((rc = parse_centre(cli_get(cmd, "centre"), c)))
            return rc;
        r->d.centre = gs_v3(c[0], c[1], c[2]);
    } else {
        gs_vec3 lo, hi;
        gs_mesh_bounds(&r->mesh, &lo, &hi);
        r->d.centre = gs_v3_scale(gs_v3_add(lo, hi), 0.5);
    }
    cli_progress_start(&prog, cmd->name);
    r->job.progress = cli_progress_cb;
    r->job.progress_ud = &prog;
    st = gs_rcs_run(&r->job, &rows, &nrows, NULL, &err);
    cli_progress_end(&prog);
    if (st)
        return cli_fail(st, &err);
    r->freq = malloc(r->job.freq_hz.n * sizeof *r->freq);
    r->phi = malloc(r->job.phi_deg.n * sizeof *r->phi);
    r->S = malloc(nrows * sizeof *r->S);
    if (!r->freq || !r->phi || !r->S) {
        free(rows);
        return cli_usage_error("%s: out of memory", cmd->name);
    }
    for (i = 0; i < nrows; i++)
        r->S[i] = rows[i].S.s[r->pol];
    for (i = 0; i < r->job.freq_hz.n; i++)
        r->freq[i] = gs_sweep_value(&r->job.freq_hz, i);
    for (i = 0; i < r->job.phi_deg.n; i++)
        r->phi[i] = gs_sweep_value(&r->job.phi_deg, i);
    free(rows);
    r->d.nf = r->job.freq_hz.n;
    r->d.nphi = r->job.phi_deg.n;
    r->d.freq_hz = r->freq;
    r->d.phi_deg = r->phi;
    r->d.theta_deg = gs_sweep_value(&r->job.theta_deg, 0);
    r->d.S = r->S;
    return 0;
}

/* The cells of im within half of extent_m of the centre along its axes in metres (x; y too when
 * both_axes), into *crop (a copy). */
static int crop_image(const gs_radar_image *im, double extent_m, int both_axes, gs_radar_image *crop)
{
    int i0 = 0, i1 = im->nx - 1, j0 = 0, j1 = im->ny - 1, i, j;
    *crop = *im;
    crop->value = NULL;
    if (extent_m > 0) {
        while (i0 < im->nx - 1 && im->x0 + i0 * im->dx < -0.5 * extent_m)
            i0++;
        while (i1 > i0 && im->x0 + i1 * im->dx > 0.5 * extent_m)
            i1--;
        if (both_axes) {
            while (j0 < im->ny - 1 && im->y0 + j0 * im->dy < -0.5 * extent_m)
                j0++;
            while (j1 > j0 && im->y0 + j1 * im->dy > 0.5 * extent_m)
                j1--;
        }
    }
    crop->nx = i1 - i0 + 1;
    crop->ny = j1 - j0 + 1;
    crop->x0 = im->x0 + i0 * im->dx;
    crop->y0 = im->y0 + j0 * im->dy;
    if (!(crop->value = malloc((size_t)crop->nx * (size_t)crop->ny * sizeof *crop->value)))
        return cli_usage_error("image: out of memory");
    for (j = 0; j < crop->ny; j++)
        for (i = 0; i < crop->nx; i++)
            crop->value[(size_t)j * crop->nx + i] = im->value[(size_t)(j + j0) * im->nx + (i + i0)];
    return 0;
}

/* dB of |v| against peak; -inf for 0 */
static double rel_db(double v, double peak) { return v > 0 ? 20 * log10(v / peak) : -INFINITY; }

/* dB as %.4f; a zero (-inf dB) is an empty field, as in the rcs CSV (docs/conventions.md) */
static void fmt_db(char *buf, size_t n, double db)
{
    if (isinf(db))
        buf[0] = 0;
    else
        snprintf(buf, n, "%.4f", db);
}

/* The outputs of an image whose x is the CSV's first column, y its second (transpose: the figure's
 * horizontal axis is y). */
/* CSV: isar rows down_m,cross_m,db down-range major (x first); hrrp rows phi_deg,range_m,db phi
 * major (y_first: the image's y first). */
static int radar_write(cli_cmd *cmd, const radar_run *r, const gs_radar_image *im, const char *col_x,
                       const char *col_y, int transpose, int y_first, const char *title, const char *hlabel,
                       const char *vlabel)
{
    const char *out = cli_get(cmd, "out"), *csv = cli_get(cmd, "csv"), *plot = cli_get(cmd, "plot");
    size_t n = (size_t)im->nx * (size_t)im->ny, k;
    double peak = 0, *db = malloc(n * sizeof *db), *fig = malloc(n * sizeof *fig);
    gs_err err = {{0}};
    gs_status st = GS_OK;
    cli_grid g;
    int i, j, rc = CLI_EXIT_OK;
    const char *written[3];
    int nw = 0;

    if (!db || !fig) {
        free(db);
        free(fig);
        return cli_usage_error("%s: out of memory", cmd->name);
    }
    for (k = 0; k < n; k++)
        peak = fmax(peak, im->value[k]);
    for (k = 0; k < n; k++)
        db[k] = peak > 0 ? rel_db(im->value[k], peak) : -INFINITY;
    memset(&g, 0, sizeof g);
    if (transpose) {
        g.nx = im->ny, g.ny = im->nx, g.x0 = im->y0, g.dx = im->dy, g.y0 = im->x0, g.dy = im->dx;
        for (j = 0; j < im->ny; j++)
            for (i = 0; i < im->nx; i++)
                fig[(size_t)i * im->ny + j] = db[(size_t)j * im->nx + i];
    } else {
        g.nx = im->nx, g.ny = im->ny, g.x0 = im->x0, g.dx = im->dx, g.y0 = im->y0, g.dy = im->dy;
        memcpy(fig, db, n * sizeof *fig);
    }
    if (g.dy == 0) /* one angle */
        g.dy = 1;
    g.db = fig;
    g.db_max = 0;
    g.db_range = r->dr_db;
    g.title = cli_get(cmd, "title") ? cli_get(cmd, "title") : title;
    g.xlabel = hlabel;
    g.ylabel = vlabel;
    if (out) {
        st = gs_path_has_ext(out, ".exr") ? cli_figure_write_exr(out, &g, &err) : cli_figure_write(out, &g, &err);
        if (st)
            goto fail;
        written[nw++] = out;
    }
    if (plot) {
        gs_plot_image img;
        img.nx = g.nx, img.ny = g.ny, img.x0 = g.x0, img.dx = g.dx, img.y0 = g.y0, img.dy = g.dy;
        img.v = g.db;
        img.vmax = 0;
        img.vrange = r->dr_db;
        img.vlabel = "dB";
        if ((st = gs_plot_svg_image(plot, g.title, hlabel, vlabel, &img, &err)))
            goto fail;
        written[nw++] = plot;
    }
    if (csv) {
        gs_outfile of;
        if ((st = gs_outfile_open(&of, csv, &err)))
            goto fail;
        fprintf(of.f, "%s,%s,db\n", y_first ? col_y : col_x, y_first ? col_x : col_y);
        for (k = 0; k < n; k++) {
            char b[32];
            /* y_first: k = j nx + i (y major); else k = i ny + j (x major) */
            size_t ii = y_first ? k % (size_t)im->nx : k / (size_t)im->ny, jj = y_first ? k / (size_t)im->nx : k % (size_t)im->ny;
            double x = im->x0 + (double)ii * im->dx, y = im->y0 + (double)jj * im->dy;
            fmt_db(b, sizeof b, db[jj * (size_t)im->nx + ii]);
            fprintf(of.f, "%.6g,%.6g,%s\n", y_first ? y : x, y_first ? x : y, b);
        }
        if ((st = gs_outfile_commit(&of, &err)))
            goto fail;
        written[nw++] = csv;
    }
    if (!cli_get(cmd, "quiet")) {
        printf("%zu frequencies x %zu angles at theta %g; window ", r->d.nf, r->d.nphi, r->d.theta_deg);
        {
            char wn[64];
            gs_window_name(&r->win, wn, sizeof wn);
            printf("%s; resolution %.4g m down range", wn, im->res_x_m);
        }
        if (im->res_y_m > 0)
            printf(", %.4g m cross range", im->res_y_m);
        printf(" (unwindowed); %d x %d cells\n", im->nx, im->ny);
        for (i = 0; i < nw; i++)
            printf("wrote %s\n", written[i]);
    }
    goto done;
fail:
    for (i = 0; i < nw; i++)
        remove(written[i]);
    rc = cli_fail(st, &err);
done:
    free(db);
    free(fig);
    return rc;
}

/* isar (an image: at least 2 angles) or hrrp (profiles: 1 or more) */
static int radar_cmd(cli_cmd *cmd, int image)
{
    radar_run r;
    gs_radar_image im, crop;
    gs_err err = {{0}};
    gs_status st;
    int rc;
    gs_radar_image_init(&im);
    gs_radar_image_init(&crop);
    if ((rc = radar_setup(cmd, &r, image ? 2 : 1))) {
        radar_release(&r);
        return rc;
    }
    if ((st = image ? gs_isar_form(&r.d, &r.win, r.pad, &im, &err) : gs_hrrp_form(&r.d, &r.win, r.pad, &im, &err)))
        rc = cli_fail(st, &err);
    else if (!(rc = crop_image(&im, r.extent_m, image, &crop)))
        rc = image ? radar_write(cmd, &r, &crop, "down_m", "cross_m", 1, 0, "ISAR image (grecosim)", "cross range (m)",
                                 "down range (m)")
                   : radar_write(cmd, &r, &crop, "range_m", "phi_deg", 0, 1, "Range profiles (grecosim)", "range (m)",
                                 "phi (deg)");
    gs_radar_image_release(&crop);
    gs_radar_image_release(&im);
    radar_release(&r);
    return rc;
}

static int cmd_isar(cli_cmd *cmd) { return radar_cmd(cmd, 1); }
static int cmd_hrrp(cli_cmd *cmd) { return radar_cmd(cmd, 0); }
