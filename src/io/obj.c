/*
 * Wavefront OBJ reader: v, vn, f (v, v/vt, v//vn, v/vt/vn; negative indices count back from the
 * latest element), usemtl; vt, o, g, s, mtllib, l, p, comments and unknown statements are
 * ignored.  A line ending in a backslash continues on the next.
 *
 * Shading: if no face corner has a normal the mesh is flat (nrm == NULL).  Otherwise every
 * distinct (v, vn) pair becomes a mesh vertex with the unit normal, and corners without a normal
 * (or with a zero-length one) get a vertex of their own carrying the polygon's normal.  Each
 * polygon is wound counter-clockwise about its normals (reversed if its winding normal disagrees
 * with the mean of its corner normals), then triangulated: a fan when convex, ear clipping in
 * the polygon's plane otherwise.
 *
 * Errors: GS_ERR_IO "FILE: strerror", GS_ERR_PARSE "FILE:LINE: why".
 */
#include "grecosim/targets.h"

#include "grecosim/file.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define OBJ_CREASE_RAD (30.0 * GS_PI / 180.0)
#define OBJ_EAR_MAX 256 /* polygons with more corners than this are fanned */

/* ---------------------------------------------------------------- growable arrays ---- */

/* Make room for n + 1 elements of size elem in *p (capacity *cap). */
static int grow(void **p, size_t *cap, size_t n, size_t elem)
{
    if (n < *cap)
        return 0;
    {
        size_t nc = *cap ? 2 * *cap : 64;
        void *q;
        if (nc < *cap || nc > SIZE_MAX / elem)
            return -1;
        q = realloc(*p, nc * elem);
        if (!q)
            return -1;
        *p = q;
        *cap = nc;
    }
    return 0;
}

typedef struct obj_corner {
    uint32_t v;  /* position index, 0-based */
    int64_t vn;  /* normal index, 0-based, or -1 */
} obj_corner;

typedef struct obj_face {
    size_t first;   /* first corner in the corner array */
    size_t count;   /* corners */
    uint16_t mat;   /* material id in the output mesh */
    long line;      /* source line, for messages */
} obj_face;

typedef struct obj_data {
    gs_vec3 *v;
    size_t nv, cap_v;
    gs_vec3 *vn;
    size_t nvn, cap_vn;
    size_t nvt;
    obj_corner *c;
    size_t nc, cap_c;
    obj_face *f;
    size_t nf, cap_f;
} obj_data;

static void obj_data_free(obj_data *d)
{
    free(d->v);
    free(d->vn);
    free(d->c);
    free(d->f);
}

/* ---------------------------------------------------------------- parsing ---- */

typedef struct obj_ctx {
    const char *path;
    long line;
    gs_err *err;
} obj_ctx;

