/* grecosim render: one frame of the accelerator, written as images. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/run.h"
#include "cli.h"
#include "grecosim/exr.h"
#include "grecosim/io.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"

static cli_opt render_opts[] = {
    {"target", "SPEC", "built-in target, e.g. sphere:r=1 (see 'grecosim targets')", NULL, NULL},
    {"model", "FILE", "model file: .stl (ASCII or binary) or .obj (metres, or --unit), or .igs/.iges (IGES NURBS, its units)", NULL, NULL},
    CLI_UNIT_OPTS,
    {"trace", "FILE", "replay a recorded command stream instead (grecosim trace record)", NULL, NULL},
    {"theta", "T", "theta of the radar direction, degrees (default 0)", NULL, NULL},
    {"phi", "P", "phi of the radar direction, degrees (default 0)", NULL, NULL},
    {"freq", "F", "frequency, Hz: sizes pixels with --ppw and the chordal error (default: none)", NULL, NULL},
    {"ppw", "P", "pixels per wavelength at --freq (default 16)", NULL, NULL},
    {"res", "N", "pixels across the larger projected extent (default 512 without --freq)", NULL, NULL},
    {"max-res", "N", "largest image width or height, pixels (default 4096, at most 8192)", NULL, NULL},
    {"chord", "M", "chordal error of built-in targets and IGES models, m (default wavelength/300, or size/2000)", NULL, NULL},
    {"machine", "NAME|FILE", "accelerator description: a name (vgx: machines/vgx.ini in the data folders) or a file (default hw/machines/default.ini, built in)", NULL, NULL},
    {"renderer", "R", "fast (the functional path, default), sim (the cycle-level model) or osmesa (Mesa OpenGL)", NULL, NULL},
    {"colour", "FILE", "colour buffer (encoded normals): .ppm, or .png with libpng", NULL, NULL},
    {"depth", "FILE", "z-buffer as 16-bit grey (near bright): .pgm, or .png with libpng", NULL, NULL},
    {"exr", "FILE.exr", "float OpenEXR: N.x N.y N.z (decoded normal), Z (height, m), A (coverage), top row first", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_render = {"render",
                          "(--target SPEC | --model FILE | --trace FILE) [--theta T --phi P]\n"
                          "                       [--freq F --ppw P | --res N] [--colour FILE] [--depth FILE] [--exr FILE.exr]",
                          "one frame of the accelerator as images (colour = normals, depth)",
                          "Render one frame as the radar sees it and write the read-back colour buffer\n"
                          "(colour = 0.5 + 0.5 n of the screen-space normal) and z-buffer as images.",
                          render_opts,
                          cmd_render};

/* The frame of a trace, on the functional interpreter or the cycle-level model. */
static gs_status replay(const char *path, const gs_machine *mach, int sim, gs_frame *fb, gs_err *err)
{
    gs_cmdbuf b;
    gs_status st;
    gs_cmdbuf_init(&b);
    st = gs_trace_read(path, &b, err);
    if (!st) {
        if (sim) {
            gs_sim_stats ss;
            st = gs_sim_run(mach, &b, fb, &ss, NULL, err);
            if (!st)
                printf("simulated on %s: %llu cycles, %.6g s at %.6g Hz\n", ss.machine, (unsigned long long)ss.cycles,
                       ss.frame_s, ss.clock_hz);
        } else {
            st = gs_hw_execute(mach, &b, fb, NULL, err);
        }
    }
    gs_cmdbuf_release(&b);
    return st;
}

