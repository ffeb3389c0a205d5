/*
 * STL reader (ASCII and binary) and binary writer.
 *
 * Format decision: a file whose size is exactly 84 + 50 * (the little-endian facet count at byte
 * 80) is binary, even if its header starts with "solid" (many exporters write that); otherwise
 * a file starting with "solid" is ASCII, and anything else is binary (and then malformed).
 *
 * STL carries facet normals only, so the mesh is flat (nrm == NULL).  Vertices are welded by
 * exact position.  A facet whose winding disagrees with a non-zero facet normal has its winding
 * swapped; a zero facet normal leaves the file's winding.  Errors: GS_ERR_IO "FILE: strerror",
 * GS_ERR_PARSE "FILE:LINE: why" (ASCII) or "FILE: why" (binary).
 */
#include "grecosim/targets.h"

#include "../geom/weld.h"
#include "grecosim/file.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define STL_HEADER 80
#define STL_FACET_BYTES 50
#define STL_CREASE_RAD (30.0 * GS_PI / 180.0)
#define STL_TOKEN_MAX 64

/* Add one facet: weld, orient by the facet normal, append. */
static gs_status add_facet(gs_weld *w, gs_mesh *m, gs_vec3 n, const gs_vec3 v[3])
{
    uint32_t i[3];
    gs_vec3 wn;
    int k;
    gs_status st;
    for (k = 0; k < 3; k++)
        if ((st = gs_weld_vertex(w, m, v[k], gs_v3(0, 0, 0), &i[k])))
            return st;
    wn = gs_v3_cross(gs_v3_sub(v[1], v[0]), gs_v3_sub(v[2], v[0]));
    if (gs_v3_dot(wn, n) < 0) {
        uint32_t t = i[1];
        i[1] = i[2];
        i[2] = t;
    }
    return gs_mesh_add_face(m, i[0], i[1], i[2], 0);
}

/* ---------------------------------------------------------------- ASCII ---- */

typedef struct stl_lexer {
    const char *start, *p, *end;
    long line;           /* line of the current position */
    long tok_line;       /* line of the last token */
    char tok[STL_TOKEN_MAX + 1];
    int eof;             /* last next_token found no token */
} stl_lexer;

/* Next whitespace-separated token into lx->tok (truncated to STL_TOKEN_MAX); 0 at end of file. */
static int next_token(stl_lexer *lx)
{
    size_t n = 0;
    while (lx->p < lx->end && isspace((unsigned char)*lx->p)) {
        if (*lx->p == '\n')
            lx->line++;
        lx->p++;
    }
    lx->tok_line = lx->line;
    if (lx->p >= lx->end) {
        /* end of file: report the last line, not the empty one after its newline */
        if (lx->end > lx->start && lx->end[-1] == '\n' && lx->tok_line > 1)
            lx->tok_line--;
        lx->tok[0] = '\0';
        lx->eof = 1;
        return 0;
    }
    while (lx->p < lx->end && !isspace((unsigned char)*lx->p)) {
        if (n < STL_TOKEN_MAX)
            lx->tok[n++] = *lx->p;
        lx->p++;
    }
    lx->tok[n] = '\0';
    lx->eof = 0;
    return 1;
}

/* Skip to the end of the current line (solid / endsolid names). */
static void skip_line(stl_lexer *lx)
{
    while (lx->p < lx->end && *lx->p != '\n')
        lx->p++;
}

static int tok_is(const stl_lexer *lx, const char *word)
{
    const char *a = lx->tok;
    while (*a && *word && tolower((unsigned char)*a) == *word)
        a++, word++;
    return *a == '\0' && *word == '\0' && !lx->eof;
}

static gs_status expect_fail(const char *path, const stl_lexer *lx, const char *want, gs_err *err)
{
    if (lx->eof)
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: expected '%s', got end of file", path, lx->tok_line, want);
    return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: expected '%s', got '%s'", path, lx->tok_line, want, lx->tok);
}

