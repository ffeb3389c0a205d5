/*
 * Trimmed faces (see include/grecosim/nurbs_model.h): point-in-region classification against
 * the trimming loops, exact to the curves (not to a sampled polygon).  The loops' sampling to a
 * chordal tolerance and the triangulation of the trimmed region are in nurbs_tess.c, which uses
 * its own sampled polygons so that classification and triangulation agree.
 *
 * Method: even-odd rule over all loops with the ray from (u, v) towards +u.  Each curve is
 * handled by recursive subdivision (gs_nurbs_curve_split, The NURBS Book A5.1 knot insertion)
 * using the convex hull property of a NURBS curve with positive weights: a piece whose control
 * points' box misses the ray contributes no crossing; a piece whose box lies wholly on the ray's
 * side (u' > u) crosses the horizontal line v an odd number of times iff its end points lie on
 * opposite sides of it; a piece smaller than CONTAINS_FLAT of the domain is taken as its chord.
 * Sides use the half-open rule (a point is "above" when its v > v), so a ray through a curve's
 * end point, shared by two curves, counts once.
 */
#include "grecosim/nurbs_model.h"

#include "nurbs_cdt.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define CONTAINS_FLAT 1e-13 /* box size, relative to the domain, below which a piece is a chord */
#define CONTAINS_DEPTH 60   /* subdivision depth limit */

/* 1 if the segment a -> b crosses the ray from (u, v) towards +u (half-open in v). */
static int segment_crosses(double ax, double ay, double bx, double by, double u, double v)
{
    double x;
    if ((ay > v) == (by > v))
        return 0;
    x = ax + (v - ay) * (bx - ax) / (by - ay);
    return x > u;
}

/*
 * PURPOSE: parity of the crossings of the ray from (u, v) towards +u with curve c.
 * INPUT:   c (checked), (u, v), flat (absolute size below which a piece is its chord), depth.
 * OUTPUT:  0 or 1; -1 when memory ran out while splitting.
 */
static int curve_parity(const gs_nurbs_curve *c, double u, double v, double flat, int depth)
{
    double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL, t0, t1;
    gs_vec3 a, b;
    int k, pl, pr;
    for (k = 0; k < c->ncp; k++) {
        gs_vec3 p = gs_nurbs_curve_get_point(c, k, NULL);
        xmin = fmin(xmin, p.x);
        xmax = fmax(xmax, p.x);
        ymin = fmin(ymin, p.y);
        ymax = fmax(ymax, p.y);
    }
    gs_nurbs_curve_domain(c, &t0, &t1);
    if (ymax <= v || ymin > v || xmax <= u)
        return 0; /* wholly on one side of the line v, or wholly left of u: no crossing */
    a = gs_nurbs_curve_point(c, t0);
    b = gs_nurbs_curve_point(c, t1);
    if (xmin > u)
        return (a.y > v) != (b.y > v);
    if ((xmax - xmin < flat && ymax - ymin < flat) || depth >= CONTAINS_DEPTH)
        return segment_crosses(a.x, a.y, b.x, b.y, u, v);
    {
        gs_nurbs_curve left, right;
        int result;
        gs_nurbs_curve_init(&left);
        gs_nurbs_curve_init(&right);
        if (gs_nurbs_curve_split(&left, &right, c, 0.5 * (t0 + t1), NULL) != GS_OK) {
            gs_nurbs_curve_release(&left);
            gs_nurbs_curve_release(&right);
            return -1;
        }
        pl = curve_parity(&left, u, v, flat, depth + 1);
        pr = pl < 0 ? -1 : curve_parity(&right, u, v, flat, depth + 1);
        result = (pl < 0 || pr < 0) ? -1 : pl ^ pr;
        gs_nurbs_curve_release(&left);
        gs_nurbs_curve_release(&right);
        return result;
    }
}

