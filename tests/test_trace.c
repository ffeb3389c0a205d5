/*
 * Trace files (src/io/trace.c, docs/trace-format.md):
 *   1. the bytes of a small trace against an encoder written here from the documented layout
 *      (with its own bitwise CRC-32, checked on "123456789" = 0xCBF43926);
 *   2. round trip bit-exact: random streams of every opcode with arbitrary payload bits (NaNs,
 *      infinities, -0, denormals included) read back identical; a driver frame of a target
 *      replays from its trace to the same buffers;
 *   3. every malformed case is GS_ERR_PARSE "FILE: why (record N)" (or header/trailer), an
 *      unreadable file GS_ERR_IO, and the buffer is left unchanged; write errors;
 *   4. fuzz: random truncations, byte flips, insertions and deletions, with and without the
 *      checksum fixed up, never crash; whatever reads back re-writes to the same bytes and runs
 *      through gs_hw_execute without crashing.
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
#include <sys/stat.h>

static uint64_t rng_state = 0x4F1BBCDCBFA53E0Bull;
static uint32_t rnd(void)
{
    return gt_rand32(&rng_state);
}

/* ---- the documented layout, encoded independently ---- */

static uint32_t ref_crc32(const unsigned char *p, size_t n)
{
    uint32_t c = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        c ^= p[i];
        for (k = 0; k < 8; k++)
            c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
    }
    return ~c;
}

typedef struct bytes {
    unsigned char *p;
    size_t n, cap;
} bytes;

static void put(bytes *b, const void *src, size_t n)
{
    if (b->n + n > b->cap) {
        b->cap = 2 * (b->n + n) + 64;
        b->p = realloc(b->p, b->cap);
        if (!b->p)
            exit(1);
    }
    memcpy(b->p + b->n, src, n);
    b->n += n;
}

static void put_u32(bytes *b, uint32_t v)
{
    unsigned char q[4] = {(unsigned char)v, (unsigned char)(v >> 8), (unsigned char)(v >> 16),
                          (unsigned char)(v >> 24)};
    put(b, q, 4);
}

static void put_f32(bytes *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_u32(b, u);
}

/* payload counts per opcode, from cmd.h */
static void counts(uint32_t op, int *ni, int *nf)
{
    static const int t[11][2] = {{0, 0}, {0, 12}, {0, 9}, {2, 6}, {2, 0}, {0, 0},
                                 {1, 0}, {0, 6},  {0, 0}, {0, 0}, {0, 0}};
    *ni = t[op][0];
    *nf = t[op][1];
}

static bytes ref_encode(const gs_cmdbuf *b)
{
    bytes o = {NULL, 0, 0};
    size_t i;
    int k, ni, nf;
    put(&o, "GRECOTRC", 8);
    put_u32(&o, 1);
    put_u32(&o, 0);
    put_u32(&o, (uint32_t)b->n);
    put_u32(&o, 0);
    for (i = 0; i < b->n; i++) {
        counts(b->cmd[i].op, &ni, &nf);
        put_u32(&o, b->cmd[i].op);
        for (k = 0; k < ni; k++)
            put_u32(&o, (uint32_t)b->cmd[i].i[k]);
        for (k = 0; k < nf; k++)
            put_f32(&o, b->cmd[i].f[k]);
    }
    put(&o, "TEND", 4);
    put_u32(&o, ref_crc32(o.p, o.n));
    return o;
}

/* ---- files ---- */

static int slurp(const char *path, bytes *out)
{
    FILE *f = fopen(path, "rb");
    unsigned char buf[4096];
    size_t n;
    out->n = 0;
    if (!f)
        return 0;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        put(out, buf, n);
    fclose(f);
    return 1;
}

static void spill(const char *path, const unsigned char *p, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f || (n && fwrite(p, 1, n, f) != n)) {
        perror(path);
        exit(1);
    }
    fclose(f);
}

static const char *tmp(const char *name)
{
    static char buf[8][4096];
    static int k;
    k = (k + 1) % 8;
    snprintf(buf[k], sizeof buf[k], "%s/%s", gt_tmpdir(), name);
    return buf[k];
}

/* Commands equal in opcode and payload bits (the unused fields read back as zero). */
static int same_stream(const gs_cmdbuf *a, const gs_cmdbuf *b)
{
    size_t i;
    if (a->n != b->n)
        return 0;
    for (i = 0; i < a->n; i++) {
        int ni, nf;
        if (a->cmd[i].op != b->cmd[i].op)
            return 0;
        counts(a->cmd[i].op, &ni, &nf);
        if (memcmp(a->cmd[i].i, b->cmd[i].i, (size_t)ni * 4) || memcmp(a->cmd[i].f, b->cmd[i].f, (size_t)nf * 4))
            return 0;
    }
    return 1;
}

