/* The own BVH and its ray/triangle test (include/grecosim/bvh.h):
 * - gs_ray_triangle against an independent Moller-Trumbore test written here, on random rays and
 *   triangles (hit/miss agree wherever the hit is not within 1e-9 of an edge; t within 1e-9);
 * - BVH nearest hits against brute force over every triangle (the same face and t), on a random
 *   triangle soup and a tessellated sphere, random rays, a fixed seed; any-hit agrees;
 * - watertightness: rays aimed at the shared edges and vertices of a triangulated grid never
 *   fall through;
 * - the tracer front end (own BVH) gives the BVH's hits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "grecosim/bvh.h"
#include "grecosim/targets.h"
#include "testutil.h"

/* Moller and Trumbore (1997), double precision: 1 and t, u, v for a hit with t > tmin. */
static int mt_hit(const double v[9], gs_vec3 o, gs_vec3 d, double *t, double *u, double *w)
{
    double e1[3] = {v[3] - v[0], v[4] - v[1], v[5] - v[2]}, e2[3] = {v[6] - v[0], v[7] - v[1], v[8] - v[2]};
    double dv[3] = {d.x, d.y, d.z}, p[3], q[3], s[3] = {o.x - v[0], o.y - v[1], o.z - v[2]}, det, inv;
    *t = *u = *w = -1; /* parallel: a miss, far from any edge */
    p[0] = dv[1] * e2[2] - dv[2] * e2[1];
    p[1] = dv[2] * e2[0] - dv[0] * e2[2];
    p[2] = dv[0] * e2[1] - dv[1] * e2[0];
    det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2];
    if (fabs(det) < 1e-300)
        return 0;
    inv = 1.0 / det;
    *u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv;
    q[0] = s[1] * e1[2] - s[2] * e1[1];
    q[1] = s[2] * e1[0] - s[0] * e1[2];
    q[2] = s[0] * e1[1] - s[1] * e1[0];
    *w = (dv[0] * q[0] + dv[1] * q[1] + dv[2] * q[2]) * inv;
    *t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) * inv;
    return *u >= 0 && *w >= 0 && *u + *w <= 1 && *t > 0;
}

static gs_vec3 rand_unit(uint64_t *st)
{
    for (;;) {
        gs_vec3 v = gs_v3(gt_urange(st, -1, 1), gt_urange(st, -1, 1), gt_urange(st, -1, 1));
        double n = gs_v3_norm(v);
        if (n > 0.1 && n <= 1)
            return gs_v3_scale(v, 1.0 / n);
    }
}

static void check_triangle_test(void)
{
    uint64_t st = 0x5eed1234ULL;
    int i, n = 200000, agree = 0, compared = 0, hits = 0;
    double worst_t = 0;
    for (i = 0; i < n; i++) {
        double v[9], t1, b1, b2, t2, u, w;
        gs_vec3 o = gs_v3(gt_urange(&st, -2, 2), gt_urange(&st, -2, 2), gt_urange(&st, -2, 2)), d;
        int k, h1, h2;
        for (k = 0; k < 9; k++)
            v[k] = gt_urange(&st, -1, 1);
        /* half of the rays aimed at a point of the triangle's plane near it (barycentric weights
         * in -0.2..1.2), the others anywhere */
        if (i & 1) {
            double a = gt_urange(&st, -0.2, 1.2), bw = gt_urange(&st, -0.2, 1.2), c0 = 1 - a - bw;
            gs_vec3 c = gs_v3(c0 * v[0] + a * v[3] + bw * v[6], c0 * v[1] + a * v[4] + bw * v[7],
                              c0 * v[2] + a * v[5] + bw * v[8]);
            d = gs_v3_unit(gs_v3_sub(c, o));
        } else {
            d = rand_unit(&st);
        }
        h1 = gs_ray_triangle(v, o, d, 0, INFINITY, &t1, &b1, &b2);
        h2 = mt_hit(v, o, d, &t2, &u, &w);
        /* skip the rays within 1e-9 of an edge or the origin plane, where either may decide */
        if (fabs(u) < 1e-9 || fabs(w) < 1e-9 || fabs(1 - u - w) < 1e-9 || fabs(t2) < 1e-9)
            continue;
        compared++;
        if (h1 == h2 && (!h1 || (fabs(t1 - t2) < 1e-9 && fabs(b1 - u) < 1e-9 && fabs(b2 - w) < 1e-9)))
            agree++;
        if (h1 && h2 && fabs(t1 - t2) > worst_t)
            worst_t = fabs(t1 - t2);
        hits += h2;
    }
    gt_check(compared > n * 0.99 && agree == compared,
             "watertight test vs Moller-Trumbore: %d of %d random rays agree (%d hits), worst |dt| %.2e (< 1e-9)", agree,
             compared, hits, worst_t);
}

