/*
 * Sweeps and parameter objects as NURBS: extrusion, compatible curves, ruled surfaces, skinning,
 * rotation-minimising frames and the general sweep, planar caps, the box, rigid transforms
 * (include/grecosim/nurbs_sweep.h, docs/modelling.md).
 */
#include "grecosim/nurbs_sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SKIN_MAX_SECTIONS 4096     /* bounds the dense interpolation system */
#define SWEEP_MAX_STEPS 1000000    /* stations x sub-steps of a frame computation */
#define CAP_PLANAR_TOL 1e-9        /* relative to the loop's size */
#define CAP_CLOSE_TOL 1e-7         /* loop closure, relative to the loop's size */

/* ------------------------------------------------------------------ helpers ---- */

static gs_vec3 hom_point(const double *h) { return gs_v3(h[0] / h[3], h[1] / h[3], h[2] / h[3]); }

gs_status gs_nurbs_surface_extrude(gs_nurbs_surface *s, const gs_nurbs_curve *profile, gs_vec3 dir,
                                   gs_err *err)
{
    gs_nurbs_surface out;
    gs_status st;
    int i;
    if ((st = gs_nurbs_curve_check(profile, err)))
        return st;
    gs_nurbs_surface_init(&out);
    if ((st = gs_nurbs_surface_alloc(&out, profile->degree, 1, profile->ncp, 2, err)))
        return st;
    memcpy(out.knots_u, profile->knots, (size_t)profile->nknots * sizeof(double));
    for (i = 0; i < profile->ncp; i++) {
        const double *h = &profile->cpw[4 * i];
        double *a = &out.cpw[4 * i], *b = &out.cpw[4 * (i + profile->ncp)];
        memcpy(a, h, 4 * sizeof(double));
        b[0] = h[0] + h[3] * dir.x;
        b[1] = h[1] + h[3] * dir.y;
        b[2] = h[2] + h[3] * dir.z;
        b[3] = h[3];
    }
    gs_nurbs_surface_release(s);
    *s = out;
    return GS_OK;
}

/*
 * PURPOSE: Clamp a curve's knot vector at both ends of its domain, the curve unchanged.
 * INPUT:   c (checked).
 * OUTPUT:  c replaced by the clamped form.
 * METHOD:  insert the domain's end knot a up to multiplicity p (A5.1); then the basis function
 *          starting at the knot before a's first copy is the only one of those left of a that is
 *          not zero on the domain, and on u >= a it depends only on the knots from a on: the
 *          knots before it and the control points they carry are dropped and a takes its place
 *          (p + 1 copies).  Likewise at the end.
 */
static gs_status clamp_curve(gs_nurbs_curve *c, gs_err *err)
{
    gs_status st;
    int p = c->degree, end;
    for (end = 0; end < 2; end++) {
        double a = end ? c->knots[c->ncp] : c->knots[p];
        int m = 0, k, first = -1, last = -1, drop;
        for (k = 0; k < c->nknots; k++)
            if (c->knots[k] == a) {
                m++;
                if (first < 0)
                    first = k;
                last = k;
            }
        if ((end == 0 && first == 0) || (end == 1 && last == c->nknots - 1))
            continue; /* already clamped */
        if (m < p && (st = gs_nurbs_curve_insert_knot(c, c, a, p - m, err)))
            return st;
        first = last = -1;
        for (k = 0; k < c->nknots; k++)
            if (c->knots[k] == a) {
                if (first < 0)
                    first = k;
                last = k;
            }
        if (end == 0) {
            drop = first - 1;
            memmove(c->knots, c->knots + drop, (size_t)(c->nknots - drop) * sizeof(double));
            c->knots[0] = a;
            memmove(c->cpw, c->cpw + 4 * drop, (size_t)(c->ncp - drop) * 4 * sizeof(double));
        } else {
            drop = c->nknots - 2 - last;
            c->knots[last + 1] = a;
        }
        c->nknots -= drop;
        c->ncp -= drop;
    }
    return gs_nurbs_curve_check(c, err);
}

