/*
 * The command stream and its functional interpreter:
 *   1. gs_cmd_words: the host-bus words of every opcode, counted here from the payload sizes;
 *   2. gs_driver_encode + gs_hw_execute give bit for bit the buffers and counts of gs_render_fast
 *      on all nine built-in targets at several aspects, on random smooth and flat meshes (with
 *      views cut so that triangles cross depth 0 and 1 and the viewport edges), on two machines;
 *   3. TRISTRIP and QUADS give the buffers of the equivalent TRIANGLES (in the order cmd.h
 *      gives), with lighting on and off, the depth test on and off, one- and two-sided;
 *      a strip keeps its first triangle's winding;
 *   4. depth test off writes colour unconditionally and leaves z; lighting off passes colours;
 *      VIEWPORT of the same size keeps the buffer, of another size clears it;
 *   5. every malformed stream gives GS_ERR_ARG "stream: command N: why" with the right N;
 *      driver errors leave the buffer as it was.
 */
#include "testutil.h"

#include "grecosim/cmd.h"
#include "grecosim/driver.h"
#include "grecosim/render.h"
#include "grecosim/targets.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

static uint64_t rng_state = 0x8CB92BA72F3D8DD7ull;
static double urand(void)
{
    return gt_urand(&rng_state);
}
static double urange(double lo, double hi)
{
    return gt_urange(&rng_state, lo, hi);
}

static int same_frame(const gs_frame *a, const gs_frame *b)
{
    size_t n;
    if (a->width != b->width || a->height != b->height || a->z_bits != b->z_bits || a->colour_bits != b->colour_bits)
        return 0;
    n = (size_t)a->width * (size_t)a->height;
    return memcmp(a->z, b->z, n * sizeof *a->z) == 0 && memcmp(a->rgb, b->rgb, 3 * n * sizeof *a->rgb) == 0;
}

static size_t covered(const gs_frame *fb)
{
    size_t i, n = 0;
    for (i = 0; i < (size_t)fb->width * (size_t)fb->height; i++)
        n += gs_frame_covered(fb, i);
    return n;
}

/* ---- 1. words ---- */
static void test_words(void)
{
    /* payload 32-bit values per opcode, from cmd.h's comments */
    static const struct {
        gs_cmd_op op;
        unsigned values;
    } t[] = {{GS_CMD_XFORM, 12}, {GS_CMD_NXFORM, 9}, {GS_CMD_VIEWPORT, 8}, {GS_CMD_MODE, 2},     {GS_CMD_CLEAR, 0},
             {GS_CMD_BEGIN, 1},  {GS_CMD_VERTEX, 6}, {GS_CMD_END, 0},      {GS_CMD_READBACK, 0}, {GS_CMD_FINISH, 0}};
    static const unsigned expect[] = {7, 6, 5, 2, 1, 2, 4, 1, 1, 1};
    int i, ok = 1;
    for (i = 0; i < 10; i++) {
        gs_cmd c = gt_cmd(t[i].op, 0, 0);
        unsigned w = gs_cmd_words(&c);
        if (w != 1 + (t[i].values + 1) / 2 || w != expect[i]) {
            ok = 0;
            printf("  op %d: %u words\n", t[i].op, w);
        }
    }
    gt_check(ok, "gs_cmd_words: XFORM 7, NXFORM 6, VIEWPORT 5, MODE 2, CLEAR 1, BEGIN 2, VERTEX 4, END, READBACK, "
                 "FINISH 1 (tag + payload 32-bit values two to a 64-bit word)");
}

/* ---- 2. driver + execute == gs_render_fast ---- */

