/*
 * NURBS models (see include/grecosim/nurbs_model.h): lifecycle of loops, faces and models,
 * materials, validation (gs_nurbs_model_check) and the model's size.  Point-in-region is in
 * nurbs_trim.c, tessellation in nurbs_tess.c.
 */
#include "grecosim/nurbs_model.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define CHECK_SAMPLES 16 /* curve samples per control point when its polygon leaves the domain */

/* ---- lifecycle ------------------------------------------------------------------------- */

void gs_trim_loop_init(gs_trim_loop *l)
{
    memset(l, 0, sizeof *l);
}

void gs_trim_loop_release(gs_trim_loop *l)
{
    int i;
    for (i = 0; i < l->ncurves; i++)
        gs_nurbs_curve_release(&l->curves[i]);
    free(l->curves);
    gs_trim_loop_init(l);
}

void gs_nurbs_face_init(gs_nurbs_face *f)
{
    memset(f, 0, sizeof *f);
    gs_nurbs_surface_init(&f->surf);
}

void gs_nurbs_face_release(gs_nurbs_face *f)
{
    int i;
    gs_nurbs_surface_release(&f->surf);
    for (i = 0; i < f->nloops; i++)
        gs_trim_loop_release(&f->loops[i]);
    free(f->loops);
    gs_nurbs_face_init(f);
}

void gs_nurbs_model_init(gs_nurbs_model *md)
{
    memset(md, 0, sizeof *md);
}

void gs_nurbs_model_release(gs_nurbs_model *md)
{
    int i;
    for (i = 0; i < md->nfaces; i++)
        gs_nurbs_face_release(&md->faces[i]);
    free(md->faces);
    for (i = 0; i < md->nmats; i++)
        free(md->mat_names[i]);
    free(md->mat_names);
    gs_nurbs_model_init(md);
}

/* ---- materials ------------------------------------------------------------------------- */

/* Append name to the material table (no lookup).  GS_OK or GS_ERR_NOMEM. */
static gs_status append_material(gs_nurbs_model *md, const char *name, gs_err *err)
{
    size_t len = strlen(name);
    char **names = realloc(md->mat_names, ((size_t)md->nmats + 1) * sizeof *names);
    char *copy;
    if (!names)
        return gs_err_set(err, GS_ERR_NOMEM, "nurbs model: out of memory for materials");
    md->mat_names = names;
    copy = malloc(len + 1);
    if (!copy)
        return gs_err_set(err, GS_ERR_NOMEM, "nurbs model: out of memory for materials");
    memcpy(copy, name, len + 1);
    md->mat_names[md->nmats++] = copy;
    return GS_OK;
}

gs_status gs_nurbs_model_material(gs_nurbs_model *md, const char *name, int *id, gs_err *err)
{
    gs_status st;
    int i;
    if (!name || !name[0])
        return gs_err_set(err, GS_ERR_ARG, "nurbs model: empty material name");
    if (md->nmats == 0 && (st = append_material(md, "default", err)) != GS_OK)
        return st;
    for (i = 0; i < md->nmats; i++)
        if (strcmp(md->mat_names[i], name) == 0) {
            if (id)
                *id = i;
            return GS_OK;
        }
    if (md->nmats >= 65536)
        return gs_err_set(err, GS_ERR_RANGE, "nurbs model: more than 65536 materials");
    if ((st = append_material(md, name, err)) != GS_OK)
        return st;
    if (id)
        *id = md->nmats - 1;
    return GS_OK;
}

gs_status gs_nurbs_model_add_face(gs_nurbs_model *md, gs_nurbs_face *f, gs_err *err)
{
    gs_nurbs_face *faces;
    gs_status st;
    if (md->nmats == 0 && (st = append_material(md, "default", err)) != GS_OK)
        return st;
    if (f->material < 0 || f->material >= md->nmats)
        return gs_err_set(err, GS_ERR_ARG, "nurbs model: face material %d outside 0..%d",
                          f->material, md->nmats - 1);
    if (f->nloops < 0 || (f->nloops > 0 && !f->loops))
        return gs_err_set(err, GS_ERR_ARG, "nurbs model: face has %d loops and no loop array",
                          f->nloops);
    if (md->nfaces >= (1 << 30))
        return gs_err_set(err, GS_ERR_RANGE, "nurbs model: too many faces");
    faces = realloc(md->faces, ((size_t)md->nfaces + 1) * sizeof *faces);
    if (!faces)
        return gs_err_set(err, GS_ERR_NOMEM, "nurbs model: out of memory for %d faces",
                          md->nfaces + 1);
    md->faces = faces;
    md->faces[md->nfaces++] = *f;
    gs_nurbs_face_init(f);
    return GS_OK;
}