static gs_status perr(const obj_ctx *cx, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* GS_ERR_PARSE "FILE:LINE: why". */
static gs_status perr(const obj_ctx *cx, const char *fmt, ...)
{
    char why[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    return gs_err_set(cx->err, GS_ERR_PARSE, "%s:%ld: %s", cx->path, cx->line, why);
}

/* Split s into whitespace-separated tokens (in place); returns the count (at most max). */
static size_t tokenize(char *s, char **tok, size_t max)
{
    size_t n = 0;
    for (;;) {
        while (*s && isspace((unsigned char)*s))
            s++;
        if (!*s)
            break;
        if (n < max)
            tok[n] = s;
        n++;
        while (*s && !isspace((unsigned char)*s))
            s++;
        if (!*s)
            break;
        *s++ = '\0';
    }
    return n;
}

static gs_status parse_num(const obj_ctx *cx, const char *s, double *out)
{
    char *end;
    double x;
    errno = 0;
    x = strtod(s, &end);
    if (end == s || *end != '\0')
        return perr(cx, "bad number '%s'", s);
    if (!isfinite(x))
        return perr(cx, "non-finite number '%s'", s);
    *out = x;
    return GS_OK;
}

/* Parse one OBJ index (1-based, or negative relative to n); result 0-based in *out. */
static gs_status parse_index(const obj_ctx *cx, const char *s, size_t len, size_t n, const char *what, int64_t *out)
{
    char buf[32];
    long long x;
    char *end;
    if (len == 0 || len >= sizeof buf)
        return perr(cx, "bad %s index '%.*s'", what, (int)(len < 40 ? len : 40), s);
    memcpy(buf, s, len);
    buf[len] = '\0';
    errno = 0;
    x = strtoll(buf, &end, 10);
    if (end == buf || *end != '\0' || errno == ERANGE) {
        return perr(cx, "bad %s index '%s'", what, buf);
    }
    if (x == 0) {
        return perr(cx, "%s index 0 (OBJ indices start at 1)", what);
    }
    if (x < 0)
        x = (long long)n + x; /* -1 is the latest */
    else
        x -= 1;
    if (x < 0 || (unsigned long long)x >= (unsigned long long)n) {
        return perr(cx, "%s index %s out of range (%zu defined so far)", what, buf, n);
    }
    *out = x;
    return GS_OK;
}

/* One face corner "v", "v/vt", "v//vn" or "v/vt/vn". */
static gs_status parse_corner(const obj_ctx *cx, const obj_data *d, const char *tok, obj_corner *c)
{
    const char *s1 = strchr(tok, '/'), *s2 = s1 ? strchr(s1 + 1, '/') : NULL;
    size_t lv = s1 ? (size_t)(s1 - tok) : strlen(tok);
    int64_t v, t;
    gs_status st;
    if ((s2 && strchr(s2 + 1, '/')) || (s1 && !s2 && s1[1] == '\0') || (s2 && s2[1] == '\0') || lv == 0)
        return perr(cx, "bad face vertex '%s' (expected v, v/vt, v//vn or v/vt/vn)", tok);
    if ((st = parse_index(cx, tok, lv, d->nv, "vertex", &v)))
        return st;
    if (v > (int64_t)UINT32_MAX - 1)
        return perr(cx, "too many vertices");
    c->v = (uint32_t)v;
    c->vn = -1;
    if (s1) {
        size_t lt = (s2 ? (size_t)(s2 - s1) : strlen(s1)) - 1;
        if (lt > 0 && (st = parse_index(cx, s1 + 1, lt, d->nvt, "texture coordinate", &t)))
            return st;
        if (s2 && (st = parse_index(cx, s2 + 1, strlen(s2 + 1), d->nvn, "normal", &c->vn)))
            return st;
    }
    return GS_OK;
}

#define OBJ_MAX_TOKENS 8

static gs_status parse_line(const obj_ctx *cx, char *line, obj_data *d, gs_mesh *out, uint16_t *cur_mat)
{
    char *tok[OBJ_MAX_TOKENS], *kw, *rest;
    size_t n;
    gs_status st;
    while (*line && isspace((unsigned char)*line))
        line++;
    if (!*line)
        return GS_OK;
    kw = line;
    while (*line && !isspace((unsigned char)*line))
        line++;
    if (*line)
        *line++ = '\0';
    rest = line;
    if (strcmp(kw, "v") == 0 || strcmp(kw, "vn") == 0) {
        int is_n = kw[1] == 'n';
        double x[3] = {0, 0, 0};
        size_t i;
        n = tokenize(rest, tok, OBJ_MAX_TOKENS);
        if (n < 3)
            return perr(cx, "%s needs 3 coordinates", kw);
        if (n > (is_n ? 3u : 7u))
            return perr(cx, "too many values after '%s'", kw);
        for (i = 0; i < n; i++) {
            double y = 0;
            if ((st = parse_num(cx, tok[i], &y)))
                return st;
            if (i < 3)
                x[i] = y;
        }
        if (is_n) {
            if (grow((void **)&d->vn, &d->cap_vn, d->nvn, sizeof *d->vn))
                return gs_err_set(cx->err, GS_ERR_NOMEM, "%s:%ld: out of memory", cx->path, cx->line);
            d->vn[d->nvn++] = gs_v3(x[0], x[1], x[2]);
        } else {
            if (grow((void **)&d->v, &d->cap_v, d->nv, sizeof *d->v))
                return gs_err_set(cx->err, GS_ERR_NOMEM, "%s:%ld: out of memory", cx->path, cx->line);
            d->v[d->nv++] = gs_v3(x[0], x[1], x[2]);
        }
        return GS_OK;
    }
    if (strcmp(kw, "vt") == 0) {
        d->nvt++;
        return GS_OK;
    }
    if (strcmp(kw, "f") == 0) {
        obj_face face;
        char *p = rest;
        face.first = d->nc;
        face.count = 0;
        face.mat = *cur_mat;
        face.line = cx->line;
        for (;;) {
            char *t;
            obj_corner c;
            while (*p && isspace((unsigned char)*p))
                p++;
            if (!*p)
                break;
            t = p;
            while (*p && !isspace((unsigned char)*p))
                p++;
            if (*p)
                *p++ = '\0';
            if ((st = parse_corner(cx, d, t, &c))) {
                d->nc = face.first;
                return st;
            }
            if (grow((void **)&d->c, &d->cap_c, d->nc, sizeof *d->c))
                return gs_err_set(cx->err, GS_ERR_NOMEM, "%s:%ld: out of memory", cx->path, cx->line);
            d->c[d->nc++] = c;
            face.count++;
        }
        if (face.count < 3) {
            d->nc = face.first;
            return perr(cx, "face needs at least 3 vertices, has %zu", face.count);
        }
        if (grow((void **)&d->f, &d->cap_f, d->nf, sizeof *d->f))
            return gs_err_set(cx->err, GS_ERR_NOMEM, "%s:%ld: out of memory", cx->path, cx->line);
        d->f[d->nf++] = face;
        return GS_OK;
    }
    if (strcmp(kw, "usemtl") == 0) {
        char *e;
        while (*rest && isspace((unsigned char)*rest))
            rest++;
        e = rest + strlen(rest);
        while (e > rest && isspace((unsigned char)e[-1]))
            *--e = '\0';
        st = gs_mesh_material(out, *rest ? rest : "default", cur_mat);
        if (st == GS_ERR_RANGE)
            return perr(cx, "more than 65536 materials");
        if (st)
            return gs_err_set(cx->err, st, "%s:%ld: out of memory", cx->path, cx->line);
        return GS_OK;
    }
    /* vt, o, g, s, mtllib, l, p, and anything unknown: ignored */
    return GS_OK;
}

/*
 * PURPOSE  Split the file into logical lines (joining backslash continuations, dropping
 *          comments) and parse each.
 */
static gs_status parse_obj(const char *path, char *data, size_t size, obj_data *d, gs_mesh *out, gs_err *err)
{
    obj_ctx cx;
    char *p = data, *end = data + size, *buf = NULL;
    size_t cap = 0;
    uint16_t cur_mat = 0;
    long line = 1;
    gs_status st = GS_OK;
    cx.path = path;
    cx.err = err;
    if (memchr(data, '\0', size)) {
        const char *z = memchr(data, '\0', size), *q;
        for (q = data; q < z; q++)
            line += *q == '\n';
        cx.line = line;
        return perr(&cx, "NUL byte in the file (not a text OBJ?)");
    }
    while (p < end && !st) {
        size_t len = 0;
        long first_line = line;
        for (;;) {
            char *nl = memchr(p, '\n', (size_t)(end - p));
            char *le = nl ? nl : end;
            size_t seg;
            int cont;
            if (le > p && le[-1] == '\r')
                le--;
            cont = le > p && le[-1] == '\\';
            seg = (size_t)(le - p) - (cont ? 1 : 0);
            if (len + seg + 2 > cap) {
                size_t nc = (len + seg + 2) * 2;
                char *nb = realloc(buf, nc);
                if (!nb) {
                    free(buf);
                    return gs_err_set(err, GS_ERR_NOMEM, "%s:%ld: out of memory", path, line);
                }
                buf = nb;
                cap = nc;
            }
            memcpy(buf + len, p, seg);
            len += seg;
            buf[len++] = ' ';
            p = nl ? nl + 1 : end;
            if (nl)
                line++;
            if (!cont || !nl)
                break;
        }
        buf[len] = '\0';
        {
            char *hash = strchr(buf, '#');
            if (hash)
                *hash = '\0';
        }
        cx.line = first_line;
        st = parse_line(&cx, buf, d, out, &cur_mat);
    }
    free(buf);
    return st;
}

/* ---------------------------------------------------------------- mesh building ---- */

/* (v, vn) -> mesh vertex map. */
typedef struct pair_map {
    uint64_t *key;
    uint32_t *val;
    size_t cap, n;
} pair_map;

static uint64_t mix64(uint64_t h)
{
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 33;
    return h;
}

static int pair_map_rehash(pair_map *pm, size_t cap)
{
    uint64_t *k = malloc(cap * sizeof *k);
    uint32_t *v = malloc(cap * sizeof *v);
    size_t i;
    if (!k || !v) {
        free(k);
        free(v);
        return -1;
    }
    for (i = 0; i < cap; i++)
        k[i] = UINT64_MAX;
    for (i = 0; i < pm->cap; i++) {
        if (pm->key[i] != UINT64_MAX) {
            size_t h = (size_t)mix64(pm->key[i]) & (cap - 1);
            while (k[h] != UINT64_MAX)
                h = (h + 1) & (cap - 1);
            k[h] = pm->key[i];
            v[h] = pm->val[i];
        }
    }
    free(pm->key);
    free(pm->val);
    pm->key = k;
    pm->val = v;
    pm->cap = cap;
    return 0;
}

/* Slot for key: *found = 1 and *val if present, else the empty slot to fill. */
static gs_status pair_map_find(pair_map *pm, uint64_t key, size_t *slot, int *found)
{
    size_t h;
    if (2 * (pm->n + 1) >= pm->cap) {
        if (pm->cap > SIZE_MAX / 4 || pair_map_rehash(pm, pm->cap ? 2 * pm->cap : 1024))
            return GS_ERR_NOMEM;
    }
    h = (size_t)mix64(key) & (pm->cap - 1);
    while (pm->key[h] != UINT64_MAX && pm->key[h] != key)
        h = (h + 1) & (pm->cap - 1);
    *slot = h;
    *found = pm->key[h] == key;
    return GS_OK;
}

/* Newell normal (not normalised) of a polygon given by positions. */
static gs_vec3 newell(const gs_vec3 *p, size_t n)
{
    gs_vec3 s = gs_v3(0, 0, 0);
    size_t i;
    for (i = 0; i < n; i++) {
        gs_vec3 a = p[i], b = p[(i + 1) % n];
        s.x += (a.y - b.y) * (a.z + b.z);
        s.y += (a.z - b.z) * (a.x + b.x);
        s.z += (a.x - b.x) * (a.y + b.y);
    }
    return s;
}

static double cross2(const double *o, const double *a, const double *b)
{
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* 1 if q lies inside or on triangle (a, b, c) (CCW). */
static int in_tri2(const double *a, const double *b, const double *c, const double *q)
{
    return cross2(a, b, q) >= 0 && cross2(b, c, q) >= 0 && cross2(c, a, q) >= 0;
}

/*
 * PURPOSE  Triangulate polygon ids[0..n-1] (positions pos, wound CCW about normal nrm) into
 *          triangles of mesh vertex ids, emitted in the polygon's winding.
 * METHOD   Projection onto the plane normal to nrm; fan if convex; ear clipping otherwise
 *          (up to OBJ_EAR_MAX corners), falling back to a fan if no ear is found.
 */
static gs_status triangulate(gs_mesh *m, const gs_vec3 *pos, const uint32_t *ids, size_t n, gs_vec3 nrm,
                             uint16_t mat, double *xy, size_t *live)
{
    gs_vec3 u, v, N = gs_v3_unit(nrm);
    size_t i, k, left;
    int convex = 1;
    gs_status st;
    if (n == 3)
        return gs_mesh_add_face(m, ids[0], ids[1], ids[2], mat);
    if (N.x == 0 && N.y == 0 && N.z == 0) {
        convex = 1; /* degenerate: any triangulation */
    } else {
        u = fabs(N.x) < 0.6 ? gs_v3(1, 0, 0) : gs_v3(0, 1, 0);
        u = gs_v3_unit(gs_v3_sub(u, gs_v3_scale(N, gs_v3_dot(u, N))));
        v = gs_v3_cross(N, u);
        for (i = 0; i < n; i++) {
            xy[2 * i] = gs_v3_dot(pos[i], u);
            xy[2 * i + 1] = gs_v3_dot(pos[i], v);
        }
        for (i = 0; i < n && convex; i++)
            if (cross2(&xy[2 * i], &xy[2 * ((i + 1) % n)], &xy[2 * ((i + 2) % n)]) < 0)
                convex = 0;
    }
    if (convex || n > OBJ_EAR_MAX) {
        for (i = 1; i + 1 < n; i++)
            if ((st = gs_mesh_add_face(m, ids[0], ids[i], ids[i + 1], mat)))
                return st;
        return GS_OK;
    }
    for (i = 0; i < n; i++)
        live[i] = i;
    left = n;
    while (left > 3) {
        int found = 0;
        for (k = 0; k < left && !found; k++) {
            size_t a = live[(k + left - 1) % left], b = live[k], c = live[(k + 1) % left], j;
            int ear = cross2(&xy[2 * a], &xy[2 * b], &xy[2 * c]) > 0;
            for (j = 0; j < left && ear; j++) {
                size_t q = live[j];
                if (q == a || q == b || q == c)
                    continue;
                if (in_tri2(&xy[2 * a], &xy[2 * b], &xy[2 * c], &xy[2 * q]))
                    ear = 0;
            }
            if (ear) {
                if ((st = gs_mesh_add_face(m, ids[a], ids[b], ids[c], mat)))
                    return st;
                memmove(&live[k], &live[k + 1], (left - k - 1) * sizeof *live);
                left--;
                found = 1;
            }
        }
        if (!found)
            break;
    }
    for (i = 1; i + 1 < left; i++)
        if ((st = gs_mesh_add_face(m, ids[live[0]], ids[live[i]], ids[live[i + 1]], mat)))
            return st;
    return GS_OK;
}

/*
 * PURPOSE  Turn the parsed OBJ into mesh vertices and triangles (see the file comment).
 */
static gs_status build_mesh(const char *path, const obj_data *d, gs_mesh *m, gs_err *err)
{
    int smooth = 0;
    size_t i, f, maxc = 3;
    uint32_t *flat_map = NULL, *ids = NULL;
    gs_vec3 *ppos = NULL;
    double *xy = NULL;
    size_t *live = NULL;
    pair_map pm = {NULL, NULL, 0, 0};
    gs_status st = GS_OK;

    for (i = 0; i < d->nc && !smooth; i++)
        if (d->c[i].vn >= 0)
            smooth = 1;
    for (f = 0; f < d->nf; f++)
        maxc = d->f[f].count > maxc ? d->f[f].count : maxc;
    ids = malloc(maxc * sizeof *ids);
    ppos = malloc(maxc * sizeof *ppos);
    xy = malloc(2 * maxc * sizeof *xy);
    live = malloc(maxc * sizeof *live);
    if (!ids || !ppos || !xy || !live)
        goto nomem;
    if (smooth) {
        if (gs_mesh_reserve(m, d->nc < 16 ? 16 : d->nc / 2, d->nc, 1))
            goto nomem;
    } else {
        flat_map = malloc((d->nv ? d->nv : 1) * sizeof *flat_map);
        if (!flat_map)
            goto nomem;
        for (i = 0; i < d->nv; i++)
            flat_map[i] = UINT32_MAX;
    }
    for (f = 0; f < d->nf && !st; f++) {
        const obj_face *fc = &d->f[f];
        const obj_corner *c = &d->c[fc->first];
        size_t n = fc->count, k;
        gs_vec3 poly_n, mean = gs_v3(0, 0, 0);
        int reverse = 0;
        for (k = 0; k < n; k++)
            ppos[k] = d->v[c[k].v];
        poly_n = newell(ppos, n);
        if (smooth) {
            gs_vec3 pu = gs_v3_unit(poly_n);
            int need_face_normal = 0;
            for (k = 0; k < n; k++) {
                gs_vec3 vn = c[k].vn >= 0 ? gs_v3_unit(d->vn[c[k].vn]) : gs_v3(0, 0, 0);
                if (vn.x == 0 && vn.y == 0 && vn.z == 0)
                    need_face_normal = 1;
                mean = gs_v3_add(mean, vn);
            }
            if (need_face_normal && pu.x == 0 && pu.y == 0 && pu.z == 0)
                continue; /* zero-area polygon that needs a face normal: dropped (no area lost) */
            reverse = gs_v3_dot(poly_n, mean) < 0;
            for (k = 0; k < n; k++) {
                gs_vec3 vn = c[k].vn >= 0 ? gs_v3_unit(d->vn[c[k].vn]) : gs_v3(0, 0, 0);
                if (vn.x == 0 && vn.y == 0 && vn.z == 0) {
                    /* corner without a normal: its own vertex with the polygon normal */
                    st = gs_mesh_add_vertex(m, ppos[k], reverse ? gs_v3_scale(pu, -1) : pu, &ids[k]);
                } else {
                    uint64_t key = (uint64_t)c[k].v << 32 | (uint64_t)c[k].vn;
                    size_t slot;
                    int found;
                    if ((uint64_t)c[k].vn > UINT32_MAX) {
                        st = GS_ERR_RANGE;
                        break;
                    }
                    if ((st = pair_map_find(&pm, key, &slot, &found)))
                        break;
                    if (found) {
                        ids[k] = pm.val[slot];
                    } else if (!(st = gs_mesh_add_vertex(m, ppos[k], vn, &ids[k]))) {
                        pm.key[slot] = key;
                        pm.val[slot] = ids[k];
                        pm.n++;
                    }
                }
                if (st)
                    break;
            }
        } else {
            for (k = 0; k < n && !st; k++) {
                uint32_t v = c[k].v;
                if (flat_map[v] == UINT32_MAX)
                    st = gs_mesh_add_vertex(m, d->v[v], gs_v3(0, 0, 0), &flat_map[v]);
                ids[k] = flat_map[v];
            }
        }
        if (st)
            break;
        if (reverse) {
            for (k = 0; k < n / 2; k++) {
                uint32_t t = ids[k];
                gs_vec3 tp = ppos[k];
                ids[k] = ids[n - 1 - k];
                ids[n - 1 - k] = t;
                ppos[k] = ppos[n - 1 - k];
                ppos[n - 1 - k] = tp;
            }
            poly_n = gs_v3_scale(poly_n, -1);
        }
        st = triangulate(m, ppos, ids, n, poly_n, fc->mat, xy, live);
    }
    if (st == GS_ERR_RANGE)
        st = gs_err_set(err, GS_ERR_PARSE, "%s: too many vertices", path);
    else if (st)
        st = gs_err_set(err, st, "%s: out of memory", path);
    goto done;
nomem:
    st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
done:
    free(flat_map);
    free(ids);
    free(ppos);
    free(xy);
    free(live);
    free(pm.key);
    free(pm.val);
    return st;
}

gs_status gs_obj_load(const char *path, gs_mesh *m, gs_err *err)
{
    char *data = NULL;
    size_t size = 0;
    obj_data d;
    gs_mesh out;
    gs_status st;
    if (m->nverts || m->nfaces)
        return gs_err_set(err, GS_ERR_ARG, "%s: the mesh to load into is not empty", path);
    if ((st = gs_read_file(path, &data, &size, err)))
        return st;
    memset(&d, 0, sizeof d);
    gs_mesh_init(&out);
    st = parse_obj(path, data, size, &d, &out, err);
    free(data);
    if (!st && d.nf == 0)
        st = gs_err_set(err, GS_ERR_PARSE, "%s: no faces", path);
    if (!st)
        st = build_mesh(path, &d, &out, err);
    if (!st && out.nfaces == 0)
        st = gs_err_set(err, GS_ERR_PARSE, "%s: no faces with area", path);
    if (!st && (st = gs_mesh_find_edges(&out, OBJ_CREASE_RAD)))
        gs_err_set(err, st, "%s: out of memory", path);
    obj_data_free(&d);
    if (st) {
        gs_mesh_release(&out);
        return st;
    }
    gs_mesh_release(m);
    *m = out;
    return GS_OK;
}

/* ---------------------------------------------------------------- writer ---- */

gs_status gs_obj_write(const char *path, const gs_mesh *m, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    size_t i;
    int cur = -1;
    if ((st = gs_outfile_open(&o, path, err)))
        return st;
    fprintf(o.f, "# grecosim OBJ: %zu vertices, %zu triangles, metres\n", m->nverts, m->nfaces);
    for (i = 0; i < m->nverts; i++)
        fprintf(o.f, "v %.9g %.9g %.9g\n", m->pos[i].x, m->pos[i].y, m->pos[i].z);
    if (m->nrm)
        for (i = 0; i < m->nverts; i++)
            fprintf(o.f, "vn %.9g %.9g %.9g\n", m->nrm[i].x, m->nrm[i].y, m->nrm[i].z);
    for (i = 0; i < m->nfaces; i++) {
        int mat = m->mat ? m->mat[i] : 0;
        const uint32_t *t = m->tri[i];
        if (mat != cur && (size_t)mat < m->nmats) {
            fprintf(o.f, "usemtl %s\n", m->mat_names ? m->mat_names[mat] : "default");
            cur = mat;
        }
        if (m->nrm)
            fprintf(o.f, "f %u//%u %u//%u %u//%u\n", t[0] + 1, t[0] + 1, t[1] + 1, t[1] + 1, t[2] + 1, t[2] + 1);
        else
            fprintf(o.f, "f %u %u %u\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    return gs_outfile_commit(&o, err);
}
