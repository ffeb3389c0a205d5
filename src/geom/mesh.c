/*
 * Triangle mesh storage: vertices, faces, materials, bounds, append, and the boundary/crease
 * edge list (gs_mesh_find_edges).
 *
 * Capacity: gs_mesh has no capacity fields, so the arrays follow an implicit rule: an array
 * holding n > 0 elements has room for at least the next power of two >= max(n, MESH_MIN_CAP)
 * elements.  Appending to an array whose count is such a power of two reallocates it to twice
 * the count.  gs_mesh_reserve() allocates the power of two above the requested size, so a
 * reserved build reallocates rarely (the rule may shrink a reservation back to twice the
 * count when the count crosses a power of two; the contents are never lost).
 */
#include "grecosim/mesh.h"

#include "weld.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MESH_MIN_CAP 16         /* smallest allocation, elements */
#define MESH_MAX_MATS GS_MESH_MAX_MATS /* fits the uint16_t ids; mesh.h says why */
#define NORMAL_SPLIT_RAD 1e-6   /* two vertex normals further apart than this are "split" */

void gs_mesh_init(gs_mesh *m)
{
    memset(m, 0, sizeof *m);
}

void gs_mesh_release(gs_mesh *m)
{
    size_t i;
    free(m->pos);
    free(m->nrm);
    free(m->tri);
    free(m->mat);
    for (i = 0; i < m->nmats; i++)
        free(m->mat_names[i]);
    free(m->mat_names);
    free(m->edges);
    gs_mesh_init(m);
}

gs_status gs_mesh_check_coords(const gs_mesh *m, const char *what, gs_err *err)
{
    size_t i;
    for (i = 0; i < m->nverts; i++) {
        const gs_vec3 *q = &m->pos[i];
        if (!(fabs(q->x) <= GS_MESH_MAX_COORD_M && fabs(q->y) <= GS_MESH_MAX_COORD_M &&
              fabs(q->z) <= GS_MESH_MAX_COORD_M))
            return gs_err_set(err, GS_ERR_RANGE, "%s: vertex %zu at (%g, %g, %g) m is beyond +-%g m (docs/limits.md)",
                              what, i + 1, q->x, q->y, q->z, GS_MESH_MAX_COORD_M);
    }
    return GS_OK;
}

/* Power of two >= max(n, MESH_MIN_CAP); 0 on overflow. */
static size_t cap_for(size_t n)
{
    size_t c = MESH_MIN_CAP;
    while (c < n) {
        if (c > SIZE_MAX / 2)
            return 0;
        c *= 2;
    }
    return c;
}

/* 1 if appending to an array of n elements needs a reallocation under the implicit rule. */
static int needs_growth(const void *ptr, size_t n)
{
    if (!ptr)
        return 1;
    return n >= MESH_MIN_CAP && (n & (n - 1)) == 0;
}

/* realloc *p to cap elements of size elem; GS_ERR_NOMEM on failure or overflow. */
static gs_status resize(void **p, size_t cap, size_t elem)
{
    void *q;
    if (cap == 0 || cap > SIZE_MAX / elem)
        return GS_ERR_NOMEM;
    q = realloc(*p, cap * elem);
    if (!q)
        return GS_ERR_NOMEM;
    *p = q;
    return GS_OK;
}

/* Make room for one more element in an array of n elements. */
static gs_status grow_one(void **p, size_t n, size_t elem)
{
    if (!needs_growth(*p, n))
        return GS_OK;
    return resize(p, n < MESH_MIN_CAP ? MESH_MIN_CAP : 2 * n, elem);
}

gs_status gs_mesh_reserve(gs_mesh *m, size_t nverts, size_t nfaces, int with_normals)
{
    size_t nv = nverts > m->nverts ? nverts : m->nverts;
    size_t nf = nfaces > m->nfaces ? nfaces : m->nfaces;
    size_t vcap = cap_for(nv), fcap = cap_for(nf);
    size_t vhave = m->pos ? cap_for(m->nverts) : 0, fhave = m->tri ? cap_for(m->nfaces) : 0;
    gs_status st;
    if (!vcap || !fcap)
        return GS_ERR_NOMEM;
    if (nv > 0 && vcap > vhave) {
        if ((st = resize((void **)&m->pos, vcap, sizeof *m->pos)))
            return st;
        if (m->nrm && (st = resize((void **)&m->nrm, vcap, sizeof *m->nrm)))
            return st;
    }
    if (with_normals && !m->nrm) {
        size_t i;
        if ((st = resize((void **)&m->nrm, vcap, sizeof *m->nrm)))
            return st;
        /* vertices added before the mesh had normals get a zero normal */
        for (i = 0; i < m->nverts; i++)
            m->nrm[i] = gs_v3(0, 0, 0);
    }
    if (nf > 0 && fcap > fhave) {
        if ((st = resize((void **)&m->tri, fcap, sizeof *m->tri)))
            return st;
        if ((st = resize((void **)&m->mat, fcap, sizeof *m->mat)))
            return st;
    }
    return GS_OK;
}

