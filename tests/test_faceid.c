/*
 * The face-ID frame: face indices through the colour path in the machine's colour-index mode.
 *
 * Compares:
 *   - the fast renderer's face-ID frame with the cycle-level model's (gs_render_sim_faces) and the
 *     functional interpreter's (gs_hw_execute of gs_driver_encode_faces): bit for bit;
 *   - its depth codes with the GRECO frame's (the same positions, snap and setup): bit for bit;
 *   - each covered pixel's face against an independent point-in-triangle test in double
 *     (the pixel centre inside the face's projection, to within 1/64 pixel of an edge) and
 *     against the nearest face there (its height the highest among the faces containing it);
 *   - the index packing at the format's extremes: every index 0, 1, 2^b - 1, 2^b, 2^24 - 1 (and
 *     clamping beyond 2^index_bits - 1) through gs_hw_snap_index, setup and the span processor,
 *     decoded by gs_hw_decode_index, for colour_bits 8 and 12 and index_bits 24 and 16;
 *   - the cycle model's setup time: colour-index mode costs setup_cycles_per_triangle (a machine
 *     with a huge value takes more cycles by at least that times the triangles set up);
 *   - the capacity: 2^index_bits - 1 faces, a mesh beyond it is GS_ERR_RANGE.
 */
#include "grecosim/cmd.h"
#include "grecosim/driver.h"
#include "grecosim/idpass.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "grecosim/targets.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int frames_equal(const gs_frame *a, const gs_frame *b, int colour)
{
    size_t n = (size_t)a->width * (size_t)a->height;
    if (a->width != b->width || a->height != b->height)
        return 0;
    if (memcmp(a->z, b->z, n * sizeof *a->z) != 0)
        return 0;
    return !colour || memcmp(a->rgb, b->rgb, 3 * n * sizeof *a->rgb) == 0;
}

/* A few random overlapping triangles in a box (the z test decides between them). */
static void random_mesh(gs_mesh *m, int ntri, uint64_t *rs)
{
    int t, k;
    gs_mesh_init(m);
    for (t = 0; t < ntri; t++) {
        uint32_t ix[3];
        for (k = 0; k < 3; k++)
            gs_mesh_add_vertex(m, gs_v3(gt_urange(rs, -1, 1), gt_urange(rs, -1, 1), gt_urange(rs, -1, 1)),
                               gs_v3(0, 0, 1), &ix[k]);
        gs_mesh_add_face(m, ix[0], ix[1], ix[2], 0);
    }
    free(m->nrm);
    m->nrm = NULL; /* flat */
}

/* Screen position and height of vertex p in view v (metres). */
static void project(const gs_view *v, gs_vec3 p, double *x, double *y, double *h)
{
    *x = gs_v3_dot(p, v->ex);
    *y = gs_v3_dot(p, v->ey);
    *h = gs_v3_dot(p, v->ez);
}

/* Barycentric test of (x, y) in face f's projection; the inside margin (in pixels) is returned in
 * *margin (negative outside) and the height there in *h. */
static void face_at(const gs_mesh *m, const gs_view *v, size_t f, double x, double y, double *margin, double *h)
{
    double X[3], Y[3], H[3], a2, l[3], e[3];
    int k;
    for (k = 0; k < 3; k++)
        project(v, m->pos[m->tri[f][k]], &X[k], &Y[k], &H[k]);
    a2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    *margin = -1e9;
    *h = 0;
    if (a2 == 0)
        return;
    for (k = 0; k < 3; k++) {
        int i = (k + 1) % 3, j = (k + 2) % 3;
        double len = hypot(X[j] - X[i], Y[j] - Y[i]);
        l[k] = ((X[i] - x) * (Y[j] - y) - (X[j] - x) * (Y[i] - y)) / a2;
        e[k] = l[k] * fabs(a2) / (len > 0 ? len : 1) / v->pixel_m; /* distance to edge k, pixels */
    }
    *margin = fmin(e[0], fmin(e[1], e[2]));
    *h = l[0] * H[0] + l[1] * H[1] + l[2] * H[2];
}

