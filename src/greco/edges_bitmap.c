/*
 * Edges found in the image alone (--edges bitmap), for comparison with the model's edges: the
 * equivalent edge currents of include/grecosim/mec.h on wedges detected from jumps between
 * 4-adjacent pixels of the read-back frame, as the first GRECO edge scheme did.
 *
 * A pair of 4-adjacent pixels a, b is an edge element when
 *   - one is covered and the other not (a boundary: a half-plane whose face is the covered pixel's),
 *   - both are covered but their heights disagree by more than either's tangent plane allows
 *     (an occluding boundary of the nearer surface: a half-plane), or
 *   - their decoded normals differ by more than GS_MEC_BITMAP_CREASE_RAD (a crease: a wedge whose
 *     faces have the two normals).
 * A boundary whose face is steep (n_z < GS_MEC_BITMAP_MIN_NZ) and still turning (the normal two
 * pixels into the face differs by more than 2 degrees) is a smooth silhouette, not an edge, and
 * is left out.  The element sits on the pixels' shared side, at the height of the
 * tangent plane(s) there.  Its direction comes from the jump's orientation: the normal of the
 * edge in the image is the first moment of the "like a" labels over the 4 x 3 block of pixels
 * about the shared side; the tangent is across it, lifted onto the face plane(s).  A straight
 * edge at screen direction tau crosses (|tau_x| + |tau_y|) / D pixel sides per unit length, so
 * each element stands for D / (|tau_x| + |tau_y|) of it.  This is where the image version is
 * noisier than the model's edges: the direction is quantised by the pixel labels and the
 * position by half a pixel.
 */
#include "grecosim/mec.h"

#include <math.h>
#include <stdlib.h>

/* Depth disagreement (beyond the tangent plane) that makes an occluding boundary: half a pixel
 * plus a few z steps. */
#define BM_DEPTH_PIXEL 0.5
#define BM_DEPTH_STEPS 8.0
/* A grazing boundary is an edge (not a smooth silhouette) if the normal two pixels into the face
 * is within 2 degrees of the boundary pixel's. */
#define BM_FLAT_COS 0.99939
/* Tangent-plane slopes are capped here (grazing faces). */
#define BM_MAX_SLOPE 50.0

typedef struct bm_pix {
    int covered;
    double n[3];   /* decoded screen-space normal (n_z >= 0 for a visible face) */
    double h;      /* height, m */
    double gx, gy; /* tangent-plane slopes dh/dx, dh/dy */
    double cx, cy; /* pixel centre, screen m */
} bm_pix;

static void load_pix(const gs_view *v, const gs_frame *fb, int i, int j, bm_pix *p)
{
    size_t k = (size_t)j * (size_t)fb->width + (size_t)i;
    gs_view_pixel_xy(v, i, j, &p->cx, &p->cy);
    p->covered = gs_frame_covered(fb, k);
    if (!p->covered)
        return;
    gs_hw_decode_normal(fb, k, p->n);
    p->h = gs_view_height(v, fb, fb->z[k]);
    {
        double nz = p->n[2] > 1.0 / BM_MAX_SLOPE ? p->n[2] : 1.0 / BM_MAX_SLOPE;
        p->gx = -p->n[0] / nz;
        p->gy = -p->n[1] / nz;
    }
}

static double plane_at(const bm_pix *p, double x, double y) { return p->h + p->gx * (x - p->cx) + p->gy * (y - p->cy); }

/* Screen vector (x, y) lifted onto a pixel's tangent plane, in world coordinates. */
static gs_vec3 lift(const gs_view *v, const bm_pix *p, double x, double y)
{
    double z = p->gx * x + p->gy * y;
    return gs_v3_add(gs_v3_add(gs_v3_scale(v->ex, x), gs_v3_scale(v->ey, y)), gs_v3_scale(v->ez, z));
}

enum { BM_NONE, BM_BOUNDARY, BM_CREASE };

/* Kind of the pair (a, b); for a boundary *near is 0 if a is the face, 1 if b is. */
static int classify(const bm_pix *a, const bm_pix *b, double tol_depth, double cos_crease, int *near)
{
    if (a->covered != b->covered) {
        *near = a->covered ? 0 : 1;
        return BM_BOUNDARY;
    }
    if (!a->covered)
        return BM_NONE;
    if (fabs(b->h - plane_at(a, b->cx, b->cy)) > tol_depth && fabs(a->h - plane_at(b, a->cx, a->cy)) > tol_depth) {
        *near = a->h >= b->h ? 0 : 1;
        return BM_BOUNDARY;
    }
    if (a->n[0] * b->n[0] + a->n[1] * b->n[1] + a->n[2] * b->n[2] < cos_crease)
        return BM_CREASE;
    return BM_NONE;
}

/* 1 if pixel x is "like" face pixel f rather than the other side o of the jump. */
static int like(const bm_pix *x, const bm_pix *f, const bm_pix *o, int kind)
{
    if (!x->covered)
        return !f->covered;
    if (!f->covered)
        return 0;
    if (!o->covered)
        return 1;
    if (kind == BM_BOUNDARY)
        return fabs(x->h - plane_at(f, x->cx, x->cy)) <= fabs(x->h - plane_at(o, x->cx, x->cy));
    return x->n[0] * f->n[0] + x->n[1] * f->n[1] + x->n[2] * f->n[2] >=
           x->n[0] * o->n[0] + x->n[1] * o->n[1] + x->n[2] * o->n[2];
}