/* A random stream: every opcode, payload words of arbitrary bits. */
static void random_stream(gs_cmdbuf *b, size_t n)
{
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        gs_cmd c = gt_cmd(1 + rnd() % 10, 0, 0);
        for (k = 0; k < 2; k++)
            c.i[k] = (int32_t)(rnd() ^ (rnd() << 16));
        for (k = 0; k < 12; k++) {
            uint32_t u = rnd() ^ (rnd() << 16);
            if (rnd() % 8 == 0)
                u = (rnd() % 2 ? 0x7FC00000u : 0x7F800001u) ^ (rnd() % 2 ? 0x80000000u : 0); /* NaNs */
            if (rnd() % 16 == 0)
                u = rnd() % 2 ? 0x80000000u : 0x00000001u; /* -0, smallest denormal */
            memcpy(&c.f[k], &u, 4);
        }
        /* unused payload fields are not stored */
        {
            int ni, nf;
            counts(c.op, &ni, &nf);
            for (k = ni; k < 2; k++)
                c.i[k] = 0;
            for (k = nf; k < 12; k++)
                c.f[k] = 0.0f;
        }
        gt_cmd_push(b, &c);
    }
}

/* ---- 1. layout ---- */
static void test_layout(void)
{
    gs_cmdbuf b;
    gs_cmd c;
    gs_err err;
    bytes want, got = {NULL, 0, 0};
    const char *path = tmp("layout.trc");
    int k;
    gt_check(ref_crc32((const unsigned char *)"123456789", 9) == 0xCBF43926u,
             "the test's CRC-32 gives 0xCBF43926 for \"123456789\"");
    gs_cmdbuf_init(&b);
    c = gt_cmd(GS_CMD_VIEWPORT, 0, 0);
    c.i[0] = 320;
    c.i[1] = 240;
    for (k = 0; k < 6; k++)
        c.f[k] = 0.5f * (float)k - 1.0f;
    gt_cmd_push(&b, &c);
    c = gt_cmd(GS_CMD_XFORM, 0, 0);
    for (k = 0; k < 12; k++)
        c.f[k] = (float)k / 7.0f;
    gt_cmd_push(&b, &c);
    c = gt_cmd(GS_CMD_NXFORM, 0, 0);
    for (k = 0; k < 9; k++)
        c.f[k] = -(float)k;
    gt_cmd_push(&b, &c);
    c = gt_cmd(GS_CMD_MODE, 0, 0);
    c.i[0] = (int32_t)GS_MODE_GRECO;
    c.i[1] = GS_GRECO_LIGHTS;
    gt_cmd_push(&b, &c);
    gt_cmd_op(&b, GS_CMD_CLEAR, 0, 0);
    c = gt_cmd(GS_CMD_BEGIN, 0, 0);
    c.i[0] = GS_PRIM_TRIANGLES;
    gt_cmd_push(&b, &c);
    c = gt_cmd(GS_CMD_VERTEX, 0, 0);
    for (k = 0; k < 6; k++)
        c.f[k] = 1.25f * (float)k;
    gt_cmd_push(&b, &c);
    gt_cmd_op(&b, GS_CMD_END, 0, 0);
    gt_cmd_op(&b, GS_CMD_READBACK, 0, 0);
    gt_cmd_op(&b, GS_CMD_FINISH, 0, 0);
    want = ref_encode(&b);
    k = gs_trace_write(path, &b, &err) == GS_OK && slurp(path, &got) && got.n == want.n &&
        memcmp(got.p, want.p, want.n) == 0;
    gt_check(k,
             "a 10-command trace is byte for byte the documented layout (%zu bytes: 24 header, records, 8 "
             "trailer)",
             got.n);
    gt_check(want.n == 24 + 4 * 10 + 4 * (8 + 12 + 9 + 2 + 1 + 6) + 8,
             "layout size: 24 + 4 per opcode + 4 per "
             "payload value + 8 = %zu",
             want.n);
    free(want.p);
    free(got.p);
    gs_cmdbuf_release(&b);
}

