/* grecosim convert: a model or a built-in target to IGES (trimmed NURBS) or STL (triangles). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "grecosim/io.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"

static cli_opt convert_opts[] = {
    {"model", "FILE", "input model: .igs/.iges (IGES NURBS), .stl or .obj", NULL, NULL},
    CLI_UNIT_OPTS,
    {"target", "SPEC", "input built-in target (see 'grecosim targets'); IGES output needs its NURBS form", NULL, NULL},
    {"out", "FILE", "output: .igs/.iges (IGES 5.3, metres) or .stl (binary STL, metres)", NULL, NULL},
    {"chord", "M", "STL output: chordal error of the tessellation, m (default wavelength/300 with --freq, else size/2000)",
     NULL, NULL},
    {"freq", "F", "STL output: tessellate for this frequency, Hz (chord wavelength/300)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_convert = {
    "convert",
    "(--model FILE | --target SPEC) --out FILE.igs|FILE.stl [--chord M | --freq F]",
    "write a model or built-in target as IGES (NURBS) or STL (triangles)",
    "Convert a model file or a built-in target.  IGES output (.igs, .iges) writes the trimmed NURBS model\n"
    "exactly (128 surfaces, 126 parameter-space trimming curves in 142s, 144 trimmed surfaces, 314 colours\n"
    "for materials; docs/iges.md); it needs a NURBS input: an IGES file, or a built-in target that has an\n"
    "exact NURBS form (gs_target_build_nurbs).  STL output tessellates any input as rcs would (--chord, or\n"
    "the chord of --freq, or 1/2000 of the size).  The output is written atomically: on any error no file\n"
    "is left.",
    convert_opts,
    cmd_convert};

/* The mesh written as binary STL under path, atomically. */
static gs_status write_stl(const char *path, const gs_mesh *m, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    if ((st = gs_outfile_open(&o, path, err)))
        return st;
    /* gs_stl_write writes the temporary by name; the open stream holds nothing, commit renames */
    if ((st = gs_stl_write(o.tmp, m, err))) {
        gs_outfile_abort(&o);
        /* the message names the temporary: name the output instead */
        return gs_err_set(err, st, "%s: could not write the STL", path);
    }
    if ((st = gs_outfile_commit(&o, err)))
        gs_outfile_abort(&o);
    return st;
}

int cmd_convert(cli_cmd *cmd)
{
    const char *out = cli_get(cmd, "out"), *model = cli_get(cmd, "model"), *spec = cli_get(cmd, "target");
    gs_err err = {{0}};
    gs_status st;
    double freq = 0, chord = 0;
    int rc;
    if (!out)
        return cli_usage_error("convert: give the output file: --out FILE.igs or --out FILE.stl");
    if (!model == !spec)
        return cli_usage_error("convert: give exactly one of --model FILE or --target SPEC");
    if ((rc = cli_double(cmd, "freq", 0, 1, &freq)) || (rc = cli_double(cmd, "chord", 0, 1, &chord)))
        return rc;
    if (gs_is_iges_path(out)) {
        gs_nurbs_model md;
        int f, loops = 0;
        if (cli_get(cmd, "chord") || cli_get(cmd, "freq"))
            return cli_usage_error("convert: --chord and --freq go with STL output (IGES output is exact)");
        gs_nurbs_model_init(&md);
        if (model) {
            if (!gs_is_iges_path(model))
                return cli_usage_error("convert: %s: IGES output needs a NURBS model; a mesh (.stl, .obj) has none "
                                       "(write .stl instead)", model);
            st = gs_iges_read(model, &md, NULL, cli_iges_warn, NULL, &err);
        } else {
            st = gs_target_build_nurbs(spec, &md, &err);
        }
        if (!st)
            st = gs_iges_write(out, &md, &err);
        for (f = 0; f < md.nfaces; f++)
            loops += md.faces[f].nloops;
        if (!st)
            printf("wrote %s: IGES 5.3 in metres, %d faces, %d trimming loops, %d materials\n", out, md.nfaces, loops,
                   md.nmats);
        gs_nurbs_model_release(&md);
        return st ? cli_fail(st, &err) : CLI_EXIT_OK;
    }
    if (gs_path_has_ext(out, ".stl")) {
        gs_mesh mesh;
        gs_mesh_init(&mesh);
        st = cli_load_target(cmd, freq, &mesh, &err);
        if (!st)
            st = write_stl(out, &mesh, &err);
        if (!st)
            printf("wrote %s: binary STL, %zu triangles, %zu vertices\n", out, mesh.nfaces, mesh.nverts);
        gs_mesh_release(&mesh);
        return st ? cli_fail(st, &err) : CLI_EXIT_OK;
    }
    return cli_usage_error("convert: --out %s: unknown output format (expected .igs, .iges or .stl)", out);
}