gs_status gs_mesh_add_vertex(gs_mesh *m, gs_vec3 p, gs_vec3 n, uint32_t *idx)
{
    gs_status st;
    if (m->nverts >= UINT32_MAX)
        return GS_ERR_RANGE;
    if ((st = grow_one((void **)&m->pos, m->nverts, sizeof *m->pos)))
        return st;
    if (m->nrm && (st = grow_one((void **)&m->nrm, m->nverts, sizeof *m->nrm)))
        return st;
    m->pos[m->nverts] = p;
    if (m->nrm)
        m->nrm[m->nverts] = n;
    if (idx)
        *idx = (uint32_t)m->nverts;
    m->nverts++;
    return GS_OK;
}

/* Register "default" as material 0 if the mesh has no materials yet. */
static gs_status ensure_default_material(gs_mesh *m)
{
    uint16_t id;
    if (m->nmats > 0)
        return GS_OK;
    return gs_mesh_material(m, "default", &id);
}

gs_status gs_mesh_add_face(gs_mesh *m, uint32_t a, uint32_t b, uint32_t c, uint16_t mat)
{
    gs_status st;
    if (a >= m->nverts || b >= m->nverts || c >= m->nverts)
        return GS_ERR_ARG;
    if ((st = ensure_default_material(m)))
        return st;
    if (mat >= m->nmats)
        return GS_ERR_ARG;
    if ((st = grow_one((void **)&m->tri, m->nfaces, sizeof *m->tri)))
        return st;
    if ((st = grow_one((void **)&m->mat, m->nfaces, sizeof *m->mat)))
        return st;
    m->tri[m->nfaces][0] = a;
    m->tri[m->nfaces][1] = b;
    m->tri[m->nfaces][2] = c;
    m->mat[m->nfaces] = mat;
    m->nfaces++;
    return GS_OK;
}

gs_status gs_mesh_material(gs_mesh *m, const char *name, uint16_t *id)
{
    size_t i, len;
    char *copy;
    gs_status st;
    if (m->nmats == 0 && strcmp(name, "default") != 0) {
        if ((st = ensure_default_material(m)))
            return st;
    }
    for (i = 0; i < m->nmats; i++) {
        if (strcmp(m->mat_names[i], name) == 0) {
            if (id)
                *id = (uint16_t)i;
            return GS_OK;
        }
    }
    if (m->nmats >= MESH_MAX_MATS)
        return GS_ERR_RANGE;
    if ((st = grow_one((void **)&m->mat_names, m->nmats, sizeof *m->mat_names)))
        return st;
    len = strlen(name);
    copy = malloc(len + 1);
    if (!copy)
        return GS_ERR_NOMEM;
    memcpy(copy, name, len + 1);
    m->mat_names[m->nmats] = copy;
    if (id)
        *id = (uint16_t)m->nmats;
    m->nmats++;
    return GS_OK;
}

void gs_mesh_bounds(const gs_mesh *m, gs_vec3 *lo, gs_vec3 *hi)
{
    size_t i;
    gs_vec3 a = gs_v3(0, 0, 0), b = gs_v3(0, 0, 0);
    if (m->nverts > 0)
        a = b = m->pos[0];
    for (i = 1; i < m->nverts; i++) {
        gs_vec3 p = m->pos[i];
        a.x = p.x < a.x ? p.x : a.x;
        a.y = p.y < a.y ? p.y : a.y;
        a.z = p.z < a.z ? p.z : a.z;
        b.x = p.x > b.x ? p.x : b.x;
        b.y = p.y > b.y ? p.y : b.y;
        b.z = p.z > b.z ? p.z : b.z;
    }
    if (lo)
        *lo = a;
    if (hi)
        *hi = b;
}

