/* grecosim model build|check: a NURBS model file (.gsm model file or IGES) written out as IGES,
 * STL or OBJ, or checked (faces, volume, area, open edges, the tessellation's tolerance). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "grecosim/csg.h"
#include "grecosim/file.h"
#include "grecosim/load.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"

static cli_opt model_opts[] = {
    {"sub", "build|check|csg", "what to do (given as the word after 'model')", NULL, NULL},
    {"a", "SOLID", "csg: the first solid: a built-in target spec (with placement keys) or a .gsm/.igs file", NULL,
     NULL},
    {"b", "SOLID", "csg: the second solid (as --a)", NULL, NULL},
    {"op", "OP", "csg: union, difference (a - b) or intersection", NULL, NULL},
    {"eps", "E", "csg: the intersection curves' tolerance, m (default 1e-7 of... see the text: 1e-7 m)", NULL, NULL},
    {"file", "FILE", "the model: .gsm (model file, docs/modelling.md) or .igs/.iges (given after the subcommand)",
     NULL, NULL},
    {"out", "FILE", "build: output .igs/.iges (IGES 5.3, exact NURBS), .stl (binary) or .obj (triangles)", NULL, NULL},
    {"chord", "M", "tessellation chordal error, m (default wavelength/300 with --freq, else size/2000)", NULL, NULL},
    {"freq", "F", "tessellate for this frequency, Hz (chord wavelength/300)", NULL, NULL},
    {"json", NULL, "check: one JSON object instead of the text report", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_model = {
    "model",
    "build FILE --out X.igs|X.stl|X.obj [--chord M | --freq F]  |  model check FILE [--json] [--chord M | --freq F]\n"
    "                      |  model csg --a SOLID --b SOLID --op union|difference|intersection --out X.igs [--eps E]",
    "build a model file into IGES/STL/OBJ, or check it (volume, area, watertightness)",
    "FILE is a grecosim model file (.gsm: curves of the appendix 2A types, patches, revolutions,\n"
    "extrusions, ruled, skinned and swept surfaces, caps, boxes, built-in targets, and the parts placed\n"
    "from them with their materials; docs/modelling.md) or an IGES file.  'build' writes the NURBS model\n"
    "exactly as IGES, or its tessellation (as rcs would make it) as STL or OBJ, atomically.  'check'\n"
    "tessellates it and reports faces, trimmed faces, triangles, the volume (divergence theorem) and area\n"
    "of the tessellation, its open edges (by position, not used by exactly two triangles in opposite\n"
    "directions; 0: watertight), the chordal tolerance used and the measured chordal error; --json gives\n"
    "volume_m3, area_m2, open_edges, faces, tolerance_m (and more).\n"
    "Errors in the file are one line 'FILE:LINE: what', exit status 2.\n"
    "'csg' does one boolean of two closed solids (built-in target specs or model files) with trimming\n"
    "curves from the surface/surface intersection within --eps (default 1e-7 m) and writes the trimmed\n"
    "NURBS result as IGES (144/142); supported: untrimmed faces meeting along closed loops inside both\n"
    "faces' domains (docs/modelling.md); other cases are refused with the reason, exit 2.",
    model_opts,
    cmd_model};

static gs_status write_mesh(const char *out, const gs_mesh *m, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    if (gs_path_has_ext(out, ".obj"))
        return gs_obj_write(out, m, err);
    /* gs_stl_write writes by name: the temporary, then the rename */
    if ((st = gs_outfile_open(&o, out, err)))
        return st;
    if ((st = gs_stl_write(o.tmp, m, err))) {
        gs_outfile_abort(&o);
        return gs_err_set(err, st, "%s: could not write the STL", out);
    }
    if ((st = gs_outfile_commit(&o, err)))
        gs_outfile_abort(&o);
    return st;
}

/* A csg operand: a model file by its extension, else a built-in target's NURBS form. */
static gs_status csg_solid(const char *what, gs_nurbs_model *md, gs_err *err)
{
    if (gs_is_nurbs_path(what))
        return gs_nurbs_file_read(what, md, cli_iges_warn, NULL, err);
    return gs_target_build_nurbs(what, md, err);
}

static int model_csg(cli_cmd *cmd)
{
    const char *sa = cli_get(cmd, "a"), *sb = cli_get(cmd, "b"), *so = cli_get(cmd, "op"), *out = cli_get(cmd, "out");
    gs_nurbs_model a, b, r;
    gs_csg_report rep;
    gs_csg_op op;
    gs_err err = {{0}};
    gs_status st;
    double eps = 1e-7;
    int rc;
    if (!sa || !sb || !so || !out)
        return cli_usage_error("model csg: give --a SOLID --b SOLID --op union|difference|intersection --out X.igs");
    if (gs_csg_op_parse(so, &op))
        return cli_usage_error("model csg: --op '%s': expected union, difference or intersection", so);
    if (!gs_is_iges_path(out))
        return cli_usage_error("model csg: --out %s: the result is written as IGES (.igs, .iges)", out);
    if ((rc = cli_double(cmd, "eps", 1e-7, 1, &eps)))
        return rc;
    gs_nurbs_model_init(&a);
    gs_nurbs_model_init(&b);
    gs_nurbs_model_init(&r);
    if (!(st = csg_solid(sa, &a, &err)) && !(st = csg_solid(sb, &b, &err)) &&
        !(st = gs_csg(&a, &b, op, eps, &r, &rep, &err)) && !(st = gs_iges_write(out, &r, &err)))
        printf("wrote %s: %d faces (%d of %d pieces kept), %d intersection loops of %zu points within %g m "
               "(measured %.3g m)\n",
               out, r.nfaces, rep.faces_out, rep.faces_in, rep.loops, rep.loop_points, eps, rep.max_err_m);
    gs_nurbs_model_release(&a);
    gs_nurbs_model_release(&b);
    gs_nurbs_model_release(&r);
    return st ? cli_fail(st, &err) : CLI_EXIT_OK;
}