static void check_mesh(const char *name, const gs_mesh *mesh, double theta, double phi, int res)
{
    gs_machine mach;
    gs_view v;
    gs_view_req req = {10e9, 0, res, 4096, 2};
    gs_frame fast, fast_mt, sim, exe, greco;
    gs_cmdbuf b;
    gs_idpass ip;
    gs_err err;
    gs_render_stats rs;
    int capped, ok_sim, ok_exe, ok_z, ok_mt;
    size_t p, n, covered = 0, wrong = 0, checked = 0, not_top = 0, npx;

    gs_machine_default(&mach);
    memset(&fast, 0, sizeof fast);
    memset(&fast_mt, 0, sizeof fast_mt);
    memset(&sim, 0, sizeof sim);
    memset(&exe, 0, sizeof exe);
    memset(&greco, 0, sizeof greco);
    gs_idpass_init(&ip);
    if (gs_view_fit(&v, mesh, theta * GS_PI / 180, phi * GS_PI / 180, &req, &capped, &err) ||
        gs_render_fast_faces(&mach, mesh, &v, &fast, &rs, &err) ||
        gs_render_fast_faces_mt(&mach, mesh, &v, &fast_mt, NULL, 2, &err) ||
        gs_render_sim_faces(&mach, mesh, &v, &sim, NULL, &err) || gs_render_fast(&mach, mesh, &v, &greco, NULL, &err) ||
        gs_idpass_render_faces(&ip, &mach, mesh, &v, gs_render_fast_faces, 1, &err)) {
        gt_check(0, "%s: render: %s", name, err.msg);
        return;
    }
    gs_cmdbuf_init(&b);
    if (gs_driver_encode_faces(mesh, &v, &b, &err) || gs_hw_execute(&mach, &b, &exe, NULL, &err)) {
        gt_check(0, "%s: execute: %s", name, err.msg);
        return;
    }
    ok_sim = frames_equal(&fast, &sim, 1);
    ok_exe = frames_equal(&fast, &exe, 1);
    ok_mt = frames_equal(&fast, &fast_mt, 1);
    ok_z = frames_equal(&fast, &greco, 0);
    npx = (size_t)fast.width * (size_t)fast.height;
    for (p = 0; p < npx; p++) {
        int i = (int)(p % (size_t)fast.width), j = (int)(p / (size_t)fast.width);
        double x, y, margin, h, hbest = -1e300;
        int32_t f = ip.face[p];
        size_t g, best = SIZE_MAX;
        if (!gs_frame_covered(&fast, p))
            continue;
        covered++;
        gs_view_pixel_xy(&v, i, j, &x, &y);
        if (f < 0) {
            wrong++;
            continue;
        }
        face_at(mesh, &v, (size_t)f, x, y, &margin, &h);
        if (margin < -1.0 / 64) {
            wrong++;
            continue;
        }
        if (margin < 1.0 / 64)
            continue; /* within rounding of an edge: either face */
        checked++;
        for (g = 0; g < mesh->nfaces; g++) {
            double mg, hg;
            face_at(mesh, &v, g, x, y, &mg, &hg);
            if (mg > 1.0 / 64 && hg > hbest) {
                hbest = hg;
                best = g;
            }
        }
        /* the nearest face, unless another is within a few z steps (depth quantisation) */
        if (best != (size_t)f && hbest - h > 8.0 * (v.hmax_m - v.hmin_m) / (double)gs_frame_zclear(&fast))
            not_top++;
    }
    n = mesh->nfaces;
    gt_check(ok_exe && ok_sim && ok_mt, "%s (%zu faces, %dx%d): face-ID frame fast == interpreter == cycle model == "
             "fast on 2 threads, bit for bit (%d %d %d)", name, n, fast.width, fast.height, ok_exe, ok_sim, ok_mt);
    gt_check(ok_z, "%s: face-ID frame's depth codes == the GRECO frame's, bit for bit", name);
    gt_check(covered > 0 && wrong == 0,
             "%s: %zu covered pixels, %zu show no face or a face whose projection misses the pixel centre by more "
             "than 1/64 pixel (0 expected)", name, covered, wrong);
    gt_check(checked > covered / 2 && not_top == 0,
             "%s: %zu pixels checked against the highest face containing them in double: %zu disagree (0 expected)",
             name, checked, not_top);
    gs_frame_release(&fast);
    gs_frame_release(&fast_mt);
    gs_frame_release(&sim);
    gs_frame_release(&exe);
    gs_frame_release(&greco);
    gs_idpass_release(&ip);
    gs_cmdbuf_release(&b);
}

/* One index through the span processor: a triangle snapped in colour-index mode, set up flat, a
 * fragment decoded. */
static uint32_t index_through(const gs_machine *m, float index)
{
    gs_hw_state st;
    gs_hw_cvert cv[3];
    gs_hw_wvert w[3];
    gs_hw_tri t;
    uint32_t z;
    uint16_t rgb[3];
    float pos[3][3] = {{1, 1, 0.5f}, {30, 2, 0.5f}, {2, 30, 0.5f}};
    int k;
    memset(&st, 0, sizeof st);
    st.width = st.height = 32;
    st.colour_index = 1;
    st.two_sided = 1;
    for (k = 0; k < 3; k++) {
        st.xform[k][k] = 1;
        st.vp_scale[k] = 1;
    }
    for (k = 0; k < 3; k++) {
        gs_hw_transform_index(&st, pos[k], index, &cv[k]);
        gs_hw_snap_index(m, &cv[k], &w[k]);
    }
    if (!gs_hw_setup(m, &st, w, &t))
        return UINT32_MAX;
    gs_hw_frag(m, &t, 5, 5, &z, rgb);
    return gs_hw_decode_index(m, rgb);
}

