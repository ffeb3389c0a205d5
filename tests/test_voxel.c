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
 *    errors (exit 2);
 *  - the octree of the sphere's grid: the leaves tile the root cube (sum of 8^(L - level) = 8^L),
 *    each leaf's voxels all agree with its flag, the inside leaves hold exactly the filled voxels,
 *    and there are far fewer leaves than voxels;
 *  - surface meshes (gs_mesh_refine_edges): the sphere r = 1 at chord 3.3e-3 refined to edges of at
 *    most L = 0.1 m: every edge <= L, still closed and conforming (no open edge by position), area
 *    between A (1 - 2 c / r) (an inscribed mesh within c of the sphere) and A; the Gmsh file read
 *    back: node and element counts, indices in range, Euler characteristic V - E + F = 2 of a
 *    sphere; the NASTRAN file's GRID* and CTRIA3 counts. */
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
                 "%.3g)",
                 h, g.filled, got, V, d, A * sqrt(3.0) * h);
        if (k)
            printf("sphere: order of convergence log2(error at %g / error at %g) = %.2f\n", 2 * h, h, log2(prev / d));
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
    /* the octree */
    {
        char tree[512], line[256];
        FILE *fp;
        long L = -1, lev, i, j, kk, in, a, b, c;
        double cover = 0, filled = 0;
        size_t leaves = 0, bad = 0;
        gs_mesh_init(&m);
        snprintf(tree, sizeof tree, "%s/t.txt", gt_tmpdir());
        if (gs_target_build("sphere:r=1", 5e-4, &m, &e) || gs_voxelize(&m, 0.05, &g, &e) ||
            gs_voxel_octree_write(tree, &g, NULL, NULL, &e) || !(fp = fopen(tree, "r"))) {
            gt_check(0, "octree: %s", e.msg);
        } else {
            if (fgets(line, sizeof line, fp))
                sscanf(line, "# grecosim octree levels %ld", &L);
            while (fgets(line, sizeof line, fp) && sscanf(line, "%ld %ld %ld %ld %ld", &lev, &i, &j, &kk, &in) == 5) {
                long n = 1L << (L - lev);
                leaves++;
                cover += pow(8.0, (double)(L - lev));
                if (in)
                    filled += pow(8.0, (double)(L - lev));
                for (c = kk * n; c < (kk + 1) * n; c++)
                    for (b = j * n; b < (j + 1) * n; b++)
                        for (a = i * n; a < (i + 1) * n; a++) {
                            int v = a < g.nx && b < g.ny && c < g.nz
                                        ? g.occ[(size_t)a + (size_t)g.nx * ((size_t)b + (size_t)g.ny * (size_t)c)]
                                        : 0;
                            bad += v != in;
                        }
            }
            fclose(fp);
            gt_check(L == 6 && cover == pow(8.0, 6) && bad == 0 && filled == (double)g.filled &&
                         leaves * 4 < (size_t)g.nx * g.ny * g.nz,
                     "octree of the sphere's 42^3 grid (voxel 0.05 m): %ld levels, %zu leaves tiling 8^L = %.0f voxels "
                     "(%.0f), %zu voxels disagreeing with their leaf, %.0f inside (grid: %zu)",
                     L, leaves, pow(8.0, 6), cover, bad, filled, g.filled);
        }
        gs_mesh_release(&m);
    }
    /* surface meshes */
    {
        gs_mesh fine;
        double L = 0.1, c = L / 30, longest = 0, area, A = 4 * GS_PI;
        size_t f, i;
        char msh[512], nas[512], line[256];
        gs_mesh_init(&m);
        gs_mesh_init(&fine);
        if (gs_target_build("sphere:r=1", c, &m, &e) || gs_mesh_refine_edges(&m, L, &fine, &e)) {
            gt_check(0, "surface mesh: %s", e.msg);
        } else {
            for (f = 0; f < fine.nfaces; f++)
                for (i = 0; i < 3; i++) {
                    double l = gs_v3_norm(gs_v3_sub(fine.pos[fine.tri[f][i]], fine.pos[fine.tri[f][(i + 1) % 3]]));
                    longest = l > longest ? l : longest;
                }
            area = gs_mesh_area(&fine);
            gt_check(longest <= L && gs_mesh_open_edges(&fine) == 0,
                     "sphere refined to L = %g m: %zu -> %zu triangles, longest edge %.6f m, %zu open edges", L,
                     m.nfaces, fine.nfaces, longest, gs_mesh_open_edges(&fine));
            gt_check(area <= A && area >= A * (1 - 2 * c),
                     "sphere surface mesh area %.6f m^2 within [A (1 - 2c/r), A] = [%.6f, %.6f]", area, A * (1 - 2 * c), A);
            snprintf(msh, sizeof msh, "%s/s.msh", gt_tmpdir());
            snprintf(nas, sizeof nas, "%s/s.nas", gt_tmpdir());
            if (gs_surface_mesh_write(msh, &fine, &e) || gs_surface_mesh_write(nas, &fine, &e)) {
                gt_check(0, "write: %s", e.msg);
            } else {
                FILE *fp = fopen(msh, "r");
                long nn = -1, ne = -1, bad = 0, k2, grids = 0, trias = 0;
                while (fp && fgets(line, sizeof line, fp)) {
                    if (strncmp(line, "$Nodes", 6) == 0 && fgets(line, sizeof line, fp)) {
                        nn = atol(line);
                        for (k2 = 0; k2 < nn && fgets(line, sizeof line, fp); k2++)
                            ;
                    } else if (strncmp(line, "$Elements", 9) == 0 && fgets(line, sizeof line, fp)) {
                        ne = atol(line);
                        for (k2 = 0; k2 < ne && fgets(line, sizeof line, fp); k2++) {
                            long id, type, ntag, t1, t2, a, b, cc;
                            if (sscanf(line, "%ld %ld %ld %ld %ld %ld %ld %ld", &id, &type, &ntag, &t1, &t2, &a, &b, &cc) != 8 ||
                                type != 2 || a < 1 || b < 1 || cc < 1 || a > nn || b > nn || cc > nn)
                                bad++;
                        }
                    }
                }
                if (fp)
                    fclose(fp);
                gt_check(nn > 0 && ne == (long)fine.nfaces && bad == 0 && nn - 3 * ne / 2 + ne == 2,
                         "s.msh: %ld nodes, %ld triangles, %ld bad elements, Euler V - E + F = %ld (sphere: 2)", nn, ne,
                         bad, nn - 3 * ne / 2 + ne);
                fp = fopen(nas, "r");
                while (fp && fgets(line, sizeof line, fp)) {
                    grids += strncmp(line, "GRID*", 5) == 0;
                    trias += strncmp(line, "CTRIA3", 6) == 0;
                }
                if (fp)
                    fclose(fp);
                gt_check(grids == nn && trias == ne, "s.nas: %ld GRID*, %ld CTRIA3 (as the .msh)", grids, trias);
            }
        }
        gs_mesh_release(&m);
        gs_mesh_release(&fine);
    }
    gs_voxel_grid_release(&g);
    gt_cleanup_tmpdir();
    return gt_finish("test_voxel");
}
