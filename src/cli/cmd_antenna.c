/* grecosim antenna: reflector antenna patterns by graphical processing (docs/antennas.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "grecosim/antenna.h"
#include "grecosim/driver.h"
#include "grecosim/io.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"
#include "preview_font.h"

#define ANT_MAX_BLOCKERS 64
#define ANT_MAX_PHI 64
#define ANT_MAX_POINTS 100001
#define ANT_MAX_UV 1024

static cli_opt antenna_opts[] = {
    {"reflector", "SPEC",
     "plane:a=,b= | disc:d= | corner:a=,b=,angle= | parabolic-cylinder:w=,l=,f= | paraboloid:d=,f=[,offset=h] | "
     "sphere-cap:d=,r= (metres, degrees; axis +z, docs/antennas.md)",
     NULL, NULL},
    {"model", "FILE", "a shaped reflector instead: .stl, .obj (metres) or .igs/.iges (NURBS); its front faces +z", NULL,
     NULL},
    {"feed", "SPEC", "dipole:l= | cos:n=[,q=] | gaussian:taper=DB,angle=DEG | table:FILE (required)", NULL, NULL},
    {"feed-at", "X,Y,Z", "the feed's phase centre, m (default: the reflector's focus)", NULL, NULL},
    {"feed-aim", "X,Y,Z", "a point the feed is aimed at, m (default: the reflector's centre)", NULL, NULL},
    {"freq", "F", "frequency, Hz (required)", NULL, NULL},
    {"theta", "T", "cuts from theta = -T to T through boresight, degrees (default 10)", NULL, NULL},
    {"points", "N", "points per cut (default 721)", NULL, NULL},
    {"phi", "LIST", "the cuts' phi, degrees, comma separated (default 0,90); theta < 0 means phi + 180", NULL, NULL},
    {"uv", "N", "also an N x N grid of u = sin theta cos phi, v = sin theta sin phi over |u|,|v| <= sin T (in the "
                "CSV and --map)",
     NULL, NULL},
    {"blocker", "SPEC...", "a blocker disc:d=D,at=X,Y,Z (normal +z; repeatable)", NULL, NULL},
    {"strut", "SPEC...", "a strut from=X,Y,Z,to=X,Y,Z,w=W (a cylinder of diameter W; repeatable)", NULL, NULL},
    {"blocker-model", "FILE", "blockers from a model file (.stl, .obj, .igs)", NULL, NULL},
    {"out", "FILE", "the pattern CSV (required): theta_deg,phi_deg,freq_hz,co_dbi,cx_dbi,co_re,co_im,cx_re,cx_im",
     NULL, NULL},
    {"plot", "FILE.svg", "co and cross (dBi) against theta, one curve per phi", NULL, NULL},
    {"map", "FILE", "the co-polar u-v map with a dB colour bar (.png, or .ppm); needs --uv", NULL, NULL},
    {"json", "FILE", "the summary as JSON", NULL, NULL},
    {"trace", "FILE", "write the feed's-view command stream (for grecosim profile --trace FILE; a cube map's first face)",
     NULL, NULL},
    {"ppw", "P", "pixels per wavelength on the feed's view's farthest plane (default 8)", NULL, NULL},
    {"res", "N", "pixels across the feed's view instead of --ppw", NULL, NULL},
    {"max-res", "N", "largest feed's-view width or height (default 8192)", NULL, NULL},
    {"chord", "M", "chordal error of the tessellation, m (default wavelength/300)", NULL, NULL},
    {"machine", "FILE", "accelerator description (default hw/machines/default.ini, built in)", NULL, NULL},
    {"renderer", "R", "fast (default) or sim (the cycle-level model)", NULL, NULL},
    {"compute", "c|opencl", "where the radiation integral runs (default c)", NULL, NULL},
    {"threads", "N", "threads of the radiation integral (default: the number of cores)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_antenna = {
    "antenna",
    "(--reflector SPEC | --model FILE) --feed SPEC --freq F [--feed-at X,Y,Z] [--feed-aim X,Y,Z]\n"
    "                        [--theta T] [--points N] [--phi LIST] [--uv N] [--blocker SPEC]... [--strut SPEC]...\n"
    "                        --out pattern.csv [--plot FILE.svg] [--map FILE.png] [--json FILE]",
    "reflector antenna patterns: the feed's view on the accelerator, PO currents, blockage",
    "Render the reflector from the feed's phase centre with the accelerator's perspective mode,\n"
    "turn each pixel into a point, a normal and a PO current J = 2 n x H of the feed's spherical\n"
    "wave, mask the pixels a blocker shadows (in the feed's view, and seen from the boresight),\n"
    "and sum the radiation integral, plus the feed's direct radiation, over the pattern cuts.\n"
    "Prints directivity, gain, efficiencies, pointing, beamwidths, sidelobes and cross-polar peak.",
    antenna_opts,
    cmd_antenna};

static int parse_vec(const char *flag, const char *s, gs_vec3 *v)
{
    double c[3];
    char buf[256], *p = buf, *q;
    int i;
    snprintf(buf, sizeof buf, "%s", s);
    for (i = 0; i < 3; i++) {
        q = strchr(p, ',');
        if ((i < 2) != (q != NULL))
            return cli_usage_error("--%s: '%s' must be three numbers X,Y,Z", flag, s);
        if (q)
            *q = '\0';
        if (gs_parse_double(gs_str_trim(p), &c[i]))
            return cli_usage_error("--%s: '%s' must be three numbers X,Y,Z", flag, s);
        p = q ? q + 1 : NULL;
    }
    *v = gs_v3(c[0], c[1], c[2]);
    return 0;
}

/* A model file (mesh or IGES) tessellated into m. */
static gs_status load_model(const char *path, double chord, double freq, gs_mesh *m, gs_err *err)
{
    if (gs_is_iges_path(path))
        return cli_load_iges(path, chord, freq, m, NULL, NULL, err);
    return gs_model_load(path, m, err);
}