/* Render mesh through view both ways; returns 1 if identical.  *pix: covered pixels. */
static int both_ways(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, size_t *pix, const char *what)
{
    gs_frame fa, fb;
    gs_render_stats rs;
    gs_exec_stats es;
    gs_cmdbuf b;
    gs_err err;
    int ok = 1;
    memset(&fa, 0, sizeof fa);
    memset(&fb, 0, sizeof fb);
    gs_cmdbuf_init(&b);
    if (gs_render_fast(m, mesh, v, &fa, &rs, &err)) {
        printf("  %s: render: %s\n", what, err.msg);
        ok = 0;
    } else if (gs_driver_encode(mesh, v, &b, &err)) {
        printf("  %s: encode: %s\n", what, err.msg);
        ok = 0;
    } else if (gs_hw_execute(m, &b, &fb, &es, &err)) {
        printf("  %s: execute: %s\n", what, err.msg);
        ok = 0;
    } else {
        if (!same_frame(&fa, &fb)) {
            printf("  %s: buffers differ\n", what);
            ok = 0;
        }
        if (es.tris_in != rs.tris_in || es.tris_setup != rs.tris_setup || es.fragments != rs.fragments ||
            es.writes != rs.writes || es.vertices != 3 * mesh->nfaces || es.cmds != b.n || es.lines != 0) {
            printf("  %s: counts differ: tris %llu/%llu setup %llu/%llu frags %llu/%llu writes %llu/%llu\n", what,
                   (unsigned long long)es.tris_in, (unsigned long long)rs.tris_in, (unsigned long long)es.tris_setup,
                   (unsigned long long)rs.tris_setup, (unsigned long long)es.fragments,
                   (unsigned long long)rs.fragments, (unsigned long long)es.writes, (unsigned long long)rs.writes);
            ok = 0;
        }
        if (b.n != 9 + 3 * mesh->nfaces || b.cmd[0].op != GS_CMD_VIEWPORT || b.cmd[3].op != GS_CMD_MODE ||
            b.cmd[3].i[0] != (int32_t)GS_MODE_GRECO || b.cmd[3].i[1] != GS_GRECO_LIGHTS ||
            b.cmd[b.n - 1].op != GS_CMD_FINISH) {
            printf("  %s: unexpected stream layout (%zu commands)\n", what, b.n);
            ok = 0;
        }
        *pix = covered(&fb);
    }
    gs_frame_release(&fa);
    gs_frame_release(&fb);
    gs_cmdbuf_release(&b);
    return ok;
}

static void machines(gs_machine m[2])
{
    gs_machine_default(&m[0]);
    gs_machine_default(&m[1]);
    snprintf(m[1].name, sizeof m[1].name, "coarse");
    m[1].z_bits = 16;
    m[1].colour_bits = 5;
    m[1].subpixel_bits = 4;
    m[1].z_frac_bits = 0;
    m[1].colour_frac_bits = 3;
}

static void test_targets(void)
{
    static const double aspects[][2] = {{90, 0}, {60, 30}, {10, 200}, {135, 77}, {0, 0}, {180, 0}, {90, 45}};
    const gs_target_info *t = gs_targets_list();
    gs_machine m[2];
    int ntarget = 0, nflat = 0, frames = 0, ok = 1, a, mi;
    size_t pixels = 0;
    machines(m);
    for (; t->name; t++) {
        gs_mesh mesh;
        gs_err err;
        gs_mesh_init(&mesh);
        if (gs_target_build(t->name, 0.004, &mesh, &err)) {
            printf("  %s: %s\n", t->name, err.msg);
            ok = 0;
            continue;
        }
        ntarget++;
        for (a = 0; a < 2 * (int)(sizeof aspects / sizeof aspects[0]); a++) {
            if (a == (int)(sizeof aspects / sizeof aspects[0])) {
                /* the same target rendered flat: drop the vertex normals (face normals) */
                free(mesh.nrm);
                mesh.nrm = NULL;
                nflat++;
            }
            for (mi = 0; mi < 2; mi++) {
                gs_view v;
                gs_view_req req;
                char what[1024];
                size_t pix = 0;
                memset(&req, 0, sizeof req);
                req.res = mi ? 97 : 240;
                req.max_res = 4096;
                req.margin_px = 2;
                const double *asp = aspects[a % (int)(sizeof aspects / sizeof aspects[0])];
                if (gs_view_fit(&v, &mesh, asp[0] * DEG, asp[1] * DEG, &req, NULL, &err)) {
                    printf("  %s: view: %s\n", t->name, err.msg);
                    ok = 0;
                    continue;
                }
                snprintf(what, sizeof what, "%s%s (%zu faces) at (%g, %g) on %s", t->name, mesh.nrm ? "" : " flat",
                         mesh.nfaces, asp[0], asp[1], m[mi].name);
                if (!both_ways(&m[mi], &mesh, &v, &pix, what))
                    ok = 0;
                pixels += pix;
                frames++;
            }
        }
        gs_mesh_release(&mesh);
    }
    gt_check(ok && ntarget == 9 && nflat == 9,
             "driver + execute == gs_render_fast, bit for bit and in every count, "
             "on %d built-in targets, smooth and flat (%d), x %d aspects x 2 machines: %d frames, %zu covered pixels",
             ntarget, nflat, (int)(sizeof aspects / sizeof aspects[0]), frames, pixels);
}

