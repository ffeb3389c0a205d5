/*
 * Bounding volume hierarchy over a mesh's triangles, and the tracer front end (own BVH or Embree).
 *
 * Build: top-down, binned surface-area heuristic (Wald, "On fast construction of SAH-based
 * bounding volume hierarchies", IEEE Symposium on Interactive Ray Tracing 2007): GS_BVH_BINS bins
 * of the centroid extent on each axis, cost 1 + (A_L N_L + A_R N_R) / A per split against N for a
 * leaf, leaves of at most GS_BVH_LEAF_MAX triangles (more only where every centroid coincides or
 * the depth limit is reached).  Children are stored side by side (left at first, right at
 * first + 1) and the triangles copied into leaf order, so a traversal touches contiguous memory.
 *
 * Traversal: a stack, nearer child first by the sign of the ray along the split axis; slab test
 * with the far distance widened by 1 + 4 eps (Ize, "Robust BVH ray traversal", JCGT 2(2), 2013)
 * so rounding can never cull a box that a watertight triangle test would hit.
 *
 * Ray/triangle: Woop, Benthin and Wald, "Watertight ray/triangle intersection", JCGT 2(1), 2013,
 * in double precision: shear to the ray's frame, three 2-D edge functions, their signs decide.
 * A shared edge gives bit-for-bit opposite edge functions in its two triangles (C11 forbids fused
 * multiply-adds here, -std=c11 turns contraction off), so a ray can fall between no two triangles.
 */
#include "grecosim/bvh.h"
#include "bvh_embree.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void gs_bvh_init(gs_bvh *b)
{
    memset(b, 0, sizeof *b);
}

void gs_bvh_release(gs_bvh *b)
{
    free(b->nodes);
    free(b->tri);
    free(b->order);
    gs_bvh_init(b);
}

/* ------------------------------------------------------------------ build ---- */

typedef struct build_item {
    double lo[3], hi[3], c[3]; /* triangle bounds and centroid */
    uint32_t face;
} build_item;

typedef struct build_ctx {
    build_item *items;
    gs_bvh_node *nodes;
    size_t nnodes;
    int depth;
} build_ctx;

static double box_area(const double lo[3], const double hi[3])
{
    double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    if (!(dx >= 0) || !(dy >= 0) || !(dz >= 0))
        return 0.0;
    return 2.0 * (dx * dy + dy * dz + dz * dx);
}

static void box_empty(double lo[3], double hi[3])
{
    int k;
    for (k = 0; k < 3; k++) {
        lo[k] = INFINITY;
        hi[k] = -INFINITY;
    }
}

/* min and max written so the compiler can use the branch-free minsd / maxsd (the build's time
 * goes into these; mispredicted branches tripled it) */
static inline double dmin(double a, double b) { return b < a ? b : a; }
static inline double dmax(double a, double b) { return b > a ? b : a; }

static inline void box_grow(double lo[3], double hi[3], const double blo[3], const double bhi[3])
{
    lo[0] = dmin(lo[0], blo[0]);
    lo[1] = dmin(lo[1], blo[1]);
    lo[2] = dmin(lo[2], blo[2]);
    hi[0] = dmax(hi[0], bhi[0]);
    hi[1] = dmax(hi[1], bhi[1]);
    hi[2] = dmax(hi[2], bhi[2]);
}

