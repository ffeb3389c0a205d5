/*
 * Occupancy grids from a closed mesh (include/grecosim/voxel.h): rows of voxel centres along x
 * crossed against the triangles binned by their (y, z) projection, winding numbers with a
 * symbolic perturbation of the row, .raw and HDF5 output.
 */
#include "grecosim/voxel.h"

#include "grecosim/file.h"

#include "weld.h"

#include <stdio.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#ifdef GS_HAVE_HDF5
#include <hdf5.h>
#endif

void gs_voxel_grid_init(gs_voxel_grid *g) { memset(g, 0, sizeof *g); }

void gs_voxel_grid_release(gs_voxel_grid *g)
{
    free(g->occ);
    gs_voxel_grid_init(g);
}

/* lexicographic order of two points in (y, z) */
static int yz_less(gs_vec3 a, gs_vec3 b) { return a.y < b.y || (a.y == b.y && a.z < b.z); }

/*
 * PURPOSE: Side of the row point p = (y, z) against the edge a -> b, perturbed.
 * RETURNS: +1 or -1 (never 0 for a non-degenerate edge).
 * METHOD:  e = (b - a) x (p - a) in (y, z), computed from the lexicographically smaller end so that
 *          an edge shared by two triangles gives exactly opposite values; where e = 0 the point is
 *          moved by (eps, eps^2): the sign of de/dy = -(b.z - a.z), then of de/dz = (b.y - a.y).
 */
static int edge_side(gs_vec3 a, gs_vec3 b, double py, double pz)
{
    int flip = 0;
    double e, dy, dz;
    if (yz_less(b, a)) {
        gs_vec3 t = a;
        a = b;
        b = t;
        flip = 1;
    }
    dy = b.y - a.y;
    dz = b.z - a.z;
    e = dy * (pz - a.z) - dz * (py - a.y);
    if (e == 0)
        e = -dz != 0 ? -dz : dy;
    return (e > 0) != flip ? 1 : -1;
}

/* The crossing of the +x ray's line through (py, pz) with triangle (a, b, c): 1 and *x, *sign
 * (+1 entering, -1 leaving along +x) if the perturbed line passes through it. */
static int row_cross(gs_vec3 a, gs_vec3 b, gs_vec3 c, double py, double pz, double *x, int *sign)
{
    double area = (b.y - a.y) * (c.z - a.z) - (b.z - a.z) * (c.y - a.y), l1, l2;
    int orient;
    if (area == 0)
        return 0; /* edge-on: no crossing under the perturbation */
    orient = area > 0 ? 1 : -1;
    if (edge_side(a, b, py, pz) != orient || edge_side(b, c, py, pz) != orient || edge_side(c, a, py, pz) != orient)
        return 0;
    l1 = ((py - a.y) * (c.z - a.z) - (pz - a.z) * (c.y - a.y)) / area;
    l2 = ((b.y - a.y) * (pz - a.z) - (b.z - a.z) * (py - a.y)) / area;
    *x = a.x + l1 * (b.x - a.x) + l2 * (c.x - a.x);
    *sign = -orient; /* normal along +x: the line leaves the solid there */
    return 1;
}

int gs_mesh_winding(const gs_mesh *m, gs_vec3 p)
{
    size_t f;
    int w = 0;
    for (f = 0; f < m->nfaces; f++) {
        double x;
        int sgn;
        if (row_cross(m->pos[m->tri[f][0]], m->pos[m->tri[f][1]], m->pos[m->tri[f][2]], p.y, p.z, &x, &sgn) && x < p.x)
            w += sgn;
    }
    return w;
}

