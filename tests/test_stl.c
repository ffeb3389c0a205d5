/*
 * STL: binary written by gs_stl_write read back as binary, as ASCII (written here) and as binary
 * with a "solid" header; facet-normal winding; malformed and truncated files give GS_ERR_PARSE
 * with "FILE:LINE: why" (ASCII) or "FILE: why" (binary); a fuzz loop of truncations and
 * mutations never crashes.  Also gs_model_load's dispatch.
 */
#include "grecosim/targets.h"
#include "testutil.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static char path_buf[4][4096];

static const char *tmp(int slot, const char *name)
{
    snprintf(path_buf[slot], sizeof path_buf[slot], "%s/%s", gt_tmpdir(), name);
    return path_buf[slot];
}

static int write_file(const char *path, const void *data, size_t n)
{
    FILE *f = fopen(path, "wb");
    size_t w;
    if (!f)
        return -1;
    w = fwrite(data, 1, n, f);
    fclose(f);
    return w == n ? 0 : -1;
}

static unsigned char *read_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    unsigned char *b;
    long len;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    len = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)len + 1);
    if (b && fread(b, 1, (size_t)len, f) != (size_t)len) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *n = (size_t)len;
    return b;
}

/* Same faces with the same vertex positions, in order (up to a rotation of each triangle). */
static int same_mesh(const gs_mesh *a, const gs_mesh *b, double tol, double *worst)
{
    size_t f;
    *worst = 0;
    if (a->nfaces != b->nfaces)
        return 0;
    for (f = 0; f < a->nfaces; f++) {
        int r, best = 0;
        double bd = 1e300;
        for (r = 0; r < 3; r++) {
            double d = 0;
            int k;
            for (k = 0; k < 3; k++)
                d = fmax(d, gs_v3_norm(gs_v3_sub(a->pos[a->tri[f][k]], b->pos[b->tri[f][(k + r) % 3]])));
            if (d < bd) {
                bd = d;
                best = r;
            }
        }
        (void)best;
        *worst = fmax(*worst, bd);
    }
    return *worst <= tol;
}

static size_t boundary_edges(const gs_mesh *m)
{
    size_t i, n = 0;
    for (i = 0; i < m->nedges; i++)
        n += m->edges[i].kind == GS_EDGE_BOUNDARY;
    return n;
}

/* ASCII STL of a mesh, %.9g (exact for float-valued coordinates). */
static char *ascii_of(const gs_mesh *m, size_t *len)
{
    size_t cap = 200 + m->nfaces * 400, n = 0, f;
    char *s = malloc(cap);
    n += (size_t)snprintf(s + n, cap - n, "solid test\n");
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 nr = gs_mesh_face_normal(m, f);
        int k;
        n += (size_t)snprintf(s + n, cap - n, "  facet normal %.9g %.9g %.9g\n    outer loop\n", nr.x, nr.y, nr.z);
        for (k = 0; k < 3; k++) {
            gs_vec3 p = m->pos[m->tri[f][k]];
            n += (size_t)snprintf(s + n, cap - n, "      vertex %.9g %.9g %.9g\n", p.x, p.y, p.z);
        }
        n += (size_t)snprintf(s + n, cap - n, "    endloop\n  endfacet\n");
    }
    n += (size_t)snprintf(s + n, cap - n, "endsolid test\n");
    *len = n;
    return s;
}