/* Split items[start, end) of node ni, recursively. */
static void build_node(build_ctx *bc, size_t ni, size_t start, size_t end, int depth)
{
    gs_bvh_node *nd = &bc->nodes[ni];
    size_t n = end - start, i, mid;
    double clo[3], chi[3], best_cost = INFINITY, parea;
    int k, best_axis = -1, best_bin = 0;

    box_empty(nd->lo, nd->hi);
    box_empty(clo, chi);
    for (i = start; i < end; i++) {
        box_grow(nd->lo, nd->hi, bc->items[i].lo, bc->items[i].hi);
        box_grow(clo, chi, bc->items[i].c, bc->items[i].c);
    }
    if (depth > bc->depth)
        bc->depth = depth;
    nd->first = (uint32_t)start;
    nd->count = (uint32_t)n;
    nd->axis = 0;
    if (n <= 1)
        return;
    parea = box_area(nd->lo, nd->hi);
    if (depth < GS_BVH_MAX_DEPTH) {
        for (k = 0; k < 3; k++) {
            double ext = chi[k] - clo[k], scale, blo[GS_BVH_BINS][3], bhi[GS_BVH_BINS][3];
            double rlo[3], rhi[3], rarea[GS_BVH_BINS];
            size_t cnt[GS_BVH_BINS], rcount[GS_BVH_BINS], lcount = 0;
            double llo[3], lhi[3];
            int b;
            if (!(ext > 0))
                continue;
            scale = GS_BVH_BINS / ext;
            for (b = 0; b < GS_BVH_BINS; b++) {
                cnt[b] = 0;
                box_empty(blo[b], bhi[b]);
            }
            for (i = start; i < end; i++) {
                int bin = (int)((bc->items[i].c[k] - clo[k]) * scale);
                if (bin >= GS_BVH_BINS)
                    bin = GS_BVH_BINS - 1;
                if (bin < 0)
                    bin = 0;
                cnt[bin]++;
                box_grow(blo[bin], bhi[bin], bc->items[i].lo, bc->items[i].hi);
            }
            /* sweep from the right: area and count of bins b.. */
            box_empty(rlo, rhi);
            {
                size_t c = 0;
                for (b = GS_BVH_BINS - 1; b > 0; b--) {
                    box_grow(rlo, rhi, blo[b], bhi[b]);
                    c += cnt[b];
                    rcount[b] = c;
                    rarea[b] = box_area(rlo, rhi);
                }
            }
            box_empty(llo, lhi);
            for (b = 0; b < GS_BVH_BINS - 1; b++) {
                double cost;
                box_grow(llo, lhi, blo[b], bhi[b]);
                lcount += cnt[b];
                if (lcount == 0 || rcount[b + 1] == 0)
                    continue;
                cost = 1.0 + (box_area(llo, lhi) * (double)lcount + rarea[b + 1] * (double)rcount[b + 1]) /
                                 (parea > 0 ? parea : 1.0);
                if (cost < best_cost) {
                    best_cost = cost;
                    best_axis = k;
                    best_bin = b;
                }
            }
        }
    }
    if (best_axis < 0) {
        /* every centroid in one point (or the depth limit): a leaf if it fits, else halves */
        if (n <= GS_BVH_LEAF_MAX || depth >= GS_BVH_MAX_DEPTH) {
            return;
        }
        mid = start + n / 2;
        best_axis = 0;
    } else {
        double scale = GS_BVH_BINS / (chi[best_axis] - clo[best_axis]);
        size_t lo = start, hi = end;
        if (n <= GS_BVH_LEAF_MAX && best_cost >= (double)n)
            return; /* a leaf is cheaper */
        while (lo < hi) {
            int bin = (int)((bc->items[lo].c[best_axis] - clo[best_axis]) * scale);
            if (bin >= GS_BVH_BINS)
                bin = GS_BVH_BINS - 1;
            if (bin <= best_bin) {
                lo++;
            } else {
                build_item t = bc->items[lo];
                bc->items[lo] = bc->items[--hi];
                bc->items[hi] = t;
            }
        }
        mid = lo;
        if (mid == start || mid == end)
            mid = start + n / 2; /* cannot happen with both sides counted non-empty; kept safe */
    }
    {
        size_t left = bc->nnodes;
        bc->nnodes += 2;
        nd->first = (uint32_t)left;
        nd->count = 0;
        nd->axis = (uint32_t)best_axis;
        build_node(bc, left, start, mid, depth + 1);
        build_node(bc, left + 1, mid, end, depth + 1);
    }
}