int gs_nurbs_face_contains(const gs_nurbs_face *f, double u, double v)
{
    double u0, u1, v0, v1, flat;
    int li, ci, parity = 0, p;
    if (!f || !f->surf.knots_u || !f->surf.knots_v)
        return 0;
    gs_nurbs_surface_domain(&f->surf, &u0, &u1, &v0, &v1);
    if (!(u >= u0 && u <= u1 && v >= v0 && v <= v1))
        return 0;
    if (f->nloops <= 0)
        return 1;
    flat = CONTAINS_FLAT * fmax(u1 - u0, v1 - v0);
    for (li = 0; li < f->nloops; li++)
        for (ci = 0; ci < f->loops[li].ncurves; ci++) {
            p = curve_parity(&f->loops[li].curves[ci], u, v, flat, 0);
            if (p < 0)
                return 0;
            parity ^= p;
        }
    return parity;
}

/* ---- constrained Delaunay triangulation (nurbs_cdt.h) ---------------------------------- */

#define CDT_STEP_LIMIT 100000000L /* walks and flip loops: beyond this the input is broken */

double cdt_orient(const double *a, const double *b, const double *p)
{
    return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
}

/* > 0 when d is inside the circle through the counter-clockwise a, b, c (relative margin). */
static int in_circle(const double *a, const double *b, const double *c, const double *d)
{
    double adx = a[0] - d[0], ady = a[1] - d[1], bdx = b[0] - d[0], bdy = b[1] - d[1];
    double cdx = c[0] - d[0], cdy = c[1] - d[1];
    double al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
    double t1 = bdx * cdy - cdx * bdy, t2 = cdx * ady - adx * cdy, t3 = adx * bdy - bdx * ady;
    double det = al * t1 + bl * t2 + cl * t3;
    double mag = al * fabs(t1) + bl * fabs(t2) + cl * fabs(t3);
    return det > 1e-10 * mag;
}

static gs_status cdt_vertex(cdt *c, double x, double y, int *id)
{
    if (c->nv == c->capv) {
        int cap = c->capv ? 2 * c->capv : 256;
        double(*xy)[2] = realloc(c->xy, (size_t)cap * sizeof *xy);
        int *vt;
        if (!xy)
            return GS_ERR_NOMEM;
        c->xy = xy;
        vt = realloc(c->vt, (size_t)cap * sizeof *vt);
        if (!vt)
            return GS_ERR_NOMEM;
        c->vt = vt;
        c->capv = cap;
    }
    c->xy[c->nv][0] = x;
    c->xy[c->nv][1] = y;
    c->vt[c->nv] = -1;
    *id = c->nv++;
    return GS_OK;
}

static gs_status cdt_new_tri(cdt *c, int *t)
{
    if (c->nt == c->capt) {
        int cap = c->capt ? 2 * c->capt : 512;
        cdt_tri *tt;
        if (cap < c->capt || (size_t)cap > SIZE_MAX / sizeof *tt)
            return GS_ERR_NOMEM;
        tt = realloc(c->t, (size_t)cap * sizeof *tt);
        if (!tt)
            return GS_ERR_NOMEM;
        c->t = tt;
        c->capt = cap;
    }
    memset(&c->t[c->nt], 0, sizeof c->t[c->nt]);
    *t = c->nt++;
    return GS_OK;
}

static void set_tri(cdt *c, int t, int v0, int v1, int v2, int n0, int n1, int n2, int c0, int c1,
                    int c2, int inside)
{
    cdt_tri *T = &c->t[t];
    T->v[0] = v0, T->v[1] = v1, T->v[2] = v2;
    T->nb[0] = n0, T->nb[1] = n1, T->nb[2] = n2;
    T->con[0] = (unsigned char)c0, T->con[1] = (unsigned char)c1, T->con[2] = (unsigned char)c2;
    T->inside = (unsigned char)inside;
    T->dirty = 1;
    c->vt[v0] = c->vt[v1] = c->vt[v2] = t;
}

static void replace_nb(cdt *c, int t, int old, int now)
{
    int i;
    if (t < 0)
        return;
    for (i = 0; i < 3; i++)
        if (c->t[t].nb[i] == old)
            c->t[t].nb[i] = now;
}