static gs_status expect_word(const char *path, stl_lexer *lx, const char *want, gs_err *err)
{
    next_token(lx);
    if (!tok_is(lx, want))
        return expect_fail(path, lx, want, err);
    return GS_OK;
}

static gs_status read_number(const char *path, stl_lexer *lx, const char *what, double *out, gs_err *err)
{
    char *end;
    double v;
    if (!next_token(lx))
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: expected %s, got end of file", path, lx->tok_line, what);
    errno = 0;
    v = strtod(lx->tok, &end);
    if (end == lx->tok || *end != '\0' || strlen(lx->tok) >= STL_TOKEN_MAX)
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: bad number '%s' for %s", path, lx->tok_line, lx->tok, what);
    if (!isfinite(v))
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: non-finite %s '%s'", path, lx->tok_line, what, lx->tok);
    *out = v;
    return GS_OK;
}

static gs_status read_vec(const char *path, stl_lexer *lx, const char *what, gs_vec3 *v, gs_err *err)
{
    gs_status st;
    if ((st = read_number(path, lx, what, &v->x, err)) || (st = read_number(path, lx, what, &v->y, err)) ||
        (st = read_number(path, lx, what, &v->z, err)))
        return st;
    return GS_OK;
}

static gs_status parse_ascii(const char *path, const char *data, size_t size, gs_mesh *m, gs_err *err)
{
    stl_lexer lx;
    gs_weld w = GS_WELD_INIT;
    gs_status st = GS_OK;
    if (memchr(data, '\0', size)) {
        const char *z = memchr(data, '\0', size);
        long line = 1;
        const char *q;
        for (q = data; q < z; q++)
            line += *q == '\n';
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: NUL byte in an ASCII STL (binary file with a 'solid' header "
                                             "and a wrong facet count?)",
                          path, line);
    }
    memset(&lx, 0, sizeof lx);
    lx.start = lx.p = data;
    lx.end = data + size;
    lx.line = 1;
    next_token(&lx);
    if (!tok_is(&lx, "solid")) {
        st = expect_fail(path, &lx, "solid", err);
        goto done;
    }
    for (;;) {
        /* inside a solid */
        skip_line(&lx);
        for (;;) {
            gs_vec3 n, v[3];
            int k;
            next_token(&lx);
            if (tok_is(&lx, "endsolid"))
                break;
            if (!tok_is(&lx, "facet")) {
                st = expect_fail(path, &lx, m->nfaces ? "facet' or 'endsolid" : "facet", err);
                goto done;
            }
            if ((st = expect_word(path, &lx, "normal", err)) || (st = read_vec(path, &lx, "facet normal", &n, err)) ||
                (st = expect_word(path, &lx, "outer", err)) || (st = expect_word(path, &lx, "loop", err)))
                goto done;
            for (k = 0; k < 3; k++) {
                if ((st = expect_word(path, &lx, "vertex", err)) ||
                    (st = read_vec(path, &lx, "vertex coordinate", &v[k], err)))
                    goto done;
            }
            next_token(&lx);
            if (tok_is(&lx, "vertex")) {
                st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: facet with more than 3 vertices", path, lx.tok_line);
                goto done;
            }
            if (!tok_is(&lx, "endloop")) {
                st = expect_fail(path, &lx, "endloop", err);
                goto done;
            }
            if ((st = expect_word(path, &lx, "endfacet", err)))
                goto done;
            if ((st = add_facet(&w, m, n, v))) {
                st = gs_err_set(err, st, "%s:%ld: %s", path, lx.tok_line,
                                st == GS_ERR_NOMEM ? "out of memory" : "too many vertices");
                goto done;
            }
        }
        skip_line(&lx);
        if (!next_token(&lx))
            break;
        if (!tok_is(&lx, "solid")) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: expected 'solid' or end of file after 'endsolid', got '%s'",
                            path, lx.tok_line, lx.tok);
            goto done;
        }
    }
    if (m->nfaces == 0)
        st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: no facets", path, lx.tok_line);
