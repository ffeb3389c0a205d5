/*
 * Booleans of closed NURBS solids (include/grecosim/csg.h, docs/modelling.md).
 *
 * METHOD: every face of a against every face of b whose control boxes overlap is intersected by
 * gs_ssi (adaptive linear, tolerance eps); each component must be a closed loop without
 * tangential points.  Its points are inverted onto both faces (Newton on |S(u, v) - P|^2 from the
 * previous point's parameters) and become one degree-1 trimming curve per face, through the same
 * 3D points with the same (uniform) parametrisation, so the tessellator finds the two boundaries
 * coincident and closes them watertight.  A face crossed by k loops gives k + 1 pieces (inside
 * each loop; outside all of them); each piece is kept or dropped by the winding number of the
 * other solid's tessellation at one of its points, and reversed for the subtracted part.
 */
#include "grecosim/csg.h"

#include "grecosim/ssi.h"
#include "grecosim/surface.h"
#include "grecosim/voxel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CSG_CLASSIFY_CHORD 2e-3   /* tessellation for classification, relative to the size: the
                                     pieces are classified at points far from the other surface */
#define CSG_NEWTON_TOL 1e-13      /* parameter step ending the inversion, relative to the domain */
#define CSG_MAX_JUMP 0.2          /* parameter step between loop points that means a seam crossing */
#define CSG_EDGE_MARGIN 1e-6      /* a loop point this close (relative) to a domain side is refused */

int gs_csg_op_parse(const char *name, gs_csg_op *op)
{
    static const char *const names[3] = {"union", "difference", "intersection"};
    int i;
    for (i = 0; i < 3; i++)
        if (strcmp(name, names[i]) == 0) {
            *op = (gs_csg_op)i;
            return 0;
        }
    return -1;
}

/* the loops crossing one face, in its parameter space */
typedef struct face_loops {
    int n, cap;
    gs_nurbs_curve *c;         /* degree-1 closed curves in (u, v, 0) */
} face_loops;

static gs_status push_loop(face_loops *fl, gs_nurbs_curve *c, gs_err *err)
{
    if (fl->n == fl->cap) {
        int cap = fl->cap ? 2 * fl->cap : 4;
        gs_nurbs_curve *n = realloc(fl->c, (size_t)cap * sizeof *n);
        if (!n)
            return gs_err_set(err, GS_ERR_NOMEM, "csg: out of memory");
        fl->c = n;
        fl->cap = cap;
    }
    fl->c[fl->n++] = *c;
    gs_nurbs_curve_init(c);
    return GS_OK;
}

/*
 * PURPOSE: Parameters of the point of s nearest p, from the start (u, v).
 * METHOD:  Newton on f = |S - p|^2 (The NURBS Book 6.1) with the full Hessian, clamped to the
 *          domain; returns the distance reached.
 */
static double invert(const gs_nurbs_surface *s, gs_vec3 p, double *u, double *v)
{
    double u0, u1, v0, v1, du, dv;
    int it;
    gs_vec3 d[GS_NURBS_SDIM][GS_NURBS_SDIM];
    gs_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    for (it = 0; it < 50; it++) {
        gs_vec3 r;
        double a11, a12, a22, b1, b2, det;
        gs_nurbs_surface_derivs(s, *u, *v, 2, d, NULL);
        r = gs_v3_sub(d[0][0], p);
        b1 = -gs_v3_dot(r, d[1][0]);
        b2 = -gs_v3_dot(r, d[0][1]);
        a11 = gs_v3_dot(d[1][0], d[1][0]) + gs_v3_dot(r, d[2][0]);
        a12 = gs_v3_dot(d[1][0], d[0][1]) + gs_v3_dot(r, d[1][1]);
        a22 = gs_v3_dot(d[0][1], d[0][1]) + gs_v3_dot(r, d[0][2]);
        det = a11 * a22 - a12 * a12;
        if (!(fabs(det) > 0))
            break;
        du = (b1 * a22 - b2 * a12) / det;
        dv = (a11 * b2 - a12 * b1) / det;
        *u = fmin(u1, fmax(u0, *u + du));
        *v = fmin(v1, fmax(v0, *v + dv));
        if (fabs(du) < CSG_NEWTON_TOL * (u1 - u0) && fabs(dv) < CSG_NEWTON_TOL * (v1 - v0))
            break;
    }
    return gs_v3_norm(gs_v3_sub(gs_nurbs_surface_point(s, *u, *v), p));
}