static int boxes_meet(gs_vec3 alo, gs_vec3 ahi, gs_vec3 blo, gs_vec3 bhi)
{
    return alo.x <= bhi.x && blo.x <= ahi.x && alo.y <= bhi.y && blo.y <= ahi.y && alo.z <= bhi.z && blo.z <= ahi.z;
}

static double db10(double g) { return g > 0 ? 10 * log10(g) : -INFINITY; }

/* A value that does not exist (NaN, the dB of a zero gain) is null in JSON and an empty field in
 * the CSV (docs/conventions.md, CSV). */
static void put_num(FILE *f, double v)
{
    if (!isfinite(v))
        fputs("null", f);
    else
        fprintf(f, "%.6g", v);
}

static void put_csv(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.6f", v);
}

/* A colour of the map's scale, t in [0, 1] (dark blue -> cyan -> yellow -> red). */
static void scale_rgb(double t, uint8_t c[3])
{
    static const double k[5][3] = {{0.05, 0.05, 0.35}, {0.0, 0.45, 0.9}, {0.1, 0.85, 0.85}, {0.95, 0.9, 0.1},
                                   {0.85, 0.1, 0.05}};
    double s;
    int i, j;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    s = t * 4;
    i = (int)s;
    if (i > 3)
        i = 3;
    s -= i;
    for (j = 0; j < 3; j++)
        c[j] = (uint8_t)(255 * ((1 - s) * k[i][j] + s * k[i + 1][j]) + 0.5);
}

/* The u-v map: N x N co-polar gains (dBi, row 0 at v = -vmax) drawn at >= 256 pixels, with axes
 * labels and a dB colour bar over the top 40 dB, written through the frame-buffer image writer. */