int cmd_render(cli_cmd *cmd)
{
    gs_mesh mesh;
    gs_machine mach;
    gs_err err = {{0}};
    gs_status st;
    gs_view v;
    gs_frame fb = {0};
    gs_render_stats stats;
    gs_renderer_fn render;
    double freq = 0;
    int capped = 0, rc, sim;
    const char *col = cli_get(cmd, "colour"), *dep = cli_get(cmd, "depth"), *trace = cli_get(cmd, "trace");
    const char *exr = cli_get(cmd, "exr");

    if ((rc = cli_renderer(cmd, &render)))
        return rc;
    sim = render == gs_render_sim;
    if (cli_get(cmd, "freq") && (rc = cli_double(cmd, "freq", 0, 1, &freq)))
        return rc;
    if (!col && !dep && !exr)
        return cli_usage_error("render: give --colour FILE, --depth FILE and/or --exr FILE.exr");
    if (exr && !gs_path_has_ext(exr, ".exr"))
        return cli_usage_error("--exr: '%s' must end in .exr", exr);
    if (exr && !gs_exr_available())
        return cli_usage_error("--exr: this build has no OpenEXR (install libopenexr-dev)");
    if (col && !gs_path_has_ext(col, ".ppm") && !gs_path_has_ext(col, ".png"))
        return cli_usage_error("--colour: '%s' must end in .ppm or .png", col);
    if (dep && !gs_path_has_ext(dep, ".pgm") && !gs_path_has_ext(dep, ".png"))
        return cli_usage_error("--depth: '%s' must end in .pgm or .png", dep);
    if (!gs_image_have_png() && ((col && gs_path_has_ext(col, ".png")) || (dep && gs_path_has_ext(dep, ".png"))))
        return cli_usage_error("render: this build has no PNG support (libpng missing); use .ppm/.pgm");
    if (trace && (cli_get(cmd, "target") || cli_get(cmd, "model")))
        return cli_usage_error("render: --trace replays a recorded frame: give no --target or --model");
    if ((st = cli_load_machine(cmd, &mach, &err)))
        return cli_fail(st, &err);
    gs_mesh_init(&mesh);
    rc = CLI_EXIT_OK;
    memset(&stats, 0, sizeof stats);
    if (trace) {
        if ((st = replay(trace, &mach, sim, &fb, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
    } else {
        if ((st = cli_load_target(cmd, freq, &mesh, &err)) || (st = cli_view(cmd, &mesh, 512, &v, &capped, &err)) ||
            (st = render(&mach, &mesh, &v, &fb, &stats, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
        if (capped)
            cli_warn("image capped at --max-res pixels");
    }
    if (col && (st = gs_image_write_colour(col, &fb, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    if (dep && (st = gs_image_write_depth(dep, &fb, &err))) {
        if (col)
            remove(col);
        rc = cli_fail(st, &err);
        goto done;
    }
    /* a replayed trace has no view: N and A only */
    if (exr && (st = gs_exr_write_frame(exr, &fb, trace ? NULL : &v, NULL, &err))) {
        if (col)
            remove(col);
        if (dep)
            remove(dep);
        rc = cli_fail(st, &err);
        goto done;
    }
    {
        size_t p, cov = 0, n = (size_t)fb.width * fb.height;
        for (p = 0; p < n; p++)
            cov += gs_frame_covered(&fb, p);
        if (trace) {
            printf("%d x %d pixels, %zu covered (replayed %s)\n", fb.width, fb.height, cov, trace);
        } else {
            printf("%d x %d pixels of %.6g m, %zu covered; %zu triangles, %llu set up, %llu fragments\n", fb.width,
                   fb.height, v.pixel_m, cov, mesh.nfaces, (unsigned long long)stats.tris_setup,
                   (unsigned long long)stats.fragments);
            printf("depth range %.6g .. %.6g m toward the radar, %d-bit z, %d-bit colour\n", v.hmin_m, v.hmax_m, fb.z_bits,
                   fb.colour_bits);
            if (sim)
                printf("simulated on %s: %llu cycles, %.6g s\n", mach.name, (unsigned long long)stats.sim_cycles,
                       stats.sim_frame_s);
        }
        if (col)
            printf("wrote %s\n", col);
        if (dep)
            printf("wrote %s\n", dep);
        if (exr)
            printf("wrote %s%s\n", exr, trace ? " (no Z: a replayed trace has no view)" : "");
    }
done:
    gs_frame_release(&fb);
    gs_mesh_release(&mesh);
    return rc;
}