done:
    gs_weld_release(&w);
    return st;
}

/* ---------------------------------------------------------------- binary ---- */

static uint32_t le32(const unsigned char *b)
{
    return (uint32_t)b[0] | (uint32_t)b[1] << 8 | (uint32_t)b[2] << 16 | (uint32_t)b[3] << 24;
}

static double lef32(const unsigned char *b)
{
    uint32_t u = le32(b);
    float f;
    memcpy(&f, &u, sizeof f);
    return (double)f;
}

static gs_status parse_binary(const char *path, const unsigned char *data, size_t size, gs_mesh *m, gs_err *err)
{
    uint32_t count;
    size_t avail, i;
    gs_weld w = GS_WELD_INIT;
    gs_status st = GS_OK;
    if (size < STL_HEADER + 4)
        return gs_err_set(err, GS_ERR_PARSE,
                          "%s: truncated: a binary STL needs an 84-byte header, file holds %zu bytes (and does not "
                          "start with 'solid')",
                          path, size);
    count = le32(data + STL_HEADER);
    avail = (size - STL_HEADER - 4) / STL_FACET_BYTES;
    if (count == 0)
        return gs_err_set(err, GS_ERR_PARSE, "%s: no facets (binary header says 0)", path);
    if ((size_t)count > avail)
        return gs_err_set(err, GS_ERR_PARSE, "%s: truncated: header says %lu facets, file holds %zu", path,
                          (unsigned long)count, avail);
    if (size != STL_HEADER + 4 + (size_t)count * STL_FACET_BYTES)
        return gs_err_set(err, GS_ERR_PARSE,
                          "%s: %zu bytes do not match the header's %lu facets (84 + 50 * %lu = %zu bytes)", path, size,
                          (unsigned long)count, (unsigned long)count, STL_HEADER + 4 + (size_t)count * STL_FACET_BYTES);
    if ((size_t)count > UINT32_MAX / 3)
        return gs_err_set(err, GS_ERR_PARSE, "%s: %lu facets are too many", path, (unsigned long)count);
    if ((st = gs_mesh_reserve(m, (size_t)count / 2 + 16, count, 0)))
        return gs_err_set(err, st, "%s: out of memory", path);
    for (i = 0; i < count; i++) {
        const unsigned char *f = data + STL_HEADER + 4 + i * STL_FACET_BYTES;
        double c[12];
        gs_vec3 v[3];
        int k;
        for (k = 0; k < 12; k++) {
            c[k] = lef32(f + 4 * k);
            if (!isfinite(c[k])) {
                st = gs_err_set(err, GS_ERR_PARSE, "%s: facet %zu: non-finite %s", path, i + 1,
                                k < 3 ? "facet normal" : "vertex coordinate");
                goto done;
            }
        }
        for (k = 0; k < 3; k++)
            v[k] = gs_v3(c[3 + 3 * k], c[4 + 3 * k], c[5 + 3 * k]);
        if ((st = add_facet(&w, m, gs_v3(c[0], c[1], c[2]), v))) {
            st = gs_err_set(err, st, "%s: facet %zu: out of memory", path, i + 1);
            goto done;
        }
    }
done:
    gs_weld_release(&w);
    return st;
}

/* 1 if the data begin (after blanks) with the word "solid", in any case ("SOLID" too). */
static int starts_with_solid(const char *d, size_t size)
{
    size_t i = 0;
    while (i < size && (d[i] == ' ' || d[i] == '\t' || d[i] == '\r' || d[i] == '\n'))
        i++;
    return size - i >= 5 && strncasecmp(d + i, "solid", 5) == 0 && (size - i == 5 || isspace((unsigned char)d[i + 5]));
}