gs_status gs_bvh_build(gs_bvh *b, const gs_mesh *m, gs_err *err)
{
    build_ctx bc;
    size_t f, n = 0, i;
    gs_bvh_release(b);
    if (m->nfaces >= UINT32_MAX)
        return gs_err_set(err, GS_ERR_ARG, "BVH: %zu faces is too many", m->nfaces);
    memset(&bc, 0, sizeof bc);
    bc.items = malloc((m->nfaces ? m->nfaces : 1) * sizeof *bc.items);
    if (!bc.items)
        return gs_err_set(err, GS_ERR_NOMEM, "BVH: out of memory for %zu faces", m->nfaces);
    for (f = 0; f < m->nfaces; f++) {
        const uint32_t *t = m->tri[f];
        gs_vec3 p[3];
        build_item *it = &bc.items[n];
        int k;
        if (t[0] >= m->nverts || t[1] >= m->nverts || t[2] >= m->nverts) {
            free(bc.items);
            return gs_err_set(err, GS_ERR_ARG, "BVH: face %zu has a vertex index out of range", f);
        }
        for (k = 0; k < 3; k++)
            p[k] = m->pos[t[k]];
        if (!(gs_v3_norm(gs_v3_cross(gs_v3_sub(p[1], p[0]), gs_v3_sub(p[2], p[0]))) > 0))
            continue; /* no area: no ray can hit it */
        it->lo[0] = dmin(p[0].x, dmin(p[1].x, p[2].x));
        it->lo[1] = dmin(p[0].y, dmin(p[1].y, p[2].y));
        it->lo[2] = dmin(p[0].z, dmin(p[1].z, p[2].z));
        it->hi[0] = dmax(p[0].x, dmax(p[1].x, p[2].x));
        it->hi[1] = dmax(p[0].y, dmax(p[1].y, p[2].y));
        it->hi[2] = dmax(p[0].z, dmax(p[1].z, p[2].z));
        it->c[0] = (p[0].x + p[1].x + p[2].x) / 3.0;
        it->c[1] = (p[0].y + p[1].y + p[2].y) / 3.0;
        it->c[2] = (p[0].z + p[1].z + p[2].z) / 3.0;
        it->face = (uint32_t)f;
        n++;
    }
    b->ntris = n;
    if (n == 0) {
        free(bc.items);
        return GS_OK;
    }
    bc.nodes = malloc((2 * n - 1) * sizeof *bc.nodes);
    b->tri = malloc(n * sizeof *b->tri);
    b->order = malloc(n * sizeof *b->order);
    if (!bc.nodes || !b->tri || !b->order) {
        free(bc.items);
        free(bc.nodes);
        gs_bvh_release(b);
        return gs_err_set(err, GS_ERR_NOMEM, "BVH: out of memory for %zu faces", n);
    }
    bc.nnodes = 1;
    build_node(&bc, 0, 0, n, 0);
    for (i = 0; i < n; i++) {
        const uint32_t *t = m->tri[bc.items[i].face];
        int k;
        for (k = 0; k < 3; k++) {
            gs_vec3 p = m->pos[t[k]];
            b->tri[i][3 * k] = p.x;
            b->tri[i][3 * k + 1] = p.y;
            b->tri[i][3 * k + 2] = p.z;
        }
        b->order[i] = bc.items[i].face;
    }
    free(bc.items);
    b->nodes = bc.nodes;
    b->nnodes = bc.nnodes;
    b->depth = bc.depth;
    return GS_OK;
}

/* ------------------------------------------------------------------ queries ---- */

/* The per-ray part of the watertight test: the axis permutation and the shear. */
typedef struct wt_ray {
    double o[3];
    int kx, ky, kz;
    double sx, sy, sz;
} wt_ray;

/* 0 for a direction of zero length (no triangle can be hit). */
static int wt_setup(wt_ray *r, gs_vec3 org, gs_vec3 dir)
{
    double d[3] = {dir.x, dir.y, dir.z};
    double ad[3] = {fabs(d[0]), fabs(d[1]), fabs(d[2])};
    int kz = ad[0] > ad[1] ? (ad[0] > ad[2] ? 0 : 2) : (ad[1] > ad[2] ? 1 : 2), kx, ky;
    kx = kz + 1 == 3 ? 0 : kz + 1;
    ky = kx + 1 == 3 ? 0 : kx + 1;
    if (d[kz] < 0) {
        int s = kx;
        kx = ky;
        ky = s;
    }
    if (d[kz] == 0)
        return 0;
    r->o[0] = org.x;
    r->o[1] = org.y;
    r->o[2] = org.z;
    r->kx = kx;
    r->ky = ky;
    r->kz = kz;
    r->sx = d[kx] / d[kz];
    r->sy = d[ky] / d[kz];
    r->sz = 1.0 / d[kz];
    return 1;
}