/* n random triangles of size up to sz in the unit cube. */
static int soup(gs_mesh *m, size_t n, double sz, uint64_t *st)
{
    size_t i;
    gs_mesh_init(m);
    for (i = 0; i < n; i++) {
        gs_vec3 c = gs_v3(gt_urand(st), gt_urand(st), gt_urand(st));
        uint32_t a, b, cc;
        if (gs_mesh_add_vertex(m, c, gs_v3(0, 0, 1), &a) ||
            gs_mesh_add_vertex(m, gs_v3_add(c, gs_v3_scale(rand_unit(st), sz * gt_urand(st))), gs_v3(0, 0, 1), &b) ||
            gs_mesh_add_vertex(m, gs_v3_add(c, gs_v3_scale(rand_unit(st), sz * gt_urand(st))), gs_v3(0, 0, 1), &cc) ||
            gs_mesh_add_face(m, a, b, cc, 0))
            return -1;
    }
    return 0;
}

static int brute(const gs_mesh *m, gs_vec3 o, gs_vec3 d, gs_ray_hit *h)
{
    size_t f;
    int found = 0;
    double best = INFINITY;
    for (f = 0; f < m->nfaces; f++) {
        double v[9], t, b1, b2;
        int k;
        for (k = 0; k < 3; k++) {
            gs_vec3 p = m->pos[m->tri[f][k]];
            v[3 * k] = p.x, v[3 * k + 1] = p.y, v[3 * k + 2] = p.z;
        }
        if (gs_ray_triangle(v, o, d, 0, best, &t, &b1, &b2)) {
            best = t;
            h->t = t, h->b1 = b1, h->b2 = b2, h->face = (uint32_t)f;
            found = 1;
        }
    }
    return found;
}

static void check_bvh(const char *name, const gs_mesh *m, int nrays, gs_vec3 lo, gs_vec3 hi, uint64_t seed)
{
    gs_bvh b;
    gs_err err = {{0}};
    gs_tracer *tr = NULL;
    uint64_t st = seed;
    int i, same = 0, hits = 0, any_ok = 0, tr_ok = 0;
    gs_bvh_init(&b);
    if (!gt_check(gs_bvh_build(&b, m, &err) == GS_OK, "%s: BVH built%s%s", name, err.msg[0] ? ": " : "", err.msg))
        return;
    gt_check(b.ntris == m->nfaces && b.nnodes <= 2 * b.ntris - 1 && b.depth <= GS_BVH_MAX_DEPTH,
             "%s: %zu triangles, %zu nodes (<= %zu), depth %d", name, b.ntris, b.nnodes, 2 * b.ntris - 1, b.depth);
    if (gs_tracer_open(&tr, m, GS_TRACER_BVH, &err))
        gt_check(0, "%s: tracer open: %s", name, err.msg);
    for (i = 0; i < nrays; i++) {
        gs_vec3 o = gs_v3(gt_urange(&st, lo.x, hi.x), gt_urange(&st, lo.y, hi.y), gt_urange(&st, lo.z, hi.z));
        /* every other ray aimed at a random point of the bounds' inner half */
        gs_vec3 aim = gs_v3(0.5 * (lo.x + hi.x) + 0.25 * (hi.x - lo.x) * gt_urange(&st, -1, 1),
                            0.5 * (lo.y + hi.y) + 0.25 * (hi.y - lo.y) * gt_urange(&st, -1, 1),
                            0.5 * (lo.z + hi.z) + 0.25 * (hi.z - lo.z) * gt_urange(&st, -1, 1));
        gs_vec3 d = (i & 1) ? gs_v3_unit(gs_v3_sub(aim, o)) : rand_unit(&st);
        gs_ray_hit h1 = {0}, h2 = {0}, h3 = {0};
        int a = gs_bvh_intersect(&b, o, d, 0, INFINITY, &h1), c = brute(m, o, d, &h2);
        int occ = gs_bvh_occluded(&b, o, d, 0, INFINITY);
        int t3 = tr ? gs_tracer_intersect(tr, o, d, INFINITY, &h3) : 0;
        if (a == c && (!a || (h1.face == h2.face && h1.t == h2.t)))
            same++;
        if (occ == c)
            any_ok++;
        if (t3 == a && (!a || (h3.face == h1.face && h3.t == h1.t)))
            tr_ok++;
        hits += c;
    }
    gt_check(same == nrays, "%s: BVH nearest hit = brute force on %d of %d random rays (%d hit)", name, same, nrays, hits);
    gt_check(any_ok == nrays, "%s: BVH any-hit = brute force on %d of %d rays", name, any_ok, nrays);
    gt_check(tr_ok == nrays, "%s: tracer (own BVH) = BVH on %d of %d rays", name, tr_ok, nrays);
    gs_tracer_close(tr);
    gs_bvh_release(&b);
}