/* A random mesh: nv vertices in a box, nf faces (some degenerate), smooth (random normals, a few
 * zero) or flat. */
static void random_mesh(gs_mesh *mesh, int smooth, int nv, int nf)
{
    int i;
    gs_mesh_init(mesh);
    gs_mesh_reserve(mesh, (size_t)nv, (size_t)nf, smooth);
    for (i = 0; i < nv; i++) {
        gs_vec3 p = gs_v3(urange(-1, 1), urange(-0.7, 0.7), urange(-0.5, 0.5));
        gs_vec3 n = i % 17 == 0 ? gs_v3(0, 0, 0) : gs_v3_unit(gs_v3(urange(-1, 1), urange(-1, 1), urange(-1, 1)));
        uint32_t idx;
        gs_mesh_add_vertex(mesh, p, n, &idx);
    }
    for (i = 0; i < nf; i++) {
        uint32_t a = (uint32_t)(urand() * nv), b = (uint32_t)(urand() * nv), c = (uint32_t)(urand() * nv);
        if (i % 23 == 0)
            b = a; /* degenerate */
        gs_mesh_add_face(mesh, a, b, c, 0);
    }
}

static void test_random_meshes(void)
{
    gs_machine m[2];
    int trial, ok = 1, frames = 0, cut = 0;
    size_t pixels = 0, faces = 0;
    machines(m);
    for (trial = 0; trial < 40; trial++) {
        gs_mesh mesh;
        gs_view v;
        gs_view_req req;
        gs_err err;
        char what[128];
        size_t pix = 0;
        int smooth = trial % 2, mi = (trial / 2) % 2;
        random_mesh(&mesh, smooth, 30 + trial * 7, 20 + trial * 11);
        faces += mesh.nfaces;
        memset(&req, 0, sizeof req);
        req.res = 64 + 5 * trial;
        req.max_res = 4096;
        req.margin_px = 2;
        if (gs_view_fit(&v, &mesh, urange(0, 180) * DEG, urange(0, 360) * DEG, &req, NULL, &err)) {
            printf("  view: %s\n", err.msg);
            ok = 0;
        } else {
            if (trial % 4 >= 2) {
                /* cut the view: a depth slab inside the mesh and a window off-centre, so that
                 * triangles cross depth 0 and 1 and the viewport's edges */
                double r = v.hmax_m - v.hmin_m;
                v.hmin_m += 0.3 * r;
                v.hmax_m -= 0.25 * r;
                v.x0_m += 0.3 * v.width * v.pixel_m;
                v.height = v.height * 2 / 3 + 1;
                cut++;
            }
            snprintf(what, sizeof what, "random %s mesh %d on %s", smooth ? "smooth" : "flat", trial, m[mi].name);
            if (!both_ways(&m[mi], &mesh, &v, &pix, what))
                ok = 0;
            pixels += pix;
            frames++;
        }
        gs_mesh_release(&mesh);
    }
    gt_check(ok,
             "driver + execute == gs_render_fast on %d random smooth and flat meshes (%zu faces, %d views cut "
             "through depth and the viewport edges): %zu covered pixels",
             frames, faces, cut, pixels);
}