gs_vec3 gs_mesh_face_normal(const gs_mesh *m, size_t f)
{
    gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
    return gs_v3_unit(gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(c, a)));
}

/* Face normal for a vertex that must carry one: a degenerate face gets +z (it covers no area). */
static gs_vec3 face_normal_or_z(const gs_mesh *m, size_t f)
{
    gs_vec3 n = gs_mesh_face_normal(m, f);
    if (n.x == 0 && n.y == 0 && n.z == 0)
        n = gs_v3(0, 0, 1);
    return n;
}

/*
 * PURPOSE  Give a flat mesh (nrm == NULL) vertex normals without changing how it renders.
 * METHOD   Every face gets three vertices of its own carrying the face normal.
 */
static gs_status split_flat(gs_mesh *m)
{
    size_t nv, cap, f;
    gs_vec3 *pos, *nrm;
    if (m->nfaces > UINT32_MAX / 3)
        return GS_ERR_RANGE;
    nv = 3 * m->nfaces;
    cap = cap_for(nv);
    pos = cap ? malloc(cap * sizeof *pos) : NULL;
    nrm = cap ? malloc(cap * sizeof *nrm) : NULL;
    if (!pos || !nrm) {
        free(pos);
        free(nrm);
        return GS_ERR_NOMEM;
    }
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 n = face_normal_or_z(m, f);
        int k;
        for (k = 0; k < 3; k++) {
            pos[3 * f + k] = m->pos[m->tri[f][k]];
            nrm[3 * f + k] = n;
            m->tri[f][k] = (uint32_t)(3 * f + k);
        }
    }
    free(m->pos);
    m->pos = pos;
    m->nrm = nrm;
    m->nverts = nv;
    return GS_OK;
}

/* Destination material id of source face f (0 if the source's id is out of its table). */
static uint16_t src_mat(const gs_mesh *src, const uint16_t *remap, size_t f)
{
    uint16_t id = src->mat ? src->mat[f] : 0;
    return id < src->nmats ? remap[id] : 0;
}

/*
 * PURPOSE  Append src to dst.
 * METHOD   Materials are remapped by name.  If only one of the two has vertex normals, the
 *          flat one is split (three vertices per face carrying the face normal), so the result
 *          renders as both did; an empty dst takes src's shading.  chord_m becomes the larger of
 *          the two (0 if either is unknown).  The edge list is dropped: re-run
 *          gs_mesh_find_edges on the result.  On failure dst keeps its old vertices and faces.
 */
gs_status gs_mesh_append(gs_mesh *dst, const gs_mesh *src)
{
    size_t v0 = dst->nverts, f0 = dst->nfaces, i;
    int dst_empty = dst->nverts == 0 && dst->nfaces == 0;
    int want_nrm;
    double chord = dst_empty ? src->chord_m
                             : (dst->chord_m > 0 && src->chord_m > 0
                                    ? (dst->chord_m > src->chord_m ? dst->chord_m : src->chord_m)
                                    : 0.0);
    uint16_t *remap = NULL;
    gs_status st = GS_OK;

    if (src->nverts == 0 && src->nfaces == 0)
        return GS_OK;
    if (dst_empty && dst->nrm && !src->nrm) {
        free(dst->nrm); /* an empty mesh takes the source's shading */
        dst->nrm = NULL;
    }
    want_nrm = dst->nrm != NULL || src->nrm != NULL;
    if (want_nrm && !dst->nrm && dst->nverts > 0 && (st = split_flat(dst)))
        return st;
    v0 = dst->nverts;
    f0 = dst->nfaces;
    if ((st = ensure_default_material(dst)))
        return st;
    remap = malloc((src->nmats ? src->nmats : 1) * sizeof *remap);
    if (!remap)
        return GS_ERR_NOMEM;
    remap[0] = 0;
    for (i = 0; !st && i < src->nmats; i++)
        st = gs_mesh_material(dst, src->mat_names[i], &remap[i]);
    if (!st && want_nrm && !dst->nrm)
        st = gs_mesh_reserve(dst, 0, 0, 1);
    if (!st && want_nrm && !src->nrm) {
        /* flat source into a mesh with normals: three vertices per face with the face normal */
        st = gs_mesh_reserve(dst, v0 + 3 * src->nfaces, f0 + src->nfaces, 1);
        for (i = 0; !st && i < src->nfaces; i++) {
            gs_vec3 n = face_normal_or_z(src, i);
            uint32_t v[3];
            int k;
            for (k = 0; !st && k < 3; k++)
                st = gs_mesh_add_vertex(dst, src->pos[src->tri[i][k]], n, &v[k]);
            if (!st)
                st = gs_mesh_add_face(dst, v[0], v[1], v[2], src_mat(src, remap, i));
        }
    } else if (!st) {
        st = gs_mesh_reserve(dst, v0 + src->nverts, f0 + src->nfaces, want_nrm);
        for (i = 0; !st && i < src->nverts; i++)
            st = gs_mesh_add_vertex(dst, src->pos[i], src->nrm ? src->nrm[i] : gs_v3(0, 0, 1), NULL);
        for (i = 0; !st && i < src->nfaces; i++)
            st = gs_mesh_add_face(dst, (uint32_t)(v0 + src->tri[i][0]), (uint32_t)(v0 + src->tri[i][1]),
                                  (uint32_t)(v0 + src->tri[i][2]), src_mat(src, remap, i));
    }
    free(remap);
    if (st) {
        dst->nverts = v0;
        dst->nfaces = f0;
        return st;
    }
    /* the old edge list no longer describes the mesh: callers re-run gs_mesh_find_edges */
    free(dst->edges);
    dst->edges = NULL;
    dst->nedges = 0;
    dst->chord_m = chord;
    return GS_OK;
}