gs_status gs_nurbs_curves_compatible(int n, const gs_nurbs_curve *in, gs_nurbs_curve *out,
                                     gs_err *err)
{
    gs_nurbs_curve *tmp;
    gs_status st = GS_OK;
    int k, i, j;
    if (n < 1)
        return gs_err_set(err, GS_ERR_ARG, "compatible curves: none given");
    for (k = 0; k < n; k++) {
        if ((st = gs_nurbs_curve_check(&in[k], err)))
            return st;
        if (in[k].degree != in[0].degree)
            return gs_err_set(err, GS_ERR_ARG,
                              "compatible curves: curve %d has degree %d, curve 0 degree %d (degree "
                              "elevation is not implemented: give curves of one degree)",
                              k + 1, in[k].degree, in[0].degree);
    }
    tmp = calloc((size_t)n, sizeof *tmp);
    if (!tmp)
        return gs_err_set(err, GS_ERR_NOMEM, "compatible curves: out of memory");
    for (k = 0; k < n && !st; k++) {
        double a, b;
        gs_nurbs_curve_init(&tmp[k]);
        if ((st = gs_nurbs_curve_copy(&tmp[k], &in[k], err)) || (st = clamp_curve(&tmp[k], err)))
            break;
        gs_nurbs_curve_domain(&tmp[k], &a, &b);
        for (i = 0; i < tmp[k].nknots; i++)
            tmp[k].knots[i] = i <= tmp[k].degree ? 0.0
                              : i >= tmp[k].ncp ? 1.0
                                                : (tmp[k].knots[i] - a) / (b - a);
    }
    /* the union of the interior knots, each at its largest multiplicity */
    for (k = 0; k < n && !st; k++)
        for (i = tmp[k].degree + 1; i < tmp[k].ncp && !st;) {
            double v = tmp[k].knots[i];
            int m = 0;
            while (i < tmp[k].ncp && tmp[k].knots[i] == v) {
                m++;
                i++;
            }
            for (j = 0; j < n && !st; j++) {
                int mj = 0, t;
                for (t = 0; t < tmp[j].nknots; t++)
                    mj += tmp[j].knots[t] == v;
                if (mj < m)
                    st = gs_nurbs_curve_insert_knot(&tmp[j], &tmp[j], v, m - mj, err);
            }
        }
    if (!st)
        for (k = 0; k < n; k++) {
            gs_nurbs_curve_release(&out[k]);
            out[k] = tmp[k];
            gs_nurbs_curve_init(&tmp[k]);
        }
    for (k = 0; k < n; k++)
        gs_nurbs_curve_release(&tmp[k]);
    free(tmp);
    return st;
}

gs_status gs_nurbs_surface_ruled(gs_nurbs_surface *s, const gs_nurbs_curve *c0,
                                 const gs_nurbs_curve *c1, gs_err *err)
{
    gs_nurbs_curve in[2], cc[2];
    gs_nurbs_surface out;
    gs_status st;
    in[0] = *c0;
    in[1] = *c1;
    gs_nurbs_curve_init(&cc[0]);
    gs_nurbs_curve_init(&cc[1]);
    gs_nurbs_surface_init(&out);
    if ((st = gs_nurbs_curves_compatible(2, in, cc, err)) ||
        (st = gs_nurbs_surface_alloc(&out, cc[0].degree, 1, cc[0].ncp, 2, err)))
        goto done;
    memcpy(out.knots_u, cc[0].knots, (size_t)cc[0].nknots * sizeof(double));
    memcpy(out.cpw, cc[0].cpw, (size_t)cc[0].ncp * 4 * sizeof(double));
    memcpy(out.cpw + 4 * cc[0].ncp, cc[1].cpw, (size_t)cc[1].ncp * 4 * sizeof(double));
    gs_nurbs_surface_release(s);
    *s = out;
    gs_nurbs_surface_init(&out);
done:
    gs_nurbs_surface_release(&out);
    gs_nurbs_curve_release(&cc[0]);
    gs_nurbs_curve_release(&cc[1]);
    return st;
}