gs_status gs_stl_load(const char *path, gs_mesh *m, gs_err *err)
{
    char *data = NULL;
    size_t size = 0;
    gs_mesh out;
    gs_status st;
    int binary;
    if (m->nverts || m->nfaces)
        return gs_err_set(err, GS_ERR_ARG, "%s: the mesh to load into is not empty", path);
    if ((st = gs_read_file(path, &data, &size, err)))
        return st;
    gs_mesh_init(&out);
    binary = !starts_with_solid(data, size);
    if (!binary && size >= STL_HEADER + 4) {
        uint32_t count = le32((const unsigned char *)data + STL_HEADER);
        if ((size - STL_HEADER - 4) % STL_FACET_BYTES == 0 && (size - STL_HEADER - 4) / STL_FACET_BYTES == count)
            binary = 1;
    }
    if (binary)
        st = parse_binary(path, (const unsigned char *)data, size, &out, err);
    else
        st = parse_ascii(path, data, size, &out, err);
    free(data);
    if (!st && (st = gs_mesh_find_edges(&out, STL_CREASE_RAD)))
        gs_err_set(err, st, "%s: out of memory", path);
    if (st) {
        gs_mesh_release(&out);
        return st;
    }
    gs_mesh_release(m);
    *m = out;
    return GS_OK;
}

/* ---------------------------------------------------------------- writer ---- */

static void put_le32(unsigned char *b, uint32_t u)
{
    b[0] = (unsigned char)(u & 0xff);
    b[1] = (unsigned char)(u >> 8 & 0xff);
    b[2] = (unsigned char)(u >> 16 & 0xff);
    b[3] = (unsigned char)(u >> 24 & 0xff);
}

static void put_f32(unsigned char *b, double x)
{
    float f = (float)x;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    put_le32(b, u);
}

/*
 * PURPOSE  Write m as a binary STL: header "grecosim binary STL" (never "solid", so readers
 *          cannot mistake it for ASCII), facet normals from the vertex positions, attribute 0.
 */
gs_status gs_stl_write(const char *path, const gs_mesh *m, gs_err *err)
{
    unsigned char head[STL_HEADER + 4], rec[STL_FACET_BYTES];
    FILE *f;
    size_t i;
    if ((uint64_t)m->nfaces > UINT32_MAX)
        return gs_err_set(err, GS_ERR_ARG, "%s: %zu faces do not fit a binary STL", path, m->nfaces);
    for (i = 0; i < m->nverts; i++) {
        gs_vec3 p = m->pos[i];
        if (!(fabs(p.x) <= FLT_MAX) || !(fabs(p.y) <= FLT_MAX) || !(fabs(p.z) <= FLT_MAX))
            return gs_err_set(err, GS_ERR_ARG, "%s: vertex %zu (%g, %g, %g) does not fit a binary STL's floats", path,
                              i, p.x, p.y, p.z);
    }
    f = fopen(path, "wb");
    if (!f)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno));
    memset(head, 0, sizeof head);
    memcpy(head, "grecosim binary STL", 19);
    put_le32(head + STL_HEADER, (uint32_t)m->nfaces);
    if (fwrite(head, 1, sizeof head, f) != sizeof head)
        goto io_fail;
    for (i = 0; i < m->nfaces; i++) {
        gs_vec3 n = gs_mesh_face_normal(m, i);
        int k;
        put_f32(rec, n.x);
        put_f32(rec + 4, n.y);
        put_f32(rec + 8, n.z);
        for (k = 0; k < 3; k++) {
            gs_vec3 p = m->pos[m->tri[i][k]];
            put_f32(rec + 12 + 12 * k, p.x);
            put_f32(rec + 16 + 12 * k, p.y);
            put_f32(rec + 20 + 12 * k, p.z);
        }
        rec[48] = rec[49] = 0;
        if (fwrite(rec, 1, sizeof rec, f) != sizeof rec)
            goto io_fail;
    }
    if (fclose(f) != 0)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno));
    return GS_OK;
io_fail : {
    int e = errno;
    fclose(f);
    return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(e ? e : EIO));
}
}