/* The nearest point of a 33 x 33 grid, as a start for invert. */
static void grid_start(const gs_nurbs_surface *s, gs_vec3 p, double *u, double *v)
{
    double u0, u1, v0, v1, best = INFINITY;
    int i, j;
    gs_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    for (i = 0; i <= 32; i++)
        for (j = 0; j <= 32; j++) {
            double uu = u0 + (u1 - u0) * i / 32, vv = v0 + (v1 - v0) * j / 32;
            double dd = gs_v3_norm(gs_v3_sub(gs_nurbs_surface_point(s, uu, vv), p));
            if (dd < best) {
                best = dd;
                *u = uu;
                *v = vv;
            }
        }
}

/* The loop's points as a closed degree-1 curve in the face's parameter space. */
static gs_status loop_on_face(const gs_nurbs_face *f, const gs_vec3 *pts, size_t n, double tol, gs_nurbs_curve *out,
                              gs_err *err)
{
    const gs_nurbs_surface *s = &f->surf;
    double u0, u1, v0, v1, u = 0, v = 0, pu = 0, pv = 0;
    size_t i;
    gs_status st;
    gs_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    if ((st = gs_nurbs_curve_alloc(out, 1, (int)n, err)))
        return st;
    for (i = 0; i < n; i++) {
        double dist;
        if (i == 0)
            grid_start(s, pts[0], &u, &v);
        dist = invert(s, pts[i], &u, &v);
        if (dist > 10 * tol + 1e-9)
            return gs_err_set(err, GS_ERR_ARG, "csg: an intersection point is %g m off a face (not on it)", dist);
        if (i > 0 && (fabs(u - pu) > CSG_MAX_JUMP * (u1 - u0) || fabs(v - pv) > CSG_MAX_JUMP * (v1 - v0)))
            return gs_err_set(err, GS_ERR_ARG,
                              "csg: an intersection loop crosses a face's seam (not supported: place the solids so "
                              "that the loops avoid seams and poles)");
        if (u - u0 < CSG_EDGE_MARGIN * (u1 - u0) || u1 - u < CSG_EDGE_MARGIN * (u1 - u0) ||
            v - v0 < CSG_EDGE_MARGIN * (v1 - v0) || v1 - v < CSG_EDGE_MARGIN * (v1 - v0))
            return gs_err_set(err, GS_ERR_ARG,
                              "csg: an intersection loop reaches a face's side, seam or pole (not supported)");
        gs_nurbs_curve_set_point(out, (int)i, gs_v3(u, v, 0), 1);
        pu = u;
        pv = v;
    }
    /* closed: the last point is the first, exactly */
    memcpy(&out->cpw[4 * (n - 1)], &out->cpw[0], 4 * sizeof(double));
    for (i = 0; i < n + 2; i++)
        out->knots[i] = i == 0 ? 0 : i >= n ? 1 : (double)(i - 1) / (double)(n - 1);
    return gs_nurbs_curve_check(out, err);
}

/* Even-odd point in polygon of a degree-1 loop. */
static int in_loop(const gs_nurbs_curve *c, double u, double v)
{
    int i, in = 0;
    for (i = 0; i + 1 < c->ncp; i++) {
        double ua = c->cpw[4 * i], va = c->cpw[4 * i + 1], ub = c->cpw[4 * i + 4], vb = c->cpw[4 * i + 5];
        if ((va > v) != (vb > v) && u < ua + (v - va) * (ub - ua) / (vb - va))
            in = !in;
    }
    return in;
}