static void test_round_trip(void)
{
    gs_mesh src, bin, asc, sol;
    gs_err e;
    gs_status st;
    double worst = 0;
    int same;
    const char *pb = tmp(0, "sphere.stl"), *pa = tmp(1, "sphere_ascii.stl"), *ps = tmp(2, "sphere_solid.stl");
    size_t n;
    unsigned char *raw;
    gs_mesh_init(&src);
    gs_mesh_init(&bin);
    gs_mesh_init(&asc);
    gs_mesh_init(&sol);
    if (gs_target_build("sphere:r=0.8", 2e-2, &src, &e)) {
        gt_check(0, "sphere for the round trip: %s", e.msg);
        return;
    }
    st = gs_stl_write(pb, &src, &e);
    gt_check(st == GS_OK, "gs_stl_write %zu faces to %s", src.nfaces, pb);
    raw = read_file(pb, &n);
    gt_check(raw && n == 84 + 50 * src.nfaces && memcmp(raw, "solid", 5) != 0,
             "binary file: %zu bytes = 84 + 50 * %zu, header not 'solid'", n, src.nfaces);
    st = gs_stl_load(pb, &bin, &e);
    gt_check(st == GS_OK, "binary STL read back: %s", st ? e.msg : "ok");
    same = same_mesh(&src, &bin, 1e-7, &worst);
    gt_check(same && bin.nrm == NULL,
             "binary: %zu faces, positions within float rounding (worst %.2g m), flat (no normals)", bin.nfaces, worst);
    gt_check(bin.nverts == src.nverts, "binary: vertices welded by position (%zu, sphere has %zu)", bin.nverts,
             src.nverts);
    gt_check(boundary_edges(&bin) == 0 && bin.chord_m == 0 && bin.nmats == 1 && strcmp(bin.mat_names[0], "default") == 0,
             "binary: closed after welding, chord unknown, material \"default\"");
    {
        size_t f, bad = 0;
        for (f = 0; f < bin.nfaces; f++) {
            gs_vec3 c = gs_v3_scale(gs_v3_add(gs_v3_add(bin.pos[bin.tri[f][0]], bin.pos[bin.tri[f][1]]),
                                              bin.pos[bin.tri[f][2]]),
                                    1.0 / 3);
            bad += gs_v3_dot(gs_mesh_face_normal(&bin, f), c) <= 0;
        }
        gt_check(bad == 0, "binary: every face wound outward (%zu not)", bad);
    }
    {
        size_t alen;
        char *a = ascii_of(&bin, &alen);
        write_file(pa, a, alen);
        free(a);
        st = gs_stl_load(pa, &asc, &e);
        gt_check(st == GS_OK && same_mesh(&bin, &asc, 1e-8, &worst) && asc.nverts == bin.nverts && asc.nrm == NULL,
                 "ASCII STL (%%.9g) of the same facets read back: same faces and welding, positions within 1e-8 m: %s", st ? e.msg : "ok");
    }
    if (raw) {
        memcpy(raw, "solid grecosim", 14);
        write_file(ps, raw, n);
        st = gs_stl_load(ps, &sol, &e);
        gt_check(st == GS_OK && same_mesh(&bin, &sol, 0, &worst),
                 "binary STL whose header starts with 'solid' read as binary: %s", st ? e.msg : "ok");
    }
    /* model dispatch, upper-case extension */
    {
        gs_mesh mm;
        const char *pu = tmp(3, "SPHERE.STL");
        gs_mesh_init(&mm);
        if (raw)
            write_file(pu, raw, n);
        st = gs_model_load(pu, &mm, &e);
        gt_check(st == GS_OK && mm.nfaces == bin.nfaces, "gs_model_load dispatches .STL: %s", st ? e.msg : "ok");
        gs_mesh_release(&mm);
    }
    free(raw);
    gs_mesh_release(&src);
    gs_mesh_release(&bin);
    gs_mesh_release(&asc);
    gs_mesh_release(&sol);
}

static void test_winding(void)
{
    static const char text[] = "solid w\n"
                               "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
                               " endloop\nendfacet\n"
                               "facet normal 0 0 0\n outer loop\n  vertex 0 0 1\n  vertex 1 0 1\n  vertex 0 1 1\n"
                               " endloop\nendfacet\n"
                               "FACET NORMAL 0 0 1\n OUTER LOOP\n  VERTEX 0 0 2\n  VERTEX 1 0 2\n  VERTEX 0 1 2\n"
                               " ENDLOOP\nENDFACET\n"
                               "endsolid w\nsolid second\nfacet normal 0 0 1 outer loop vertex 0 0 3 vertex 1 0 3 "
                               "vertex 0 1 3 endloop endfacet endsolid\n";
    const char *p = tmp(0, "winding.stl");
    gs_mesh m;
    gs_err e;
    gs_status st;
    gs_mesh_init(&m);
    write_file(p, text, sizeof text - 1);
    st = gs_stl_load(p, &m, &e);
    gt_check(st == GS_OK && m.nfaces == 4, "ASCII with upper-case keywords, two solids, free layout: %zu facets (%s)",
             m.nfaces, st ? e.msg : "ok");
    if (!st) {
        gt_check(gs_mesh_face_normal(&m, 0).z == -1, "facet whose normal (-z) disagrees with its winding: swapped");
        gt_check(gs_mesh_face_normal(&m, 1).z == 1, "zero facet normal: file winding kept");
        gt_check(gs_mesh_face_normal(&m, 2).z == 1 && gs_mesh_face_normal(&m, 3).z == 1, "agreeing normals: kept");
    }
    gs_mesh_release(&m);
}

