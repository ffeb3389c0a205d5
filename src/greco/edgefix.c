/*
 * Model edges in the pixel image: exact integrals of the strips between an edge and the pixel
 * grid's version of it.  See greco.h.
 */
#include "grecosim/greco.h"
#include "edgefix_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A face this close to edge-on (|n . r| below it) is not integrated: it covers no area. */
#define EF_MIN_NZ 1e-3
/* Depth agreement for "this pixel shows this face": a few z steps plus a hundredth of a pixel of
 * slope. */
#define EF_TOL_STEPS 8.0
#define EF_TOL_PIXEL 0.01

typedef struct ef_plane {
    double h0, gx, gy; /* h = h0 + gx x + gy y in screen metres (absolute) */
    int ok;
    int32_t face;      /* the mesh face (materials) */
} ef_plane;

void gs_edgefix_init(gs_edgefix *ef) { memset(ef, 0, sizeof *ef); }

void gs_edgefix_release(gs_edgefix *ef)
{
    free(ef->xy);
    free(ef->nv);
    free(ef->cx);
    free(ef->cy);
    free(ef->h0);
    free(ef->gx);
    free(ef->gy);
    free(ef->area);
    free(ef->sign);
    free(ef->face);
    gs_edgefix_init(ef);
}

int gs_edgefix_face_plane(const gs_mesh *m, size_t f, const gs_view *v, double *h0, double *gx, double *gy)
{
    gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
    gs_vec3 n = gs_v3_unit(gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(c, a)));
    double nx = gs_v3_dot(n, v->ex), ny = gs_v3_dot(n, v->ey), nz = gs_v3_dot(n, v->ez);
    if (fabs(nz) < EF_MIN_NZ)
        return 0;
    *h0 = gs_v3_dot(n, a) / nz;
    *gx = -nx / nz;
    *gy = -ny / nz;
    return 1;
}

static double plane_at(const ef_plane *p, double x, double y) { return p->h0 + p->gx * x + p->gy * y; }

static ef_plane face_plane(const gs_mesh *m, size_t f, const gs_view *v)
{
    ef_plane pl = {0, 0, 0, 0, (int32_t)f};
    pl.ok = gs_edgefix_face_plane(m, f, v, &pl.h0, &pl.gx, &pl.gy);
    return pl;
}

int gs_edgefix_clip_half(double *poly, int n, double a, double b, double c)
{
    double out[2 * (GS_EDGEFIX_MAXV + 4)];
    int i, k = 0;
    for (i = 0; i < n; i++) {
        const double *p = poly + 2 * i, *q = poly + 2 * ((i + 1) % n);
        double dp = a * p[0] + b * p[1] + c, dq = a * q[0] + b * q[1] + c;
        if (dp >= 0 && k < GS_EDGEFIX_MAXV + 3) {
            out[2 * k] = p[0];
            out[2 * k + 1] = p[1];
            k++;
        }
        if ((dp >= 0) != (dq >= 0) && k < GS_EDGEFIX_MAXV + 3) {
            double t = dp / (dp - dq);
            out[2 * k] = p[0] + t * (q[0] - p[0]);
            out[2 * k + 1] = p[1] + t * (q[1] - p[1]);
            k++;
        }
    }
    if (k > GS_EDGEFIX_MAXV)
        k = 0; /* cannot happen for a square cut by three lines (at most 7 vertices) */
    memcpy(poly, out, sizeof(double) * 2 * k);
    return k;
}