int cmd_model(cli_cmd *cmd)
{
    const char *sub = cli_get(cmd, "sub"), *file = cli_get(cmd, "file"), *out = cli_get(cmd, "out");
    gs_nurbs_model md;
    gs_mesh mesh;
    gs_tess_report rep;
    gs_err err = {{0}};
    gs_status st;
    double freq = 0, chord = 0;
    int rc, build;
    if (sub && strcmp(sub, "csg") == 0) {
        if (file)
            return cli_usage_error("model csg: the solids go with --a and --b");
        return model_csg(cmd);
    }
    if (!sub || (strcmp(sub, "build") != 0 && strcmp(sub, "check") != 0))
        return cli_usage_error("model: expected 'model build FILE ...', 'model check FILE ...' or 'model csg ...'");
    if (cli_get(cmd, "a") || cli_get(cmd, "b") || cli_get(cmd, "op") || cli_get(cmd, "eps"))
        return cli_usage_error("model %s: --a, --b, --op and --eps go with 'model csg'", sub);
    build = strcmp(sub, "build") == 0;
    if (!file)
        return cli_usage_error("model %s: give the model file", sub);
    if (!gs_is_nurbs_path(file))
        return cli_usage_error("model %s: %s: expected a .gsm model file or an IGES file (.igs, .iges)", sub, file);
    if ((rc = cli_double(cmd, "freq", 0, 1, &freq)) || (rc = cli_double(cmd, "chord", 0, 1, &chord)))
        return rc;
    if (build) {
        if (!out)
            return cli_usage_error("model build: give the output: --out X.igs, X.stl or X.obj");
        if (!gs_is_iges_path(out) && !gs_path_has_ext(out, ".stl") && !gs_path_has_ext(out, ".obj"))
            return cli_usage_error("model build: --out %s: unknown output format (expected .igs, .iges, .stl or .obj)",
                                   out);
        if (cli_get(cmd, "json"))
            return cli_usage_error("model build: --json goes with 'model check'");
        if (gs_is_iges_path(out) && (cli_get(cmd, "chord") || cli_get(cmd, "freq")))
            return cli_usage_error("model build: --chord and --freq go with STL or OBJ output (IGES is exact)");
    } else if (out) {
        return cli_usage_error("model check: --out goes with 'model build'");
    }
    gs_nurbs_model_init(&md);
    gs_mesh_init(&mesh);
    memset(&rep, 0, sizeof rep);
    if ((st = gs_nurbs_file_read(file, &md, cli_iges_warn, NULL, &err)))
        goto done;
    if (build && gs_is_iges_path(out)) {
        if (!(st = gs_iges_write(out, &md, &err)))
            printf("wrote %s: IGES 5.3 in metres, %d faces, %d materials\n", out, md.nfaces, md.nmats);
        goto done;
    }
    chord = gs_load_nurbs_chord(&md, chord, freq);
    if ((st = gs_nurbs_model_tessellate(&md, chord, &mesh, &rep, &err)))
        goto done;
    if (build) {
        if (!(st = write_mesh(out, &mesh, &err)))
            printf("wrote %s: %zu triangles, %zu vertices, chord %.6g m\n", out, mesh.nfaces, mesh.nverts, chord);
        goto done;
    }
    {
        size_t open = gs_mesh_open_edges(&mesh), i;
        int f, trimmed = 0;
        double vol = gs_mesh_volume(&mesh), area = gs_mesh_area(&mesh);
        if (open == (size_t)-1) {
            st = gs_err_set(&err, GS_ERR_NOMEM, "model check: out of memory");
            goto done;
        }
        for (f = 0; f < md.nfaces; f++)
            trimmed += md.faces[f].nloops > 0;
        if (cli_get(cmd, "json")) {
            printf("{\"file\": \"");
            for (i = 0; file[i]; i++)
                printf(file[i] == '"' || file[i] == '\\' ? "\\%c" : "%c", file[i]);
            printf("\", \"faces\": %d, \"trimmed_faces\": %d, \"materials\": %d, \"triangles\": %zu, "
                   "\"volume_m3\": %.12g, \"area_m2\": %.12g, \"open_edges\": %zu, \"watertight\": %s, "
                   "\"tolerance_m\": %.6g, \"max_err_m\": %.6g}\n",
                   md.nfaces, trimmed, md.nmats, mesh.nfaces, vol, area, open, open ? "false" : "true", chord,
                   rep.max_err_m);
        } else {
            printf("%s: %d faces (%d trimmed), %d materials\n", file, md.nfaces, trimmed, md.nmats);
            printf("tessellation: chord %.6g m (measured max error %.6g m), %zu triangles, %zu vertices\n", chord,
                   rep.max_err_m, mesh.nfaces, mesh.nverts);
            printf("volume %.12g m^3, area %.12g m^2 (of the tessellation)\n", vol, area);
            printf("open edges %zu: %s\n", open, open ? "not watertight" : "watertight");
        }
    }
done:
    gs_mesh_release(&mesh);
    gs_nurbs_model_release(&md);
    return st ? cli_fail(st, &err) : CLI_EXIT_OK;
}