/* Solve A x = b for nrhs right-hand sides in place (Gaussian elimination, partial pivoting);
 * A is n x n row-major, b is n x nrhs row-major.  Returns 0, or -1 if singular. */
static int dense_solve(int n, double *A, double *b, int nrhs)
{
    int i, j, k, r;
    for (k = 0; k < n; k++) {
        int piv = k;
        for (i = k + 1; i < n; i++)
            if (fabs(A[i * n + k]) > fabs(A[piv * n + k]))
                piv = i;
        if (!(fabs(A[piv * n + k]) > 1e-14))
            return -1;
        if (piv != k) {
            for (j = 0; j < n; j++) {
                double t = A[k * n + j];
                A[k * n + j] = A[piv * n + j];
                A[piv * n + j] = t;
            }
            for (r = 0; r < nrhs; r++) {
                double t = b[k * nrhs + r];
                b[k * nrhs + r] = b[piv * nrhs + r];
                b[piv * nrhs + r] = t;
            }
        }
        for (i = k + 1; i < n; i++) {
            double f = A[i * n + k] / A[k * n + k];
            if (f == 0)
                continue;
            for (j = k; j < n; j++)
                A[i * n + j] -= f * A[k * n + j];
            for (r = 0; r < nrhs; r++)
                b[i * nrhs + r] -= f * b[k * nrhs + r];
        }
    }
    for (k = n - 1; k >= 0; k--)
        for (r = 0; r < nrhs; r++) {
            double s = b[k * nrhs + r];
            for (j = k + 1; j < n; j++)
                s -= A[k * n + j] * b[j * nrhs + r];
            b[k * nrhs + r] = s / A[k * n + k];
        }
    return 0;
}

/*
 * PURPOSE: Skinning with given or chord-length parameters (gs_nurbs_surface_skin, and the sweep
 *          with its stations' parameters).
 * INPUT:   n sections, degree_v, v_given (NULL: average chord length).
 * OUTPUT:  *s, v_at.
 * METHOD:  The NURBS Book 10.3: sections made compatible; parameters v_k averaged over the
 *          control point columns; knots by averaging (9.8); one (n x n) system N_{j,q}(v_k) solved
 *          for all columns and the four homogeneous coordinates at once.
 */