gs_status gs_edgefix_push(gs_edgefix *ef, size_t *cap, const double *poly, int nv, double h0, double gx, double gy,
                          double sign, int32_t face, gs_err *err)
{
    double cx = 0, cy = 0, area = 0;
    size_t i;
    int k;
    /* centroid and area (shoelace) */
    for (k = 0; k < nv; k++) {
        const double *p = poly + 2 * k, *q = poly + 2 * ((k + 1) % nv);
        double cr = p[0] * q[1] - q[0] * p[1];
        area += cr;
        cx += (p[0] + q[0]) * cr;
        cy += (p[1] + q[1]) * cr;
    }
    if (fabs(area) < 1e-300)
        return GS_OK;
    cx /= 3 * area;
    cy /= 3 * area;
    area *= 0.5;
    if (ef->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 256;
#define GROW(field, per)                                                                 \
    do {                                                                                 \
        void *q_ = realloc(ef->field, nc * (per) * sizeof *ef->field);                   \
        if (!q_)                                                                         \
            return gs_err_set(err, GS_ERR_NOMEM, "edge correction: out of memory");     \
        ef->field = q_;                                                                  \
    } while (0)
        GROW(xy, 2 * GS_EDGEFIX_MAXV);
        GROW(nv, 1);
        GROW(cx, 1);
        GROW(cy, 1);
        GROW(h0, 1);
        GROW(gx, 1);
        GROW(gy, 1);
        GROW(area, 1);
        GROW(sign, 1);
        GROW(face, 1);
#undef GROW
        *cap = nc;
    }
    i = ef->n++;
    /* store CCW */
    for (k = 0; k < nv; k++) {
        int src = area > 0 ? k : nv - 1 - k;
        ef->xy[i * 2 * GS_EDGEFIX_MAXV + 2 * k] = poly[2 * src] - cx;
        ef->xy[i * 2 * GS_EDGEFIX_MAXV + 2 * k + 1] = poly[2 * src + 1] - cy;
    }
    ef->nv[i] = (unsigned char)nv;
    ef->cx[i] = cx;
    ef->cy[i] = cy;
    ef->h0[i] = h0 + gx * cx + gy * cy;
    ef->gx[i] = gx;
    ef->gy[i] = gy;
    ef->area[i] = fabs(area);
    ef->sign[i] = sign;
    ef->face[i] = face;
    return GS_OK;
}

static gs_status push(gs_edgefix *ef, size_t *cap, const double *poly, int nv, const ef_plane *pl, double sign,
                      gs_err *err)
{
    return gs_edgefix_push(ef, cap, poly, nv, pl->h0, pl->gx, pl->gy, sign, pl->face, err);
}

double gs_edgefix_side(const double a[2], const double b[2], double x, double y)
{
    return (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]);
}

double gs_edgefix_face_side(const gs_mesh *m, size_t f, const gs_view *v, const double a[2], const double b[2])
{
    double best = 0;
    int c;
    for (c = 0; c < 3; c++) {
        gs_vec3 p = m->pos[m->tri[f][c]];
        double sd = gs_edgefix_side(a, b, gs_v3_dot(p, v->ex), gs_v3_dot(p, v->ey));
        if (fabs(sd) > fabs(best))
            best = sd;
    }
    return best;
}