static inline int wt_hit(const wt_ray *r, const double v[9], double tmin, double tmax, double *t_out, double *b1_out,
                         double *b2_out)
{
    const int kx = r->kx, ky = r->ky, kz = r->kz;
    double A[3], B[3], C[3], ax, ay, bx, by, cx, cy, U, V, W, det, T, t;
    int k;
    for (k = 0; k < 3; k++) {
        A[k] = v[k] - r->o[k];
        B[k] = v[3 + k] - r->o[k];
        C[k] = v[6 + k] - r->o[k];
    }
    ax = A[kx] - r->sx * A[kz];
    ay = A[ky] - r->sy * A[kz];
    bx = B[kx] - r->sx * B[kz];
    by = B[ky] - r->sy * B[kz];
    cx = C[kx] - r->sx * C[kz];
    cy = C[ky] - r->sy * C[kz];
    U = cx * by - cy * bx;
    V = ax * cy - ay * cx;
    W = bx * ay - by * ax;
    if ((U < 0 || V < 0 || W < 0) && (U > 0 || V > 0 || W > 0))
        return 0;
    det = U + V + W;
    if (det == 0)
        return 0;
    T = U * (r->sz * A[kz]) + V * (r->sz * B[kz]) + W * (r->sz * C[kz]);
    t = T / det;
    if (!(t > tmin && t < tmax))
        return 0;
    *t_out = t;
    *b1_out = V / det;
    *b2_out = W / det;
    return 1;
}

int gs_ray_triangle(const double v[9], gs_vec3 org, gs_vec3 dir, double tmin, double tmax, double *t_out,
                    double *b1_out, double *b2_out)
{
    wt_ray r;
    if (!wt_setup(&r, org, dir))
        return 0;
    return wt_hit(&r, v, tmin, tmax, t_out, b1_out, b2_out);
}

/* Inverse direction for the slab test: a zero component becomes a huge one of its sign, so
 * 0 * inv is 0 (on the slab plane) and never NaN. */
static void inv_dir(gs_vec3 dir, double inv[3])
{
    double d[3] = {dir.x, dir.y, dir.z};
    int k;
    for (k = 0; k < 3; k++)
        inv[k] = d[k] != 0 ? 1.0 / d[k] : copysign(1e300, d[k]);
}

/* The slab test: 1 if the ray meets the box with tmin < t < tmax (conservatively). */
static int box_hit(const gs_bvh_node *nd, const double o[3], const double inv[3], double tmin, double tmax)
{
    double t0 = tmin, t1 = tmax;
    int k;
    for (k = 0; k < 3; k++) {
        double a = (nd->lo[k] - o[k]) * inv[k], b = (nd->hi[k] - o[k]) * inv[k];
        if (a > b) {
            double s = a;
            a = b;
            b = s;
        }
        b *= 1.0 + 4.0 * DBL_EPSILON;
        if (a > t0)
            t0 = a;
        if (b < t1)
            t1 = b;
    }
    return t0 <= t1;
}

/* Shared traversal: any = 1 stops at the first hit. */
static int traverse(const gs_bvh *b, gs_vec3 org, gs_vec3 dir, double tmin, double tmax, gs_ray_hit *hit, int any)
{
    uint32_t stack[2 * GS_BVH_MAX_DEPTH + 4];
    int sp = 0, found = 0;
    double o[3] = {org.x, org.y, org.z}, inv[3], dv[3] = {dir.x, dir.y, dir.z};
    double best = tmax;

    wt_ray wr;

    if (b->ntris == 0 || !wt_setup(&wr, org, dir))
        return 0;
    inv_dir(dir, inv);
    stack[sp++] = 0;
    while (sp > 0) {
        const gs_bvh_node *nd = &b->nodes[stack[--sp]];
        if (!box_hit(nd, o, inv, tmin, best))
            continue;
        if (nd->count) {
            uint32_t i;
            for (i = nd->first; i < nd->first + nd->count; i++) {
                double t, b1, b2;
                if (wt_hit(&wr, b->tri[i], tmin, best, &t, &b1, &b2)) {
                    found = 1;
                    if (any)
                        return 1;
                    best = t;
                    hit->t = t;
                    hit->b1 = b1;
                    hit->b2 = b2;
                    hit->face = b->order[i];
                }
            }
        } else if (dv[nd->axis] >= 0) {
            stack[sp++] = nd->first + 1; /* far */
            stack[sp++] = nd->first;     /* near, popped first */
        } else {
            stack[sp++] = nd->first;
            stack[sp++] = nd->first + 1;
        }
    }
    return found;
}