static gs_status skin(gs_nurbs_surface *s, int n, const gs_nurbs_curve *sections, int degree_v,
                      const double *v_given, double *v_at, gs_err *err)
{
    gs_nurbs_curve *cc = NULL;
    gs_nurbs_surface out;
    double *v = NULL, *A = NULL, *B = NULL, basis[GS_NURBS_MAX_DEGREE + 1];
    gs_status st = GS_OK;
    int q, ncp, i, j, k;
    if (n < 2 || n > SKIN_MAX_SECTIONS)
        return gs_err_set(err, GS_ERR_ARG, "skin: %d sections (2..%d)", n, SKIN_MAX_SECTIONS);
    if (degree_v < 1 || degree_v > GS_NURBS_MAX_DEGREE)
        return gs_err_set(err, GS_ERR_ARG, "skin: degree %d (1..%d)", degree_v, GS_NURBS_MAX_DEGREE);
    q = degree_v < n - 1 ? degree_v : n - 1;
    gs_nurbs_surface_init(&out);
    cc = calloc((size_t)n, sizeof *cc);
    v = malloc((size_t)n * sizeof *v);
    if (!cc || !v) {
        st = gs_err_set(err, GS_ERR_NOMEM, "skin: out of memory");
        goto done;
    }
    for (k = 0; k < n; k++)
        gs_nurbs_curve_init(&cc[k]);
    if ((st = gs_nurbs_curves_compatible(n, sections, cc, err)))
        goto done;
    ncp = cc[0].ncp;
    if (v_given) {
        for (k = 0; k < n; k++)
            v[k] = v_given[k];
    } else {
        int cols = 0;
        for (k = 0; k < n; k++)
            v[k] = 0;
        for (i = 0; i < ncp; i++) {
            double total = 0, acc = 0;
            for (k = 1; k < n; k++)
                total += gs_v3_norm(gs_v3_sub(hom_point(&cc[k].cpw[4 * i]), hom_point(&cc[k - 1].cpw[4 * i])));
            if (!(total > 0))
                continue;
            cols++;
            for (k = 1; k < n; k++) {
                acc += gs_v3_norm(gs_v3_sub(hom_point(&cc[k].cpw[4 * i]), hom_point(&cc[k - 1].cpw[4 * i])));
                v[k] += acc / total;
            }
        }
        if (!cols) {
            st = gs_err_set(err, GS_ERR_ARG, "skin: all sections coincide");
            goto done;
        }
        for (k = 1; k < n; k++)
            v[k] /= cols;
    }
    v[0] = 0;
    v[n - 1] = 1;
    for (k = 1; k < n; k++)
        if (!(v[k] > v[k - 1])) {
            st = gs_err_set(err, GS_ERR_ARG, "skin: sections %d and %d coincide", k, k + 1);
            goto done;
        }
    if ((st = gs_nurbs_surface_alloc(&out, cc[0].degree, q, ncp, n, err)))
        goto done;
    memcpy(out.knots_u, cc[0].knots, (size_t)cc[0].nknots * sizeof(double));
    for (j = 0; j <= q; j++) {
        out.knots_v[j] = 0;
        out.knots_v[n + j] = 1;
    }
    for (j = 1; j <= n - 1 - q; j++) {
        double a = 0;
        for (i = j; i < j + q; i++)
            a += v[i];
        out.knots_v[j + q] = a / q;
    }
    A = calloc((size_t)n * (size_t)n, sizeof *A);
    B = malloc((size_t)n * (size_t)ncp * 4 * sizeof *B);
    if (!A || !B) {
        st = gs_err_set(err, GS_ERR_NOMEM, "skin: out of memory");
        goto done;
    }
    for (k = 0; k < n; k++) {
        int span = gs_nurbs_find_span(q, n, out.knots_v, v[k]);
        gs_nurbs_basis_funs(span, v[k], q, out.knots_v, basis);
        for (j = 0; j <= q; j++)
            A[k * n + span - q + j] = basis[j];
        memcpy(&B[(size_t)k * ncp * 4], cc[k].cpw, (size_t)ncp * 4 * sizeof(double));
    }
    if (dense_solve(n, A, B, ncp * 4)) {
        st = gs_err_set(err, GS_ERR_ARG, "skin: singular interpolation system");
        goto done;
    }
    memcpy(out.cpw, B, (size_t)n * ncp * 4 * sizeof(double));
    if ((st = gs_nurbs_surface_check(&out, err))) {
        st = gs_err_set(err, GS_ERR_ARG, "skin: the interpolated surface is invalid (%s)", err ? err->msg : "");
        goto done;
    }
    if (v_at)
        memcpy(v_at, v, (size_t)n * sizeof *v);
    gs_nurbs_surface_release(s);
    *s = out;
    gs_nurbs_surface_init(&out);
done:
    if (cc)
        for (k = 0; k < n; k++)
            gs_nurbs_curve_release(&cc[k]);
    free(cc);
    free(v);
    free(A);
    free(B);
    gs_nurbs_surface_release(&out);
    return st;
}

gs_status gs_nurbs_surface_skin(gs_nurbs_surface *s, int n, const gs_nurbs_curve *sections,
                                int degree_v, double *v_at, gs_err *err)
{
    return skin(s, n, sections, degree_v, NULL, v_at, err);
}

/* ------------------------------------------------------------- general sweep ---- */

static gs_status path_tangent(const gs_nurbs_curve *path, double u, gs_vec3 *o, gs_vec3 *t, gs_err *err)
{
    gs_vec3 d[2];
    gs_status st = gs_nurbs_curve_derivs(path, u, 1, d, err);
    double len;
    if (st)
        return st;
    len = gs_v3_norm(d[1]);
    if (!(len > 0))
        return gs_err_set(err, GS_ERR_ARG, "sweep: the path's tangent vanishes at u = %g", u);
    *o = d[0];
    *t = gs_v3_scale(d[1], 1 / len);
    return GS_OK;
}

