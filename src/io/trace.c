/*
 * Trace files: a command stream (include/grecosim/cmd.h) stored byte for byte, so that a replay
 * is bit-exact.  Layout (docs/hardware.md, "Trace files"), all integers little-endian:
 *
 *   header   "GRECOTRC"  u32 version (1)  u32 reserved (0)  u64 command count
 *   records  per command: u32 opcode, then exactly its payload: int32 values (i[0], i[1], ...)
 *            then binary32 floats (f[0], f[1], ...) as their IEEE-754 bit patterns:
 *              XFORM 12 f, NXFORM 9 f, VIEWPORT 2 i + 6 f, MODE 2 i, BEGIN 1 i, VERTEX 6 f,
 *              CLEAR, END, READBACK, FINISH nothing
 *   trailer  "TEND"  u32 CRC-32 (IEEE 802.3, as zlib's crc32) of every byte before it
 *
 * The reader checks the structure first (magic, version, reserved, count against the file size,
 * each record's opcode and length, the end marker where the count says), then the checksum,
 * then that nothing follows; each failure is GS_ERR_PARSE "FILE: why (record N)", N counting the
 * commands from 0, or "(header)" / "(trailer)".  It never reads outside the file's bytes, and
 * allocates only what the file's size can hold (a corrupt count costs no memory).
 */
#include "grecosim/cmd.h"
#include "grecosim/io.h"

#include "grecosim/file.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TRACE_MAGIC "GRECOTRC"
#define TRACE_VERSION 1u
#define TRACE_HEADER_BYTES 24
#define TRACE_END_TAG 0x444E4554u /* the bytes "TEND" read as a little-endian u32 */
#define TRACE_TRAILER_BYTES 8
#define TRACE_RECORD_MAX (4 + 4 * 14) /* opcode + the largest payload (XFORM 12 f; VIEWPORT 8) */

/* CRC-32, reflected polynomial 0xEDB88320, four bits at a time. */
static uint32_t crc32_update(uint32_t crc, const unsigned char *p, size_t n)
{
    static const uint32_t nib[16] = {0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
                                     0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
                                     0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
    size_t i;
    crc = ~crc;
    for (i = 0; i < n; i++) {
        crc = nib[(crc ^ p[i]) & 15u] ^ (crc >> 4);
        crc = nib[(crc ^ (uint32_t)(p[i] >> 4)) & 15u] ^ (crc >> 4);
    }
    return ~crc;
}

static void put32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)v;
    p[1] = (unsigned char)(v >> 8);
    p[2] = (unsigned char)(v >> 16);
    p[3] = (unsigned char)(v >> 24);
}