/* A 16 x 16 grid of unit squares in the plane z = 0.25, each split in two; rays from above aimed
 * at the vertices and edge midpoints must all hit. */
static void check_watertight(void)
{
    gs_mesh m;
    gs_bvh b;
    gs_err err;
    uint64_t st = 0xabcdef01ULL;
    int i, j, n = 16, rays = 0, miss = 0;
    uint32_t id;
    gs_mesh_init(&m);
    for (j = 0; j <= n; j++)
        for (i = 0; i <= n; i++)
            gs_mesh_add_vertex(&m, gs_v3(i, j, 0.25), gs_v3(0, 0, 1), &id);
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++) {
            uint32_t a = (uint32_t)(j * (n + 1) + i), bb = a + 1, c = a + (uint32_t)(n + 1), d = c + 1;
            gs_mesh_add_face(&m, a, bb, d, 0);
            gs_mesh_add_face(&m, a, d, c, 0);
        }
    gs_bvh_init(&b);
    if (!gt_check(gs_bvh_build(&b, &m, &err) == GS_OK, "grid: BVH built"))
        return;
    for (j = 1; j < 2 * n; j++)
        for (i = 1; i < 2 * n; i++) {
            int k;
            for (k = 0; k < 8; k++) {
                gs_vec3 target = gs_v3(0.5 * i, 0.5 * j, 0.25);
                gs_vec3 o = gs_v3(gt_urange(&st, -3, 19), gt_urange(&st, -3, 19), gt_urange(&st, 1, 6));
                gs_ray_hit h;
                rays++;
                if (!gs_bvh_intersect(&b, o, gs_v3_unit(gs_v3_sub(target, o)), 0, INFINITY, &h))
                    miss++;
            }
        }
    gt_check(miss == 0, "watertight: %d rays aimed at shared vertices, edges and diagonals of a grid, %d fell through (0)",
             rays, miss);
    gs_bvh_release(&b);
    gs_mesh_release(&m);
}

int main(void)
{
    gs_mesh m;
    gs_err err = {{0}};
    uint64_t st = 0x1234567ULL;
    check_triangle_test();
    if (soup(&m, 3000, 0.08, &st) == 0)
        check_bvh("soup of 3000", &m, 4000, gs_v3(-0.5, -0.5, -0.5), gs_v3(1.5, 1.5, 1.5), 42);
    gs_mesh_release(&m);
    gs_mesh_init(&m);
    if (gt_check(gs_target_build("sphere:r=1", 0.002, &m, &err) == GS_OK, "sphere r=1 built at chord 2 mm"))
        check_bvh("sphere", &m, 1500, gs_v3(-2, -2, -2), gs_v3(2, 2, 2), 7);
    gs_mesh_release(&m);
    check_watertight();
    {
        gs_mesh e;
        gs_bvh b;
        gs_mesh_init(&e);
        gs_bvh_init(&b);
        gt_check(gs_bvh_build(&b, &e, &err) == GS_OK && b.ntris == 0 &&
                     !gs_bvh_intersect(&b, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 0, INFINITY, NULL),
                 "empty mesh: empty BVH, no hits");
        gs_bvh_release(&b);
    }
    return gt_finish("test_bvh");
}