/* ---- 3. strips and quads ---- */

typedef struct rvert {
    float f[6];
} rvert;

/* Identity transform: window = object coordinates, depth = z. */
static void head(gs_cmdbuf *b, int w, int h, unsigned mode)
{
    gt_cmd_viewport(b, w, h, 1.0);
    gt_cmd_op(b, GS_CMD_MODE, (int32_t)mode, 3);
    gt_cmd_op(b, GS_CMD_CLEAR, 0, 0);
}

static void vert(gs_cmdbuf *b, const rvert *v)
{
    gs_cmd c = gt_cmd(GS_CMD_VERTEX, 0, 0);
    memcpy(c.f, v->f, sizeof v->f);
    gt_cmd_push(b, &c);
}

static void vtx(gs_cmdbuf *b, double x, double y, double z, double r, double g, double bl)
{
    rvert v;
    v.f[0] = (float)x, v.f[1] = (float)y, v.f[2] = (float)z;
    v.f[3] = (float)r, v.f[4] = (float)g, v.f[5] = (float)bl;
    vert(b, &v);
}

static int exec_ok(const gs_machine *m, const gs_cmdbuf *b, gs_frame *fb, gs_exec_stats *st)
{
    gs_err err;
    if (gs_hw_execute(m, b, fb, st, &err)) {
        printf("  execute: %s\n", err.msg);
        return 0;
    }
    return 1;
}