static gs_status write_map(const char *path, const double *g_db, int N, double umax, double peak_db, gs_err *err)
{
    const int S = N >= 256 ? N : (256 / N + 1) * N, ML = 40, MB = 30, MR = 90, MT = 20;
    const int W = ML + S + MR, H = MB + S + MT;
    const uint8_t white[3] = {255, 255, 255}, black[3] = {0, 0, 0};
    uint8_t *rgb = malloc((size_t)W * H * 3);
    gs_frame fb;
    gs_machine m;
    gs_status st;
    char lab[32];
    int x, y, k;
    if (!rgb)
        return gs_err_set(err, GS_ERR_NOMEM, "map: out of memory");
    memset(rgb, 255, (size_t)W * H * 3);
    for (y = 0; y < S; y++)
        for (x = 0; x < S; x++) {
            double g = g_db[(size_t)(y * N / S) * N + (size_t)(x * N / S)];
            uint8_t *p = rgb + 3 * ((size_t)(MB + y) * W + ML + x);
            scale_rgb((g - (peak_db - 40)) / 40, p);
        }
    /* colour bar */
    for (y = 0; y < S; y++)
        for (x = 0; x < 16; x++)
            scale_rgb((double)y / (S - 1), rgb + 3 * ((size_t)(MB + y) * W + ML + S + 12 + x));
    for (k = 0; k <= 4; k++) {
        int yy = MB + (S - 1) * k / 4;
        snprintf(lab, sizeof lab, "%.0f", peak_db - 40 + 10 * k);
        preview_text(rgb, W, H, ML + S + 32, H - 1 - yy - 3, 1, lab, black);
    }
    preview_text(rgb, W, H, ML + S + 12, MT - 14, 1, "co dBi", black);
    /* axes: u along x, v along y, ticks at -umax, 0, umax */
    for (k = 0; k <= 2; k++) {
        int px = ML + (S - 1) * k / 2, py = MB + (S - 1) * k / 2;
        snprintf(lab, sizeof lab, "%.2f", umax * (k - 1));
        preview_text(rgb, W, H, px - 12, H - MB + 4, 1, lab, black);
        preview_text(rgb, W, H, 2, H - 1 - py - 3, 1, lab, black);
        for (y = 0; y < 4; y++) {
            uint8_t *p = rgb + 3 * ((size_t)(MB - 1 - y) * W + px), *q = rgb + 3 * ((size_t)py * W + ML - 1 - y);
            memcpy(p, black, 3);
            memcpy(q, black, 3);
        }
    }
    preview_text(rgb, W, H, ML + S / 2 - 3, H - 10, 1, "u", black);
    preview_text(rgb, W, H, ML - 12, MT - 14, 1, "v", black);
    (void)white;
    gs_machine_default(&m);
    m.colour_bits = 8;
    memset(&fb, 0, sizeof fb);
    if ((st = gs_frame_alloc(&fb, W, H, &m))) {
        free(rgb);
        return gs_err_set(err, st, "map: out of memory");
    }
    for (k = 0; k < W * H * 3; k++)
        fb.rgb[k] = rgb[k];
    for (k = 0; k < W * H; k++)
        fb.z[k] = 0;
    free(rgb);
    st = gs_image_write_colour(path, &fb, err);
    gs_frame_release(&fb);
    return st;
}

typedef struct ant_point {
    double theta_deg, phi_deg;  /* as written: theta signed along a cut */
    double t_rad, p_rad;        /* the direction */
    double complex co, cx;      /* sqrt-gain amplitudes (|co|^2 = co-polar gain) */
} ant_point;