gs_status gs_sweep_frames(const gs_nurbs_curve *path, gs_vec3 r0, int nst, int sub,
                          gs_sweep_frame *frames, gs_err *err)
{
    double a, b;
    gs_vec3 x, t, r;
    gs_status st;
    int i, k;
    if ((st = gs_nurbs_curve_check(path, err)))
        return st;
    if (nst < 2 || sub < 1 || (double)nst * sub > SWEEP_MAX_STEPS)
        return gs_err_set(err, GS_ERR_ARG, "sweep: %d stations x %d sub-steps (at least 2 x 1, at most %d steps)",
                          nst, sub, SWEEP_MAX_STEPS);
    gs_nurbs_curve_domain(path, &a, &b);
    if ((st = path_tangent(path, a, &x, &t, err)))
        return st;
    r = gs_v3_sub(r0, gs_v3_scale(t, gs_v3_dot(r0, t)));
    if (!(gs_v3_norm(r) > 1e-9 * gs_v3_norm(r0)))
        return gs_err_set(err, GS_ERR_ARG, "sweep: the start frame's r lies along the path's tangent");
    r = gs_v3_unit(r);
    frames[0].origin = x;
    frames[0].t = t;
    frames[0].r = r;
    frames[0].s = gs_v3_cross(t, r);
    for (i = 1; i < nst; i++) {
        for (k = 1; k <= sub; k++) {
            /* double reflection from (x, t, r) to the next sub-step */
            double u = a + (b - a) * ((double)(i - 1) + (double)k / sub) / (nst - 1), c1, c2;
            gs_vec3 x1, t1, v1, rl, tl, v2;
            if (i == nst - 1 && k == sub)
                u = b;
            if ((st = path_tangent(path, u, &x1, &t1, err)))
                return st;
            v1 = gs_v3_sub(x1, x);
            c1 = gs_v3_dot(v1, v1);
            if (c1 > 0) {
                rl = gs_v3_sub(r, gs_v3_scale(v1, 2 / c1 * gs_v3_dot(v1, r)));
                tl = gs_v3_sub(t, gs_v3_scale(v1, 2 / c1 * gs_v3_dot(v1, t)));
            } else {
                rl = r;
                tl = t;
            }
            v2 = gs_v3_sub(t1, tl);
            c2 = gs_v3_dot(v2, v2);
            r = c2 > 0 ? gs_v3_sub(rl, gs_v3_scale(v2, 2 / c2 * gs_v3_dot(v2, rl))) : rl;
            /* keep r exactly in the normal plane and of unit length against rounding drift */
            r = gs_v3_unit(gs_v3_sub(r, gs_v3_scale(t1, gs_v3_dot(r, t1))));
            x = x1;
            t = t1;
        }
        frames[i].origin = x;
        frames[i].t = t;
        frames[i].r = r;
        frames[i].s = gs_v3_cross(t, r);
    }
    return GS_OK;
}

gs_status gs_nurbs_surface_sweep(gs_nurbs_surface *s, const gs_nurbs_curve *profile,
                                 const gs_nurbs_curve *path, gs_vec3 r0, int nst, int degree_v,
                                 gs_err *err)
{
    gs_sweep_frame *fr = NULL;
    gs_nurbs_curve *sec = NULL;
    double *v = NULL;
    gs_status st;
    int k, i;
    if ((st = gs_nurbs_curve_check(profile, err)))
        return st;
    if (nst < 2 || nst > SKIN_MAX_SECTIONS)
        return gs_err_set(err, GS_ERR_ARG, "sweep: %d stations (2..%d)", nst, SKIN_MAX_SECTIONS);
    fr = malloc((size_t)nst * sizeof *fr);
    sec = calloc((size_t)nst, sizeof *sec);
    v = malloc((size_t)nst * sizeof *v);
    if (!fr || !sec || !v) {
        st = gs_err_set(err, GS_ERR_NOMEM, "sweep: out of memory");
        goto done;
    }
    for (k = 0; k < nst; k++)
        gs_nurbs_curve_init(&sec[k]);
    if ((st = gs_sweep_frames(path, r0, nst, 32, fr, err)))
        goto done;
    for (k = 0; k < nst && !st; k++) {
        if ((st = gs_nurbs_curve_copy(&sec[k], profile, err)))
            break;
        for (i = 0; i < profile->ncp; i++) {
            double w;
            gs_vec3 p = gs_nurbs_curve_get_point(profile, i, &w), q = fr[k].origin;
            q = gs_v3_add(q, gs_v3_scale(fr[k].r, p.x));
            q = gs_v3_add(q, gs_v3_scale(fr[k].s, p.y));
            q = gs_v3_add(q, gs_v3_scale(fr[k].t, p.z));
            gs_nurbs_curve_set_point(&sec[k], i, q, w);
        }
        v[k] = (double)k / (nst - 1);
    }
    if (!st)
        st = skin(s, nst, sec, degree_v, v, NULL, err);
done:
    if (sec)
        for (k = 0; k < nst; k++)
            gs_nurbs_curve_release(&sec[k]);
    free(sec);
    free(fr);
    free(v);
    return st;
}