static void test_strips_quads(void)
{
    gs_machine m;
    int trial, ok_strip = 1, ok_quad = 1;
    uint64_t tris = 0;
    gs_machine_default(&m);
    for (trial = 0; trial < 64; trial++) {
        static const unsigned modes[] = {GS_MODE_GRECO,
                                         GS_MODE_DEPTH_TEST,
                                         GS_MODE_TWO_SIDED | GS_MODE_DEPTH_TEST,
                                         GS_MODE_LIGHTING,
                                         0,
                                         GS_MODE_TWO_SIDED | GS_MODE_LIGHTING};
        unsigned mode = modes[trial % 6];
        rvert v[40];
        int n = 3 + trial % 30, i, k;
        gs_cmdbuf a, b;
        gs_frame fa, fb;
        gs_exec_stats sa, sb;
        for (i = 0; i < n; i++) {
            /* a wandering strip (or loose vertices) over a 96 x 80 window, depths around [0,1] */
            v[i].f[0] = (float)(8 + 2.7 * i + urange(-6, 6));
            v[i].f[1] = (float)(40 + urange(-30, 30));
            v[i].f[2] = (float)urange(-0.1, 1.1);
            for (k = 3; k < 6; k++)
                v[i].f[k] = (float)urange(-1, 1);
        }
        memset(&fa, 0, sizeof fa);
        memset(&fb, 0, sizeof fb);

        /* TRISTRIP vs TRIANGLES (v_i, v_i+1, v_i+2) for even i, (v_i+1, v_i, v_i+2) for odd */
        gs_cmdbuf_init(&a);
        gs_cmdbuf_init(&b);
        head(&a, 96, 80, mode);
        head(&b, 96, 80, mode);
        gt_cmd_op(&a, GS_CMD_BEGIN, GS_PRIM_TRISTRIP, 0);
        gt_cmd_op(&b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
        for (i = 0; i < n; i++)
            vert(&a, &v[i]);
        for (i = 0; i + 2 < n; i++) {
            vert(&b, &v[i + (i & 1)]);
            vert(&b, &v[i + 1 - (i & 1)]);
            vert(&b, &v[i + 2]);
        }
        gt_cmd_op(&a, GS_CMD_END, 0, 0);
        gt_cmd_op(&b, GS_CMD_END, 0, 0);
        if (!exec_ok(&m, &a, &fa, &sa) || !exec_ok(&m, &b, &fb, &sb) || !same_frame(&fa, &fb) ||
            sa.tris_in != (uint64_t)(n - 2) || sa.tris_in != sb.tris_in || sa.tris_setup != sb.tris_setup ||
            sa.fragments != sb.fragments || sa.writes != sb.writes)
            ok_strip = 0;
        tris += sa.tris_in;
        gs_cmdbuf_release(&a);
        gs_cmdbuf_release(&b);

        /* QUADS vs TRIANGLES (v0 v1 v2), (v0 v2 v3); a trailing partial quad is dropped */
        gs_cmdbuf_init(&a);
        gs_cmdbuf_init(&b);
        head(&a, 96, 80, mode);
        head(&b, 96, 80, mode);
        gt_cmd_op(&a, GS_CMD_BEGIN, GS_PRIM_QUADS, 0);
        gt_cmd_op(&b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
        for (i = 0; i < n; i++)
            vert(&a, &v[i]);
        for (i = 0; i + 3 < n; i += 4) {
            vert(&b, &v[i]);
            vert(&b, &v[i + 1]);
            vert(&b, &v[i + 2]);
            vert(&b, &v[i]);
            vert(&b, &v[i + 2]);
            vert(&b, &v[i + 3]);
        }
        gt_cmd_op(&a, GS_CMD_END, 0, 0);
        gt_cmd_op(&b, GS_CMD_END, 0, 0);
        if (!exec_ok(&m, &a, &fa, &sa) || !exec_ok(&m, &b, &fb, &sb) || !same_frame(&fa, &fb) ||
            sa.tris_in != (uint64_t)(2 * (n / 4)) || sa.tris_in != sb.tris_in || sa.writes != sb.writes)
            ok_quad = 0;
        gs_cmdbuf_release(&a);
        gs_cmdbuf_release(&b);
        gs_frame_release(&fa);
        gs_frame_release(&fb);
    }
    gt_check(ok_strip,
             "64 TRISTRIPs (3..32 vertices, 6 modes) == TRIANGLES (v_i, v_i+1, v_i+2) / (v_i+1, v_i, v_i+2) "
             "bit for bit and in every count (%llu triangles)",
             (unsigned long long)tris);
    gt_check(ok_quad, "64 QUADS streams == TRIANGLES (v0 v1 v2), (v0 v2 v3), trailing partial quads dropped");

    /* a two-sided strip of a 10 x 6 grid of quads: every triangle keeps the first's (front)
     * winding, so no pixel shows a complemented colour, and the strip covers the rectangle
     * without a gap */
    {
        gs_cmdbuf b;
        gs_frame fb;
        gs_exec_stats st;
        int good, col, x, y;
        memset(&fb, 0, sizeof fb);
        gs_cmdbuf_init(&b);
        head(&b, 64, 32, GS_MODE_TWO_SIDED | GS_MODE_DEPTH_TEST);
        gt_cmd_op(&b, GS_CMD_BEGIN, GS_PRIM_TRISTRIP, 0);
        for (col = 0; col <= 10; col++) {
            vtx(&b, 2 + 5.3 * col, 26, 0.5, 0.25, 0.5, 1.0); /* top, then bottom: CCW */
            vtx(&b, 2 + 5.3 * col, 2, 0.5, 0.25, 0.5, 1.0);
        }
        gt_cmd_op(&b, GS_CMD_END, 0, 0);
        good = exec_ok(&m, &b, &fb, &st);
        for (y = 0; y < 32; y++)
            for (x = 0; x < 64; x++) {
                size_t p = (size_t)y * 64 + (size_t)x;
                int inside = x + 0.5 > 2 && x + 0.5 < 55 && y + 0.5 > 2 && y + 0.5 < 26;
                if (inside != gs_frame_covered(&fb, p) ||
                    (inside && (fb.rgb[3 * p] != 64 || fb.rgb[3 * p + 1] != 128 || fb.rgb[3 * p + 2] != 255)))
                    good = 0;
            }
        gt_check(good && st.tris_in == 20 && st.fragments == 53 * 24 && st.writes == 53 * 24,
                 "a two-sided 22-vertex strip: 20 triangles, all front-facing (colour (0.25, 0.5, 1) -> codes (64, "
                 "128, 255), none complemented), covering the 53 x 24 rectangle exactly once");
        gs_cmdbuf_release(&b);
        gs_frame_release(&fb);
    }
}

/* ---- 4. modes and the viewport ---- */
static void test_modes(void)
{
    gs_machine m;
    gs_cmdbuf b;
    gs_frame fb;
    gs_exec_stats st;
    int good;
    size_t p = 10 * 32 + 10;
    gs_machine_default(&m);
    memset(&fb, 0, sizeof fb);

    /* depth test off: the second (farther) triangle overwrites, z stays clear */
    gs_cmdbuf_init(&b);
    head(&b, 32, 32, 0);
    gt_cmd_op(&b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
    vtx(&b, 1, 1, 0.2, 1, 0, 0);
    vtx(&b, 30, 1, 0.2, 1, 0, 0);
    vtx(&b, 1, 30, 0.2, 1, 0, 0);
    vtx(&b, 1, 1, 0.8, 0, 1, 0);
    vtx(&b, 30, 1, 0.8, 0, 1, 0);
    vtx(&b, 1, 30, 0.8, 0, 1, 0);
    gt_cmd_op(&b, GS_CMD_END, 0, 0);
    good = exec_ok(&m, &b, &fb, &st) && fb.rgb[3 * p] == 0 && fb.rgb[3 * p + 1] == 255 && covered(&fb) == 0 &&
           st.writes == st.fragments && st.writes > 0;
    gt_check(good,
             "depth test off: the later, farther triangle's colour everywhere, z left clear, every covered "
             "pixel written (%llu)",
             (unsigned long long)st.writes);
    /* the same with the depth test on: the nearer one stays */
    b.cmd[3].i[0] = GS_MODE_DEPTH_TEST;
    good = exec_ok(&m, &b, &fb, &st) && fb.rgb[3 * p] == 255 && fb.rgb[3 * p + 1] == 0 &&
           fb.z[p] == (uint32_t)llround(0.2 * 0xFFFFFF) && st.writes * 2 == st.fragments;
    gt_check(good, "depth test on: the nearer triangle stays, its depth code %u = round(0.2 (2^24 - 1))",
             (unsigned)fb.z[p]);

    /* VIEWPORT again, same size: contents kept; another size: cleared; no VIEWPORT: empty */
    {
        gs_cmd vp = b.cmd[0];
        gt_cmd_push(&b, &vp);
        good = exec_ok(&m, &b, &fb, &st) && fb.rgb[3 * p] == 255 && fb.width == 32;
        vp.i[0] = 40;
        gt_cmd_push(&b, &vp);
        good = good && exec_ok(&m, &b, &fb, &st) && fb.width == 40 && covered(&fb) == 0 && fb.rgb[3 * p] == 0;
        gt_check(good, "a second VIEWPORT of the same size keeps the frame; one of another size gives a cleared "
                       "40 x 32 frame");
        gs_cmdbuf_release(&b);
        gs_cmdbuf_init(&b);
        gt_cmd_op(&b, GS_CMD_MODE, 0, 0);
        gt_cmd_op(&b, GS_CMD_FINISH, 0, 0);
        good = exec_ok(&m, &b, &fb, &st) && fb.width == 0 && fb.z == NULL && st.cmds == 2;
        gt_check(good, "a stream with no VIEWPORT leaves the frame empty");
        gs_cmdbuf_release(&b);
        gs_cmdbuf_init(&b);
        good = exec_ok(&m, &b, &fb, &st) && st.cmds == 0;
        gt_check(good, "an empty stream runs");
        gs_cmdbuf_release(&b);
    }
    gs_frame_release(&fb);
}

/* ---- 5. malformed streams ---- */

typedef struct bad_case {
    const char *what;
    int at;           /* index of the bad command */
    const char *says; /* part of the message */
} bad_case;

static void build_bad(int which, gs_cmdbuf *b)
{
    gs_cmd c;
    gs_cmdbuf_init(b);
    switch (which) {
    case 0: /* vertex outside */
        head(b, 16, 16, 0);
        vtx(b, 1, 1, 0.5, 1, 1, 1);
        break;
    case 1: /* nested BEGIN */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
        break;
    case 2: /* unknown opcode */
        head(b, 16, 16, 0);
        gt_cmd_op(b, (gs_cmd_op)99, 0, 0);
        break;
    case 3: /* unknown primitive */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, 6, 0);
        break;
    case 4: /* drawing before VIEWPORT */
        gt_cmd_op(b, GS_CMD_MODE, 0, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
        break;
    case 5: /* viewport 0 wide */
        c = gt_cmd(GS_CMD_VIEWPORT, 0, 16);
        gt_cmd_push(b, &c);
        break;
    case 6: /* viewport too tall */
        c = gt_cmd(GS_CMD_VIEWPORT, 16, GS_HW_MAX_VIEWPORT + 1);
        gt_cmd_push(b, &c);
        break;
    case 7: /* NaN in XFORM */
        head(b, 16, 16, 0);
        c = gt_cmd(GS_CMD_XFORM, 0, 0);
        c.f[7] = NAN;
        gt_cmd_push(b, &c);
        break;
    case 8: /* infinity in a vertex */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_LINES, 0);
        c = gt_cmd(GS_CMD_VERTEX, 0, 0);
        c.f[4] = INFINITY;
        gt_cmd_push(b, &c);
        break;
    case 9: /* NaN in VIEWPORT */
        c = gt_cmd(GS_CMD_VIEWPORT, 16, 16);
        c.f[4] = NAN;
        gt_cmd_push(b, &c);
        break;
    case 10: /* END outside */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_END, 0, 0);
        break;
    case 11: /* state inside BEGIN/END */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
        vtx(b, 1, 1, 0.5, 1, 1, 1);
        gt_cmd_op(b, GS_CMD_MODE, 0, 0);
        break;
    case 12: /* stream ends inside BEGIN/END */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0);
        vtx(b, 1, 1, 0.5, 1, 1, 1);
        break;
    case 13: /* command after FINISH */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_FINISH, 0, 0);
        gt_cmd_op(b, GS_CMD_CLEAR, 0, 0);
        break;
    case 14: /* unknown MODE flag */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_MODE, 16, 0); /* 8 is GS_MODE_COLOUR_INDEX */
        break;
    case 15: /* light count */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_MODE, 0, -1);
        break;
    case 16: /* CLEAR before VIEWPORT */
        gt_cmd_op(b, GS_CMD_CLEAR, 0, 0);
        break;
    case 17: /* opcode 0 */
        head(b, 16, 16, 0);
        gt_cmd_op(b, (gs_cmd_op)0, 0, 0);
        break;
    case 18: /* NaN in NXFORM */
        head(b, 16, 16, 0);
        c = gt_cmd(GS_CMD_NXFORM, 0, 0);
        c.f[8] = -NAN;
        gt_cmd_push(b, &c);
        break;
    default: /* unknown opcode inside BEGIN/END */
        head(b, 16, 16, 0);
        gt_cmd_op(b, GS_CMD_BEGIN, GS_PRIM_QUADS, 0);
        gt_cmd_op(b, (gs_cmd_op)11, 0, 0);
        break;
    }
}