/* ---- edges ---- */

typedef struct half_edge {
    uint32_t lo, hi;    /* welded end vertices, lo < hi */
    uint32_t vlo, vhi;  /* the face's own vertices at the lo and hi ends */
    uint32_t face;
    int fwd;            /* 1 if the face runs lo -> hi */
} half_edge;

static int cmp_half_edge(const void *pa, const void *pb)
{
    const half_edge *a = pa, *b = pb;
    if (a->lo != b->lo)
        return a->lo < b->lo ? -1 : 1;
    if (a->hi != b->hi)
        return a->hi < b->hi ? -1 : 1;
    if (a->face != b->face)
        return a->face < b->face ? -1 : 1;
    return 0;
}

/* 1 if vertices a and b (at the same position) carry different normals. */
static int normals_split(const gs_mesh *m, uint32_t a, uint32_t b)
{
    gs_vec3 na, nb;
    if (!m->nrm || a == b)
        return 0;
    na = m->nrm[a];
    nb = m->nrm[b];
    return atan2(gs_v3_norm(gs_v3_cross(na, nb)), gs_v3_dot(na, nb)) > NORMAL_SPLIT_RAD;
}

/*
 * PURPOSE  Fill m->edges with the boundary and crease edges, each once.
 * INPUT    crease_rad: face-normal angle above which an interior edge is a crease.
 * OUTPUT   edges with v[] the welded (lowest-index) end vertices in the winding order of face[0],
 *          face[1] = -1 on a boundary.  An edge shared by three or more faces (non-manifold) is
 *          reported once as a crease between the first two.
 * METHOD   Weld vertices by exact position, sort the 3*nfaces half-edges by their welded ends,
 *          and classify each group: one face = boundary; two faces = crease if the face normals
 *          differ by more than crease_rad, or if both ends have split vertex normals.
 */