gs_status cdt_init(cdt *c, double x0, double y0, double x1, double y1)
{
    double s = fmax(x1 - x0, y1 - y0), cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    int a, b, d, t;
    memset(c, 0, sizeof *c);
    if (!(s > 0) || !isfinite(s))
        s = 1.0;
    c->eps = 1e-12 * s;
    if (cdt_vertex(c, cx - 30 * s, cy - 20 * s, &a) || cdt_vertex(c, cx + 30 * s, cy - 20 * s, &b) ||
        cdt_vertex(c, cx, cy + 40 * s, &d) || cdt_new_tri(c, &t)) {
        cdt_free(c);
        return GS_ERR_NOMEM;
    }
    set_tri(c, t, a, b, d, -1, -1, -1, 0, 0, 0, 0);
    return GS_OK;
}

void cdt_free(cdt *c)
{
    free(c->xy);
    free(c->t);
    free(c->vt);
    memset(c, 0, sizeof *c);
}

/* Rotate triangle t's arrays so that index j becomes 0 (orientation kept). */
static void rotate_tri(cdt *c, int t, int j)
{
    cdt_tri *T = &c->t[t];
    int v[3], nb[3], k;
    unsigned char cn[3];
    for (k = 0; k < 3; k++) {
        v[k] = T->v[(j + k) % 3];
        nb[k] = T->nb[(j + k) % 3];
        cn[k] = T->con[(j + k) % 3];
    }
    for (k = 0; k < 3; k++) {
        T->v[k] = v[k];
        T->nb[k] = nb[k];
        T->con[k] = cn[k];
    }
}

/* Flip the edge opposite v[0] of t (t = (p, a, b), neighbour u = (q, b, a)) into p-q:
 * t becomes (p, a, q), u becomes (p, q, b). */
static void flip(cdt *c, int t)
{
    cdt_tri T = c->t[t];
    int u = T.nb[0], k;
    cdt_tri U = c->t[u];
    int p = T.v[0], a = T.v[1], b = T.v[2], q, nta = T.nb[1], ntb = T.nb[2], nub, nua;
    int cta = T.con[1], ctb = T.con[2], cub, cua;
    for (k = 0; k < 3; k++)
        if (U.nb[k] == t)
            break;
    q = U.v[k];
    nub = U.nb[(k + 1) % 3];
    cub = U.con[(k + 1) % 3];
    nua = U.nb[(k + 2) % 3];
    cua = U.con[(k + 2) % 3];
    set_tri(c, t, p, a, q, nub, u, ntb, cub, 0, ctb, T.inside);
    set_tri(c, u, p, q, b, nua, nta, t, cua, cta, 0, T.inside);
    replace_nb(c, nub, u, t);
    replace_nb(c, nta, t, u);
}

/* The vertex of u opposite its edge shared with t. */
static int opposite_vertex(const cdt *c, int t, int u)
{
    int k;
    for (k = 0; k < 3; k++)
        if (c->t[u].nb[k] == t)
            return c->t[u].v[k];
    return -1;
}

/* Lawson: restore the Delaunay property around the new point v[0] of the stacked triangles. */
static gs_status legalize(cdt *c, int *stack, int n, int cap)
{
    long steps = 0;
    while (n > 0) {
        int t = stack[--n], u = c->t[t].nb[0], q;
        if (++steps > CDT_STEP_LIMIT)
            return GS_ERR_INTERNAL;
        if (++c->work > c->work_max && c->work_max)
            return GS_ERR_RANGE;
        if (u < 0 || c->t[t].con[0])
            continue;
        q = opposite_vertex(c, t, u);
        if (q < 0 || !in_circle(c->xy[c->t[t].v[0]], c->xy[c->t[t].v[1]], c->xy[c->t[t].v[2]],
                                c->xy[q]))
            continue;
        flip(c, t);
        if (n + 2 > cap)
            return GS_ERR_INTERNAL;
        stack[n++] = t;
        stack[n++] = u;
    }
    return GS_OK;
}

/* Distance-scaled orientation: signed distance of p from the line a-b (0 for a degenerate
 * edge). */
static double side_dist(const double *a, const double *b, const double *p)
{
    double l = hypot(b[0] - a[0], b[1] - a[1]);
    return l > 0 ? cdt_orient(a, b, p) / l : 0.0;
}

/*
 * Locate p: *t its triangle; returns 0 inside, 1 on the edge *e of *t, 2 at the vertex *e.
 * Visibility walk from c->last; a full scan if the walk runs too long.
 */