static void test_errors(void)
{
    static const bad_case cases[] = {
        {"vertex outside BEGIN/END", 5, "VERTEX outside BEGIN/END"},
        {"nested BEGIN", 6, "nested BEGIN"},
        {"unknown opcode", 5, "unknown opcode 99"},
        {"unknown primitive", 5, "unknown primitive 6"},
        {"BEGIN before VIEWPORT", 1, "BEGIN before any VIEWPORT"},
        {"viewport 0 x 16", 0, "size 0x16 out of range"},
        {"viewport 16 x 8193", 0, "size 16x8193 out of range"},
        {"NaN in XFORM", 5, "XFORM: non-finite"},
        {"infinity in a vertex", 6, "VERTEX: non-finite"},
        {"NaN in VIEWPORT", 0, "VIEWPORT: non-finite"},
        {"END outside BEGIN/END", 5, "END outside BEGIN/END"},
        {"MODE inside BEGIN/END", 7, "MODE inside BEGIN/END"},
        {"stream ends inside BEGIN/END", 7, "ends inside BEGIN/END"},
        {"CLEAR after FINISH", 6, "CLEAR after FINISH"},
        {"unknown MODE flag", 5, "unknown flag bits 0x10"},
        {"-1 lights", 5, "-1 lights"},
        {"CLEAR before VIEWPORT", 0, "CLEAR before any VIEWPORT"},
        {"opcode 0", 5, "unknown opcode 0"},
        {"NaN in NXFORM", 5, "NXFORM: non-finite"},
        {"unknown opcode inside BEGIN/END", 6, "unknown opcode 11"},
    };
    gs_machine m;
    int i;
    gs_machine_default(&m);
    for (i = 0; i < (int)(sizeof cases / sizeof cases[0]); i++) {
        gs_cmdbuf b;
        gs_frame fb;
        gs_exec_stats st;
        gs_err err;
        gs_status rc;
        char prefix[64];
        memset(&fb, 0, sizeof fb);
        memset(&err, 0, sizeof err);
        build_bad(i, &b);
        rc = gs_hw_execute(&m, &b, &fb, &st, &err);
        snprintf(prefix, sizeof prefix, "stream: command %d: ", cases[i].at);
        gt_check(rc == GS_ERR_ARG && strncmp(err.msg, prefix, strlen(prefix)) == 0 && strstr(err.msg, cases[i].says),
                 "%s: GS_ERR_ARG \"%s\"", cases[i].what, err.msg);
        gs_frame_release(&fb);
        gs_cmdbuf_release(&b);
    }

    /* driver errors: the buffer is left as it was */
    {
        gs_mesh mesh;
        gs_view v;
        gs_view_req req;
        gs_cmdbuf b;
        gs_err err;
        gs_status rc;
        random_mesh(&mesh, 1, 10, 10);
        memset(&req, 0, sizeof req);
        req.res = 32;
        req.max_res = 4096;
        gs_view_fit(&v, &mesh, 1.0, 0.5, &req, NULL, &err);
        gs_cmdbuf_init(&b);
        gt_cmd_op(&b, GS_CMD_CLEAR, 0, 0);
        mesh.tri[7][1] = 10;
        rc = gs_driver_encode(&mesh, &v, &b, &err);
        gt_check(rc == GS_ERR_ARG && b.n == 1 && strstr(err.msg, "face 7"),
                 "driver: a face index out of range is GS_ERR_ARG \"%s\", the buffer unchanged", err.msg);
        mesh.tri[7][1] = 1;
        v.width = GS_HW_MAX_VIEWPORT + 1;
        rc = gs_driver_encode(&mesh, &v, &b, &err);
        gt_check(rc == GS_ERR_RANGE && b.n == 1, "driver: a view of %d pixels is GS_ERR_RANGE \"%s\"", v.width,
                 err.msg);
        v.width = 32;
        mesh.pos[mesh.tri[0][0]].x = 1e39;
        rc = gs_driver_encode(&mesh, &v, &b, &err);
        gt_check(rc == GS_ERR_RANGE && b.n == 1, "driver: a position beyond float range is GS_ERR_RANGE \"%s\"",
                 err.msg);
        gs_cmdbuf_release(&b);
        gs_mesh_release(&mesh);
    }
}

int main(void)
{
    test_words();
    test_targets();
    test_random_meshes();
    test_strips_quads();
    test_modes();
    test_errors();
    return gt_finish("test_stream");
}