gs_status gs_mesh_find_edges(gs_mesh *m, double crease_rad)
{
    uint32_t *rep = NULL;
    half_edge *he = NULL;
    gs_edge *out = NULL;
    size_t nhe = 0, nout = 0, i, j, f;
    gs_status st = GS_OK;

    free(m->edges);
    m->edges = NULL;
    m->nedges = 0;
    if (m->nfaces == 0)
        return GS_OK;
    if (m->nfaces > SIZE_MAX / (3 * sizeof *he) || m->nfaces > INT32_MAX)
        return GS_ERR_NOMEM;
    rep = malloc((m->nverts ? m->nverts : 1) * sizeof *rep);
    he = malloc(3 * m->nfaces * sizeof *he);
    if (!rep || !he) {
        st = GS_ERR_NOMEM;
        goto done;
    }
    if ((st = gs_weld_positions(m->pos, m->nverts, rep)))
        goto done;
    for (f = 0; f < m->nfaces; f++) {
        int k;
        for (k = 0; k < 3; k++) {
            uint32_t a = m->tri[f][k], b = m->tri[f][(k + 1) % 3];
            uint32_t ra = rep[a], rb = rep[b];
            half_edge *h = &he[nhe];
            if (ra == rb)
                continue; /* collapsed edge of a degenerate face */
            h->face = (uint32_t)f;
            if (ra < rb) {
                h->lo = ra, h->hi = rb, h->vlo = a, h->vhi = b, h->fwd = 1;
            } else {
                h->lo = rb, h->hi = ra, h->vlo = b, h->vhi = a, h->fwd = 0;
            }
            nhe++;
        }
    }
    qsort(he, nhe, sizeof *he, cmp_half_edge);
    out = malloc((nhe ? nhe : 1) * sizeof *out);
    if (!out) {
        st = GS_ERR_NOMEM;
        goto done;
    }
    for (i = 0; i < nhe; i = j) {
        const half_edge *a = &he[i], *b;
        gs_edge e;
        j = i + 1;
        while (j < nhe && he[j].lo == a->lo && he[j].hi == a->hi)
            j++;
        e.v[0] = a->fwd ? a->lo : a->hi;
        e.v[1] = a->fwd ? a->hi : a->lo;
        e.face[0] = (int32_t)a->face;
        if (j - i == 1) {
            e.face[1] = -1;
            e.kind = GS_EDGE_BOUNDARY;
            out[nout++] = e;
            continue;
        }
        b = &he[i + 1];
        e.face[1] = (int32_t)b->face;
        if (j - i > 2) {
            e.kind = GS_EDGE_CREASE;
            out[nout++] = e;
            continue;
        }
        {
            gs_vec3 na = gs_mesh_face_normal(m, a->face), nb = gs_mesh_face_normal(m, b->face);
            int crease = 0;
            if (gs_v3_dot(na, na) > 0 && gs_v3_dot(nb, nb) > 0) {
                double ang = atan2(gs_v3_norm(gs_v3_cross(na, nb)), gs_v3_dot(na, nb));
                crease = ang > crease_rad;
            }
            if (!crease)
                crease = normals_split(m, a->vlo, b->vlo) && normals_split(m, a->vhi, b->vhi);
            if (crease) {
                e.kind = GS_EDGE_CREASE;
                out[nout++] = e;
            }
        }
    }
    if (nout == 0) {
        free(out);
        out = NULL;
    }
    m->edges = out;
    m->nedges = nout;
    out = NULL;
done:
    free(out);
    free(he);
    free(rep);
    return st;
}

double gs_mesh_volume(const gs_mesh *m)
{
    double v = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
        v += gs_v3_dot(a, gs_v3_cross(b, c));
    }
    return v / 6;
}

double gs_mesh_area(const gs_mesh *m)
{
    double s = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
        s += gs_v3_norm(gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(c, a)));
    }
    return s / 2;
}

typedef struct edge_rec {
    uint32_t a, b; /* position representatives, a < b */
    int dir;       /* +1 if the triangle runs a -> b */
} edge_rec;

static int cmp_edge_rec(const void *x, const void *y)
{
    const edge_rec *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return p->dir - q->dir;
}

size_t gs_mesh_open_edges(const gs_mesh *m)
{
    edge_rec *e = malloc(3 * m->nfaces * sizeof *e + 1);
    uint32_t *rep = malloc((m->nverts + 1) * sizeof *rep);
    size_t n = 0, i, bad = 0;
    int k;
    if (!e || !rep || gs_weld_positions(m->pos, m->nverts, rep)) {
        free(e);
        free(rep);
        return (size_t)-1;
    }
    for (i = 0; i < m->nfaces; i++)
        for (k = 0; k < 3; k++) {
            uint32_t a = rep[m->tri[i][k]], b = rep[m->tri[i][(k + 1) % 3]];
            e[n].a = a < b ? a : b;
            e[n].b = a < b ? b : a;
            e[n].dir = a < b ? 1 : -1;
            n++;
        }
    qsort(e, n, sizeof *e, cmp_edge_rec);
    for (i = 0; i < n;) {
        size_t j = i;
        while (j < n && e[j].a == e[i].a && e[j].b == e[i].b)
            j++;
        if (j - i != 2 || e[i].dir == e[i + 1].dir)
            bad++;
        i = j;
    }
    free(e);
    free(rep);
    return bad;
}