static int locate(cdt *c, const double *p, int *t, int *e)
{
    int cur = c->last >= 0 && c->last < c->nt ? c->last : 0, k, i;
    long steps = 0, limit = 4L * c->nt + 64;
    for (;;) {
        const cdt_tri *T = &c->t[cur];
        int moved = 0;
        for (k = 0; k < 3; k++) {
            i = (k + (int)(steps % 3)) % 3;
            if (T->nb[i] >= 0 &&
                side_dist(c->xy[T->v[(i + 1) % 3]], c->xy[T->v[(i + 2) % 3]], p) < -c->eps) {
                cur = T->nb[i];
                moved = 1;
                break;
            }
        }
        if (!moved)
            break;
        c->work++;
        if (++steps > limit) {
            c->work += c->nt; /* fall back to a scan */
            for (cur = 0; cur < c->nt; cur++) {
                const cdt_tri *S = &c->t[cur];
                for (k = 0; k < 3; k++)
                    if (side_dist(c->xy[S->v[(k + 1) % 3]], c->xy[S->v[(k + 2) % 3]], p) < -c->eps)
                        break;
                if (k == 3)
                    break;
            }
            if (cur == c->nt)
                cur = 0;
            break;
        }
    }
    *t = cur;
    c->last = cur;
    for (k = 0; k < 3; k++) {
        const double *q = c->xy[c->t[cur].v[k]];
        if (hypot(q[0] - p[0], q[1] - p[1]) <= c->eps) {
            *e = c->t[cur].v[k];
            return 2;
        }
    }
    for (k = 0; k < 3; k++)
        if (fabs(side_dist(c->xy[c->t[cur].v[(k + 1) % 3]], c->xy[c->t[cur].v[(k + 2) % 3]], p)) <=
            c->eps) {
            *e = k;
            return 1;
        }
    return 0;
}

gs_status cdt_insert(cdt *c, double x, double y, int *id)
{
    double p[2] = {x, y};
    int t, e, where, pid, stack_cap = 0, *stack = NULL, n = 0;
    gs_status st;
    if (c->work_max && c->work > c->work_max)
        return GS_ERR_RANGE;
    where = locate(c, p, &t, &e);
    if (where == 2) {
        *id = e;
        return GS_OK;
    }
    if ((st = cdt_vertex(c, x, y, &pid)) != GS_OK)
        return st;
    stack_cap = 4 * c->nt + 64;
    if (where == 0) {
        cdt_tri T = c->t[t];
        int t1, t2;
        if ((st = cdt_new_tri(c, &t1)) || (st = cdt_new_tri(c, &t2)))
            return st;
        set_tri(c, t, pid, T.v[1], T.v[2], T.nb[0], t1, t2, T.con[0], 0, 0, T.inside);
        set_tri(c, t1, pid, T.v[2], T.v[0], T.nb[1], t2, t, T.con[1], 0, 0, T.inside);
        set_tri(c, t2, pid, T.v[0], T.v[1], T.nb[2], t, t1, T.con[2], 0, 0, T.inside);
        replace_nb(c, T.nb[1], t, t1);
        replace_nb(c, T.nb[2], t, t2);
        stack = malloc((size_t)stack_cap * sizeof *stack);
        if (!stack)
            return GS_ERR_NOMEM;
        stack[n++] = t;
        stack[n++] = t1;
        stack[n++] = t2;
    } else {
        cdt_tri T, U;
        int u, k, p0, a, b, q, na, nbb, ua, ub, ca, cb, cua, cub, ce, t1, u1;
        rotate_tri(c, t, e);
        T = c->t[t];
        u = T.nb[0];
        p0 = T.v[0], a = T.v[1], b = T.v[2];
        na = T.nb[1], ca = T.con[1];
        nbb = T.nb[2], cb = T.con[2];
        ce = T.con[0];
        if ((st = cdt_new_tri(c, &t1)) != GS_OK)
            return st;
        if (u < 0) {
            set_tri(c, t, pid, b, p0, na, t1, -1, ca, 0, ce, T.inside);
            set_tri(c, t1, pid, p0, a, nbb, -1, t, cb, ce, 0, T.inside);
            replace_nb(c, nbb, t, t1);
            stack = malloc((size_t)stack_cap * sizeof *stack);
            if (!stack)
                return GS_ERR_NOMEM;
            stack[n++] = t;
            stack[n++] = t1;
        } else {
            U = c->t[u];
            for (k = 0; k < 3; k++)
                if (U.nb[k] == t)
                    break;
            q = U.v[k];
            ub = U.nb[(k + 1) % 3], cub = U.con[(k + 1) % 3];
            ua = U.nb[(k + 2) % 3], cua = U.con[(k + 2) % 3];
            if ((st = cdt_new_tri(c, &u1)) != GS_OK)
                return st;
            set_tri(c, t, pid, b, p0, na, t1, u, ca, 0, ce, T.inside);
            set_tri(c, t1, pid, p0, a, nbb, u1, t, cb, ce, 0, T.inside);
            set_tri(c, u, pid, q, b, ua, t, u1, cua, ce, 0, U.inside);
            set_tri(c, u1, pid, a, q, ub, u, t1, cub, 0, ce, U.inside);
            replace_nb(c, nbb, t, t1);
            replace_nb(c, ub, u, u1);
            stack = malloc((size_t)stack_cap * sizeof *stack);
            if (!stack)
                return GS_ERR_NOMEM;
            stack[n++] = t;
            stack[n++] = t1;
            stack[n++] = u;
            stack[n++] = u1;
        }
    }
    st = legalize(c, stack, n, stack_cap);
    free(stack);
    *id = pid;
    return st;
}