/* A parameter point of the piece away from its loops: inside loop `which` (>= 0) or outside all. */
static int piece_point(const face_loops *fl, int which, const gs_nurbs_surface *s, double *pu, double *pv)
{
    double u0, u1, v0, v1, best = -1;
    int i, j, k, n = 48;
    gs_nurbs_surface_domain(s, &u0, &u1, &v0, &v1);
    for (i = 1; i < n; i++)
        for (j = 1; j < n; j++) {
            double u = u0 + (u1 - u0) * i / n, v = v0 + (v1 - v0) * j / n, dmin = INFINITY;
            int ok = which >= 0 ? in_loop(&fl->c[which], u, v) : 1;
            for (k = 0; k < fl->n && ok; k++) {
                int p;
                if (k != which && in_loop(&fl->c[k], u, v))
                    ok = 0;
                for (p = 0; p < fl->c[k].ncp; p++) {
                    double du = (fl->c[k].cpw[4 * p] - u) / (u1 - u0), dv = (fl->c[k].cpw[4 * p + 1] - v) / (v1 - v0);
                    double dd = du * du + dv * dv;
                    dmin = dd < dmin ? dd : dmin;
                }
            }
            if (ok && dmin > best) {
                best = dmin;
                *pu = u;
                *pv = v;
            }
        }
    if (best < 0 && which >= 0) {
        /* a small loop between the grid points: its polygon's centroid */
        const gs_nurbs_curve *c = &fl->c[which];
        double su = 0, sv = 0;
        for (k = 0; k + 1 < c->ncp; k++) {
            su += c->cpw[4 * k];
            sv += c->cpw[4 * k + 1];
        }
        *pu = su / (c->ncp - 1);
        *pv = sv / (c->ncp - 1);
        return in_loop(c, *pu, *pv);
    }
    return best >= 0;
}

static gs_status add_piece(gs_nurbs_model *out, const gs_nurbs_face *src, const face_loops *fl, int which,
                           int reverse, const gs_nurbs_model *srcmd, gs_err *err)
{
    gs_nurbs_face f;
    gs_status st;
    int k, mat, nl = which >= 0 ? 1 : fl->n + 1, l;
    gs_nurbs_face_init(&f);
    if ((st = gs_nurbs_surface_copy(&f.surf, &src->surf, err)))
        return st;
    f.reversed = reverse ? !src->reversed : src->reversed;
    if ((st = gs_nurbs_model_material(out, srcmd->mat_names[src->material], &mat, err)))
        goto fail;
    f.material = mat;
    if (fl->n) {
        f.loops = calloc((size_t)nl, sizeof *f.loops);
        if (!f.loops) {
            st = gs_err_set(err, GS_ERR_NOMEM, "csg: out of memory");
            goto fail;
        }
        f.nloops = nl;
        for (l = 0; l < nl; l++) {
            gs_trim_loop_init(&f.loops[l]);
            f.loops[l].curves = calloc(which < 0 && l == 0 ? 4 : 1, sizeof(gs_nurbs_curve));
            if (!f.loops[l].curves) {
                st = gs_err_set(err, GS_ERR_NOMEM, "csg: out of memory");
                goto fail;
            }
        }
        if (which >= 0) {
            f.loops[0].ncurves = 1;
            gs_nurbs_curve_init(&f.loops[0].curves[0]);
            if ((st = gs_nurbs_curve_copy(&f.loops[0].curves[0], &fl->c[which], err)))
                goto fail;
        } else {
            /* loop 0: the domain rectangle; then every loop as a hole */
            double u0, u1, v0, v1;
            gs_vec3 cn[4];
            gs_nurbs_surface_domain(&src->surf, &u0, &u1, &v0, &v1);
            cn[0] = gs_v3(u0, v0, 0);
            cn[1] = gs_v3(u1, v0, 0);
            cn[2] = gs_v3(u1, v1, 0);
            cn[3] = gs_v3(u0, v1, 0);
            f.loops[0].ncurves = 4;
            for (k = 0; k < 4; k++) {
                gs_nurbs_curve_init(&f.loops[0].curves[k]);
                if ((st = gs_nurbs_curve_line(&f.loops[0].curves[k], cn[k], cn[(k + 1) % 4], err)))
                    goto fail;
            }
            for (l = 1; l < nl; l++) {
                f.loops[l].ncurves = 1;
                gs_nurbs_curve_init(&f.loops[l].curves[0]);
                if ((st = gs_nurbs_curve_copy(&f.loops[l].curves[0], &fl->c[l - 1], err)))
                    goto fail;
            }
        }
    }
    if ((st = gs_nurbs_model_add_face(out, &f, err)))
        goto fail;
    return GS_OK;
fail:
    gs_nurbs_face_release(&f);
    return st;
}