/* One element between pixel a = (i, j) and b = (i + di, j + dj). */
static gs_status element(gs_mec *mec, const gs_view *v, const gs_frame *fb, int i, int j, int di, int dj,
                         double tol_depth, double cos_crease, gs_err *err)
{
    bm_pix a, b, f, o;
    int kind, near = 0, x, y, x0, x1, y0, y1;
    double mx, my, nu_x = 0, nu_y = 0, nn, tx, ty, D = v->pixel_m, len_s, w[3], h;
    gs_vec3 t, d0, d1;

    load_pix(v, fb, i, j, &a);
    load_pix(v, fb, i + di, j + dj, &b);
    kind = classify(&a, &b, tol_depth, cos_crease, &near);
    if (kind == BM_NONE)
        return GS_OK;
    f = near ? b : a; /* the face side (boundary) or side 0 (crease) */
    o = near ? a : b;
    if (kind == BM_BOUNDARY && f.n[2] < GS_MEC_BITMAP_MIN_NZ) {
        /* grazing: a smooth silhouette if the normal still turns two pixels into the face */
        int fi = near ? i + di : i, fj = near ? j + dj : j, ii = fi + (near ? 2 * di : -2 * di), jj = fj + (near ? 2 * dj : -2 * dj);
        bm_pix in;
        if (ii < 0 || jj < 0 || ii >= fb->width || jj >= fb->height)
            return GS_OK;
        load_pix(v, fb, ii, jj, &in);
        if (!in.covered || in.n[0] * f.n[0] + in.n[1] * f.n[1] + in.n[2] * f.n[2] < BM_FLAT_COS)
            return GS_OK;
    }
    mx = 0.5 * (a.cx + b.cx);
    my = 0.5 * (a.cy + b.cy);
    /* the 4 x 3 block about the shared side */
    x0 = i - 1;
    x1 = i + (di ? 2 : 1);
    y0 = j - 1;
    y1 = j + (dj ? 2 : 1);
    for (y = y0; y <= y1; y++)
        for (x = x0; x <= x1; x++) {
            bm_pix p;
            double l;
            if (x < 0 || y < 0 || x >= fb->width || y >= fb->height) {
                p.covered = 0;
                gs_view_pixel_xy(v, x, y, &p.cx, &p.cy);
            } else {
                load_pix(v, fb, x, y, &p);
            }
            l = like(&p, &f, &o, kind) ? 0.5 : -0.5;
            nu_x += l * (p.cx - mx);
            nu_y += l * (p.cy - my);
        }
    nn = hypot(nu_x, nu_y);
    if (!(nn > 1e-9 * D)) {
        nu_x = f.cx - o.cx;
        nu_y = f.cy - o.cy;
        nn = hypot(nu_x, nu_y);
    }
    nu_x /= nn;
    nu_y /= nn;
    tx = -nu_y;
    ty = nu_x;
    len_s = D / (fabs(tx) + fabs(ty));
    if (kind == BM_BOUNDARY) {
        gs_vec3 ts = lift(v, &f, tx, ty), ds;
        t = gs_v3_unit(ts);
        ds = lift(v, &f, nu_x, nu_y);
        d0 = gs_v3_unit(gs_v3_sub(ds, gs_v3_scale(t, gs_v3_dot(ds, t))));
        h = plane_at(&f, mx, my);
        if (!gs_mec_edge_coeffs(t, d0, NULL, v->theta_rad, v->phi_rad, w)) {
            mec->skipped++;
            return GS_OK;
        }
        len_s *= gs_v3_norm(ts);
    } else {
        gs_vec3 ta = lift(v, &f, tx, ty), tb = lift(v, &o, tx, ty), ts = gs_v3_scale(gs_v3_add(ta, tb), 0.5), da, db;
        t = gs_v3_unit(ts);
        da = lift(v, &f, nu_x, nu_y);
        db = lift(v, &o, -nu_x, -nu_y);
        d0 = gs_v3_unit(gs_v3_sub(da, gs_v3_scale(t, gs_v3_dot(da, t))));
        d1 = gs_v3_unit(gs_v3_sub(db, gs_v3_scale(t, gs_v3_dot(db, t))));
        h = 0.5 * (plane_at(&f, mx, my) + plane_at(&o, mx, my));
        if (!gs_mec_edge_coeffs(t, d0, &d1, v->theta_rad, v->phi_rad, w)) {
            mec->skipped++;
            return GS_OK;
        }
        len_s *= gs_v3_norm(ts);
    }
    mec->samples++;
    return gs_mec_push(mec, h, gs_v3_dot(t, v->ez) * len_s, w, len_s, err);
}

gs_status gs_mec_extract_bitmap(gs_mec *mec, const gs_view *v, const gs_frame *fb, gs_err *err)
{
    double tol_depth = BM_DEPTH_PIXEL * v->pixel_m + BM_DEPTH_STEPS * (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb);
    double cos_crease = cos(GS_MEC_BITMAP_CREASE_RAD);
    int i, j;
    gs_status st;

    mec->n = 0;
    mec->samples = mec->hidden = mec->skipped = 0;
    for (j = 0; j < fb->height; j++)
        for (i = 0; i < fb->width; i++) {
            if (i + 1 < fb->width && (st = element(mec, v, fb, i, j, 1, 0, tol_depth, cos_crease, err)))
                return st;
            if (j + 1 < fb->height && (st = element(mec, v, fb, i, j, 0, 1, tol_depth, cos_crease, err)))
                return st;
        }
    return GS_OK;
}