/* ---- 2. round trip ---- */
static void test_round_trip(void)
{
    int t, ok = 1;
    size_t total = 0;
    for (t = 0; t < 50; t++) {
        gs_cmdbuf a, b;
        gs_err err;
        const char *path = tmp("rt.trc");
        bytes want, got = {NULL, 0, 0};
        gs_cmdbuf_init(&a);
        gs_cmdbuf_init(&b);
        random_stream(&a, (size_t)(t * 37 % 500));
        want = ref_encode(&a);
        if (gs_trace_write(path, &a, &err) || gs_trace_read(path, &b, &err) || !same_stream(&a, &b) ||
            !slurp(path, &got) || got.n != want.n || memcmp(got.p, want.p, want.n)) {
            ok = 0;
            printf("  trial %d: %s\n", t, err.msg);
        }
        total += a.n;
        free(want.p);
        free(got.p);
        gs_cmdbuf_release(&a);
        gs_cmdbuf_release(&b);
    }
    gt_check(ok,
             "50 random streams (%zu commands, every opcode, payloads of arbitrary bits with NaNs, -0 and "
             "denormals) write and read back bit for bit, bytes as the layout",
             total);

    /* a driver frame of a target replays from its trace to the same buffers */
    {
        gs_mesh mesh;
        gs_view v;
        gs_view_req req;
        gs_cmdbuf a, b;
        gs_frame fa, fb;
        gs_machine m;
        gs_err err;
        const char *path = tmp("almond.trc");
        int good;
        gs_machine_default(&m);
        gs_mesh_init(&mesh);
        memset(&req, 0, sizeof req);
        req.res = 200;
        req.max_res = 4096;
        req.margin_px = 2;
        gs_cmdbuf_init(&a);
        gs_cmdbuf_init(&b);
        memset(&fa, 0, sizeof fa);
        memset(&fb, 0, sizeof fb);
        good = gs_target_build("almond", 0.002, &mesh, &err) == GS_OK &&
               gs_view_fit(&v, &mesh, 1.2, 0.4, &req, NULL, &err) == GS_OK &&
               gs_driver_encode(&mesh, &v, &a, &err) == GS_OK && gs_trace_write(path, &a, &err) == GS_OK &&
               gs_trace_read(path, &b, &err) == GS_OK && gs_hw_execute(&m, &a, &fa, NULL, &err) == GS_OK &&
               gs_hw_execute(&m, &b, &fb, NULL, &err) == GS_OK && fa.width == fb.width && fa.height == fb.height &&
               memcmp(fa.z, fb.z, (size_t)fa.width * (size_t)fa.height * sizeof *fa.z) == 0 &&
               memcmp(fa.rgb, fb.rgb, 3 * (size_t)fa.width * (size_t)fa.height * sizeof *fa.rgb) == 0;
        gt_check(good, "the almond's GRECO frame (%zu commands) replays from its trace to identical buffers%s%s", a.n,
                 good ? "" : ": ", good ? "" : err.msg);
        {
            bytes f = {NULL, 0, 0};
            size_t faces = mesh.nfaces;
            int read_ok = slurp(path, &f);
            gt_check(read_ok && f.n == 196 + 84 * faces, "its trace is 196 + 84 n bytes for n = %zu faces (%zu bytes)",
                     faces, f.n);
            free(f.p);
        }
        gs_frame_release(&fa);
        gs_frame_release(&fb);
        gs_cmdbuf_release(&a);
        gs_cmdbuf_release(&b);
        gs_mesh_release(&mesh);
    }
}

/* ---- 3. malformed ---- */

/* Read bytes p[0..n) as a trace; returns the status and the message in err.  A buffer holding
 * one command beforehand must be left as it was on error. */
static gs_status read_bytes(const unsigned char *p, size_t n, gs_err *err, int *unchanged)
{
    const char *path = tmp("bad.trc");
    gs_cmdbuf b;
    gs_status rc;
    gs_cmdbuf_init(&b);
    gt_cmd_op(&b, GS_CMD_CLEAR, 0, 0);
    spill(path, p, n);
    memset(err, 0, sizeof *err);
    rc = gs_trace_read(path, &b, err);
    if (unchanged)
        *unchanged = b.n == 1 && b.cmd[0].op == GS_CMD_CLEAR;
    gs_cmdbuf_release(&b);
    return rc;
}

static void fix_crc(unsigned char *p, size_t n)
{
    uint32_t c = ref_crc32(p, n - 4);
    p[n - 4] = (unsigned char)c, p[n - 3] = (unsigned char)(c >> 8), p[n - 2] = (unsigned char)(c >> 16),
          p[n - 1] = (unsigned char)(c >> 24);
}