/* A binary STL of nfacets facets claiming count in its header. */
static unsigned char *binary_stl(uint32_t count, size_t nfacets, const char *head, size_t *len)
{
    size_t n = 84 + 50 * nfacets, i;
    unsigned char *b = calloc(1, n);
    float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    memcpy(b, head, strlen(head));
    b[80] = (unsigned char)(count & 0xff);
    b[81] = (unsigned char)(count >> 8 & 0xff);
    b[82] = (unsigned char)(count >> 16 & 0xff);
    b[83] = (unsigned char)(count >> 24 & 0xff);
    for (i = 0; i < nfacets; i++) {
        tri[11] = (float)i; /* distinct facets */
        tri[5] = (float)i;
        tri[8] = (float)i;
        memcpy(b + 84 + 50 * i, tri, sizeof tri); /* little-endian host assumed by the test */
    }
    *len = n;
    return b;
}

static void expect_fail(const char *name, const void *data, size_t n, gs_status want, const char *msg)
{
    const char *p = tmp(0, name);
    char full[8192];
    gs_mesh m;
    gs_err e;
    gs_status st;
    gs_mesh_init(&m);
    write_file(p, data, n);
    strcpy(e.msg, "(none)");
    st = gs_stl_load(p, &m, &e);
    snprintf(full, sizeof full, "%s%s", p, msg);
    gt_check(st == want && strstr(e.msg, full) != NULL && m.nfaces == 0 && m.pos == NULL,
             "%s: status %d (want %d), \"%s\" contains \"FILE%s\"", name, st, want, e.msg, msg);
    gs_mesh_release(&m);
}