int cmd_antenna(cli_cmd *cmd)
{
    const char *rs = cli_get(cmd, "reflector"), *ms = cli_get(cmd, "model"), *fs = cli_get(cmd, "feed");
    const char *out = cli_get(cmd, "out");
    const char *blk[ANT_MAX_BLOCKERS], *str[ANT_MAX_BLOCKERS], *phis_s = cli_get(cmd, "phi");
    gs_reflector refl;
    gs_mesh rmesh, bmesh;
    gs_feed feed;
    gs_antenna ant;
    gs_ant_setup set;
    gs_machine mach;
    gs_err err;
    gs_status st = GS_OK;
    gs_vec3 at, aim_pt, rlo, rhi;
    gs_ant_backend be = GS_ANT_C;
    double freq, lambda, theta_max, chord, ppw, phis[ANT_MAX_PHI + 2];
    long npts, nuv = 0, threads, res = 0, maxres = 0;
    int nblk, nstr, nphi = 0, nphi_all, i, rc = 0, have_refl = 0, feed_ok = 0, ant_ok = 0;
    size_t ndir = 0, k;
    gs_vec3 *dirs = NULL;
    double complex *E = NULL;
    ant_point *pts = NULL;

    memset(&refl, 0, sizeof refl);
    gs_mesh_init(&rmesh);
    gs_mesh_init(&bmesh);
    if ((!rs) == (!ms))
        return cli_usage_error("antenna: give exactly one of --reflector SPEC and --model FILE");
    if (!fs)
        return cli_usage_error("antenna: --feed SPEC is required");
    if (!out)
        return cli_usage_error("antenna: --out FILE is required");
    if (!cli_get(cmd, "freq"))
        return cli_usage_error("antenna: --freq F is required");
    if ((rc = cli_double(cmd, "freq", 0, 1, &freq)) || (rc = cli_double(cmd, "theta", 10, 1, &theta_max)) ||
        (rc = cli_long(cmd, "points", 721, 3, ANT_MAX_POINTS, &npts)) ||
        (rc = cli_long(cmd, "uv", 0, 0, ANT_MAX_UV, &nuv)) || (rc = cli_double(cmd, "ppw", 8, 1, &ppw)) ||
        (rc = cli_long(cmd, "res", 0, 0, GS_HW_MAX_VIEWPORT, &res)) ||
        (rc = cli_long(cmd, "max-res", GS_HW_MAX_VIEWPORT, 16, GS_HW_MAX_VIEWPORT, &maxres)) ||
        (rc = cli_long(cmd, "threads", gs_default_threads(), 1, GS_MAX_THREADS, &threads)))
        return rc;
    if (theta_max > 180)
        return cli_usage_error("--theta: %g must be at most 180 degrees", theta_max);
    if (nuv == 1)
        return cli_usage_error("--uv: %ld must be at least 2", nuv);
    if (cli_get(cmd, "map") && nuv < 2)
        return cli_usage_error("--map needs --uv N");
    lambda = GS_C0 / freq;
    if ((rc = cli_double(cmd, "chord", lambda * GS_DEFAULT_CHORD_WAVELENGTHS, 1, &chord)))
        return rc;
    {
        const char *r = cli_get(cmd, "renderer");
        if (r && strcmp(r, "osmesa") == 0)
            return cli_usage_error("--renderer osmesa: the reference renderer has no perspective view (fast or sim)");
    }
    {
        const char *cs = cli_get(cmd, "compute");
        if (cs && strcmp(cs, "opencl") == 0)
            be = GS_ANT_OPENCL;
        else if (cs && strcmp(cs, "c") != 0)
            return cli_usage_error("--compute: '%s' must be c or opencl", cs);
    }
    /* phi list */
    {
        char buf[1024], *p, *q;
        snprintf(buf, sizeof buf, "%s", phis_s ? phis_s : "0,90");
        for (p = buf; p; p = q) {
            q = strchr(p, ',');
            if (q)
                *q++ = '\0';
            if (nphi >= ANT_MAX_PHI)
                return cli_usage_error("--phi: more than %d cuts", ANT_MAX_PHI);
            if (gs_parse_double(gs_str_trim(p), &phis[nphi]))
                return cli_usage_error("--phi: '%s' is not a list of angles in degrees", phis_s);
            nphi++;
        }
    }
    nblk = cli_get_all(cmd, "blocker", blk, ANT_MAX_BLOCKERS);
    nstr = cli_get_all(cmd, "strut", str, ANT_MAX_BLOCKERS);
    if (nblk > ANT_MAX_BLOCKERS || nstr > ANT_MAX_BLOCKERS)
        return cli_usage_error("antenna: at most %d --blocker and %d --strut", ANT_MAX_BLOCKERS, ANT_MAX_BLOCKERS);
    {
        gs_renderer_fn fn;
        if ((rc = cli_renderer(cmd, &fn)))
            return rc;
        memset(&set, 0, sizeof set);
        set.render = fn;
    }
    if ((st = cli_load_machine(cmd, &mach, &err)))
        goto fail;

    /* the reflector */
    if (rs) {
        if ((st = gs_reflector_parse(rs, &refl, &err)) || (st = gs_reflector_build(&refl, chord, &rmesh, &err)))
            goto fail;
    } else {
        if ((st = load_model(ms, chord, freq, &rmesh, &err)))
            goto fail;
        if (rmesh.nfaces == 0) {
            st = gs_err_set(&err, GS_ERR_ARG, "%s: no triangles", ms);
            goto fail;
        }
    }
    have_refl = 1;
    gs_mesh_bounds(&rmesh, &rlo, &rhi);
    if (!refl.has_focus && !cli_get(cmd, "feed-at")) {
        st = gs_err_set(&err, GS_ERR_ARG, "antenna: %s has no focus: give --feed-at X,Y,Z", rs ? rs : ms);
        goto fail;
    }
    at = refl.focus_m;
    if (rs)
        aim_pt = refl.centre_m;
    else
        aim_pt = gs_v3_scale(gs_v3_add(rlo, rhi), 0.5);
    if ((cli_get(cmd, "feed-at") && (rc = parse_vec("feed-at", cli_get(cmd, "feed-at"), &at))) ||
        (cli_get(cmd, "feed-aim") && (rc = parse_vec("feed-aim", cli_get(cmd, "feed-aim"), &aim_pt))))
        goto done;

    /* blockers, each checked to lie in the scene: the box of the reflector and the feed, grown by half */
    {
        gs_vec3 slo = rlo, shi = rhi, c, hs;
        slo = gs_v3(fmin(slo.x, at.x), fmin(slo.y, at.y), fmin(slo.z, at.z));
        shi = gs_v3(fmax(shi.x, at.x), fmax(shi.y, at.y), fmax(shi.z, at.z));
        c = gs_v3_scale(gs_v3_add(slo, shi), 0.5);
        hs = gs_v3_scale(gs_v3_sub(shi, slo), 0.75);
        slo = gs_v3_sub(c, hs);
        shi = gs_v3_add(c, hs);
        for (i = 0; i < nblk + nstr + (cli_get(cmd, "blocker-model") ? 1 : 0); i++) {
            gs_nurbs_model md;
            gs_mesh one;
            gs_vec3 lo, hi;
            const char *what = i < nblk ? blk[i] : i < nblk + nstr ? str[i - nblk] : cli_get(cmd, "blocker-model");
            gs_nurbs_model_init(&md);
            gs_mesh_init(&one);
            if (i < nblk)
                st = gs_blocker_add(blk[i], &md, &err);
            else if (i < nblk + nstr)
                st = gs_strut_add(str[i - nblk], &md, &err);
            if (!st && i < nblk + nstr)
                st = gs_nurbs_model_tessellate(&md, chord, &one, NULL, &err);
            else if (!st)
                st = load_model(what, chord, freq, &one, &err);
            gs_nurbs_model_release(&md);
            if (!st && one.nverts) {
                gs_mesh_bounds(&one, &lo, &hi);
                if (!boxes_meet(lo, hi, slo, shi))
                    st = gs_err_set(&err, GS_ERR_ARG,
                                    "blocker '%s': outside the scene (the reflector and the feed span (%g, %g, %g) .. "
                                    "(%g, %g, %g))",
                                    what, rlo.x, rlo.y, rlo.z, rhi.x, rhi.y, rhi.z);
            }
            if (!st && (st = gs_mesh_append(&bmesh, &one)))
                gs_err_set(&err, st, "blocker: out of memory");
            gs_mesh_release(&one);
            if (st)
                goto fail;
        }
    }

    /* the feed, the feed's view, its pixels */
    if ((st = gs_feed_parse(fs, &feed, &err)))
        goto fail;
    feed_ok = 1;
    if (gs_v3_norm(gs_v3_sub(aim_pt, at)) <= 0) {
        st = gs_err_set(&err, GS_ERR_ARG, "antenna: the feed is at the point it aims at");
        goto fail;
    }
    if ((st = gs_feed_place(&feed, at, gs_v3_sub(aim_pt, at), freq, &err)))
        goto fail;
    set.m = &mach;
    set.freq_hz = freq;
    set.ppw = ppw;
    set.res = (int)res;
    set.max_res = (int)maxres;
    if ((st = gs_antenna_prepare(&ant, &set, &rmesh, &bmesh, &feed, &err)))
        goto fail;
    ant_ok = 1;
    if (ant.capped)
        cli_warn("the feed's view is capped at %ld pixels: fewer than %g pixels per wavelength", maxres, ppw);
    if (cli_get(cmd, "trace")) {
        gs_cmdbuf b;
        gs_cmdbuf_init(&b);
        if (!(st = gs_driver_encode(&rmesh, &ant.view, &b, &err)))
            st = gs_trace_write(cli_get(cmd, "trace"), &b, &err);
        gs_cmdbuf_release(&b);
        if (st)
            goto fail;
    }

    /* directions: the cuts, the principal planes, the u-v grid */
    {
        int need0 = 1, need90 = 1;
        for (i = 0; i < nphi; i++) {
            need0 = need0 && fmod(fabs(phis[i]), 360.0) != 0;
            need90 = need90 && phis[i] != 90;
        }
        nphi_all = nphi;
        if (need0)
            phis[nphi_all++] = 0;
        if (need90)
            phis[nphi_all++] = 90;
    }
    ndir = (size_t)nphi_all * (size_t)npts + (size_t)nuv * (size_t)nuv;
    dirs = malloc(ndir * sizeof *dirs);
    E = malloc(3 * ndir * sizeof *E);
    pts = malloc(ndir * sizeof *pts);
    if (!dirs || !E || !pts) {
        st = gs_err_set(&err, GS_ERR_NOMEM, "antenna: %zu directions: out of memory", ndir);
        goto fail;
    }
    for (i = 0, k = 0; i < nphi_all; i++) {
        long j;
        for (j = 0; j < npts; j++, k++) {
            double t = -theta_max + 2 * theta_max * j / (npts - 1), p = phis[i];
            pts[k].theta_deg = t;
            pts[k].phi_deg = p;
            pts[k].t_rad = fabs(t) * GS_PI / 180;
            pts[k].p_rad = (t < 0 ? p + 180 : p) * GS_PI / 180;
        }
    }
    {
        double umax = sin(fmin(theta_max, 90) * GS_PI / 180);
        long a, b;
        for (b = 0; b < nuv; b++)
            for (a = 0; a < nuv; a++, k++) {
                double u = -umax + 2 * umax * a / (nuv - 1), v = -umax + 2 * umax * b / (nuv - 1);
                double s = sqrt(u * u + v * v);
                if (s > 1)
                    s = 1; /* the invisible corner: drawn at the horizon */
                pts[k].t_rad = asin(s);
                pts[k].p_rad = atan2(v, u);
                pts[k].theta_deg = pts[k].t_rad * 180 / GS_PI;
                pts[k].phi_deg = pts[k].p_rad * 180 / GS_PI;
            }
    }
    for (k = 0; k < ndir; k++)
        dirs[k] = gs_radar_dir(pts[k].t_rad, pts[k].p_rad);
    if ((st = gs_antenna_field(&ant, dirs, ndir, 1, 1, be, (int)threads, E, &err)))
        goto fail;
    for (k = 0; k < ndir; k++) {
        double sc = sqrt(2 * GS_PI / GS_ETA0);
        gs_ant_ludwig3(E + 3 * k, pts[k].t_rad, pts[k].p_rad, &pts[k].co, &pts[k].cx);
        pts[k].co *= sc;
        pts[k].cx *= sc;
    }

    /* the CSV: the requested cuts, then the u-v grid */
    {
        gs_outfile o;
        if ((st = gs_outfile_open(&o, out, &err)))
            goto fail;
        fputs("theta_deg,phi_deg,freq_hz,co_dbi,cx_dbi,co_re,co_im,cx_re,cx_im\n", o.f);
        for (k = 0; k < ndir; k++) {
            ant_point *p = &pts[k];
            if (k < (size_t)nphi_all * (size_t)npts && k >= (size_t)nphi * (size_t)npts)
                continue; /* the principal planes added for the summary */
            fprintf(o.f, "%.6f,%.6f,%.9g,", p->theta_deg, p->phi_deg, freq);
            put_csv(o.f, db10(creal(p->co * conj(p->co))));
            fputc(',', o.f);
            put_csv(o.f, db10(creal(p->cx * conj(p->cx))));
            fprintf(o.f, ",%.9g,%.9g,%.9g,%.9g\n", creal(p->co), cimag(p->co), creal(p->cx), cimag(p->cx));
        }
        if ((st = gs_outfile_commit(&o, &err)))
            goto fail;
    }

    /* the summary */
    {
        size_t pk = 0, nall = ndir;
        double gpk = -1, xpk = 0, g_unb, eps_pol, eps_blk, eps_ap, eps_t, area, hp[2], sl[2];
        double complex eu[3];
        int pl;
        for (k = 0; k < nall; k++) {
            double g = creal(pts[k].co * conj(pts[k].co)) + creal(pts[k].cx * conj(pts[k].cx));
            if (g > gpk)
                gpk = g, pk = k;
            if (creal(pts[k].cx * conj(pts[k].cx)) > xpk)
                xpk = creal(pts[k].cx * conj(pts[k].cx));
        }
        if ((st = gs_antenna_field(&ant, &dirs[pk], 1, 0, 1, GS_ANT_C, 1, eu, &err)))
            goto fail;
        g_unb = gs_ant_gain(eu);
        eps_blk = g_unb > 0 ? gpk / g_unb : 0;
        eps_pol = gs_antenna_eps_pol(&ant);
        area = refl.aperture_m2 > 0 ? refl.aperture_m2 : ant.aperture_m2;
        eps_ap = gpk / (4 * GS_PI * area / (lambda * lambda));
        eps_t = eps_ap / (ant.eps_s * eps_pol * eps_blk);
        for (pl = 0; pl < 2; pl++) {
            double *tt = malloc((size_t)npts * sizeof *tt), *gg = malloc((size_t)npts * sizeof *gg);
            int ci = -1;
            hp[pl] = sl[pl] = NAN;
            for (i = 0; i < nphi_all; i++)
                if ((pl == 0 && fmod(fabs(phis[i]), 360.0) == 0) || (pl == 1 && phis[i] == 90))
                    ci = i;
            if (tt && gg && ci >= 0) {
                long j;
                for (j = 0; j < npts; j++) {
                    ant_point *p = &pts[(size_t)ci * (size_t)npts + (size_t)j];
                    tt[j] = p->theta_deg;
                    gg[j] = db10(creal(p->co * conj(p->co)));
                    if (!isfinite(gg[j]))
                        gg[j] = -400;
                }
                gs_ant_cut_figures(tt, gg, (size_t)npts, &hp[pl], &sl[pl]);
            }
            free(tt);
            free(gg);
        }
        {
            double pt = pts[pk].t_rad * 180 / GS_PI, pp = fmod(pts[pk].p_rad * 180 / GS_PI + 360, 360);
            double xdb = db10(xpk) - db10(creal(pts[pk].co * conj(pts[pk].co)));
            printf("antenna: %s, feed %s at (%g, %g, %g), %g Hz (lambda %g m)\n", rs ? rs : ms, fs, at.x, at.y, at.z,
                   freq, lambda);
            if (ant.nviews > 1)
                printf("feed's view: a cube map, %d faces of %dx%d pixels, %zu on the reflector, %llu triangles set "
                       "up\n",
                       ant.nviews, ant.view.width, ant.view.height, ant.px.n, (unsigned long long)ant.st_refl.tris_setup);
            else
                printf("feed's view: %dx%d pixels, %zu on the reflector, %llu triangles set up\n", ant.view.width,
                       ant.view.height, ant.px.n, (unsigned long long)ant.st_refl.tris_setup);
            printf("directivity     %.3f dBi\n", db10(gpk));
            printf("gain            %.3f dBi\n", db10(gpk));
            printf("efficiencies    spillover %.4f  taper %.4f  polarisation %.4f  blockage %.4f  aperture %.4f\n",
                   ant.eps_s, eps_t, eps_pol, eps_blk, eps_ap);
            printf("pointing        theta %.3f deg  phi %.3f deg\n", pt, pp);
            printf("hpbw            phi 0: %.4f deg  phi 90: %.4f deg\n", hp[0], hp[1]);
            printf("first sidelobe  phi 0: %.2f dB  phi 90: %.2f dB\n", sl[0], sl[1]);
            printf("cross-pol peak  %.2f dB (below the co-polar peak)\n", xdb);
            if (cli_get(cmd, "json")) {
                gs_outfile o;
                if ((st = gs_outfile_open(&o, cli_get(cmd, "json"), &err)))
                    goto fail;
                fputs("{\n  \"directivity_dbi\": ", o.f);
                put_num(o.f, db10(gpk));
                fputs(",\n  \"gain_dbi\": ", o.f);
                put_num(o.f, db10(gpk));
                fputs(",\n  \"eff_spillover\": ", o.f);
                put_num(o.f, ant.eps_s);
                fputs(",\n  \"eff_taper\": ", o.f);
                put_num(o.f, eps_t);
                fputs(",\n  \"eff_pol\": ", o.f);
                put_num(o.f, eps_pol);
                fputs(",\n  \"eff_block\": ", o.f);
                put_num(o.f, eps_blk);
                fputs(",\n  \"eff_aperture\": ", o.f);
                put_num(o.f, eps_ap);
                fputs(",\n  \"pointing_theta_deg\": ", o.f);
                put_num(o.f, pt);
                fputs(",\n  \"pointing_phi_deg\": ", o.f);
                put_num(o.f, pp);
                fputs(",\n  \"hpbw_deg\": {\"phi0\": ", o.f);
                put_num(o.f, hp[0]);
                fputs(", \"phi90\": ", o.f);
                put_num(o.f, hp[1]);
                fputs("},\n  \"sll_db\": {\"phi0\": ", o.f);
                put_num(o.f, sl[0]);
                fputs(", \"phi90\": ", o.f);
                put_num(o.f, sl[1]);
                fputs("},\n  \"xpol_peak_db\": ", o.f);
                put_num(o.f, xdb);
                fputs("\n}\n", o.f);
                if ((st = gs_outfile_commit(&o, &err)))
                    goto fail;
            }
        }
        if (cli_get(cmd, "plot")) {
            gs_plot_series ser[2 * ANT_MAX_PHI];
            char labels[2 * ANT_MAX_PHI][48];
            double *xs = malloc((size_t)npts * sizeof *xs), *ys = malloc(2 * (size_t)nphi * (size_t)npts * sizeof *ys);
            long j;
            if (!xs || !ys) {
                free(xs);
                free(ys);
                st = gs_err_set(&err, GS_ERR_NOMEM, "plot: out of memory");
                goto fail;
            }
            for (j = 0; j < npts; j++)
                xs[j] = pts[j].theta_deg;
            for (i = 0; i < nphi; i++) {
                for (j = 0; j < npts; j++) {
                    ant_point *p = &pts[(size_t)i * (size_t)npts + (size_t)j];
                    ys[(2 * (size_t)i) * (size_t)npts + (size_t)j] = db10(creal(p->co * conj(p->co)));
                    ys[(2 * (size_t)i + 1) * (size_t)npts + (size_t)j] = db10(creal(p->cx * conj(p->cx)));
                }
                snprintf(labels[2 * i], sizeof labels[0], "co, phi = %g deg", phis[i]);
                snprintf(labels[2 * i + 1], sizeof labels[0], "cross, phi = %g deg", phis[i]);
                ser[2 * i].label = labels[2 * i];
                ser[2 * i + 1].label = labels[2 * i + 1];
                ser[2 * i].n = ser[2 * i + 1].n = (size_t)npts;
                ser[2 * i].x = ser[2 * i + 1].x = xs;
                ser[2 * i].y = ys + (2 * (size_t)i) * (size_t)npts;
                ser[2 * i + 1].y = ys + (2 * (size_t)i + 1) * (size_t)npts;
            }
            st = gs_plot_svg(cli_get(cmd, "plot"), "antenna pattern (Ludwig 3)", "theta, deg", "gain, dBi", ser,
                             2 * (size_t)nphi, &err);
            free(xs);
            free(ys);
            if (st)
                goto fail;
        }
        if (cli_get(cmd, "map")) {
            size_t base = (size_t)nphi_all * (size_t)npts, q, nn = (size_t)nuv * (size_t)nuv;
            double *g = malloc(nn * sizeof *g);
            if (!g) {
                st = gs_err_set(&err, GS_ERR_NOMEM, "map: out of memory");
                goto fail;
            }
            for (q = 0; q < nn; q++)
                g[q] = db10(creal(pts[base + q].co * conj(pts[base + q].co)));
            st = write_map(cli_get(cmd, "map"), g, (int)nuv, sin(fmin(theta_max, 90) * GS_PI / 180), db10(gpk), &err);
            free(g);
            if (st)
                goto fail;
        }
    }
    goto done;
fail:
    rc = cli_fail(st, &err);
done:
    free(dirs);
    free(E);
    free(pts);
    if (ant_ok)
        gs_antenna_release(&ant);
    if (feed_ok)
        gs_feed_release(&feed);
    (void)have_refl;
    gs_mesh_release(&rmesh);
    gs_mesh_release(&bmesh);
    return rc;
}