/* ------------------------------------------------------------------------ caps ---- */

gs_status gs_nurbs_face_cap(gs_nurbs_face *f, int ncurves, const gs_nurbs_curve *loop,
                            gs_vec3 outward, gs_err *err)
{
    gs_nurbs_face out;
    gs_vec3 o, nrm = gs_v3(0, 0, 0), e1 = gs_v3(0, 0, 0), e2, prev;
    double size = 0, x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY, gap;
    gs_status st;
    int k, i, npts = 0;
    if (ncurves < 1)
        return gs_err_set(err, GS_ERR_ARG, "cap: no curves");
    for (k = 0; k < ncurves; k++)
        if ((st = gs_nurbs_curve_check(&loop[k], err)))
            return st;
    o = gs_nurbs_curve_get_point(&loop[0], 0, NULL);
    /* Newell's normal of the control polygon, and the size */
    prev = gs_nurbs_curve_get_point(&loop[ncurves - 1], loop[ncurves - 1].ncp - 1, NULL);
    for (k = 0; k < ncurves; k++)
        for (i = 0; i < loop[k].ncp; i++) {
            gs_vec3 p = gs_v3_sub(gs_nurbs_curve_get_point(&loop[k], i, NULL), o), q = gs_v3_sub(prev, o);
            nrm = gs_v3_add(nrm, gs_v3_cross(q, p));
            if (gs_v3_norm(p) > size)
                size = gs_v3_norm(p);
            prev = gs_v3_add(p, o);
            npts++;
        }
    if (!(size > 0) || !(gs_v3_norm(nrm) > 1e-12 * size * size))
        return gs_err_set(err, GS_ERR_ARG, "cap: the loop encloses no area");
    nrm = gs_v3_unit(nrm);
    for (k = 0; k < ncurves; k++) {
        double lo, hi;
        const gs_nurbs_curve *c = &loop[k], *next = &loop[(k + 1) % ncurves];
        gs_nurbs_curve_domain(c, &lo, &hi);
        (void)lo;
        gap = gs_v3_norm(gs_v3_sub(gs_nurbs_curve_point(c, hi), gs_nurbs_curve_point(next, next->knots[next->degree])));
        if (gap > CAP_CLOSE_TOL * size)
            return gs_err_set(err, GS_ERR_ARG, "cap: the loop is open (gap %g m after curve %d)", gap, k + 1);
        for (i = 0; i < c->ncp; i++) {
            gs_vec3 p = gs_v3_sub(gs_nurbs_curve_get_point(c, i, NULL), o);
            if (fabs(gs_v3_dot(p, nrm)) > CAP_PLANAR_TOL * size)
                return gs_err_set(err, GS_ERR_ARG, "cap: the loop is not planar (a control point %g m off its plane)",
                                  fabs(gs_v3_dot(p, nrm)));
            if (gs_v3_norm(e1) == 0 && gs_v3_norm(p) > 1e-6 * size)
                e1 = gs_v3_unit(gs_v3_sub(p, gs_v3_scale(nrm, gs_v3_dot(p, nrm))));
        }
    }
    if (fabs(gs_v3_dot(outward, nrm)) <= 1e-9 * gs_v3_norm(outward))
        return gs_err_set(err, GS_ERR_ARG, "cap: the outward direction lies in the loop's plane");
    e2 = gs_v3_cross(nrm, e1);
    for (k = 0; k < ncurves; k++)
        for (i = 0; i < loop[k].ncp; i++) {
            gs_vec3 p = gs_v3_sub(gs_nurbs_curve_get_point(&loop[k], i, NULL), o);
            double x = gs_v3_dot(p, e1), y = gs_v3_dot(p, e2);
            x0 = x < x0 ? x : x0;
            x1 = x > x1 ? x : x1;
            y0 = y < y0 ? y : y0;
            y1 = y > y1 ? y : y1;
        }
    gs_nurbs_face_init(&out);
#define CAP_AT(x, y) gs_v3_add(o, gs_v3_add(gs_v3_scale(e1, (x)), gs_v3_scale(e2, (y))))
    if ((st = gs_nurbs_surface_bilinear(&out.surf, CAP_AT(x0, y0), CAP_AT(x1, y0), CAP_AT(x0, y1), CAP_AT(x1, y1), err)))
        goto fail;
#undef CAP_AT
    out.loops = calloc(1, sizeof *out.loops);
    if (!out.loops) {
        st = gs_err_set(err, GS_ERR_NOMEM, "cap: out of memory");
        goto fail;
    }
    out.nloops = 1;
    gs_trim_loop_init(&out.loops[0]);
    out.loops[0].curves = calloc((size_t)ncurves, sizeof *out.loops[0].curves);
    if (!out.loops[0].curves) {
        st = gs_err_set(err, GS_ERR_NOMEM, "cap: out of memory");
        goto fail;
    }
    out.loops[0].ncurves = ncurves;
    for (k = 0; k < ncurves; k++)
        gs_nurbs_curve_init(&out.loops[0].curves[k]);
    for (k = 0; k < ncurves; k++) {
        gs_nurbs_curve *c = &out.loops[0].curves[k];
        if ((st = gs_nurbs_curve_copy(c, &loop[k], err)))
            goto fail;
        for (i = 0; i < c->ncp; i++) {
            double w;
            gs_vec3 p = gs_v3_sub(gs_nurbs_curve_get_point(&loop[k], i, &w), o);
            gs_nurbs_curve_set_point(c, i,
                                     gs_v3((gs_v3_dot(p, e1) - x0) / (x1 - x0), (gs_v3_dot(p, e2) - y0) / (y1 - y0), 0), w);
        }
    }
    out.reversed = gs_v3_dot(outward, nrm) < 0;
    (void)npts;
    gs_nurbs_face_release(f);
    *f = out;
    return GS_OK;
fail:
    gs_nurbs_face_release(&out);
    return st;
}