gs_status gs_voxelize(const gs_mesh *m, double voxel_m, gs_voxel_grid *g, gs_err *err)
{
    gs_voxel_grid out;
    gs_vec3 lo, hi;
    size_t *start = NULL, *fill = NULL, *list = NULL, nrows, f, total = 0;
    double *xs = NULL;
    int *sg = NULL;
    size_t capx = 0;
    gs_status st = GS_OK;
    double nvox;
    int j, k;
    if (!(voxel_m > 0) || !isfinite(voxel_m))
        return gs_err_set(err, GS_ERR_ARG, "voxel: the voxel size must be a positive length, got %g m", voxel_m);
    if (!m->nfaces)
        return gs_err_set(err, GS_ERR_ARG, "voxel: the mesh has no triangles");
    gs_mesh_bounds(m, &lo, &hi);
    gs_voxel_grid_init(&out);
    out.voxel_m = voxel_m;
    nvox = 1;
    {
        double ext[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}, n[3];
        int a;
        for (a = 0; a < 3; a++) {
            n[a] = ceil(ext[a] / voxel_m) + 2;
            nvox *= n[a];
        }
        if (!(nvox <= GS_VOXEL_MAX))
            return gs_err_set(err, GS_ERR_RANGE, "voxel: %.3g voxels of %g m (at most %.0f): use larger voxels", nvox,
                              voxel_m, GS_VOXEL_MAX);
        out.nx = (int)n[0];
        out.ny = (int)n[1];
        out.nz = (int)n[2];
        /* centred on the box */
        out.origin = gs_v3(0.5 * (lo.x + hi.x) - 0.5 * out.nx * voxel_m, 0.5 * (lo.y + hi.y) - 0.5 * out.ny * voxel_m,
                           0.5 * (lo.z + hi.z) - 0.5 * out.nz * voxel_m);
    }
    nrows = (size_t)out.ny * (size_t)out.nz;
    out.occ = calloc((size_t)nvox, 1);
    start = calloc(nrows + 1, sizeof *start);
    fill = calloc(nrows + 1, sizeof *fill);
    if (!out.occ || !start || !fill) {
        st = gs_err_set(err, GS_ERR_NOMEM, "voxel: out of memory for %.0f voxels", nvox);
        goto done;
    }
    /* bin the triangles by the rows their (y, z) box covers: count, then place */
    for (int pass = 0; pass < 2; pass++) {
        for (f = 0; f < m->nfaces; f++) {
            gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
            double ylo = fmin(a.y, fmin(b.y, c.y)), yhi = fmax(a.y, fmax(b.y, c.y));
            double zlo = fmin(a.z, fmin(b.z, c.z)), zhi = fmax(a.z, fmax(b.z, c.z));
            /* rows j with centre y = origin.y + (j + 0.5) h in [ylo, yhi] */
            int j0 = (int)ceil((ylo - out.origin.y) / voxel_m - 0.5), j1 = (int)floor((yhi - out.origin.y) / voxel_m - 0.5);
            int k0 = (int)ceil((zlo - out.origin.z) / voxel_m - 0.5), k1 = (int)floor((zhi - out.origin.z) / voxel_m - 0.5);
            j0 = j0 < 0 ? 0 : j0;
            k0 = k0 < 0 ? 0 : k0;
            j1 = j1 >= out.ny ? out.ny - 1 : j1;
            k1 = k1 >= out.nz ? out.nz - 1 : k1;
            for (k = k0; k <= k1; k++)
                for (j = j0; j <= j1; j++) {
                    size_t r = (size_t)j + (size_t)k * out.ny;
                    if (pass == 0)
                        start[r + 1]++;
                    else
                        list[start[r] + fill[r]++] = f;
                }
        }
        if (pass == 0) {
            size_t r;
            for (r = 0; r < nrows; r++)
                start[r + 1] += start[r];
            total = start[nrows];
            list = malloc((total + 1) * sizeof *list);
            if (!list) {
                st = gs_err_set(err, GS_ERR_NOMEM, "voxel: out of memory");
                goto done;
            }
        }
    }
    /* each row: its crossings (x, sign), sorted; winding number left of each centre */
    for (k = 0; k < out.nz && !st; k++)
        for (j = 0; j < out.ny; j++) {
            size_t r = (size_t)j + (size_t)k * out.ny, t, n = 0, q;
            double py = out.origin.y + (j + 0.5) * voxel_m, pz = out.origin.z + (k + 0.5) * voxel_m;
            int i, wind = 0;
            if (start[r + 1] - start[r] > capx) {
                size_t cap = 2 * (start[r + 1] - start[r]);
                double *nx2 = realloc(xs, cap * sizeof *xs);
                int *ns = nx2 ? realloc(sg, cap * sizeof *sg) : NULL;
                if (nx2)
                    xs = nx2;
                if (!nx2 || !ns) {
                    st = gs_err_set(err, GS_ERR_NOMEM, "voxel: out of memory");
                    break;
                }
                sg = ns;
                capx = cap;
            }
            for (t = start[r]; t < start[r + 1]; t++) {
                const uint32_t *v = m->tri[list[t]];
                if (row_cross(m->pos[v[0]], m->pos[v[1]], m->pos[v[2]], py, pz, &xs[n], &sg[n]))
                    n++;
            }
            /* insertion sort by x (rows hold few crossings) */
            for (q = 1; q < n; q++) {
                double x = xs[q];
                int s = sg[q];
                size_t p = q;
                while (p > 0 && xs[p - 1] > x) {
                    xs[p] = xs[p - 1];
                    sg[p] = sg[p - 1];
                    p--;
                }
                xs[p] = x;
                sg[p] = s;
            }
            q = 0;
            for (i = 0; i < out.nx; i++) {
                double cx = out.origin.x + (i + 0.5) * voxel_m;
                while (q < n && xs[q] < cx)
                    wind += sg[q++];
                if (wind > 0) {
                    out.occ[(size_t)i + r * (size_t)out.nx] = 1;
                    out.filled++;
                }
            }
        }
    if (!st) {
        gs_voxel_grid_release(g);
        *g = out;
        gs_voxel_grid_init(&out);
    }
done:
    gs_voxel_grid_release(&out);
    free(start);
    free(fill);
    free(list);
    free(xs);
    free(sg);
    return st;
}