gs_status gs_nurbs_model_copy(gs_nurbs_model *dst, const gs_nurbs_model *src, gs_err *err)
{
    gs_nurbs_model out;
    gs_status st = GS_OK;
    int f, l, c;
    gs_nurbs_model_init(&out);
    for (f = 1; !st && f < src->nmats; f++)
        st = gs_nurbs_model_material(&out, src->mat_names[f], NULL, err);
    for (f = 0; !st && f < src->nfaces; f++) {
        const gs_nurbs_face *sf = &src->faces[f];
        gs_nurbs_face nf;
        gs_nurbs_face_init(&nf);
        st = gs_nurbs_surface_copy(&nf.surf, &sf->surf, err);
        if (!st && sf->nloops > 0) {
            nf.loops = calloc((size_t)sf->nloops, sizeof *nf.loops);
            if (!nf.loops)
                st = gs_err_set(err, GS_ERR_NOMEM, "nurbs model: out of memory copying face %d", f);
            else
                nf.nloops = sf->nloops;
            for (l = 0; !st && l < sf->nloops; l++) {
                gs_trim_loop_init(&nf.loops[l]);
                nf.loops[l].curves = calloc((size_t)sf->loops[l].ncurves, sizeof *nf.loops[l].curves);
                if (!nf.loops[l].curves) {
                    st = gs_err_set(err, GS_ERR_NOMEM, "nurbs model: out of memory copying face %d", f);
                    break;
                }
                nf.loops[l].ncurves = sf->loops[l].ncurves;
                for (c = 0; c < sf->loops[l].ncurves; c++)
                    gs_nurbs_curve_init(&nf.loops[l].curves[c]);
                for (c = 0; !st && c < sf->loops[l].ncurves; c++)
                    st = gs_nurbs_curve_copy(&nf.loops[l].curves[c], &sf->loops[l].curves[c], err);
            }
        }
        nf.reversed = sf->reversed;
        nf.material = sf->material;
        nf.de = sf->de;
        nf.surf_de = sf->surf_de;
        if (!st)
            st = gs_nurbs_model_add_face(&out, &nf, err);
        gs_nurbs_face_release(&nf);
    }
    if (st) {
        gs_nurbs_model_release(&out);
        return st;
    }
    gs_nurbs_model_release(dst);
    *dst = out;
    return GS_OK;
}

/* ---- validation ------------------------------------------------------------------------ */

/*
 * PURPOSE: check one trimming loop of face fi.
 * INPUT:   loop, its index li, the face's domain and its larger side (for the gap tolerance).
 * OUTPUT:  GS_OK or GS_ERR_ARG naming face, loop and curve.
 * METHOD:  each curve passes gs_nurbs_curve_check; its control points lie in the domain
 *          enlarged by the tolerance (the curve is in their convex hull), or else its samples
 *          do; each curve's end meets
 *          the next one's start (the last the first's) within GS_TRIM_GAP_TOL * side.
 */