/* ------------------------------------------------------------- box, transform ---- */

/* Append the face holding *surf (taken over) with material mat; on failure the face is released. */
static gs_status append_surface(gs_nurbs_model *md, gs_nurbs_face *f, int mat, gs_err *err)
{
    gs_status st;
    f->material = mat;
    if ((st = gs_nurbs_model_add_face(md, f, err)))
        gs_nurbs_face_release(f);
    return st;
}

gs_status gs_nurbs_model_add_box(gs_nurbs_model *md, double a, double b, double c, int mat,
                                 gs_err *err)
{
    double A = a / 2, B = b / 2, C = c / 2;
    /* corners p00, p10 (u), p01 (v), p11 with (p10 - p00) x (p01 - p00) outward */
    const double q[6][4][3] = {
        {{A, -B, -C}, {A, B, -C}, {A, -B, C}, {A, B, C}},       /* +x: u y, v z */
        {{-A, -B, -C}, {-A, -B, C}, {-A, B, -C}, {-A, B, C}},   /* -x: u z, v y */
        {{-A, B, -C}, {-A, B, C}, {A, B, -C}, {A, B, C}},       /* +y: u z, v x */
        {{-A, -B, -C}, {A, -B, -C}, {-A, -B, C}, {A, -B, C}},   /* -y: u x, v z */
        {{-A, -B, C}, {A, -B, C}, {-A, B, C}, {A, B, C}},       /* +z: u x, v y */
        {{-A, -B, -C}, {-A, B, -C}, {A, -B, -C}, {A, B, -C}}};  /* -z: u y, v x */
    gs_status st;
    int k;
    if (!(a > 0 && b > 0 && c > 0 && isfinite(a) && isfinite(b) && isfinite(c)))
        return gs_err_set(err, GS_ERR_ARG, "box: sides must be positive and finite");
    for (k = 0; k < 6; k++) {
        gs_nurbs_face f;
        gs_nurbs_face_init(&f);
        if ((st = gs_nurbs_surface_bilinear(&f.surf, gs_v3(q[k][0][0], q[k][0][1], q[k][0][2]),
                                            gs_v3(q[k][1][0], q[k][1][1], q[k][1][2]),
                                            gs_v3(q[k][2][0], q[k][2][1], q[k][2][2]),
                                            gs_v3(q[k][3][0], q[k][3][1], q[k][3][2]), err)) ||
            (st = append_surface(md, &f, mat, err)))
            return st;
    }
    return GS_OK;
}

