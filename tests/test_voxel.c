/* Occupancy grids (include/grecosim/voxel.h):
 *  - a unit cube of 12 triangles with voxels of 0.2 m: the rows of centres with y = z run exactly
 *    through the faces' diagonals (shared edges), the row (0, 0) through the face centres; the
 *    winding number with the symbolic perturbation must count every face once: exactly 125
 *    voxels (5 centres inside per axis);
 *  - the sphere r = 1 (built-in, tessellated at voxel/100): the filled volume against 4/3 pi r^3
 *    at voxels 0.2, 0.1, 0.05, 0.025 m, within the bound A sqrt(3) h (only voxels the surface
 *    crosses can be wrong, and their centres lie within sqrt(3) h / 2 of it), and converging;
 *  - two overlapping boxes in a model file fill as their union (winding number > 0), exactly;
 *  - .raw and .h5 output (read back with the HDF5 library where built with it), and the command's
 *    errors (exit 2). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef GS_HAVE_HDF5
#include <hdf5.h>
#endif

#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"
#include "grecosim/voxel.h"
#include "testutil.h"

int main(void)
{
    gs_mesh m;
    gs_voxel_grid g;
    gs_err e;
    double h, prev = 0;
    int k;
    gs_mesh_init(&m);
    gs_voxel_grid_init(&g);
    if (gt_box_mesh(&m, 1, 1) || gs_voxelize(&m, 0.2, &g, &e)) {
        gt_check(0, "cube: %s", e.msg);
        return gt_finish("test_voxel");
    }
    gt_check(g.nx == 7 && g.ny == 7 && g.nz == 7 && g.filled == 125,
             "unit cube, voxel 0.2 m (rows through the faces' diagonals): %d x %d x %d grid, %zu filled (want 125)",
             g.nx, g.ny, g.nz, g.filled);
    gs_mesh_release(&m);
    /* the sphere: the voxel rate */
    for (k = 0, h = 0.2; k < 4; k++, h /= 2) {
        double V = 4.0 / 3.0 * GS_PI, A = 4 * GS_PI, got, d;
        gs_mesh_init(&m);
        if (gs_target_build("sphere:r=1", h / 100, &m, &e) || gs_voxelize(&m, h, &g, &e)) {
            gt_check(0, "sphere: %s", e.msg);
            break;
        }
        got = (double)g.filled * h * h * h;
        d = fabs(got - V);
        gt_check(d <= A * sqrt(3.0) * h,
                 "sphere r=1, voxel %g m: %zu voxels, %.6f m^3 against 4/3 pi = %.6f, |error| %.3g (bound A sqrt(3) h = "
                 "%.3g)%s%.2f",
                 h, g.filled, got, V, d, A * sqrt(3.0) * h, k ? ", order log2(previous/this) = " : "",
                 k ? log2(prev / d) : 0.0);
        if (k)
            gt_check(d < prev, "sphere: the error falls when the voxel halves (%.3g after %.3g)", d, prev);
        prev = d;
        gs_mesh_release(&m);
    }
    /* two overlapping boxes: their union (1 x 1 x 1 and 1 x 1 x 1 moved by 0.5 in x: 1.5 m^3) */
    {
        char path[512];
        gs_nurbs_model md;
        snprintf(path, sizeof path, "%s/two.gsm", gt_tmpdir());
        gt_write_file(path, "box b 1 1 1\npart a b\npart c b move 0.5 0 0\n");
        gs_nurbs_model_init(&md);
        gs_mesh_init(&m);
        if (gs_gsm_read(path, &md, &e) || gs_nurbs_model_tessellate(&md, 1e-3, &m, NULL, &e) ||
            gs_voxelize(&m, 0.125, &g, &e)) {
            gt_check(0, "two boxes: %s", e.msg);
        } else {
            gt_check(fabs((double)g.filled * 0.125 * 0.125 * 0.125 - 1.5) < 1e-12,
                     "two overlapping unit boxes (0.5 m apart), voxel 0.125 m: %zu voxels = %.6f m^3 (the union, 1.5)",
                     g.filled, (double)g.filled * 0.125 * 0.125 * 0.125);
        }
        gs_mesh_release(&m);
        gs_nurbs_model_release(&md);
    }
    /* output */
    {
        char raw[512], h5[512], cmd[2048], out[2048];
        int rc;
        snprintf(raw, sizeof raw, "%s/s.raw", gt_tmpdir());
        snprintf(h5, sizeof h5, "%s/s.h5", gt_tmpdir());
        snprintf(cmd, sizeof cmd, "%s mesh --target sphere:r=1 --voxel 0.1 --out %s 2>&1", gt_build_path("grecosim"), raw);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 0 && gt_file_size(raw) == 22 * 22 * 22 && strstr(out, "22 x 22 x 22"),
                 "mesh --voxel 0.1 --out s.raw: exit %d, %ld bytes (want 10648): %s", rc, gt_file_size(raw), out);
        snprintf(cmd, sizeof cmd, "%s mesh --target sphere:r=1 --voxel 0.1 --out %s 2>&1", gt_build_path("grecosim"), h5);
        rc = gt_run(cmd, out, sizeof out);
#ifdef GS_HAVE_HDF5
        {
            hid_t f = H5Fopen(h5, H5F_ACC_RDONLY, H5P_DEFAULT), d = f >= 0 ? H5Dopen2(f, "occupancy", H5P_DEFAULT) : -1;
            unsigned char *buf = malloc(22 * 22 * 22);
            size_t i, n = 0;
            double vm = 0;
            if (d >= 0 && buf && H5Dread(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0) {
                hid_t a = H5Aopen(d, "voxel_m", H5P_DEFAULT);
                H5Aread(a, H5T_NATIVE_DOUBLE, &vm);
                H5Aclose(a);
                for (i = 0; i < 22 * 22 * 22; i++)
                    n += buf[i];
            }
            gt_check(rc == 0 && n == 4224 && vm == 0.1,
                     "mesh --out s.h5: exit %d, read back %zu filled voxels (want 4224, as .raw), voxel_m %g", rc, n, vm);
            free(buf);
            if (d >= 0)
                H5Dclose(d);
            if (f >= 0)
                H5Fclose(f);
        }
#else
        gt_check(rc == 2, "mesh --out s.h5 without HDF5: exit %d (want 2): %s", rc, out);
#endif
        snprintf(cmd, sizeof cmd, "%s mesh --target plate --voxel 0.1 --out %s 2>&1", gt_build_path("grecosim"), raw);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strstr(out, "not closed") && gt_count_lines(out) == 1,
                 "mesh of an open plate: exit %d (want 2): %s", rc, out);
        snprintf(cmd, sizeof cmd, "%s mesh --target sphere --out %s 2>&1", gt_build_path("grecosim"), raw);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && strstr(out, "--voxel"), "mesh without --voxel: exit %d (want 2): %s", rc, out);
    }
    gs_voxel_grid_release(&g);
    gt_cleanup_tmpdir();
    return gt_finish("test_voxel");
}