static gs_status check_loop(const gs_trim_loop *loop, int fi, int li, double u0, double u1,
                            double v0, double v1, gs_err *err)
{
    double side = fmax(u1 - u0, v1 - v0), tol = GS_TRIM_GAP_TOL * side;
    gs_err sub;
    int c, k;
    if (loop->ncurves < 1 || !loop->curves)
        return gs_err_set(err, GS_ERR_ARG, "nurbs model: face %d loop %d has no curves", fi, li);
    for (c = 0; c < loop->ncurves; c++) {
        const gs_nurbs_curve *cv = &loop->curves[c];
        if (gs_nurbs_curve_check(cv, &sub) != GS_OK)
            return gs_err_set(err, GS_ERR_ARG, "nurbs model: face %d loop %d curve %d: %s", fi,
                              li, c, sub.msg);
        for (k = 0; k < cv->ncp; k++) {
            gs_vec3 p = gs_nurbs_curve_get_point(cv, k, NULL);
            if (p.x < u0 - tol || p.x > u1 + tol || p.y < v0 - tol || p.y > v1 + tol)
                break;
        }
        if (k < cv->ncp) {
            /* the control polygon leaves the domain (a rotated circle does): check the curve
             * itself at CHECK_SAMPLES points per control point */
            double t0, t1;
            int n = CHECK_SAMPLES * cv->ncp, i;
            gs_nurbs_curve_domain(cv, &t0, &t1);
            for (i = 0; i <= n; i++) {
                gs_vec3 p = gs_nurbs_curve_point(cv, t0 + (t1 - t0) * i / n);
                if (p.x < u0 - tol || p.x > u1 + tol || p.y < v0 - tol || p.y > v1 + tol)
                    return gs_err_set(err, GS_ERR_ARG,
                                      "nurbs model: face %d loop %d curve %d: point (%g, %g) "
                                      "outside the domain [%g, %g] x [%g, %g]",
                                      fi, li, c, p.x, p.y, u0, u1, v0, v1);
            }
        }
    }
    for (c = 0; c < loop->ncurves; c++) {
        const gs_nurbs_curve *a = &loop->curves[c], *b = &loop->curves[(c + 1) % loop->ncurves];
        double a0, a1, b0, b1;
        gs_vec3 pa, pb;
        gs_nurbs_curve_domain(a, &a0, &a1);
        gs_nurbs_curve_domain(b, &b0, &b1);
        pa = gs_nurbs_curve_point(a, a1);
        pb = gs_nurbs_curve_point(b, b0);
        if (!(hypot(pa.x - pb.x, pa.y - pb.y) <= tol))
            return gs_err_set(err, GS_ERR_ARG,
                              "nurbs model: face %d loop %d is not closed: curve %d ends at "
                              "(%g, %g), curve %d starts at (%g, %g)",
                              fi, li, c, pa.x, pa.y, (c + 1) % loop->ncurves, pb.x, pb.y);
    }
    return GS_OK;
}

gs_status gs_nurbs_model_check(const gs_nurbs_model *md, gs_err *err)
{
    gs_err sub;
    gs_status st;
    int fi, li;
    if (!md)
        return gs_err_set(err, GS_ERR_ARG, "nurbs model: no model");
    if (md->nfaces < 0 || (md->nfaces > 0 && !md->faces))
        return gs_err_set(err, GS_ERR_ARG, "nurbs model: %d faces and no face array",
                          md->nfaces);
    for (fi = 0; fi < md->nfaces; fi++) {
        const gs_nurbs_face *f = &md->faces[fi];
        double u0, u1, v0, v1;
        if (gs_nurbs_surface_check(&f->surf, &sub) != GS_OK)
            return gs_err_set(err, GS_ERR_ARG, "nurbs model: face %d: %s", fi, sub.msg);
        if (f->material < 0 || f->material >= (md->nmats > 0 ? md->nmats : 1))
            return gs_err_set(err, GS_ERR_ARG, "nurbs model: face %d: material %d outside 0..%d",
                              fi, f->material, md->nmats > 0 ? md->nmats - 1 : 0);
        if (f->nloops < 0 || (f->nloops > 0 && !f->loops))
            return gs_err_set(err, GS_ERR_ARG, "nurbs model: face %d: %d loops, no loop array",
                              fi, f->nloops);
        gs_nurbs_surface_domain(&f->surf, &u0, &u1, &v0, &v1);
        for (li = 0; li < f->nloops; li++)
            if ((st = check_loop(&f->loops[li], fi, li, u0, u1, v0, v1, err)) != GS_OK)
                return st;
    }
    return GS_OK;
}

double gs_nurbs_model_size(const gs_nurbs_model *md)
{
    double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    int fi, i, j, any = 0;
    if (!md)
        return 0.0;
    for (fi = 0; fi < md->nfaces; fi++) {
        const gs_nurbs_surface *s = &md->faces[fi].surf;
        if (!s->cpw)
            continue;
        for (j = 0; j < s->ncp_v; j++)
            for (i = 0; i < s->ncp_u; i++) {
                gs_vec3 p = gs_nurbs_surface_get_point(s, i, j, NULL);
                double c[3] = {p.x, p.y, p.z};
                int k;
                for (k = 0; k < 3; k++) {
                    lo[k] = fmin(lo[k], c[k]);
                    hi[k] = fmax(hi[k], c[k]);
                }
                any = 1;
            }
    }
    if (!any)
        return 0.0;
    return fmax(hi[0] - lo[0], fmax(hi[1] - lo[1], hi[2] - lo[2]));
}