int gs_bvh_intersect(const gs_bvh *b, gs_vec3 org, gs_vec3 dir, double tmin, double tmax, gs_ray_hit *hit)
{
    return traverse(b, org, dir, tmin, tmax, hit, 0);
}

int gs_bvh_occluded(const gs_bvh *b, gs_vec3 org, gs_vec3 dir, double tmin, double tmax)
{
    gs_ray_hit h;
    return traverse(b, org, dir, tmin, tmax, &h, 1);
}

/* ------------------------------------------------------------------ tracer ---- */

struct gs_tracer {
    gs_tracer_kind kind;
    const gs_mesh *mesh;
    gs_bvh bvh;
    void *embree; /* bvh_embree.c's scene, GS_TRACER_EMBREE */
};

int gs_tracer_have_embree(void)
{
    return gs_embree_available();
}

const char *gs_tracer_kind_name(gs_tracer_kind kind)
{
    switch (kind) {
    case GS_TRACER_AUTO:
        return "auto";
    case GS_TRACER_BVH:
        return "bvh";
    case GS_TRACER_EMBREE:
        return "embree";
    }
    return "?";
}

gs_status gs_tracer_open(gs_tracer **out, const gs_mesh *m, gs_tracer_kind kind, gs_err *err)
{
    gs_tracer *tr;
    gs_status st;
    *out = NULL;
    if (kind == GS_TRACER_AUTO)
        kind = gs_embree_available() ? GS_TRACER_EMBREE : GS_TRACER_BVH;
    if (kind != GS_TRACER_BVH && kind != GS_TRACER_EMBREE)
        return gs_err_set(err, GS_ERR_ARG, "tracer: unknown kind %d", (int)kind);
    if (kind == GS_TRACER_EMBREE && !gs_embree_available())
        return gs_err_set(err, GS_ERR_ARG, "tracer: this build has no Embree (install libembree-dev and rebuild)");
    tr = calloc(1, sizeof *tr);
    if (!tr)
        return gs_err_set(err, GS_ERR_NOMEM, "tracer: out of memory");
    tr->kind = kind;
    tr->mesh = m;
    gs_bvh_init(&tr->bvh);
    if (kind == GS_TRACER_BVH)
        st = gs_bvh_build(&tr->bvh, m, err);
    else
        st = gs_embree_open(&tr->embree, m, err);
    if (st) {
        gs_tracer_close(tr);
        return st;
    }
    *out = tr;
    return GS_OK;
}

void gs_tracer_close(gs_tracer *tr)
{
    if (!tr)
        return;
    gs_bvh_release(&tr->bvh);
    if (tr->embree)
        gs_embree_close(tr->embree);
    free(tr);
}

gs_tracer_kind gs_tracer_kind_of(const gs_tracer *tr)
{
    return tr->kind;
}

int gs_tracer_intersect(const gs_tracer *tr, gs_vec3 org, gs_vec3 dir, double tmax, gs_ray_hit *hit)
{
    uint32_t face;
    double v[9], t, b1, b2;
    int k;
    if (tr->kind == GS_TRACER_BVH)
        return gs_bvh_intersect(&tr->bvh, org, dir, 0.0, tmax, hit);
    if (!gs_embree_intersect(tr->embree, org, dir, tmax, &face, &t, &b1, &b2))
        return 0;
    /* the same face in double precision; where Embree's float hit lies on an edge the double test
     * may just miss, and Embree's own distance and weights are kept */
    for (k = 0; k < 3; k++) {
        gs_vec3 p = tr->mesh->pos[tr->mesh->tri[face][k]];
        v[3 * k] = p.x;
        v[3 * k + 1] = p.y;
        v[3 * k + 2] = p.z;
    }
    {
        double td, b1d, b2d;
        if (gs_ray_triangle(v, org, dir, 0.0, INFINITY, &td, &b1d, &b2d)) {
            t = td;
            b1 = b1d;
            b2 = b2d;
        }
    }
    hit->t = t;
    hit->b1 = b1;
    hit->b2 = b2;
    hit->face = face;
    return 1;
}

int gs_tracer_occluded(const gs_tracer *tr, gs_vec3 org, gs_vec3 dir, double tmax)
{
    if (tr->kind == GS_TRACER_BVH)
        return gs_bvh_occluded(&tr->bvh, org, dir, 0.0, tmax);
    return gs_embree_occluded(tr->embree, org, dir, tmax);
}