gs_status gs_edgefix_extract(gs_edgefix *ef, const gs_mesh *m, const gs_view *v, const gs_frame *fb, gs_err *err)
{
    size_t e, cap = 0;
    double D = v->pixel_m, zstep = (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb);
    gs_edgefix_release(ef);
    for (e = 0; e < m->nedges; e++) {
        const gs_edge *ed = &m->edges[e];
        int nf = ed->face[1] >= 0 ? 2 : 1, k, fside[2], only = -1;
        ef_plane pl[2];
        double A[2], B[2], len, ix0, ix1, iy0, iy1;
        long i, j, i0, i1, j0, j1;
        gs_vec3 pa = m->pos[ed->v[0]], pb = m->pos[ed->v[1]];
        A[0] = gs_v3_dot(pa, v->ex);
        A[1] = gs_v3_dot(pa, v->ey);
        B[0] = gs_v3_dot(pb, v->ex);
        B[1] = gs_v3_dot(pb, v->ey);
        len = hypot(B[0] - A[0], B[1] - A[1]);
        if (!(len > 1e-6 * D))
            continue;
        for (k = 0; k < nf; k++) {
            size_t f = (size_t)ed->face[k];
            double best = gs_edgefix_face_side(m, f, v, A, B);
            pl[k] = face_plane(m, f, v);
            fside[k] = best > 0 ? 1 : -1;
            if (best == 0)
                pl[k].ok = 0;
        }
        if (nf == 2 && fside[0] == fside[1]) {
            /* a fold (silhouette crease): only the nearer face shows at the edge */
            double mx = 0.5 * (A[0] + B[0]), my = 0.5 * (A[1] + B[1]);
            double nx = -(B[1] - A[1]) / len * fside[0] * D, ny = (B[0] - A[0]) / len * fside[0] * D;
            if (!pl[0].ok && !pl[1].ok)
                continue;
            if (!pl[1].ok || (pl[0].ok && plane_at(&pl[0], mx + nx, my + ny) >= plane_at(&pl[1], mx + nx, my + ny)))
                only = 0;
            else
                only = 1;
            nf = 1;
            if (only == 1) {
                pl[0] = pl[1];
                fside[0] = fside[1];
            }
        }
        if (!pl[0].ok && (nf == 1 || !pl[1].ok))
            continue;
        ix0 = fmin(A[0], B[0]);
        ix1 = fmax(A[0], B[0]);
        iy0 = fmin(A[1], B[1]);
        iy1 = fmax(A[1], B[1]);
        i0 = (long)floor((ix0 - v->x0_m) / D) - 1;
        i1 = (long)floor((ix1 - v->x0_m) / D) + 1;
        j0 = (long)floor((iy0 - v->y0_m) / D) - 1;
        j1 = (long)floor((iy1 - v->y0_m) / D) + 1;
        if (i0 < 0) i0 = 0;
        if (j0 < 0) j0 = 0;
        if (i1 >= fb->width) i1 = fb->width - 1;
        if (j1 >= fb->height) j1 = fb->height - 1;
        for (j = j0; j <= j1; j++)
            for (i = i0; i <= i1; i++) {
                double x0 = v->x0_m + i * D, y0 = v->y0_m + j * D, xc = x0 + 0.5 * D, yc = y0 + 0.5 * D;
                double s1 = gs_edgefix_side(A, B, x0, y0), s2 = gs_edgefix_side(A, B, x0 + D, y0);
                double s3 = gs_edgefix_side(A, B, x0 + D, y0 + D), s4 = gs_edgefix_side(A, B, x0, y0 + D);
                double tx = (B[0] - A[0]) / len, ty = (B[1] - A[1]) / len, sc = gs_edgefix_side(A, B, xc, yc);
                size_t p = (size_t)j * fb->width + (size_t)i;
                int owner = -1, covered = gs_frame_covered(fb, p);
                double hp = covered ? gs_view_height(v, fb, fb->z[p]) : 0;
                double poly[2 * (GS_EDGEFIX_MAXV + 4)];
                int n, want_side;
                gs_status st;
                if ((s1 > 0 && s2 > 0 && s3 > 0 && s4 > 0) || (s1 < 0 && s2 < 0 && s3 < 0 && s4 < 0))
                    continue;
                (void)sc;
                for (k = 0; k < nf; k++) {
                    double tol;
                    if (!pl[k].ok || !covered)
                        continue;
                    tol = EF_TOL_STEPS * zstep + EF_TOL_PIXEL * D * (1 + hypot(pl[k].gx, pl[k].gy));
                    if (fabs(hp - plane_at(&pl[k], xc, yc)) <= tol)
                        owner = k;
                }
                if (covered && owner < 0) {
                    /* shown by something else: hidden here if nearer, else left alone */
                    continue;
                }
                /* the pixel square, clipped to the edge's slab */
                poly[0] = x0, poly[1] = y0, poly[2] = x0 + D, poly[3] = y0;
                poly[4] = x0 + D, poly[5] = y0 + D, poly[6] = x0, poly[7] = y0 + D;
                n = gs_edgefix_clip_half(poly, 4, tx, ty, -(tx * A[0] + ty * A[1]));
                n = gs_edgefix_clip_half(poly, n, -tx, -ty, tx * B[0] + ty * B[1]);
                if (n < 3)
                    continue;
                if (owner < 0) {
                    /* uncovered: add the face's part of the pixel (boundary edges only; across a
                     * crease both sides are normally covered) */
                    if (nf != 1)
                        continue;
                    want_side = fside[0];
                    {
                        double nxl = -(B[1] - A[1]) * want_side, nyl = (B[0] - A[0]) * want_side;
                        n = gs_edgefix_clip_half(poly, n, nxl, nyl, -(nxl * A[0] + nyl * A[1]));
                    }
                    if (n >= 3 && (st = push(ef, &cap, poly, n, &pl[0], +1.0, err)))
                        return st;
                    continue;
                }
                /* owned by face `owner`: the part on the other side is not the owner's */
                want_side = -fside[owner];
                {
                    double nxl = -(B[1] - A[1]) * want_side, nyl = (B[0] - A[0]) * want_side;
                    n = gs_edgefix_clip_half(poly, n, nxl, nyl, -(nxl * A[0] + nyl * A[1]));
                }
                if (n < 3)
                    continue;
                if ((st = push(ef, &cap, poly, n, &pl[owner], -1.0, err)))
                    return st;
                if (nf == 2 && pl[1 - owner].ok && (st = push(ef, &cap, poly, n, &pl[1 - owner], +1.0, err)))
                    return st;
            }
    }
    return GS_OK;
}