static void check_packing(int colour_bits, int index_bits)
{
    gs_machine m;
    const uint32_t b = (uint32_t)colour_bits;
    uint32_t imax, vals[8], want[8];
    int k, nv, bad = 0;
    gs_machine_default(&m);
    m.colour_bits = colour_bits;
    m.colourindex.index_bits = index_bits;
    imax = (uint32_t)((1ull << gs_hw_index_bits(&m)) - 1);
    nv = 0;
    vals[nv] = 0, want[nv++] = 0;
    vals[nv] = 1, want[nv++] = 1;
    vals[nv] = (1u << b) - 1, want[nv++] = (1u << b) - 1;
    vals[nv] = 1u << b, want[nv++] = 1u << b;
    vals[nv] = imax - 1, want[nv++] = imax - 1;
    vals[nv] = imax, want[nv++] = imax;
    vals[nv] = 16777215u, want[nv++] = imax < 16777215u ? imax : 16777215u;
    for (k = 0; k < nv; k++) {
        uint32_t got = index_through(&m, (float)vals[k]);
        if (got != want[k]) {
            printf("  colour_bits %d index_bits %d: index %u came back %u (want %u)\n", colour_bits, index_bits,
                   vals[k], got, want[k]);
            bad++;
        }
    }
    gt_check(bad == 0, "colour_bits %d, index_bits %d: %d indices at the format's extremes (0, 1, 2^%d - 1, 2^%d, "
             "2^%d - 2, 2^%d - 1, 2^24 - 1 clamped) through snap, flat setup and the span processor", colour_bits,
             index_bits, nv, colour_bits, colour_bits, gs_hw_index_bits(&m), gs_hw_index_bits(&m));
}

static void check_cycles(const gs_mesh *mesh)
{
    gs_machine m1, m2;
    gs_view v;
    gs_view_req req = {10e9, 0, 96, 4096, 2};
    gs_frame a, b;
    gs_render_stats s1, s2;
    gs_err err;
    int capped;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    gs_machine_default(&m1);
    m2 = m1;
    m2.colourindex.setup_cycles_per_triangle = 5000;
    m2.stall_cycles = 1000000;
    m1.stall_cycles = 1000000;
    if (gs_view_fit(&v, mesh, 0.3, 0.2, &req, &capped, &err) || gs_render_sim_faces(&m1, mesh, &v, &a, &s1, &err) ||
        gs_render_sim_faces(&m2, mesh, &v, &b, &s2, &err)) {
        gt_check(0, "cycles: %s", err.msg);
        return;
    }
    gt_check(frames_equal(&a, &b, 1) &&
                 s2.sim_cycles >= s1.sim_cycles + (uint64_t)(5000 - m1.colourindex.setup_cycles_per_triangle) *
                                                      s1.tris_in * 9 / 10,
             "cycle model: setup_cycles_per_triangle 24 -> 5000 over %llu triangles: %llu -> %llu cycles, same frame",
             (unsigned long long)s1.tris_in, (unsigned long long)s1.sim_cycles, (unsigned long long)s2.sim_cycles);
    gs_frame_release(&a);
    gs_frame_release(&b);
}

int main(void)
{
    gs_mesh m;
    gs_err err;
    uint64_t rs = 0x5eedf00dULL;
    gs_machine small;
    gs_view v;
    gs_view_req req = {10e9, 0, 64, 4096, 2};
    gs_frame fb;
    int capped;
    gs_status st;

    random_mesh(&m, 40, &rs);
    check_mesh("40 random overlapping triangles", &m, 20, 30, 128);
    check_mesh("40 random overlapping triangles, other side", &m, 160, 200, 96);
    check_cycles(&m);
    gs_mesh_release(&m);
    gs_mesh_init(&m);
    if (gs_target_build("sphere:r=0.1", 0.002, &m, &err)) {
        gt_check(0, "sphere: %s", err.msg);
    } else {
        check_mesh("sphere r 0.1 (smooth)", &m, 40, 10, 160);
        gs_mesh_release(&m);
    }
    check_packing(8, 24);
    check_packing(8, 16);
    check_packing(12, 24);
    check_packing(4, 24);

    /* capacity: index_bits 8 names 255 faces */
    gs_machine_default(&small);
    small.colourindex.index_bits = 8;
    rs = 99;
    random_mesh(&m, 256, &rs);
    memset(&fb, 0, sizeof fb);
    gt_check(gs_render_face_capacity(&small) == 255 && gs_render_face_capacity(&(gs_machine){0}) == 0,
             "capacity at 8 index bits: %lu faces", (unsigned long)gs_render_face_capacity(&small));
    gs_machine_default(&small);
    gt_check(gs_render_face_capacity(&small) == 16777215u, "capacity at 24 index bits: %lu faces (2^24 - 1)",
             (unsigned long)gs_render_face_capacity(&small));
    small.colourindex.index_bits = 8;
    if (gs_view_fit(&v, &m, 0.1, 0.1, &req, &capped, &err) == GS_OK) {
        st = gs_render_fast_faces(&small, &m, &v, &fb, NULL, &err);
        gt_check(st == GS_ERR_RANGE, "256 faces on an 8-bit index: GS_ERR_RANGE (%s)", st ? err.msg : "ok");
        st = gs_render_sim_faces(&small, &m, &v, &fb, NULL, &err);
        gt_check(st == GS_ERR_RANGE, "the same on the cycle model: GS_ERR_RANGE (%s)", st ? err.msg : "ok");
    }
    gs_frame_release(&fb);
    gs_mesh_release(&m);
    return gt_finish("test_faceid");
}