static void set_u32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16),
    p[3] = (unsigned char)(v >> 24);
}

static void check_bad(const char *what, const unsigned char *p, size_t n, const char *says)
{
    gs_err err;
    int unchanged;
    gs_status rc = read_bytes(p, n, &err, &unchanged);
    gt_check(rc == GS_ERR_PARSE && strstr(err.msg, says) && strstr(err.msg, "bad.trc: ") && unchanged,
             "%s: GS_ERR_PARSE \"%s\"", what, strstr(err.msg, "bad.trc") ? strstr(err.msg, "bad.trc") : err.msg);
}

static void test_malformed(void)
{
    gs_cmdbuf b;
    bytes good;
    unsigned char *p;
    size_t n, cut;
    gs_err err;
    int ok = 1, k, unchanged;
    /* a stream: VIEWPORT, MODE, CLEAR, BEGIN, 3 VERTEX, END, FINISH (9 records) */
    gs_cmd c;
    gs_cmdbuf_init(&b);
    c = gt_cmd(GS_CMD_VIEWPORT, 0, 0);
    c.i[0] = c.i[1] = 8;
    c.f[0] = c.f[1] = c.f[2] = 1.0f;
    gt_cmd_push(&b, &c);
    c = gt_cmd(GS_CMD_MODE, 0, 0);
    gt_cmd_push(&b, &c);
    gt_cmd_op(&b, GS_CMD_CLEAR, 0, 0);
    c = gt_cmd(GS_CMD_BEGIN, 0, 0);
    c.i[0] = GS_PRIM_TRIANGLES;
    gt_cmd_push(&b, &c);
    for (k = 0; k < 3; k++) {
        c = gt_cmd(GS_CMD_VERTEX, 0, 0);
        c.f[0] = (float)(k == 1 ? 7 : 1);
        c.f[1] = (float)(k == 2 ? 7 : 1);
        c.f[2] = 0.5f;
        c.f[3] = 1.0f;
        gt_cmd_push(&b, &c);
    }
    gt_cmd_op(&b, GS_CMD_END, 0, 0);
    gt_cmd_op(&b, GS_CMD_FINISH, 0, 0);
    good = ref_encode(&b);
    n = good.n;
    p = malloc(n + 16);
    if (!p)
        exit(1);

    gt_check(read_bytes(good.p, n, &err, NULL) == GS_OK, "the well-formed 9-record trace reads");

    memcpy(p, good.p, n);
    p[3] ^= 0x20;
    check_bad("bad magic", p, n, "bad magic, not a grecosim trace (header)");
    memcpy(p, good.p, n);
    set_u32(p + 8, 2);
    check_bad("version 2", p, n, "unsupported version 2 (this build reads 1) (header)");
    memcpy(p, good.p, n);
    set_u32(p + 12, 5);
    check_bad("reserved field 5", p, n, "reserved header field is 0x5, not 0 (header)");
    check_bad("empty file", p, 0, "truncated (header)");
    check_bad("12 bytes", good.p, 12, "truncated (header)");

    /* truncation at every length */
    for (cut = 0; cut < n; cut++) {
        gs_status rc = read_bytes(good.p, cut, &err, &unchanged);
        if (rc != GS_ERR_PARSE || !unchanged || !strstr(err.msg, "truncated")) {
            ok = 0;
            printf("  cut at %zu: %d %s\n", cut, rc, err.msg);
        }
    }
    gt_check(ok, "truncated at each of the %zu lengths 0..%zu: GS_ERR_PARSE \"truncated\", buffer unchanged", n, n - 1);
    check_bad("cut inside record 4", good.p, 24 + 4 + 32 + 12 + 4 + 8 + 4 + 10, "truncated (record 4)");
    check_bad("cut inside the trailer", good.p, n - 2, "truncated (trailer)");

    /* unknown opcode in record 2 (CLEAR at 24 + 36 + 12) */
    memcpy(p, good.p, n);
    set_u32(p + 24 + 36 + 12, 42);
    check_bad("unknown opcode", p, n, "unknown opcode 42 (record 2)");
    memcpy(p, good.p, n);
    set_u32(p + 24 + 36 + 12, 0);
    check_bad("opcode 0", p, n, "unknown opcode 0 (record 2)");

    /* counts */
    memcpy(p, good.p, n);
    set_u32(p + 16, 8);
    check_bad("count 8 for 9 records", p, n, "more commands than the count 8 (record 8)");
    memcpy(p, good.p, n);
    set_u32(p + 16, 10);
    check_bad("count 10 for 9 records", p, n, "the count says 10 commands, the trace ends after 9 (record 9)");
    memcpy(p, good.p, n);
    set_u32(p + 16, 0xFFFFFFFFu);
    set_u32(p + 20, 0x7FFFFFFFu);
    check_bad("count 2^63 - 1", p, n, "the count says 9223372036854775807 commands, the trace ends after 9 (record 9)");

    /* checksum, end marker, trailing bytes */
    memcpy(p, good.p, n);
    p[24 + 4 + 8 + 3] ^= 0x01; /* a bit of the VIEWPORT's vp_scale[0] */
    check_bad("one flipped payload bit", p, n, "bad checksum");
    memcpy(p, good.p, n);
    p[n - 1] ^= 0x80;
    check_bad("a flipped checksum bit", p, n, "bad checksum");
    memcpy(p, good.p, n);
    memcpy(p + n - 8, "TENX", 4);
    check_bad("no end marker", p, n, "no end marker after 9 commands (trailer)");
    memcpy(p, good.p, n);
    memcpy(p + n, "junk", 4);
    check_bad("4 bytes after the checksum", p, n + 4, "4 bytes after the checksum (trailer)");

    /* unreadable files */
    {
        gs_cmdbuf r;
        gs_status rc;
        gs_cmdbuf_init(&r);
        rc = gs_trace_read(tmp("does-not-exist.trc"), &r, &err);
        gt_check(rc == GS_ERR_IO, "a missing file is GS_ERR_IO \"%s\"",
                 strstr(err.msg, "does-not") ? strstr(err.msg, "does-not") : err.msg);
        rc = gs_trace_read(gt_tmpdir(), &r, &err);
        gt_check(rc == GS_ERR_IO || rc == GS_ERR_PARSE, "a directory is refused (status %d)", rc);
        gs_cmdbuf_release(&r);
    }

    /* write errors */
    {
        gs_cmdbuf w;
        gs_status rc;
        const char *path = tmp("unknown-op.trc");
        gs_cmdbuf_init(&w);
        gt_cmd_op(&w, GS_CMD_CLEAR, 0, 0);
        gt_cmd_op(&w, 77, 0, 0);
        rc = gs_trace_write(path, &w, &err);
        gt_check(rc == GS_ERR_ARG && strstr(err.msg, "command 1: unknown opcode 77") && !gt_exists(path),
                 "writing an unknown opcode is GS_ERR_ARG \"...%s\", no file",
                 strstr(err.msg, "command 1") ? strstr(err.msg, "command 1") : err.msg);
        w.n = 1;
        rc = gs_trace_write(tmp("no-such-dir/x.trc"), &w, &err);
        gt_check(rc == GS_ERR_IO, "writing into a missing directory is GS_ERR_IO");
        gs_cmdbuf_release(&w);
    }
    free(p);
    free(good.p);
    gs_cmdbuf_release(&b);
}