int gs_voxel_have_hdf5(void)
{
#ifdef GS_HAVE_HDF5
    return 1;
#else
    return 0;
#endif
}

#ifdef GS_HAVE_HDF5
static gs_status write_h5(const char *tmp, const gs_voxel_grid *g)
{
    hid_t file, space, set, aspace, attr;
    hsize_t dims[3] = {(hsize_t)g->nz, (hsize_t)g->ny, (hsize_t)g->nx}, three = 3, one = 1;
    double origin[3] = {g->origin.x, g->origin.y, g->origin.z};
    herr_t ok = 0;
    file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0)
        return GS_ERR_IO;
    space = H5Screate_simple(3, dims, NULL);
    set = H5Dcreate2(file, "occupancy", H5T_NATIVE_UINT8, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (space < 0 || set < 0 || H5Dwrite(set, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, g->occ) < 0)
        ok = -1;
    aspace = H5Screate_simple(1, &one, NULL);
    attr = H5Acreate2(set, "voxel_m", H5T_NATIVE_DOUBLE, aspace, H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0 || H5Awrite(attr, H5T_NATIVE_DOUBLE, &g->voxel_m) < 0)
        ok = -1;
    H5Aclose(attr);
    H5Sclose(aspace);
    aspace = H5Screate_simple(1, &three, NULL);
    attr = H5Acreate2(set, "origin_m", H5T_NATIVE_DOUBLE, aspace, H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0 || H5Awrite(attr, H5T_NATIVE_DOUBLE, origin) < 0)
        ok = -1;
    H5Aclose(attr);
    H5Sclose(aspace);
    H5Dclose(set);
    H5Sclose(space);
    if (H5Fclose(file) < 0)
        ok = -1;
    return ok < 0 ? GS_ERR_IO : GS_OK;
}
#endif

gs_status gs_voxel_write(const char *path, const gs_voxel_grid *g, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    size_t n = (size_t)g->nx * (size_t)g->ny * (size_t)g->nz;
    int h5 = gs_path_has_ext(path, ".h5");
    if (!h5 && !gs_path_has_ext(path, ".raw"))
        return gs_err_set(err, GS_ERR_ARG, "%s: unknown grid format (expected .raw or .h5)", path);
#ifndef GS_HAVE_HDF5
    if (h5)
        return gs_err_set(err, GS_ERR_ARG, "%s: HDF5 output needs a build with HDF5 (WITH_HDF5; write .raw)", path);
#endif
    if ((st = gs_outfile_open(&o, path, err)))
        return st;
    if (!h5) {
        if (fwrite(g->occ, 1, n, o.f) != n) {
            gs_outfile_abort(&o);
            return gs_err_set(err, GS_ERR_IO, "%s: write failed", path);
        }
    }
#ifdef GS_HAVE_HDF5
    else {
        /* HDF5 writes the temporary by name (the open stream holds nothing), commit renames */
        if (write_h5(o.tmp, g)) {
            gs_outfile_abort(&o);
            return gs_err_set(err, GS_ERR_IO, "%s: HDF5 write failed", path);
        }
    }
#endif
    if ((st = gs_outfile_commit(&o, err)))
        gs_outfile_abort(&o);
    return st;
}

/* ---------------------------------------------------------- surface meshes ---- */

typedef struct split_rec {
    uint32_t a, b; /* position representatives, a < b */
    uint32_t mid;  /* the midpoint's vertex in the output */
} split_rec;