static void test_malformed(void)
{
    static const char head[] = "solid x\nfacet normal 0 0 1\n outer loop\n";
    static const struct {
        const char *name, *text, *msg;
    } ascii[] = {
        {"two_vertices.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n endloop\n",
         ":6: expected 'vertex', got 'endloop'"},
        {"bad_number.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 abc\n", ":4: bad number 'abc'"},
        {"nan.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex nan 0 0\n", ":4: non-finite vertex coordinate 'nan'"},
        {"inf_normal.stl", "solid x\nfacet normal 0 inf 1\n", ":2: non-finite facet normal 'inf'"},
        {"short_normal.stl", "solid x\nfacet normal 0 0\n outer loop\n", ":3: bad number 'outer'"},
        {"truncated.stl", "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0", ":5: expected vertex "
                                                                                                  "coordinate, got end "
                                                                                                  "of file"},
        {"no_endsolid.stl",
         "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n",
         ":8: expected 'facet' or 'endsolid', got end of file"},
        {"four_vertices.stl",
         "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n  vertex 1 1 0\n",
         ":7: facet with more than 3 vertices"},
        {"no_facets.stl", "solid empty\nendsolid empty\n", ":2: no facets"},
        {"junk_after.stl",
         "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n"
         "endsolid x\ngarbage\n",
         ":10: expected 'solid' or end of file after 'endsolid', got 'garbage'"},
        {"no_loop.stl", "solid x\nfacet normal 0 0 1\n vertex 0 0 0\n", ":3: expected 'outer', got 'vertex'"},
        {"bad_keyword.stl", "solid x\nfacets normal 0 0 1\n", ":2: expected 'facet', got 'facets'"},
        {"missing_endfacet.stl",
         "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nfacet\n",
         ":8: expected 'endfacet', got 'facet'"},
    };
    size_t i, n;
    unsigned char *b;
    (void)head;
    for (i = 0; i < sizeof ascii / sizeof *ascii; i++)
        expect_fail(ascii[i].name, ascii[i].text, strlen(ascii[i].text), GS_ERR_PARSE, ascii[i].msg);
    b = binary_stl(12, 7, "binary", &n);
    expect_fail("truncated_bin.stl", b, n, GS_ERR_PARSE, ": truncated: header says 12 facets, file holds 7");
    free(b);
    b = binary_stl(0, 0, "binary", &n);
    expect_fail("zero_bin.stl", b, n, GS_ERR_PARSE, ": no facets");
    free(b);
    b = binary_stl(2, 3, "binary", &n);
    expect_fail("long_bin.stl", b, n, GS_ERR_PARSE, ": 234 bytes do not match the header's 2 facets");
    free(b);
    expect_fail("tiny_bin.stl", "binary", 6, GS_ERR_PARSE, ": truncated: a binary STL needs an 84-byte header");
    expect_fail("empty.stl", "", 0, GS_ERR_PARSE, ": truncated");
    b = binary_stl(3, 3, "binary", &n);
    {
        float bad = NAN;
        memcpy(b + 84 + 50 + 12 + 4, &bad, 4); /* facet 2, first vertex y */
    }
    expect_fail("nan_bin.stl", b, n, GS_ERR_PARSE, ": facet 2: non-finite vertex coordinate");
    free(b);
    /* a binary file with a 'solid' header and the wrong count is taken for ASCII and fails cleanly */
    b = binary_stl(5, 3, "solid looks like text", &n);
    expect_fail("solid_bad_count.stl", b, n, GS_ERR_PARSE, ":1: NUL byte");
    free(b);
    {
        gs_mesh m;
        gs_err e;
        gs_status st;
        const char *p = tmp(0, "does_not_exist.stl");
        gs_mesh_init(&m);
        st = gs_stl_load(p, &m, &e);
        gt_check(st == GS_ERR_IO && strstr(e.msg, p) && strstr(e.msg, "No such file"), "missing file: GS_ERR_IO \"%s\"",
                 e.msg);
        st = gs_model_load(p, &m, &e);
        gt_check(st == GS_ERR_IO && strstr(e.msg, p) && strstr(e.msg, "No such file"),
                 "gs_model_load missing file: GS_ERR_IO \"%s\"", e.msg);
        st = gs_model_load("part.ply", &m, &e);
        gt_check(st == GS_ERR_ARG && strcmp(e.msg, "part.ply: unknown model format (expected .stl, .obj, .igs or .iges)") == 0,
                 "gs_model_load .ply: GS_ERR_ARG \"%s\"", e.msg);
        st = gs_model_load("noext", &m, &e);
        gt_check(st == GS_ERR_ARG && strstr(e.msg, "unknown model format"), "gs_model_load without extension: \"%s\"",
                 e.msg);
        st = gs_model_load(gt_tmpdir(), &m, &e);
        gt_check(st == GS_ERR_ARG, "gs_model_load of a directory name without extension: GS_ERR_ARG");
        {
            char dir[4200];
            snprintf(dir, sizeof dir, "%s/dir.stl", gt_tmpdir());
            gt_run("true", NULL, 0);
            {
                char cmd[4300];
                snprintf(cmd, sizeof cmd, "mkdir -p '%s'", dir);
                gt_run(cmd, NULL, 0);
            }
            st = gs_model_load(dir, &m, &e);
            gt_check(st == GS_ERR_IO && strstr(e.msg, dir), "a directory named .stl: GS_ERR_IO \"%s\"", e.msg);
        }
        {
            gs_mesh one;
            gs_mesh_init(&one);
            gs_mesh_add_vertex(&one, gs_v3(0, 0, 0), gs_v3(0, 0, 0), NULL);
            gs_mesh_add_vertex(&one, gs_v3(1, 0, 0), gs_v3(0, 0, 0), NULL);
            gs_mesh_add_vertex(&one, gs_v3(0, 1, 0), gs_v3(0, 0, 0), NULL);
            gs_mesh_add_face(&one, 0, 1, 2, 0);
            st = gs_stl_write("/nonexistent-dir/x.stl", &one, &e);
            gt_check(st == GS_ERR_IO && strstr(e.msg, "/nonexistent-dir/x.stl: "), "write to a missing directory: \"%s\"",
                     e.msg);
            one.pos[1].x = 1e300;
            st = gs_stl_write(tmp(0, "big.stl"), &one, &e);
            gt_check(st == GS_ERR_ARG, "write of a coordinate beyond float range refused: \"%s\"", e.msg);
            gs_mesh_release(&one);
        }
        gs_mesh_release(&m);
    }
}

