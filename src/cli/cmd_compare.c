/* grecosim compare: two renderers on the same view, pixel by pixel and in RCS. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/run.h"
#include "cli.h"
#include "grecosim/io.h"
#include "grecosim/osmesa.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"

/* Declared here until cli.h lists them (the lead wires the command into main.c). */

static cli_opt compare_opts[] = {
    {"target", "SPEC", "built-in target, e.g. sphere:r=1 (see 'grecosim targets')", NULL, NULL},
    {"model", "FILE", "model file: .stl or .obj (metres, or --unit), or .igs/.iges (IGES NURBS, its units)", NULL, NULL},
    CLI_UNIT_OPTS,
    {"theta", "T", "theta of the radar direction, degrees (default 0)", NULL, NULL},
    {"phi", "P", "phi of the radar direction, degrees (default 0)", NULL, NULL},
    {"freq", "F", "frequency of the RCS, Hz; sizes pixels with --ppw (default 10e9, pixels from --res)", NULL, NULL},
    {"ppw", "P", "pixels per wavelength at --freq (default 16)", NULL, NULL},
    {"res", "N", "pixels across the larger projected extent (default 256 without --freq)", NULL, NULL},
    {"max-res", "N", "largest image width or height, pixels (default 4096, at most 8192)", NULL, NULL},
    {"chord", "M", "chordal error of built-in targets, m (default wavelength/300, or size/2000)", NULL, NULL},
    {"machine", "NAME|FILE", "accelerator description: a name (vgx: machines/vgx.ini in the data folders) or a file (default hw/machines/default.ini, built in)", NULL, NULL},
    {"a", "R", "first renderer: fast, sim, osmesa or osmesa-gl (default fast)", NULL, NULL},
    {"b", "R", "second renderer: fast, sim, osmesa or osmesa-gl (default osmesa)", NULL, NULL},
    CLI_TERM_OPTS,
    {"json", "FILE", "write the comparison as JSON", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_compare = {
    "compare",
    "(--target SPEC | --model FILE) --theta T --phi P [--freq F] [--res N] --a R --b R\n"
    "                        [--machine NAME|FILE] [--json FILE]",
    "two renderers on the same view: coverage, depth, colour and RCS differences",
    "Render the same view with renderers A and B (fast, sim, osmesa: Mesa's OpenGL off-screen,\n"
    "fed the hardware's snapped vertices; osmesa-gl: object metres through GL's own matrices) and\n"
    "report pixels covered by each and by one only, colour differences per channel and PSNR,\n"
    "depth differences in LSB where both cover, and the RCS (VV and HH, the rcs command's chain:\n"
    "tangent-plane sum, silhouette, sub-pixel edges and edge currents, or as the chain flags say)\n"
    "of both frames with the difference in dB; side A equals 'grecosim rcs' at the same aspect.  Pixels covered by\n"
    "one only come from edge-ownership ties and sub-pixel rounding at the silhouette; depth\n"
    "differences of a few LSB from llvmpipe's float depth plane (grecosim's is exact integer).",
    compare_opts,
    cmd_compare};

static int compare_renderer(const char *what, const char *r, gs_renderer_fn *fn)
{
    if (strcmp(r, "fast") == 0)
        *fn = gs_render_fast;
    else if (strcmp(r, "sim") == 0)
        *fn = gs_render_sim;
    else if (strcmp(r, "osmesa") == 0)
        *fn = gs_render_osmesa;
    else if (strcmp(r, "osmesa-gl") == 0)
        *fn = gs_render_osmesa_gl;
    else
        return cli_usage_error("--%s: unknown renderer '%s' (fast, sim, osmesa or osmesa-gl)", what, r);
    return 0;
}

static double sigma_of(const gs_rcs_row *r, gs_pol p)
{
    double complex x = r->S.s[p];
    return creal(x) * creal(x) + cimag(x) * cimag(x);
}

static void say_warning(const char *text, void *ud)
{
    (void)ud;
    cli_warn("%s", text);
}

/* A number for JSON: null where not finite. */
static void json_num(FILE *f, const char *key, double x, int last)
{
    if (isfinite(x))
        fprintf(f, "  \"%s\": %.10g%s\n", key, x, last ? "" : ",");
    else
        fprintf(f, "  \"%s\": null%s\n", key, last ? "" : ",");
}

int cmd_compare(cli_cmd *cmd)
{
    gs_mesh mesh;
    gs_machine mach;
    gs_err err = {{0}};
    gs_status st;
    gs_frame_diff d;
    gs_renderer_fn ra, rb;
    gs_rcs_job ja, jb;
    gs_eval *ea = NULL, *eb = NULL;
    gs_rcs_row rowa, rowb;
    gs_rcs_times ta, tb;
    const gs_view *vp;
    const gs_frame *fa, *fb;
    const char *na = cli_get(cmd, "a") ? cli_get(cmd, "a") : "fast";
    const char *nb = cli_get(cmd, "b") ? cli_get(cmd, "b") : "osmesa";
    const char *json = cli_get(cmd, "json"), *fs = cli_get(cmd, "freq");
    double freq = 10e9, sa, sb, da, db, ddb, th, ph;
    int rc;

    if ((rc = compare_renderer("a", na, &ra)) || (rc = compare_renderer("b", nb, &rb)))
        return rc;
    if (fs && (gs_parse_freq(fs, &freq) || !(freq > 0)))
        return cli_usage_error("--freq: '%s' must be a positive frequency in Hz", fs);
    if ((st = cli_load_machine(cmd, &mach, &err)))
        return cli_fail(st, &err);
    gs_mesh_init(&mesh);
    gs_rcs_job_init(&ja, &mesh, &mach);
    if ((rc = cli_terms(cmd, &ja.terms)))
        return rc;
    ja.freq_hz = gs_sweep_point(freq);
    if ((st = cli_view_req(cmd, 256, &ja.req, &th, &ph, &err)) || (st = cli_load_target(cmd, fs ? freq : 0, &mesh, &err)))
        goto fail;
    /* an OSMesa context is current per thread: the frame-wide work on this one */
    if (strncmp(na, "osmesa", 6) == 0 || strncmp(nb, "osmesa", 6) == 0)
        ja.threads = 1;
    jb = ja;
    ja.render = ra;
    jb.render = rb;
    if ((st = gs_eval_open(&ea, &ja, &err)) || (st = gs_eval_open(&eb, &jb, &err)) ||
        (st = gs_eval_aspect(ea, th, ph, NULL, &rowa, &ta, &err)) ||
        (st = gs_eval_aspect(eb, th, ph, NULL, &rowb, &tb, &err)))
        goto fail;
    vp = gs_eval_view(ea);
    fa = gs_eval_frame(ea);
    fb = gs_eval_frame(eb);
    gs_aspect_measures_merge(&ta.meas, &tb.meas);
    gs_rcs_warnings(&ta.meas, say_warning, NULL);
    if (ta.capped)
        cli_warn("compare: image capped at %dx%d (%.3g pixels per wavelength)", vp->width, vp->height,
                 GS_C0 / freq / vp->pixel_m);
    if ((st = gs_frame_compare(fa, fb, &d, &err)))
        goto fail;
    sa = sigma_of(&rowa, GS_POL_VV);
    sb = sigma_of(&rowb, GS_POL_VV);
    da = gs_dbsm(sa);
    db = gs_dbsm(sb);
    ddb = (sa == sb) ? 0.0 : db - da;

    if (strncmp(na, "osmesa", 6) == 0 || strncmp(nb, "osmesa", 6) == 0)
        printf("Mesa: %s\n", gs_osmesa_version() ? gs_osmesa_version() : "(none)");
    printf("view: %dx%d pixels of %.4g m, theta %.6g, phi %.6g deg\n", vp->width, vp->height, vp->pixel_m, th, ph);
    printf("A = %s (z %d, colour %d bits), B = %s (z %d, colour %d bits)\n", na, fa->z_bits, fa->colour_bits, nb,
           fb->z_bits, fb->colour_bits);
    printf("covered: A %zu, B %zu, both %zu; only A %zu, only B %zu (%zu of them on both coverage edges)\n",
           d.covered_a, d.covered_b, d.both, d.only_a, d.only_b, d.only_edge);
    printf("depth where both cover (LSB of %d bits): max %.6g, mean %.4g; %zu pixels over 1 LSB, %zu over %g\n",
           d.depth_bits, d.depth_max_lsb, d.depth_mean_lsb, d.depth_over1, d.depth_over_float, GS_CMP_DEPTH_FLOAT_LSB);
    printf("colour where both cover (8-bit codes): max R %u G %u B %u, mean R %.4g G %.4g B %.4g; "
           "%zu pixels over 1 code; PSNR %.2f dB\n",
           d.colour_max[0], d.colour_max[1], d.colour_max[2], d.colour_mean[0], d.colour_mean[1], d.colour_mean[2],
           d.colour_over1, d.psnr_db);
    printf("RCS VV at %.6g Hz: A %.4f dBsm, B %.4f dBsm, B - A %.4f dB\n", freq, da, db, ddb);
    printf("RCS HH at %.6g Hz: A %.4f dBsm, B %.4f dBsm\n", freq, gs_dbsm(sigma_of(&rowa, GS_POL_HH)),
           gs_dbsm(sigma_of(&rowb, GS_POL_HH)));
    printf("where the rules differ: only-one pixels are edge-ownership ties and sub-pixel rounding at\n"
           "the silhouette; depth differences of a few LSB are llvmpipe's float plane evaluation\n"
           "(grecosim's is exact integer); colour differences of 1 code are rounding.\n");
    if (json) {
        gs_outfile o;
        if ((st = gs_outfile_open(&o, json, &err)))
            goto fail;
        fprintf(o.f, "{\n  \"a\": \"%s\",\n  \"b\": \"%s\",\n", na, nb);
        fprintf(o.f, "  \"width\": %d,\n  \"height\": %d,\n", vp->width, vp->height);
        fprintf(o.f, "  \"covered_a\": %zu,\n  \"covered_b\": %zu,\n  \"covered_both\": %zu,\n", d.covered_a,
                d.covered_b, d.both);
        fprintf(o.f, "  \"covered_only_a\": %zu,\n  \"covered_only_b\": %zu,\n  \"covered_only_edge\": %zu,\n",
                d.only_a, d.only_b, d.only_edge);
        fprintf(o.f, "  \"depth_bits\": %d,\n", d.depth_bits);
        json_num(o.f, "depth_max_lsb", d.depth_max_lsb, 0);
        json_num(o.f, "depth_mean_lsb", d.depth_mean_lsb, 0);
        fprintf(o.f, "  \"depth_over1\": %zu,\n", d.depth_over1);
        fprintf(o.f, "  \"colour_max\": [%u, %u, %u],\n", d.colour_max[0], d.colour_max[1], d.colour_max[2]);
        fprintf(o.f, "  \"colour_mean\": [%.6g, %.6g, %.6g],\n", d.colour_mean[0], d.colour_mean[1], d.colour_mean[2]);
        json_num(o.f, "psnr_db", d.psnr_db, 0);
        json_num(o.f, "freq_hz", freq, 0);
        {
            char w[256];
            gs_warn_join(ta.meas.warnings, "\", \"", w, sizeof w);
            fprintf(o.f, "  \"warnings\": [%s%s%s],\n", w[0] ? "\"" : "", w, w[0] ? "\"" : "");
        }
        json_num(o.f, "rcs_a_dbsm", da, 0);
        json_num(o.f, "rcs_b_dbsm", db, 0);
        json_num(o.f, "rcs_diff_db", ddb, 1);
        fprintf(o.f, "}\n");
        if ((st = gs_outfile_commit(&o, &err)))
            goto fail;
        printf("wrote %s\n", json);
    }
    gs_eval_close(ea);
    gs_eval_close(eb);
    gs_mesh_release(&mesh);
    return CLI_EXIT_OK;
fail:
    gs_eval_close(ea);
    gs_eval_close(eb);
    gs_mesh_release(&mesh);
    return cli_fail(st, &err);
}