/* Find the triangle *t holding the edge x-y, and the index *j of the edge (opposite v[j]).
 * Returns 1 if found. */
static int find_edge(const cdt *c, int x, int y, int *t, int *j)
{
    int start = c->vt[x], cur = start, i, steps = 0;
    if (start < 0)
        return 0;
    do {
        const cdt_tri *T = &c->t[cur];
        for (i = 0; i < 3; i++)
            if (T->v[i] == x)
                break;
        if (i == 3)
            return 0; /* stale: cannot happen */
        if (T->v[(i + 1) % 3] == y) {
            *t = cur;
            *j = (i + 2) % 3;
            return 1;
        }
        if (T->v[(i + 2) % 3] == y) {
            *t = cur;
            *j = (i + 1) % 3;
            return 1;
        }
        cur = T->nb[(i + 1) % 3]; /* across the edge (v[i+2], x): the next triangle around x */
        if (++steps > c->nt + 8)
            return 0;
    } while (cur >= 0 && cur != start);
    if (cur < 0) { /* hull vertex: walk the other way */
        cur = start;
        for (steps = 0; cur >= 0 && steps <= c->nt + 8; steps++) {
            const cdt_tri *T = &c->t[cur];
            for (i = 0; i < 3; i++)
                if (T->v[i] == x)
                    break;
            if (i == 3)
                return 0;
            if (T->v[(i + 1) % 3] == y) {
                *t = cur;
                *j = (i + 2) % 3;
                return 1;
            }
            if (T->v[(i + 2) % 3] == y) {
                *t = cur;
                *j = (i + 1) % 3;
                return 1;
            }
            cur = T->nb[(i + 2) % 3];
        }
    }
    return 0;
}

static void mark_constraint(cdt *c, int t, int j)
{
    int u = c->t[t].nb[j], k;
    c->t[t].con[j] = 1;
    if (u >= 0)
        for (k = 0; k < 3; k++)
            if (c->t[u].nb[k] == t)
                c->t[u].con[k] = 1;
}

typedef struct edge_list {
    int (*e)[2];
    size_t n, cap;
} edge_list;

static gs_status edge_push(edge_list *l, int x, int y)
{
    if (l->n == l->cap) {
        size_t cap = l->cap ? 2 * l->cap : 64;
        int(*e)[2] = realloc(l->e, cap * sizeof *e);
        if (!e)
            return GS_ERR_NOMEM;
        l->e = e;
        l->cap = cap;
    }
    l->e[l->n][0] = x;
    l->e[l->n][1] = y;
    l->n++;
    return GS_OK;
}