/* ---- 4. fuzz ---- */

/* Run a stream that read back, with viewports limited (a mutated size could ask for 8192^2). */
static int exec_safely(gs_cmdbuf *b)
{
    gs_machine m;
    gs_frame fb;
    gs_err err;
    gs_status rc;
    size_t i;
    for (i = 0; i < b->n; i++)
        if (b->cmd[i].op == GS_CMD_VIEWPORT && (b->cmd[i].i[0] > 64 || b->cmd[i].i[1] > 64))
            return 1;
    gs_machine_default(&m);
    memset(&fb, 0, sizeof fb);
    rc = gs_hw_execute(&m, b, &fb, NULL, &err);
    gs_frame_release(&fb);
    return rc == GS_OK || rc == GS_ERR_ARG;
}

static void test_fuzz(void)
{
    gs_cmdbuf b;
    bytes good;
    unsigned char *p;
    const char *path = tmp("fuzz.trc"), *again = tmp("fuzz-again.trc");
    int t, ok = 1, n_ok = 0, n_parse = 0, n_exec = 0;
    gs_cmdbuf_init(&b);
    random_stream(&b, 60);
    /* make part of it a drawable frame so that some mutants get executed */
    {
        gs_cmd c = gt_cmd(GS_CMD_VIEWPORT, 0, 0);
        c.i[0] = c.i[1] = 32;
        c.f[0] = c.f[1] = c.f[2] = 1.0f;
        b.cmd[0] = c;
        b.cmd[1] = gt_cmd(GS_CMD_CLEAR, 0, 0);
    }
    good = ref_encode(&b);
    p = malloc(good.n + 64);
    if (!p)
        exit(1);
    for (t = 0; t < 6000; t++) {
        size_t n = good.n, k;
        int kind = (int)(rnd() % 6), edits = 1 + (int)(rnd() % 4), e;
        gs_cmdbuf r;
        gs_err err;
        gs_status rc;
        memcpy(p, good.p, n);
        for (e = 0; e < edits; e++) {
            switch (kind) {
            case 0: /* truncate */
                n = rnd() % (n + 1);
                break;
            case 1: /* flip bits */
            case 4:
                if (n)
                    p[rnd() % n] ^= (unsigned char)(1u << (rnd() % 8));
                break;
            case 2: /* insert a byte */
                if (n < good.n + 60) {
                    k = rnd() % (n + 1);
                    memmove(p + k + 1, p + k, n - k);
                    p[k] = (unsigned char)rnd();
                    n++;
                }
                break;
            case 3: /* delete a byte */
                if (n) {
                    k = rnd() % n;
                    memmove(p + k, p + k + 1, n - k - 1);
                    n--;
                }
                break;
            default: /* overwrite a word with a small value (opcodes, counts, sizes) */
                if (n >= 4) {
                    k = rnd() % (n - 3);
                    set_u32(p + k, rnd() % 12);
                }
                break;
            }
        }
        if (kind >= 4 && n >= 8)
            fix_crc(p, n); /* let the structure checks and the interpreter see the mutant */
        spill(path, p, n);
        gs_cmdbuf_init(&r);
        rc = gs_trace_read(path, &r, &err);
        if (rc == GS_OK) {
            bytes back = {NULL, 0, 0};
            n_ok++;
            /* canonical: what reads back writes back to the same bytes */
            if (gs_trace_write(again, &r, &err) || !slurp(again, &back) || back.n != n || memcmp(back.p, p, n)) {
                ok = 0;
                printf("  mutant %d read but did not re-write identically\n", t);
            }
            free(back.p);
            if (!exec_safely(&r)) {
                ok = 0;
                printf("  mutant %d: execute failed badly\n", t);
            }
            n_exec++;
        } else if (rc == GS_ERR_PARSE) {
            n_parse++;
        } else {
            ok = 0;
            printf("  mutant %d: status %d %s\n", t, rc, err.msg);
        }
        gs_cmdbuf_release(&r);
    }
    gt_check(ok,
             "6000 mutants (truncations, bit flips, insertions, deletions, small words; a third with the "
             "checksum fixed up): %d rejected with GS_ERR_PARSE, %d read, re-written identically and executed",
             n_parse, n_ok);
    gt_check(n_parse > 0 && n_exec > 0, "the fuzz reached both the parser's errors and the interpreter");

    /* the interpreter alone on random streams of random commands, small viewports */
    {
        int i, good_exec = 1, ran = 0;
        for (i = 0; i < 3000; i++) {
            gs_cmdbuf s;
            size_t j;
            gs_cmdbuf_init(&s);
            random_stream(&s, 1 + rnd() % 40);
            for (j = 0; j < s.n; j++) {
                gs_cmd *c = &s.cmd[j];
                int k;
                if (rnd() % 3 == 0)
                    for (k = 0; k < 12; k++)
                        c->f[k] = (float)((int)(rnd() % 200) - 50) / 4.0f; /* finite, mostly on screen */
                if (c->op == GS_CMD_VIEWPORT) {
                    c->i[0] = (int32_t)(rnd() % 70) - 2;
                    c->i[1] = (int32_t)(rnd() % 70) - 2;
                }
                if (c->op == GS_CMD_BEGIN)
                    c->i[0] = (int32_t)(rnd() % 7);
                if (c->op == GS_CMD_MODE) {
                    c->i[0] = (int32_t)(rnd() % 9);
                    c->i[1] = (int32_t)(rnd() % 10) - 1;
                }
            }
            if (!exec_safely(&s))
                good_exec = 0;
            ran++;
            gs_cmdbuf_release(&s);
        }
        gt_check(good_exec,
                 "%d random streams of random commands run through gs_hw_execute: each GS_OK or "
                 "GS_ERR_ARG, none crashes",
                 ran);
    }
    free(p);
    free(good.p);
    gs_cmdbuf_release(&b);
}

int main(void)
{
    test_layout();
    test_round_trip();
    test_malformed();
    test_fuzz();
    return gt_finish("test_trace");
}
