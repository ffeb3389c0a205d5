/* grecosim info: what an OpenEXR file holds (channels, types, ranges, size), or what a model file
 * holds (IGES: faces, surfaces, loops, unit, and its tessellation's triangle count and measured
 * chordal error; STL/OBJ: triangles, vertices, bounds). */
#include <math.h>
#include <stdio.h>

#include "cli.h"
#include "grecosim/load.h"
#include "grecosim/exr.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"

static cli_opt info_opts[] = {
    {"file", "FILE.exr", "the OpenEXR file to describe (also accepted as the first argument)", NULL, NULL},
    {"model", "FILE", "a model to describe instead: .igs/.iges (IGES NURBS), .stl or .obj", NULL, NULL},
    CLI_UNIT_OPTS,
    {"chord", "M", "with an IGES model: chordal error of the tessellation, m (default size/2000)", NULL, NULL},
    {"freq", "F", "with an IGES model: tessellate for this frequency, Hz (chord wavelength/300)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_info = {"info",
                        "FILE.exr | --model FILE [--chord M | --freq F]",
                        "what an OpenEXR image or a model file (IGES, STL, OBJ) holds",
                        "Print the size of a scanline OpenEXR image (as written by render --exr or rcs --exr)\n"
                        "and, per channel, its name, stored type (float, half, uint) and the minimum and\n"
                        "maximum of its values over the image (NaNs are counted, not ranged).\n"
                        "With --model FILE.igs (or a first argument ending in .igs/.iges): the IGES file's unit,\n"
                        "entities, faces, surfaces and trimming loops, then its tessellation at --chord (or the\n"
                        "chord of --freq, or 1/2000 of the model's size): triangles, vertices and the measured\n"
                        "maximum chordal error.  With an .stl or .obj model: triangles, vertices and bounds.",
                        info_opts,
                        cmd_info};

static int info_iges(cli_cmd *cmd, const char *path)
{
    gs_nurbs_model md;
    gs_iges_info ii;
    gs_tess_report rep;
    gs_mesh mesh;
    gs_err err = {{0}};
    gs_status st;
    double chord = 0, freq = 0, t0;
    int f, k, loops = 0, trimmed = 0, surfaces = 0, rc;
    if ((rc = cli_double(cmd, "chord", 0, 1, &chord)) || (rc = cli_double(cmd, "freq", 0, 1, &freq)))
        return rc;
    if (chord > 0 && freq > 0)
        return cli_usage_error("info: give --chord or --freq, not both");
    gs_nurbs_model_init(&md);
    if ((st = gs_iges_read(path, &md, &ii, cli_iges_warn, NULL, &err)))
        return cli_fail(st, &err);
    for (f = 0; f < md.nfaces; f++) {
        loops += md.faces[f].nloops;
        trimmed += md.faces[f].nloops > 0;
        for (k = 0; k < f; k++)
            if (md.faces[k].surf_de == md.faces[f].surf_de && md.faces[f].surf_de)
                break;
        surfaces += k == f || !md.faces[f].surf_de;
    }
    printf("%s: IGES, model unit %.9g m, %d directory entries (%d of unsupported types ignored, %d blanked or "
           "dependent surfaces not rendered)\n", path, ii.unit_m, ii.entities, ii.skipped, ii.blanked);
    printf("  faces %d (%d trimmed), surfaces %d, trimming loops %d, materials %d, size %.6g m\n", md.nfaces, trimmed,
           surfaces, loops, md.nmats, gs_nurbs_model_size(&md));
    chord = gs_load_nurbs_chord(&md, chord, freq);
    gs_mesh_init(&mesh);
    t0 = cli_now();
    st = gs_nurbs_model_tessellate(&md, chord, &mesh, &rep, &err);
    gs_nurbs_model_release(&md);
    if (st) {
        gs_mesh_release(&mesh);
        return cli_fail(st, &err);
    }
    printf("  tessellation at chord %.6g m: %zu triangles, %zu vertices, measured max chordal error %.6g m "
           "(%.3f of the chord), %.2f s\n", chord, rep.ntris, rep.nverts, rep.max_err_m, rep.max_err_m / chord,
           cli_now() - t0);
    gs_mesh_release(&mesh);
    return CLI_EXIT_OK;
}

static int info_mesh(const cli_cmd *cmd, const char *path)
{
    gs_mesh m;
    gs_vec3 lo, hi;
    gs_err err = {{0}};
    gs_status st;
    double mul, div;
    gs_mesh_init(&m);
    if ((st = cli_model_unit(cmd, &mul, &div, &err)) ||
        (st = gs_load_target(NULL, path, 0, 0, mul, div, NULL, NULL, &m, &err)))
        return cli_fail(st, &err);
    gs_mesh_bounds(&m, &lo, &hi);
    printf("%s: mesh, %zu triangles, %zu vertices, %zu materials, bounds (%.6g, %.6g, %.6g) .. (%.6g, %.6g, %.6g) m\n",
           path, m.nfaces, m.nverts, m.nmats, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z);
    gs_mesh_release(&m);
    return CLI_EXIT_OK;
}

int cmd_info(cli_cmd *cmd)
{
    const char *path = cli_get(cmd, "file");
    gs_exr_image img;
    gs_err err = {{0}};
    gs_status st;
    int c;

    const char *model = cli_get(cmd, "model");
    if (path && model)
        return cli_usage_error("info: give FILE.exr or --model FILE, not both");
    if (!model && path && gs_is_iges_path(path))
        model = path;
    if (model) {
        if (gs_is_iges_path(model) && (cli_get(cmd, "unit") || cli_get(cmd, "scale")))
            return cli_usage_error("%s: an IGES file carries its own unit: give no --unit or --scale", model);
        return gs_is_iges_path(model) ? info_iges(cmd, model) : info_mesh(cmd, model);
    }
    if (cli_get(cmd, "chord") || cli_get(cmd, "freq"))
        return cli_usage_error("info: --chord and --freq go with --model FILE");
    if (!path)
        return cli_usage_error("info: give the file: grecosim info FILE.exr or grecosim info --model FILE");
    if ((st = gs_exr_read(path, &img, &err)))
        return cli_fail(st, &err);
    printf("%s: %d x %d pixels, %d channel%s\n", path, img.width, img.height, img.nchannels,
           img.nchannels == 1 ? "" : "s");
    printf("  %-12s %-6s %16s %16s\n", "channel", "type", "min", "max");
    for (c = 0; c < img.nchannels; c++) {
        const gs_exr_channel *ch = &img.channels[c];
        size_t i, n = (size_t)img.width * (size_t)img.height, nan = 0;
        float lo = INFINITY, hi = -INFINITY;
        for (i = 0; i < n; i++) {
            float x = ch->data[i];
            if (isnan(x)) {
                nan++;
                continue;
            }
            if (x < lo)
                lo = x;
            if (x > hi)
                hi = x;
        }
        if (nan == n)
            printf("  %-12s %-6s %16s %16s", ch->name, gs_exr_type_name(ch->type), "nan", "nan");
        else
            printf("  %-12s %-6s %16.9g %16.9g", ch->name, gs_exr_type_name(ch->type), (double)lo, (double)hi);
        if (nan)
            printf("   (%zu NaN)", nan);
        printf("\n");
    }
    gs_exr_image_release(&img);
    return CLI_EXIT_OK;
}