static uint32_t get32(const unsigned char *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static uint64_t get64(const unsigned char *p)
{
    return (uint64_t)get32(p) | (uint64_t)get32(p + 4) << 32;
}

static uint32_t float_bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static float bits_float(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

/* Write n bytes to o and into the running checksum. */
static int emit(gs_outfile *o, uint32_t *crc, const unsigned char *p, size_t n)
{
    *crc = crc32_update(*crc, p, n);
    return fwrite(p, 1, n, o->f) == n;
}

/*
 * PURPOSE  Write the stream b to path as a trace file (atomically: a temporary renamed on success).
 * INPUT    path; b: commands with known opcodes.
 * OUTPUT   GS_OK; GS_ERR_ARG "PATH: command N: unknown opcode X" (nothing written), GS_ERR_IO
 *          when the file cannot be written (no file is left behind).
 */
gs_status gs_trace_write(const char *path, const gs_cmdbuf *b, gs_err *err)
{
    gs_outfile o;
    unsigned char buf[TRACE_RECORD_MAX];
    uint32_t crc = 0;
    gs_status rc;
    size_t i;
    int ni = 0, nf = 0, k, ok;

    for (i = 0; i < b->n; i++)
        if (!gs_cmd_payload(b->cmd[i].op, &ni, &nf))
            return gs_err_set(err, GS_ERR_ARG, "%s: command %zu: unknown opcode %u", path, i, (unsigned)b->cmd[i].op);
    rc = gs_outfile_open(&o, path, err);
    if (rc != GS_OK)
        return rc;
    memcpy(buf, TRACE_MAGIC, 8);
    put32(buf + 8, TRACE_VERSION);
    put32(buf + 12, 0);
    put32(buf + 16, (uint32_t)((uint64_t)b->n & 0xffffffffu));
    put32(buf + 20, (uint32_t)((uint64_t)b->n >> 32));
    ok = emit(&o, &crc, buf, TRACE_HEADER_BYTES);
    for (i = 0; ok && i < b->n; i++) {
        const gs_cmd *c = &b->cmd[i];
        size_t len = 4;
        gs_cmd_payload(c->op, &ni, &nf);
        put32(buf, c->op);
        for (k = 0; k < ni; k++, len += 4)
            put32(buf + len, (uint32_t)c->i[k]);
        for (k = 0; k < nf; k++, len += 4)
            put32(buf + len, float_bits(c->f[k]));
        ok = emit(&o, &crc, buf, len);
    }
    if (ok) {
        put32(buf, TRACE_END_TAG);
        crc = crc32_update(crc, buf, 4);
        put32(buf + 4, crc);
        ok = fwrite(buf, 1, TRACE_TRAILER_BYTES, o.f) == TRACE_TRAILER_BYTES;
    }
    if (!ok) {
        gs_outfile_abort(&o);
        return gs_err_set(err, GS_ERR_IO, "%s: write failed", path);
    }
    return gs_outfile_commit(&o, err);
}

/* Parse the bytes of a trace into out (empty on entry); see the file comment. */
static gs_status parse(const char *path, const unsigned char *d, size_t size, gs_cmdbuf *out, gs_err *err)
{
    uint64_t count, r;
    size_t pos;
    uint32_t v, crc;

    if (size < 8 ? memcmp(d, TRACE_MAGIC, size) != 0 : memcmp(d, TRACE_MAGIC, 8) != 0)
        return gs_err_set(err, GS_ERR_PARSE, "%s: bad magic, not a grecosim trace (header)", path);
    if (size < TRACE_HEADER_BYTES)
        return gs_err_set(err, GS_ERR_PARSE, "%s: truncated (header)", path);
    v = get32(d + 8);
    if (v != TRACE_VERSION)
        return gs_err_set(err, GS_ERR_PARSE, "%s: unsupported version %u (this build reads %u) (header)", path,
                          (unsigned)v, TRACE_VERSION);
    v = get32(d + 12);
    if (v != 0)
        return gs_err_set(err, GS_ERR_PARSE, "%s: reserved header field is 0x%x, not 0 (header)", path, (unsigned)v);
    count = get64(d + 16);
    /* allocate no more than the file can hold (every record takes at least 4 bytes), so that a
     * corrupt count costs nothing; a count beyond that shows as a truncation or an early end */
    {
        uint64_t room = (uint64_t)(size - TRACE_HEADER_BYTES) / 4, want = count < room ? count : room;
        if (want > 0) {
            out->cmd = calloc((size_t)want, sizeof *out->cmd);
            if (!out->cmd)
                return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory for %llu commands", path,
                                  (unsigned long long)want);
            out->cap = (size_t)want;
        }
    }

    pos = TRACE_HEADER_BYTES;
    for (r = 0; r < count; r++) {
        gs_cmd *c;
        int ni, nf, k;
        if (size - pos < 4)
            return gs_err_set(err, GS_ERR_PARSE, "%s: truncated (record %llu)", path, (unsigned long long)r);
        v = get32(d + pos);
        if (v == TRACE_END_TAG)
            return gs_err_set(err, GS_ERR_PARSE,
                              "%s: the count says %llu commands, the trace ends after %llu (record %llu)", path,
                              (unsigned long long)count, (unsigned long long)r, (unsigned long long)r);
        if (!gs_cmd_payload(v, &ni, &nf))
            return gs_err_set(err, GS_ERR_PARSE, "%s: unknown opcode %u (record %llu)", path, (unsigned)v,
                              (unsigned long long)r);
        pos += 4;
        if (size - pos < (size_t)(4 * (ni + nf)))
            return gs_err_set(err, GS_ERR_PARSE, "%s: truncated (record %llu)", path, (unsigned long long)r);
        if (out->n == out->cap) /* cannot happen: the records fit in the file */
            return gs_err_set(err, GS_ERR_INTERNAL, "%s: record %llu beyond the allocation", path,
                              (unsigned long long)r);
        c = &out->cmd[out->n];
        c->op = v;
        for (k = 0; k < ni; k++, pos += 4)
            c->i[k] = (int32_t)get32(d + pos);
        for (k = 0; k < nf; k++, pos += 4)
            c->f[k] = bits_float(get32(d + pos));
        out->n++;
    }

    if (size - pos < 4)
        return gs_err_set(err, GS_ERR_PARSE, "%s: truncated (trailer)", path);
    v = get32(d + pos);
    if (v != TRACE_END_TAG) {
        int ni, nf;
        if (gs_cmd_payload(v, &ni, &nf))
            return gs_err_set(err, GS_ERR_PARSE, "%s: more commands than the count %llu (record %llu)", path,
                              (unsigned long long)count, (unsigned long long)count);
        return gs_err_set(err, GS_ERR_PARSE, "%s: no end marker after %llu commands (trailer)", path,
                          (unsigned long long)count);
    }
    pos += 4;
    if (size - pos < 4)
        return gs_err_set(err, GS_ERR_PARSE, "%s: truncated (trailer)", path);
    crc = crc32_update(0, d, pos);
    v = get32(d + pos);
    if (v != crc)
        return gs_err_set(err, GS_ERR_PARSE, "%s: bad checksum 0x%08x, the contents give 0x%08x (trailer)", path,
                          (unsigned)v, (unsigned)crc);
    pos += 4;
    if (pos != size)
        return gs_err_set(err, GS_ERR_PARSE, "%s: %zu bytes after the checksum (trailer)", path, size - pos);
    return GS_OK;
}

/*
 * PURPOSE  Read a trace file into b.
 * INPUT    path; b: an initialised buffer.
 * OUTPUT   GS_OK and b's commands replaced by the trace's (unused payload fields zero);
 *          GS_ERR_IO when the file cannot be read, GS_ERR_PARSE "PATH: why (record N)" for a
 *          malformed trace, GS_ERR_NOMEM; on error b is unchanged.
 */
/* Window-space x, y of a vertex command under the state's transform (geometry.c's formula). */
static void win_xy(const float xf[3][4], const float sc[3], const float off[3], const float *p, double w[2])
{
    int r;
    for (r = 0; r < 2; r++)
        w[r] = sc[r] * ((double)xf[r][0] * p[0] + (double)xf[r][1] * p[1] + (double)xf[r][2] * p[2] + xf[r][3]) +
               off[r];
}

/* Pixels of the bounding box of n window points within a w x h viewport (+1 for edges). */
static double box_pixels(const double (*q)[2], int n, double w, double h)
{
    double x0 = q[0][0], x1 = q[0][0], y0 = q[0][1], y1 = q[0][1];
    int k;
    for (k = 1; k < n; k++) {
        x0 = fmin(x0, q[k][0]), x1 = fmax(x1, q[k][0]);
        y0 = fmin(y0, q[k][1]), y1 = fmax(y1, q[k][1]);
    }
    x0 = fmax(x0, 0), y0 = fmax(y0, 0), x1 = fmin(x1, w), y1 = fmin(y1, h);
    if (!(x1 >= x0 && y1 >= y0)) /* outside, or NaN */
        return isnan(x0 + x1 + y0 + y1) ? w * h : 0;
    return (x1 - x0 + 1) * (y1 - y0 + 1);
}

double gs_cmd_pixel_work(const gs_cmdbuf *b)
{
    float xf[3][4] = {{0}}, sc[3] = {0}, off[3] = {0};
    double w = 0, h = 0, work = 0, q[3][2];
    int prim = -1, nv = 0, k;
    size_t i;
    for (i = 0; i < b->n; i++) {
        const gs_cmd *c = &b->cmd[i];
        switch (c->op) {
        case GS_CMD_XFORM:
            for (k = 0; k < 12; k++)
                xf[k / 4][k % 4] = c->f[k];
            break;
        case GS_CMD_VIEWPORT:
            if ((double)c->i[0] != w || (double)c->i[1] != h)
                work += (double)c->i[0] * (double)c->i[1]; /* a new, cleared buffer */
            w = c->i[0], h = c->i[1];
            for (k = 0; k < 3; k++)
                sc[k] = c->f[k], off[k] = c->f[3 + k];
            break;
        case GS_CMD_CLEAR:
        case GS_CMD_READBACK: work += w * h; break;
        case GS_CMD_BEGIN: prim = c->i[0], nv = 0; break;
        case GS_CMD_END: prim = -1; break;
        case GS_CMD_VERTEX: {
            /* every vertex after the first of a primitive closes at most one triangle or line: its
             * box with the two before it (a bound for every assembly rule) */
            int slot = nv % 3;
            win_xy((const float(*)[4])xf, sc, off, c->f, q[slot]);
            nv++;
            if (prim >= 0 && nv >= 2)
                work += box_pixels((const double(*)[2])q, nv >= 3 ? 3 : 2, w, h);
            break;
        }
        default: break;
        }
    }
    return work;
}

gs_status gs_trace_check_work(const char *path, const gs_cmdbuf *b, gs_err *err)
{
    double w = gs_cmd_pixel_work(b);
    if (!(w <= GS_TRACE_MAX_WORK))
        return gs_err_set(err, GS_ERR_RANGE,
                          "%s: the trace asks for %.3g pixels of work (clears, read-backs and primitives' boxes; limit "
                          "%.3g, docs/limits.md)",
                          path, w, GS_TRACE_MAX_WORK);
    return GS_OK;
}

gs_status gs_trace_read(const char *path, gs_cmdbuf *b, gs_err *err)
{
    char *data = NULL;
    size_t size = 0;
    gs_cmdbuf tmp;
    gs_status rc;

    rc = gs_read_file(path, &data, &size, err);
    if (rc != GS_OK)
        return rc;
    gs_cmdbuf_init(&tmp);
    rc = parse(path, (const unsigned char *)data, size, &tmp, err);
    free(data);
    if (rc != GS_OK) {
        gs_cmdbuf_release(&tmp);
        return rc;
    }
    gs_cmdbuf_release(b);
    *b = tmp;
    return GS_OK;
}