static int cmp_split(const void *x, const void *y)
{
    const split_rec *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    return p->b < q->b ? -1 : p->b > q->b;
}

static double edge_len(const gs_mesh *m, uint32_t a, uint32_t b) { return gs_v3_norm(gs_v3_sub(m->pos[a], m->pos[b])); }

/*
 * PURPOSE: One pass of gs_mesh_refine_edges: split every edge longer than L once.
 * INPUT:   in (positions), L.  OUTPUT: *out (init'ed, empty); *nsplit edges split.
 * METHOD:  vertices welded by position; the long edges (by representative pair) sorted and given a
 *          midpoint vertex 0.5 (p_a + p_b) with a < b; each triangle rotated so that its longest
 *          split edge comes first, then cut into 2 (one split), 3 (two) or 4 (three) triangles of
 *          the same winding.
 */
static gs_status refine_pass(const gs_mesh *in, double L, gs_mesh *out, size_t *nsplit, gs_err *err)
{
    uint32_t *rep = malloc((in->nverts + 1) * sizeof *rep);
    split_rec *sp = malloc((3 * in->nfaces + 1) * sizeof *sp);
    size_t ns = 0, f, i;
    gs_status st = GS_OK;
    *nsplit = 0;
    if (!rep || !sp || gs_weld_positions(in->pos, in->nverts, rep)) {
        st = gs_err_set(err, GS_ERR_NOMEM, "surface mesh: out of memory");
        goto done;
    }
    for (f = 0; f < in->nfaces; f++)
        for (i = 0; i < 3; i++) {
            uint32_t a = rep[in->tri[f][i]], b = rep[in->tri[f][(i + 1) % 3]];
            if (edge_len(in, a, b) > L) {
                sp[ns].a = a < b ? a : b;
                sp[ns].b = a < b ? b : a;
                ns++;
            }
        }
    qsort(sp, ns, sizeof *sp, cmp_split);
    {
        size_t w = 0;
        for (i = 0; i < ns; i++)
            if (!w || sp[i].a != sp[w - 1].a || sp[i].b != sp[w - 1].b)
                sp[w++] = sp[i];
        ns = w;
    }
    *nsplit = ns;
    if ((double)in->nfaces + 3.0 * ns > GS_VOXEL_MAX) {
        st = gs_err_set(err, GS_ERR_RANGE, "surface mesh: more than %.0f triangles", GS_VOXEL_MAX);
        goto done;
    }
    if ((st = gs_mesh_reserve(out, in->nverts + ns, in->nfaces + 3 * ns, 0))) {
        gs_err_set(err, st, "surface mesh: out of memory");
        goto done;
    }
    for (i = 0; i < in->nmats && !st; i++) {
        uint16_t id;
        st = gs_mesh_material(out, in->mat_names[i], &id);
    }
    for (i = 0; i < in->nverts && !st; i++) {
        uint32_t idx;
        st = gs_mesh_add_vertex(out, in->pos[i], gs_v3(0, 0, 0), &idx);
    }
    for (i = 0; i < ns && !st; i++) {
        gs_vec3 pa = in->pos[sp[i].a], pb = in->pos[sp[i].b];
        st = gs_mesh_add_vertex(out, gs_v3(0.5 * (pa.x + pb.x), 0.5 * (pa.y + pb.y), 0.5 * (pa.z + pb.z)), gs_v3(0, 0, 0),
                                &sp[i].mid);
    }
    for (f = 0; f < in->nfaces && !st; f++) {
        uint32_t v[3], mid[3];
        uint16_t mat = in->mat ? in->mat[f] : 0;
        int cut[3], r = 0, ncut = 0;
        double best = -1;
        for (i = 0; i < 3; i++)
            v[i] = in->tri[f][i];
        for (i = 0; i < 3; i++) {
            split_rec key, *hit;
            uint32_t a = rep[v[i]], b = rep[v[(i + 1) % 3]];
            key.a = a < b ? a : b;
            key.b = a < b ? b : a;
            hit = ns ? bsearch(&key, sp, ns, sizeof *sp, cmp_split) : NULL;
            cut[i] = hit != NULL;
            mid[i] = hit ? hit->mid : 0;
            ncut += cut[i];
            if (cut[i] && edge_len(in, v[i], v[(i + 1) % 3]) > best) {
                best = edge_len(in, v[i], v[(i + 1) % 3]);
                r = (int)i;
            }
        }
        if (ncut == 0) {
            st = gs_mesh_add_face(out, v[0], v[1], v[2], mat);
            continue;
        }
        {
            /* rotate: the longest cut edge is edge 0 (v0 -> v1) */
            uint32_t a = v[r], b = v[(r + 1) % 3], c = v[(r + 2) % 3];
            uint32_t mab = mid[r], mbc = mid[(r + 1) % 3], mca = mid[(r + 2) % 3];
            int cbc = cut[(r + 1) % 3], cca = cut[(r + 2) % 3];
            /* always split from the longest edge's midpoint to the opposite corner c */
            if (cbc && cca) {
                if (!(st = gs_mesh_add_face(out, a, mab, mca, mat)) && !(st = gs_mesh_add_face(out, mab, c, mca, mat)) &&
                    !(st = gs_mesh_add_face(out, mab, b, mbc, mat)))
                    st = gs_mesh_add_face(out, mab, mbc, c, mat);
            } else if (cbc) {
                if (!(st = gs_mesh_add_face(out, a, mab, c, mat)) && !(st = gs_mesh_add_face(out, mab, b, mbc, mat)))
                    st = gs_mesh_add_face(out, mab, mbc, c, mat);
            } else if (cca) {
                if (!(st = gs_mesh_add_face(out, a, mab, mca, mat)) && !(st = gs_mesh_add_face(out, mab, c, mca, mat)))
                    st = gs_mesh_add_face(out, mab, b, c, mat);
            } else {
                if (!(st = gs_mesh_add_face(out, a, mab, c, mat)))
                    st = gs_mesh_add_face(out, mab, b, c, mat);
            }
        }
    }
    if (st && err && !err->msg[0])
        gs_err_set(err, st, "surface mesh: out of memory");
done:
    free(rep);
    free(sp);
    return st;
}