/* fuzz generator state (gt_rand) */
static uint64_t rng_state = 88172645463325252ull;
static uint64_t rnd(void) { return gt_rand(&rng_state); }

static int valid_mesh(const gs_mesh *m)
{
    size_t i;
    if (m->nfaces == 0 || m->nrm != NULL)
        return 0;
    for (i = 0; i < m->nfaces; i++)
        if (m->tri[i][0] >= m->nverts || m->tri[i][1] >= m->nverts || m->tri[i][2] >= m->nverts || m->mat[i] >= m->nmats)
            return 0;
    for (i = 0; i < m->nverts; i++)
        if (!isfinite(m->pos[i].x) || !isfinite(m->pos[i].y) || !isfinite(m->pos[i].z))
            return 0;
    return 1;
}

static void fuzz(const char *label, const unsigned char *orig, size_t n, int iters)
{
    unsigned char *buf = malloc(n + 64);
    const char *p = tmp(0, "fuzz.stl");
    int i, bad = 0, ok = 0, parse = 0;
    for (i = 0; i < iters; i++) {
        size_t len = n, k, nm;
        gs_mesh m;
        gs_err e;
        gs_status st;
        memcpy(buf, orig, n);
        if (rnd() % 3 == 0)
            len = (size_t)(rnd() % (n + 1));
        nm = (size_t)(rnd() % 8);
        for (k = 0; k < nm && len > 0; k++) {
            size_t at = (size_t)(rnd() % len);
            static const char pick[] = " \n0123456789.-+eE/nanifNAsolidfacetvertex\0\xff";
            buf[at] = rnd() % 2 ? (unsigned char)pick[rnd() % (sizeof pick - 1)] : (unsigned char)rnd();
        }
        write_file(p, buf, len);
        gs_mesh_init(&m);
        st = gs_stl_load(p, &m, &e);
        if (st == GS_OK) {
            ok++;
            bad += !valid_mesh(&m);
        } else if (st == GS_ERR_PARSE && strncmp(e.msg, p, strlen(p)) == 0) {
            parse++;
        } else {
            bad++;
            if (bad < 5)
                printf("info fuzz %s: status %d \"%s\"\n", label, st, e.msg);
        }
        gs_mesh_release(&m);
    }
    gt_check(bad == 0, "fuzz %s: %d mutated/truncated files, %d loaded valid, %d GS_ERR_PARSE with the file name, %d other",
             label, iters, ok, parse, bad);
    free(buf);
}

static void test_fuzz(void)
{
    gs_mesh src;
    gs_err e;
    const char *pb = tmp(1, "fuzz_src.stl");
    size_t n, alen;
    unsigned char *raw;
    char *a;
    gs_mesh_init(&src);
    if (gs_target_build("cylinder:r=0.1,l=0.3", 1e9, &src, &e))
        return;
    src.nfaces = 40;
    gs_stl_write(pb, &src, &e);
    raw = read_file(pb, &n);
    a = ascii_of(&src, &alen);
    if (raw)
        fuzz("binary", raw, n, 1500);
    fuzz("ascii", (const unsigned char *)a, alen, 1500);
    if (raw) {
        memcpy(raw, "solid ", 6);
        fuzz("binary with 'solid' header", raw, n, 500);
    }
    free(raw);
    free(a);
    gs_mesh_release(&src);
}

int main(void)
{
    test_round_trip();
    test_winding();
    test_malformed();
    test_fuzz();
    gt_cleanup_tmpdir();
    return gt_finish("test_stl");
}
