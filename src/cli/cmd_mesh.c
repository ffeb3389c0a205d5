/* grecosim mesh: an occupancy grid (voxels) of a closed model for FDTD and CG-FFT, or a surface
 * mesh with a largest edge for MoM. */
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
    {"voxel", "SIZE", "an occupancy grid of voxels of this edge, m", NULL, NULL},
    {"octree", NULL, "with --voxel: write the grid as an octree (text: one leaf a line, surface cells refined to "
     "single voxels) instead of the grid",
     NULL, NULL},
    {"surface", NULL, "a surface mesh instead, with edges of at most --max-edge", NULL, NULL},
    {"max-edge", "L", "--surface: the largest edge, m (e.g. wavelength/10 for RWG functions)", NULL, NULL},
    {"out", "FILE",
     "output: grid .raw (uint8 0/1, x fastest, then y, then z) or .h5 (HDF5, where built with it); surface "
     ".msh (Gmsh 2.2) or .nas/.bdf (NASTRAN)",
     NULL, NULL},
    {"chord", "M", "tessellation chordal error for NURBS models and targets, m (default voxel/100, max-edge/30)", NULL,
     NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_mesh = {
    "mesh",
    "(--model FILE | --target SPEC) (--voxel SIZE --out GRID.raw|GRID.h5 | --voxel SIZE --octree --out TREE.txt |\n"
    "                     --surface --max-edge L --out M.msh|M.nas) [--chord M]",
    "an occupancy grid for FDTD and CG-FFT, or a surface mesh for MoM",
    "Fill a regular grid of voxels of edge SIZE covering the model (one voxel to spare on every side):\n"
    "a voxel is 1 where its centre is inside, by the winding number of the model's closed tessellation\n"
    "(overlapping closed parts fill as their union; exact for the B-rep at every centre farther than the\n"
    "chord from the surface; docs/modelling.md).  Prints the grid's size, origin (the lowest corner) and\n"
    "filled volume.  .h5 holds the dataset \"occupancy\" (nz, ny, nx) with attributes voxel_m and origin_m.\n"
    "--octree: the grid as an octree over a cube of 2^L voxels, cells split only where they hold both\n"
    "inside and outside voxels (so down to single voxels at the surface), one leaf a line.\n"
    "--surface: the model's tessellation refined until no edge is longer than L (edges split at their\n"
    "midpoints, conforming), its vertices merged by position, written as Gmsh MSH 2.2 or NASTRAN bulk data\n"
    "(GRID*, CTRIA3; tags and PIDs = material id + 1).",
    mesh_opts,
    cmd_mesh};

int cmd_mesh(cli_cmd *cmd)
{
    const char *model = cli_get(cmd, "model"), *spec = cli_get(cmd, "target"), *out = cli_get(cmd, "out");
    double voxel = 0, chord = 0, max_edge = 0;
    int surface;
    gs_mesh m;
    gs_voxel_grid g;
    gs_err err = {{0}};
    gs_status st;
    int rc;
    if (!model == !spec)
        return cli_usage_error("mesh: give exactly one of --model FILE or --target SPEC");
    surface = cli_get(cmd, "surface") != NULL;
    if (surface) {
        if (cli_get(cmd, "voxel") || cli_get(cmd, "octree"))
            return cli_usage_error("mesh: give --voxel SIZE [--octree] or --surface --max-edge L, not both");
        if (!cli_get(cmd, "max-edge"))
            return cli_usage_error("mesh --surface: give the largest edge: --max-edge L (m)");
        if ((rc = cli_double(cmd, "max-edge", 0, 1, &max_edge)) ||
            (rc = cli_double(cmd, "chord", max_edge / 30, 1, &chord)))
            return rc;
        if (!out || (!gs_path_has_ext(out, ".msh") && !gs_path_has_ext(out, ".nas") && !gs_path_has_ext(out, ".bdf")))
            return cli_usage_error("mesh --surface: give the output: --out M.msh, M.nas or M.bdf");
    } else {
        if (!cli_get(cmd, "voxel"))
            return cli_usage_error("mesh: give the voxel size: --voxel SIZE (m), or --surface --max-edge L");
        if (cli_get(cmd, "max-edge"))
            return cli_usage_error("mesh: --max-edge goes with --surface");
        if ((rc = cli_double(cmd, "voxel", 0, 1, &voxel)) || (rc = cli_double(cmd, "chord", voxel / 100, 1, &chord)))
            return rc;
        if (!out)
            return cli_usage_error("mesh: give the output: --out GRID.raw or GRID.h5 (--octree: TREE.txt)");
        if (cli_get(cmd, "octree")) {
            if (!gs_path_has_ext(out, ".txt"))
                return cli_usage_error("mesh --octree: --out %s: the octree is text (TREE.txt)", out);
        } else if (!gs_path_has_ext(out, ".raw") && !gs_path_has_ext(out, ".h5"))
            return cli_usage_error("mesh: --out %s: unknown grid format (expected .raw or .h5)", out);
        if (gs_path_has_ext(out, ".h5") && !gs_voxel_have_hdf5())
            return cli_usage_error("mesh: --out %s: this build has no HDF5 (WITH_HDF5); write .raw", out);
    }
    gs_mesh_init(&m);
    gs_voxel_grid_init(&g);
    if (model && gs_is_nurbs_path(model))
        st = cli_load_iges(model, chord, 0, &m, NULL, NULL, &err);
    else if (model)
        st = gs_model_load(model, &m, &err);
    else
        st = gs_target_build(spec, chord, &m, &err);
    if (!st && surface) {
        gs_mesh fine;
        double longest = 0;
        size_t f, k;
        gs_mesh_init(&fine);
        if (!(st = gs_mesh_refine_edges(&m, max_edge, &fine, &err)))
            st = gs_surface_mesh_write(out, &fine, &err);
        for (f = 0; !st && f < fine.nfaces; f++)
            for (k = 0; k < 3; k++) {
                double l = gs_v3_norm(gs_v3_sub(fine.pos[fine.tri[f][k]], fine.pos[fine.tri[f][(k + 1) % 3]]));
                longest = l > longest ? l : longest;
            }
        if (!st)
            printf("wrote %s: %zu triangles, longest edge %.6g m (at most %g), area %.9g m^2, chord %.6g m\n", out,
                   fine.nfaces, longest, max_edge, gs_mesh_area(&fine), chord);
        gs_mesh_release(&fine);
        gs_mesh_release(&m);
        return st ? cli_fail(st, &err) : CLI_EXIT_OK;
    }
    if (!st && gs_mesh_open_edges(&m) != 0)
        st = gs_err_set(&err, GS_ERR_ARG, "mesh: %s: the model is not closed (%zu open edges): inside is undefined",
                        model ? model : spec, gs_mesh_open_edges(&m));
    if (!st)
        st = gs_voxelize(&m, voxel, &g, &err);
    if (!st && cli_get(cmd, "octree")) {
        size_t leaves = 0, inside = 0;
        if (!(st = gs_voxel_octree_write(out, &g, &leaves, &inside, &err)))
            printf("wrote %s: octree of %zu leaves (%zu inside) for %d x %d x %d voxels of %g m, %zu filled: %.9g m^3\n",
                   out, leaves, inside, g.nx, g.ny, g.nz, voxel, g.filled, (double)g.filled * voxel * voxel * voxel);
        gs_voxel_grid_release(&g);
        gs_mesh_release(&m);
        return st ? cli_fail(st, &err) : CLI_EXIT_OK;
    }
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