gs_status gs_mesh_refine_edges(const gs_mesh *in, double max_edge_m, gs_mesh *out, gs_err *err)
{
    gs_mesh cur, next;
    gs_status st;
    size_t nsplit = 1;
    int pass;
    if (!(max_edge_m > 0) || !isfinite(max_edge_m))
        return gs_err_set(err, GS_ERR_ARG, "surface mesh: the largest edge must be a positive length, got %g m",
                          max_edge_m);
    if (err)
        err->msg[0] = '\0';
    gs_mesh_init(&cur);
    if ((st = gs_mesh_reserve(&cur, in->nverts, in->nfaces, 0)) || (st = gs_mesh_append(&cur, in))) {
        gs_mesh_release(&cur);
        return gs_err_set(err, st, "surface mesh: out of memory");
    }
    /* each pass halves every long edge: at most log2(longest / L) + a few passes */
    for (pass = 0; pass < 200 && nsplit; pass++) {
        gs_mesh_init(&next);
        if ((st = refine_pass(&cur, max_edge_m, &next, &nsplit, err))) {
            gs_mesh_release(&next);
            gs_mesh_release(&cur);
            return st;
        }
        gs_mesh_release(&cur);
        cur = next;
    }
    gs_mesh_release(out);
    *out = cur;
    return GS_OK;
}