gs_status gs_csg(const gs_nurbs_model *a, const gs_nurbs_model *b, gs_csg_op op, double eps_m, gs_nurbs_model *out,
                 gs_csg_report *rep, gs_err *err)
{
    const gs_nurbs_model *md[2] = {a, b};
    gs_mesh mesh[2];
    face_loops *fl[2] = {NULL, NULL};
    gs_nurbs_model res;
    gs_csg_report r;
    gs_status st = GS_OK;
    double size;
    int s, i, j, k;
    memset(&r, 0, sizeof r);
    r.eps_m = eps_m;
    if (!(eps_m > 0) || !isfinite(eps_m))
        return gs_err_set(err, GS_ERR_ARG, "csg: the tolerance must be a positive length, got %g m", eps_m);
    size = fmax(gs_nurbs_model_size(a), gs_nurbs_model_size(b));
    gs_nurbs_model_init(&res);
    gs_mesh_init(&mesh[0]);
    gs_mesh_init(&mesh[1]);
    for (s = 0; s < 2; s++) {
        size_t open;
        if ((st = gs_nurbs_model_check(md[s], err)))
            goto done;
        for (i = 0; i < md[s]->nfaces; i++)
            if (md[s]->faces[i].nloops) {
                st = gs_err_set(err, GS_ERR_ARG, "csg: solid %c face %d is trimmed (only untrimmed faces are supported)",
                                s ? 'b' : 'a', i + 1);
                goto done;
            }
        if ((st = gs_nurbs_model_tessellate(md[s], CSG_CLASSIFY_CHORD * size, &mesh[s], NULL, err)))
            goto done;
        open = gs_mesh_open_edges(&mesh[s]);
        if (open) {
            st = gs_err_set(err, GS_ERR_ARG, "csg: solid %c is not closed (%zu open edges): a boolean needs closed solids",
                            s ? 'b' : 'a', open);
            goto done;
        }
        fl[s] = calloc((size_t)md[s]->nfaces + 1, sizeof *fl[s]);
        if (!fl[s]) {
            st = gs_err_set(err, GS_ERR_NOMEM, "csg: out of memory");
            goto done;
        }
    }
    /* the intersection loops of every pair of faces */
    for (i = 0; i < a->nfaces && !st; i++)
        for (j = 0; j < b->nfaces && !st; j++) {
            gs_vec3 la, ha, lb, hb;
            gs_surface sa, sb;
            gs_ssi_opts o;
            gs_ssi_result res_ssi;
            size_t c;
            if ((st = gs_surface_nurbs(&sa, &a->faces[i].surf, err)) || (st = gs_surface_nurbs(&sb, &b->faces[j].surf, err)))
                break;
            gs_surface_bbox(&sa, &la, &ha);
            gs_surface_bbox(&sb, &lb, &hb);
            if (la.x > hb.x || lb.x > ha.x || la.y > hb.y || lb.y > ha.y || la.z > hb.z || lb.z > ha.z)
                continue;
            memset(&o, 0, sizeof o);
            o.eps_m = eps_m;
            o.method = GS_SSI_ADAPTIVE_LINEAR;
            gs_ssi_result_init(&res_ssi);
            if ((st = gs_ssi(&sa, &sb, &o, &res_ssi, err)))
                break;
            if (res_ssi.ntangent) {
                st = gs_err_set(err, GS_ERR_ARG,
                                "csg: faces a%d and b%d touch tangentially (coincident or tangent surfaces are not "
                                "supported)",
                                i + 1, j + 1);
            }
            for (c = 0; c < res_ssi.ncomp && !st; c++) {
                const gs_ssi_component *cp = &res_ssi.comp[c];
                gs_nurbs_curve ca, cb;
                if (!cp->closed) {
                    st = gs_err_set(err, GS_ERR_ARG,
                                    "csg: faces a%d and b%d meet along a curve that runs to a face's side (only closed "
                                    "intersection loops inside both faces are supported)",
                                    i + 1, j + 1);
                    break;
                }
                if (!cp->within_eps) {
                    st = gs_err_set(err, GS_ERR_ARG, "csg: an intersection loop could not be brought within %g m", eps_m);
                    break;
                }
                gs_nurbs_curve_init(&ca);
                gs_nurbs_curve_init(&cb);
                if (!(st = loop_on_face(&a->faces[i], cp->pts, cp->npts, eps_m, &ca, err)) &&
                    !(st = loop_on_face(&b->faces[j], cp->pts, cp->npts, eps_m, &cb, err)) &&
                    !(st = push_loop(&fl[0][i], &ca, err)))
                    st = push_loop(&fl[1][j], &cb, err);
                gs_nurbs_curve_release(&ca);
                gs_nurbs_curve_release(&cb);
                r.loops++;
                r.loop_points += cp->npts;
                r.max_err_m = fmax(r.max_err_m, cp->max_err_m);
            }
            gs_ssi_result_release(&res_ssi);
        }
    /* nested loops are not supported */
    for (s = 0; s < 2 && !st; s++)
        for (i = 0; i < md[s]->nfaces && !st; i++)
            for (j = 0; j < fl[s][i].n && !st; j++)
                for (k = 0; k < fl[s][i].n; k++)
                    if (j != k && in_loop(&fl[s][i].c[k], fl[s][i].c[j].cpw[0], fl[s][i].c[j].cpw[1])) {
                        st = gs_err_set(err, GS_ERR_ARG, "csg: nested intersection loops on one face (not supported)");
                        break;
                    }
    /* classify and keep the pieces */
    for (s = 0; s < 2 && !st; s++)
        for (i = 0; i < md[s]->nfaces && !st; i++) {
            const gs_nurbs_face *f = &md[s]->faces[i];
            int w;
            for (w = -1; w < fl[s][i].n && !st; w++) { /* -1: outside every loop */
                double u = 0, v = 0;
                int inside, keep;
                if (!piece_point(&fl[s][i], w, &f->surf, &u, &v)) {
                    st = gs_err_set(err, GS_ERR_INTERNAL, "csg: no point found in a face piece");
                    break;
                }
                r.faces_in++;
                inside = gs_mesh_winding(&mesh[1 - s], gs_nurbs_surface_point(&f->surf, u, v)) > 0;
                /* union: both outside; intersection: both inside; a - b: a outside, b inside */
                keep = op == GS_CSG_UNION ? !inside : op == GS_CSG_INTERSECTION ? inside : s == 0 ? !inside : inside;
                if (keep) {
                    st = add_piece(&res, f, &fl[s][i], w, op == GS_CSG_DIFFERENCE && s == 1, md[s], err);
                    r.faces_out++;
                }
            }
        }
    if (!st && res.nfaces == 0)
        st = gs_err_set(err, GS_ERR_ARG, "csg: the result is empty");
    if (!st)
        st = gs_nurbs_model_check(&res, err);
    if (!st) {
        gs_nurbs_model_release(out);
        *out = res;
        gs_nurbs_model_init(&res);
        if (rep)
            *rep = r;
    }
done:
    for (s = 0; s < 2; s++) {
        if (fl[s])
            for (i = 0; i < md[s]->nfaces; i++) {
                for (k = 0; k < fl[s][i].n; k++)
                    gs_nurbs_curve_release(&fl[s][i].c[k]);
                free(fl[s][i].c);
            }
        free(fl[s]);
        gs_mesh_release(&mesh[s]);
    }
    gs_nurbs_model_release(&res);
    return st;
}
