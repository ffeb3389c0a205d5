/* grecosim mesh: an occupancy grid (voxels) of a closed model for FDTD and CG-FFT. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "grecosim/file.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"
#include "grecosim/voxel.h"

static cli_opt mesh_opts[] = {
    {"model", "FILE", "the model: .gsm, .igs/.iges (tessellated at --chord), or a closed .stl/.obj mesh", NULL, NULL},
    {"target", "SPEC", "or a built-in target (see 'grecosim targets')", NULL, NULL},
    {"voxel", "SIZE", "voxel edge, m", NULL, NULL},
    {"out", "FILE", "output: .raw (uint8 0/1, x fastest, then y, then z) or .h5 (HDF5, where built with it)", NULL,
     NULL},
    {"chord", "M", "tessellation chordal error for NURBS models and targets, m (default voxel/100)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_mesh = {
    "mesh",
    "(--model FILE | --target SPEC) --voxel SIZE --out GRID.raw|GRID.h5 [--chord M]",
    "an occupancy grid (voxels inside the model) for FDTD and CG-FFT",
    "Fill a regular grid of voxels of edge SIZE covering the model (one voxel to spare on every side):\n"
    "a voxel is 1 where its centre is inside, by the winding number of the model's closed tessellation\n"
    "(overlapping closed parts fill as their union; exact for the B-rep at every centre farther than the\n"
    "chord from the surface; docs/modelling.md).  Prints the grid's size, origin (the lowest corner) and\n"
    "filled volume.  .h5 holds the dataset \"occupancy\" (nz, ny, nx) with attributes voxel_m and origin_m.",
    mesh_opts,
    cmd_mesh};

int cmd_mesh(cli_cmd *cmd)
{
    const char *model = cli_get(cmd, "model"), *spec = cli_get(cmd, "target"), *out = cli_get(cmd, "out");
    double voxel = 0, chord = 0;
    gs_mesh m;
    gs_voxel_grid g;
    gs_err err = {{0}};
    gs_status st;
    int rc;
    if (!model == !spec)
        return cli_usage_error("mesh: give exactly one of --model FILE or --target SPEC");
    if (!cli_get(cmd, "voxel"))
        return cli_usage_error("mesh: give the voxel size: --voxel SIZE (m)");
    if ((rc = cli_double(cmd, "voxel", 0, 1, &voxel)) || (rc = cli_double(cmd, "chord", voxel / 100, 1, &chord)))
        return rc;
    if (!out)
        return cli_usage_error("mesh: give the output: --out GRID.raw or GRID.h5");
    if (!gs_path_has_ext(out, ".raw") && !gs_path_has_ext(out, ".h5"))
        return cli_usage_error("mesh: --out %s: unknown grid format (expected .raw or .h5)", out);
    if (gs_path_has_ext(out, ".h5") && !gs_voxel_have_hdf5())
        return cli_usage_error("mesh: --out %s: this build has no HDF5 (WITH_HDF5); write .raw", out);
    gs_mesh_init(&m);
    gs_voxel_grid_init(&g);
    if (model && gs_is_nurbs_path(model))
        st = cli_load_iges(model, chord, 0, &m, NULL, NULL, &err);
    else if (model)
        st = gs_model_load(model, &m, &err);
    else
        st = gs_target_build(spec, chord, &m, &err);
    if (!st && gs_mesh_open_edges(&m) != 0)
        st = gs_err_set(&err, GS_ERR_ARG, "mesh: %s: the model is not closed (%zu open edges): inside is undefined",
                        model ? model : spec, gs_mesh_open_edges(&m));
    if (!st)
        st = gs_voxelize(&m, voxel, &g, &err);
    if (!st)
        st = gs_voxel_write(out, &g, &err);
    if (!st)
        printf("wrote %s: %d x %d x %d voxels of %g m, origin (%.9g, %.9g, %.9g) m, %zu filled: %.9g m^3\n", out, g.nx,
               g.ny, g.nz, voxel, g.origin.x, g.origin.y, g.origin.z, g.filled,
               (double)g.filled * voxel * voxel * voxel);
    gs_voxel_grid_release(&g);
    gs_mesh_release(&m);
    return st ? cli_fail(st, &err) : CLI_EXIT_OK;
}