gs_status gs_surface_mesh_write(const char *path, const gs_mesh *m, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    uint32_t *rep = malloc((m->nverts + 1) * sizeof *rep), *id = malloc((m->nverts + 1) * sizeof *id);
    size_t i, n = 0;
    int msh = gs_path_has_ext(path, ".msh");
    if (!msh && !gs_path_has_ext(path, ".nas") && !gs_path_has_ext(path, ".bdf")) {
        free(rep);
        free(id);
        return gs_err_set(err, GS_ERR_ARG, "%s: unknown surface mesh format (expected .msh, .nas or .bdf)", path);
    }
    if (!rep || !id || gs_weld_positions(m->pos, m->nverts, rep)) {
        free(rep);
        free(id);
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
    }
    for (i = 0; i < m->nverts; i++)
        id[i] = rep[i] == i ? (uint32_t)++n : 0; /* 1-based node numbers of the representatives */
    if ((st = gs_outfile_open(&o, path, err))) {
        free(rep);
        free(id);
        return st;
    }
    if (msh) {
        fprintf(o.f, "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n%zu\n", n);
        for (i = 0; i < m->nverts; i++)
            if (id[i])
                fprintf(o.f, "%u %.17g %.17g %.17g\n", id[i], m->pos[i].x, m->pos[i].y, m->pos[i].z);
        fprintf(o.f, "$EndNodes\n$Elements\n%zu\n", m->nfaces);
        for (i = 0; i < m->nfaces; i++) {
            int tag = (m->mat ? m->mat[i] : 0) + 1;
            fprintf(o.f, "%zu 2 2 %d %d %u %u %u\n", i + 1, tag, tag, id[rep[m->tri[i][0]]], id[rep[m->tri[i][1]]],
                    id[rep[m->tri[i][2]]]);
        }
        fprintf(o.f, "$EndElements\n");
    } else {
        fprintf(o.f, "$ grecosim surface mesh: %zu nodes, %zu CTRIA3, metres\nCEND\nBEGIN BULK\n", n, m->nfaces);
        for (i = 0; i < m->nverts; i++)
            if (id[i])
                fprintf(o.f, "GRID*   %16u%16s%16.9E%16.9E\n*       %16.9E\n", id[i], "", m->pos[i].x, m->pos[i].y,
                        m->pos[i].z);
        for (i = 0; i < m->nfaces; i++)
            fprintf(o.f, "CTRIA3  %8zu%8d%8u%8u%8u\n", i + 1, (m->mat ? m->mat[i] : 0) + 1, id[rep[m->tri[i][0]]],
                    id[rep[m->tri[i][1]]], id[rep[m->tri[i][2]]]);
        fprintf(o.f, "ENDDATA\n");
    }
    free(rep);
    free(id);
    if ((st = gs_outfile_commit(&o, err)))
        gs_outfile_abort(&o);
    return st;
}

/* ------------------------------------------------------------------ octree ---- */

typedef struct octree_ctx {
    const gs_voxel_grid *g;
    FILE *f;
    int levels;
    size_t leaves, inside;
} octree_ctx;

/* 0 all outside, 1 all inside, 2 mixed, for the cell of side n voxels at voxel (i, j, k); voxels
 * beyond the grid are outside */
static int cell_state(const gs_voxel_grid *g, long i, long j, long k, long n)
{
    long a, b, c;
    int first;
    if (i >= g->nx || j >= g->ny || k >= g->nz)
        return 0; /* cells are aligned: one that starts beyond the grid lies wholly beyond it */
    first = g->occ[(size_t)i + (size_t)g->nx * ((size_t)j + (size_t)g->ny * (size_t)k)];
    for (c = k; c < k + n && c < g->nz; c++)
        for (b = j; b < j + n && b < g->ny; b++)
            for (a = i; a < i + n && a < g->nx; a++)
                if (g->occ[(size_t)a + (size_t)g->nx * ((size_t)b + (size_t)g->ny * (size_t)c)] != first)
                    return 2;
    if (first && (i + n > g->nx || j + n > g->ny || k + n > g->nz))
        return 2;
    return first;
}

static void octree_node(octree_ctx *cx, int level, long i, long j, long k)
{
    long n = 1L << (cx->levels - level);
    int st = cell_state(cx->g, i * n, j * n, k * n, n);
    if (st != 2 || level == cx->levels) {
        fprintf(cx->f, "%d %ld %ld %ld %d\n", level, i, j, k, st == 1);
        cx->leaves++;
        cx->inside += st == 1;
        return;
    }
    {
        int c;
        for (c = 0; c < 8; c++)
            octree_node(cx, level + 1, 2 * i + (c & 1), 2 * j + ((c >> 1) & 1), 2 * k + ((c >> 2) & 1));
    }
}

gs_status gs_voxel_octree_write(const char *path, const gs_voxel_grid *g, size_t *leaves, size_t *inside_leaves,
                                gs_err *err)
{
    gs_outfile o;
    gs_status st;
    octree_ctx cx;
    int n = g->nx > g->ny ? g->nx : g->ny;
    n = n > g->nz ? n : g->nz;
    memset(&cx, 0, sizeof cx);
    cx.g = g;
    while ((1L << cx.levels) < n)
        cx.levels++;
    if ((st = gs_outfile_open(&o, path, err)))
        return st;
    cx.f = o.f;
    fprintf(o.f, "# grecosim octree levels %d origin %.17g %.17g %.17g size %.17g\n", cx.levels, g->origin.x,
            g->origin.y, g->origin.z, g->voxel_m * (double)(1L << cx.levels));
    octree_node(&cx, 0, 0, 0, 0);
    if ((st = gs_outfile_commit(&o, err)))
        gs_outfile_abort(&o);
    if (leaves)
        *leaves = cx.leaves;
    if (inside_leaves)
        *inside_leaves = cx.inside;
    return st;
}