double complex gs_edgefix_term(const gs_edgefix *ef, double freq_hz, size_t i)
{
    double k2 = 4.0 * GS_PI * freq_hz / GS_C0;
    return cexp(I * k2 * ef->h0[i]) * gs_edgefix_poly(ef, i, k2 * ef->gx[i], k2 * ef->gy[i]);
}

double complex gs_edgefix_poly(const gs_edgefix *ef, size_t i, double ax, double ay)
{
    const double *xy = ef->xy + i * 2 * GS_EDGEFIX_MAXV;
    double a2 = ax * ax + ay * ay, diam2 = 0;
    double complex sum = 0;
    int nv = ef->nv[i], v;
    for (v = 0; v < nv; v++) {
        double d2 = xy[2 * v] * xy[2 * v] + xy[2 * v + 1] * xy[2 * v + 1];
        if (d2 > diam2)
            diam2 = d2;
    }
    if (a2 * diam2 < 1e-8) {
        sum = ef->area[i];
    } else {
        /* divergence theorem: integral of e^{j a.x} = sum over edges (a . n_i) L_i / (j |a|^2)
         * e^{j a.m_i} sinc(a . e_i / 2), n_i L_i = (e_y, -e_x) for a CCW polygon */
        for (v = 0; v < nv; v++) {
            const double *p = xy + 2 * v, *q = xy + 2 * ((v + 1) % nv);
            double ex = q[0] - p[0], ey = q[1] - p[1], mx = 0.5 * (p[0] + q[0]), my = 0.5 * (p[1] + q[1]);
            double an = ax * ey - ay * ex, u = 0.5 * (ax * ex + ay * ey);
            double sn = fabs(u) < 1e-4 ? 1.0 - u * u / 6.0 : sin(u) / u;
            sum += an * sn * cexp(I * (ax * mx + ay * my));
        }
        sum /= I * a2;
    }
    return ef->sign[i] * sum;
}

void gs_edgefix_integral(const gs_edgefix *ef, const double *freq_hz, size_t nfreq, double complex *I_acc)
{
    size_t f, i;
    for (f = 0; f < nfreq; f++) {
        double complex acc = 0;
        for (i = 0; i < ef->n; i++)
            acc += gs_edgefix_term(ef, freq_hz[f], i);
        I_acc[f] += acc;
    }
}

void gs_edgefix_drop_faces(gs_edgefix *ef, const unsigned char *drop)
{
    size_t i, n = 0;
    for (i = 0; i < ef->n; i++) {
        if (ef->face[i] >= 0 && drop[ef->face[i]])
            continue;
        if (n != i) {
            memcpy(ef->xy + n * 2 * GS_EDGEFIX_MAXV, ef->xy + i * 2 * GS_EDGEFIX_MAXV, 2 * GS_EDGEFIX_MAXV * sizeof *ef->xy);
            ef->nv[n] = ef->nv[i];
            ef->cx[n] = ef->cx[i];
            ef->cy[n] = ef->cy[i];
            ef->h0[n] = ef->h0[i];
            ef->gx[n] = ef->gx[i];
            ef->gy[n] = ef->gy[i];
            ef->area[n] = ef->area[i];
            ef->sign[n] = ef->sign[i];
            ef->face[n] = ef->face[i];
        }
        n++;
    }
    ef->n = n;
}