gs_status gs_nurbs_model_add_revolved(gs_nurbs_model *md, int n, const gs_nurbs_curve *profile,
                                      gs_vec3 axis_point, gs_vec3 axis_dir, int mat, gs_err *err)
{
    gs_status st;
    int k;
    for (k = 0; k < n; k++) {
        gs_nurbs_face f;
        gs_nurbs_face_init(&f);
        if ((st = gs_nurbs_surface_revolve(&f.surf, &profile[k], axis_point, axis_dir, 2 * GS_PI, err)) ||
            (st = append_surface(md, &f, mat, err)))
            return st;
    }
    return GS_OK;
}

/* cos and sin of an angle in degrees, exact at multiples of 90 */
static void cos_sin_deg(double deg, double *c, double *s)
{
    double q = deg / 90.0;
    if (q == nearbyint(q) && fabs(q) < 1e15) {
        static const double cq[4] = {1, 0, -1, 0}, sq[4] = {0, 1, 0, -1};
        long m = ((long)fmod(q, 4.0) + 4) % 4;
        *c = cq[m];
        *s = sq[m];
        return;
    }
    *c = cos(deg * GS_PI / 180.0);
    *s = sin(deg * GS_PI / 180.0);
}

void gs_rotation_xyz_deg(double rx_deg, double ry_deg, double rz_deg, double R[3][3])
{
    double cx, sx, cy, sy, cz, sz;
    cos_sin_deg(rx_deg, &cx, &sx);
    cos_sin_deg(ry_deg, &cy, &sy);
    cos_sin_deg(rz_deg, &cz, &sz);
    R[0][0] = cz * cy;
    R[0][1] = cz * sy * sx - sz * cx;
    R[0][2] = cz * sy * cx + sz * sx;
    R[1][0] = sz * cy;
    R[1][1] = sz * sy * sx + cz * cx;
    R[1][2] = sz * sy * cx - cz * sx;
    R[2][0] = -sy;
    R[2][1] = cy * sx;
    R[2][2] = cy * cx;
}

void gs_nurbs_model_transform(gs_nurbs_model *md, const double R[3][3], gs_vec3 t)
{
    int f, i;
    for (f = 0; f < md->nfaces; f++) {
        gs_nurbs_surface *s = &md->faces[f].surf;
        for (i = 0; i < s->ncp_u * s->ncp_v; i++) {
            double *h = &s->cpw[4 * i], x = h[0], y = h[1], z = h[2], w = h[3];
            h[0] = R[0][0] * x + R[0][1] * y + R[0][2] * z + w * t.x;
            h[1] = R[1][0] * x + R[1][1] * y + R[1][2] * z + w * t.y;
            h[2] = R[2][0] * x + R[2][1] * y + R[2][2] * z + w * t.z;
        }
    }
}