/* 1 if segments p-q and a-b cross at a point interior to both. */
static int segments_cross(const double *p, const double *q, const double *a, const double *b)
{
    double o1 = cdt_orient(a, b, p), o2 = cdt_orient(a, b, q), o3 = cdt_orient(p, q, a),
           o4 = cdt_orient(p, q, b);
    return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

gs_status cdt_constrain(cdt *c, int a, int b)
{
    edge_list cross = {NULL, 0, 0}, made = {NULL, 0, 0};
    const double *pa, *pb;
    int t, j, i, x, y, cur, split = -1, pass;
    long steps = 0;
    size_t head;
    gs_status st = GS_OK;
    if (a == b)
        return GS_OK;
    if (c->work_max && c->work > c->work_max)
        return GS_ERR_RANGE;
    if (find_edge(c, a, b, &t, &j)) {
        mark_constraint(c, t, j);
        return GS_OK;
    }
    pa = c->xy[a];
    pb = c->xy[b];
    /* the triangle of a's fan that the segment leaves a through */
    cur = c->vt[a];
    for (steps = 0;; steps++) {
        const cdt_tri *T = &c->t[cur];
        double dx, dy, ox, oy;
        if (steps > c->nt + 8)
            return GS_ERR_INTERNAL;
        for (i = 0; i < 3; i++)
            if (T->v[i] == a)
                break;
        x = T->v[(i + 1) % 3];
        y = T->v[(i + 2) % 3];
        ox = side_dist(pa, pb, c->xy[x]);
        oy = side_dist(pa, pb, c->xy[y]);
        dx = (c->xy[x][0] - pa[0]) * (pb[0] - pa[0]) + (c->xy[x][1] - pa[1]) * (pb[1] - pa[1]);
        dy = (c->xy[y][0] - pa[0]) * (pb[0] - pa[0]) + (c->xy[y][1] - pa[1]) * (pb[1] - pa[1]);
        if (fabs(ox) <= c->eps && dx > 0) {
            split = x;
            break;
        }
        if (fabs(oy) <= c->eps && dy > 0) {
            split = y;
            break;
        }
        if (ox < 0 && oy > 0)
            break;
        cur = T->nb[(i + 1) % 3];
        if (cur < 0)
            return GS_ERR_INTERNAL;
    }
    if (split < 0) {
        /* walk the crossed edges x (right) - y (left) to b */
        for (steps = 0;; steps++) {
            const cdt_tri *T = &c->t[cur];
            int u, z;
            double oz;
            if (steps > c->nt + 8) {
                st = GS_ERR_INTERNAL;
                goto done;
            }
            c->work++;
            for (i = 0; i < 3; i++)
                if (T->v[i] != x && T->v[i] != y)
                    break;
            if (T->con[i]) {
                st = GS_ERR_ARG; /* crosses another constraint */
                goto done;
            }
            if ((st = edge_push(&cross, x, y)) != GS_OK)
                goto done;
            u = T->nb[i];
            if (u < 0) {
                st = GS_ERR_INTERNAL;
                goto done;
            }
            z = opposite_vertex(c, cur, u);
            cur = u;
            if (z == b)
                break;
            oz = side_dist(pa, pb, c->xy[z]);
            if (fabs(oz) <= c->eps) {
                split = z;
                break;
            }
            if (oz < 0)
                x = z;
            else
                y = z;
        }
    }
    if (split >= 0) {
        free(cross.e);
        if ((st = cdt_constrain(c, a, split)) != GS_OK)
            return st;
        return cdt_constrain(c, split, b);
    }
    /* Sloan: flip crossing edges until none is left */
    head = 0;
    steps = 0;
    while (head < cross.n) {
        int ex = cross.e[head][0], ey = cross.e[head][1], p, q;
        head++;
        if (++steps > CDT_STEP_LIMIT) {
            st = GS_ERR_INTERNAL;
            goto done;
        }
        if (++c->work > c->work_max && c->work_max) {
            st = GS_ERR_RANGE;
            goto done;
        }
        if (!find_edge(c, ex, ey, &t, &j)) {
            st = GS_ERR_INTERNAL;
            goto done;
        }
        rotate_tri(c, t, j);
        p = c->t[t].v[0];
        q = opposite_vertex(c, t, c->t[t].nb[0]);
        if (!(cdt_orient(c->xy[p], c->xy[c->t[t].v[1]], c->xy[q]) > 0 &&
              cdt_orient(c->xy[p], c->xy[q], c->xy[c->t[t].v[2]]) > 0)) {
            if ((st = edge_push(&cross, ex, ey)) != GS_OK) /* not convex yet: later */
                goto done;
            continue;
        }
        flip(c, t);
        if (p != a && p != b && q != a && q != b && segments_cross(c->xy[p], c->xy[q], pa, pb))
            st = edge_push(&cross, p, q);
        else
            st = edge_push(&made, p, q);
        if (st != GS_OK)
            goto done;
        if (cross.n - head > 0 && head > 4096 && head * 2 > cross.n) { /* compact the queue */
            memmove(cross.e, cross.e + head, (cross.n - head) * sizeof *cross.e);
            cross.n -= head;
            head = 0;
        }
    }
    if (!find_edge(c, a, b, &t, &j)) {
        st = GS_ERR_INTERNAL;
        goto done;
    }
    mark_constraint(c, t, j);
    /* restore the Delaunay property on the new edges (not the constraint) */
    for (pass = 0; pass < 64; pass++) {
        int flipped = 0;
        size_t k;
        for (k = 0; k < made.n; k++) {
            int ex = made.e[k][0], ey = made.e[k][1], q;
            if (!find_edge(c, ex, ey, &t, &j) || c->t[t].con[j] || c->t[t].nb[j] < 0)
                continue;
            rotate_tri(c, t, j);
            q = opposite_vertex(c, t, c->t[t].nb[0]);
            if (!in_circle(c->xy[c->t[t].v[0]], c->xy[c->t[t].v[1]], c->xy[c->t[t].v[2]],
                           c->xy[q]))
                continue;
            if (!(cdt_orient(c->xy[c->t[t].v[0]], c->xy[c->t[t].v[1]], c->xy[q]) > 0 &&
                  cdt_orient(c->xy[c->t[t].v[0]], c->xy[q], c->xy[c->t[t].v[2]]) > 0))
                continue;
            made.e[k][0] = c->t[t].v[0];
            made.e[k][1] = q;
            flip(c, t);
            flipped = 1;
        }
        if (!flipped)
            break;
    }
done:
    free(cross.e);
    free(made.e);
    return st;
}

gs_status cdt_classify(cdt *c)
{
    int *queue = malloc((size_t)(c->nt + 1) * sizeof *queue), head = 0, tail = 0, t, k;
    unsigned char *seen = calloc((size_t)c->nt + 1, 1);
    if (!queue || !seen) {
        free(queue);
        free(seen);
        return GS_ERR_NOMEM;
    }
    for (t = 0; t < c->nt; t++)
        if (c->t[t].v[0] < 3 || c->t[t].v[1] < 3 || c->t[t].v[2] < 3)
            break;
    if (t < c->nt) {
        seen[t] = 1;
        c->t[t].inside = 0;
        queue[tail++] = t;
    }
    while (head < tail) {
        int cur = queue[head++];
        for (k = 0; k < 3; k++) {
            int u = c->t[cur].nb[k];
            if (u < 0 || seen[u])
                continue;
            seen[u] = 1;
            c->t[u].inside = (unsigned char)(c->t[cur].inside ^ c->t[cur].con[k]);
            queue[tail++] = u;
        }
    }
    for (t = 0; t < c->nt; t++)
        if (c->t[t].v[0] < 3 || c->t[t].v[1] < 3 || c->t[t].v[2] < 3)
            c->t[t].inside = 0;
    free(queue);
    free(seen);
    return GS_OK;
}

int cdt_flip(cdt *c, int t, int j)
{
    int u = c->t[t].nb[j], q;
    if (u < 0 || c->t[t].con[j])
        return 0;
    rotate_tri(c, t, j);
    q = opposite_vertex(c, t, u);
    if (q < 0 || !(cdt_orient(c->xy[c->t[t].v[0]], c->xy[c->t[t].v[1]], c->xy[q]) > 0 &&
                   cdt_orient(c->xy[c->t[t].v[0]], c->xy[q], c->xy[c->t[t].v[2]]) > 0))
        return 0;
    flip(c, t);
    return 1;
}

