/*
 * Second-order (double) edge diffraction across flat faces, monostatic: the wave that one
 * boundary edge of a planar face diffracts along the face to the opposite, parallel edge, which
 * diffracts it back to the radar (both orders).  Formula, normalisation and sources in
 * include/grecosim/mec.h (the block "second-order (double) edge diffraction"): two-dimensional
 * GTD with Keller's half-plane coefficients (Kouyoumjian-Pathak form), the 1/2 grazing factor and
 * cylindrical spreading across the face, as R. A. Ross (IEEE Trans. AP-14(3), 1966) used for
 * rectangular plates.
 *
 * Per aspect: every pair of boundary edges whose faces are coplanar, whose directions are
 * parallel and whose into-face directions point at each other gets its coefficients; their
 * common length (the overlap of the two edges along t) is sampled like the first-order edges,
 * a sample kept when the points on both edges are visible (the first-order z-buffer rule), and
 * runs of kept samples become pieces integrated with the linear phase (a sinc).
 */
#include "grecosim/mec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Coplanarity: the second edge's points within this fraction of the distance across. */
#define MEC2_PLANE_TOL 1e-3
/* An overlap is cut into at most this many samples. */
#define MEC2_MAX_SAMPLES 1000000

void gs_mec2_init(gs_mec2 *mec2) { memset(mec2, 0, sizeof *mec2); }

void gs_mec2_release(gs_mec2 *mec2)
{
    free(mec2->h_m);
    free(mec2->dh_m);
    free(mec2->wt_m);
    free(mec2->w);
    gs_mec2_init(mec2);
}

int gs_mec2_pair_coeffs(gs_vec3 t, gs_vec3 n, double w_perp_m, double theta_rad, double phi_rad, double w[3],
                        double *wt_m)
{
    gs_vec3 r = gs_radar_dir(theta_rad, phi_rad), V = gs_theta_hat(theta_rad, phi_rad), H = gs_phi_hat(theta_rad, phi_rad);
    gs_vec3 rt;
    double tv = gs_v3_dot(t, V), th = gs_v3_dot(t, H), sb2 = tv * tv + th * th, sb, sphi, c;

    w[0] = w[1] = w[2] = 0.0;
    *wt_m = 0.0;
    sb = sqrt(sb2);
    if (!(sb >= GS_MEC_MIN_SINB) || !(w_perp_m > 0))
        return 0;
    rt = gs_v3_sub(r, gs_v3_scale(t, gs_v3_dot(r, t)));
    sphi = fabs(gs_v3_dot(rt, n)) / sb;
    if (!(sphi >= GS_MEC2_MIN_SINPHI))
        return 0;
    c = sqrt(2.0) / GS_PI / sphi / sb2;
    w[0] = th * th * c;
    w[1] = tv * tv * c;
    w[2] = -tv * th * c;
    *wt_m = w_perp_m * sb;
    return 1;
}

static gs_status push(gs_mec2 *q, double h, double dh, double wt, const double w[3], double len, gs_err *err)
{
    if (q->n == q->cap) {
        size_t nc = q->cap ? 2 * q->cap : 64;
        double *a = realloc(q->h_m, nc * sizeof *a), *b = NULL, *c = NULL, *d = NULL;
        if (a)
            q->h_m = a;
        if (a && (b = realloc(q->dh_m, nc * sizeof *b)))
            q->dh_m = b;
        if (b && (c = realloc(q->wt_m, nc * sizeof *c)))
            q->wt_m = c;
        if (c && (d = realloc(q->w, 3 * nc * sizeof *d)))
            q->w = d;
        if (!d)
            return gs_err_set(err, GS_ERR_NOMEM, "double diffraction: out of memory");
        q->cap = nc;
    }
    q->h_m[q->n] = h;
    q->dh_m[q->n] = dh;
    q->wt_m[q->n] = wt;
    q->w[3 * q->n] = w[0] * len;
    q->w[3 * q->n + 1] = w[1] * len;
    q->w[3 * q->n + 2] = w[2] * len;
    q->n++;
    return GS_OK;
}

/* Unit vector normal to t from a toward face f's centroid (into the face); 0 if degenerate. */
static int into_face(const gs_mesh *m, int32_t f, gs_vec3 a, gs_vec3 t, gs_vec3 *d)
{
    const uint32_t *tri = m->tri[f];
    gs_vec3 c = gs_v3_scale(gs_v3_add(gs_v3_add(m->pos[tri[0]], m->pos[tri[1]]), m->pos[tri[2]]), 1.0 / 3.0);
    gs_vec3 q = gs_v3_sub(c, a);
    q = gs_v3_sub(q, gs_v3_scale(t, gs_v3_dot(q, t)));
    if (!(gs_v3_norm(q) > 0))
        return 0;
    *d = gs_v3_unit(q);
    return 1;
}

/* 1 if face f is PEC (mats NULL: every face). */
static int face_pec(const gs_mesh *m, const gs_material *mats, int32_t f)
{
    return !mats || mats[m->mat ? m->mat[f] : 0].kind == GS_MAT_PEC;
}

gs_status gs_mec2_extract(gs_mec2 *mec2, const gs_mesh *m, const gs_material *mats, const gs_view *v, const gs_frame *fb,
                          double freq_max_hz, gs_err *err)
{
    double step, cpar = cos(GS_MEC2_PARALLEL_RAD);
    size_t e1, e2;
    gs_status st;

    mec2->n = 0;
    mec2->pairs = 0;
    if (!(freq_max_hz > 0))
        return gs_err_set(err, GS_ERR_ARG, "double diffraction: frequency %g Hz is not positive", freq_max_hz);
    step = GS_MEC_SAMPLE_LAMBDA * GS_C0 / freq_max_hz;
    if (v->pixel_m < step)
        step = v->pixel_m;
    for (e1 = 0; e1 < m->nedges; e1++) {
        const gs_edge *a = &m->edges[e1];
        gs_vec3 a0 = m->pos[a->v[0]], a1 = m->pos[a->v[1]], t, na, da;
        double La = gs_v3_norm(gs_v3_sub(a1, a0));
        if (a->face[0] < 0 || a->face[1] >= 0 || !(La > 0) || !face_pec(m, mats, a->face[0]))
            continue;
        t = gs_v3_scale(gs_v3_sub(a1, a0), 1.0 / La);
        na = gs_mesh_face_normal(m, (size_t)a->face[0]);
        if (!into_face(m, a->face[0], a0, t, &da))
            continue;
        for (e2 = e1 + 1; e2 < m->nedges; e2++) {
            const gs_edge *b = &m->edges[e2];
            gs_vec3 b0 = m->pos[b->v[0]], b1 = m->pos[b->v[1]], tb, nb, db, q, qp;
            double Lb = gs_v3_norm(gs_v3_sub(b1, b0)), u0, u1, wp, w[3], wt;
            long ns, i, run = -1;
            if (b->face[0] < 0 || b->face[1] >= 0 || !(Lb > 0) || !face_pec(m, mats, b->face[0]))
                continue;
            tb = gs_v3_scale(gs_v3_sub(b1, b0), 1.0 / Lb);
            if (fabs(gs_v3_dot(t, tb)) < cpar)
                continue;
            nb = gs_mesh_face_normal(m, (size_t)b->face[0]);
            if (fabs(gs_v3_dot(na, nb)) < cpar)
                continue;
            q = gs_v3_sub(b0, a0);
            qp = gs_v3_sub(q, gs_v3_scale(t, gs_v3_dot(q, t))); /* across, a to b */
            wp = gs_v3_dot(qp, da);
            if (!(wp > 0) || fabs(gs_v3_dot(qp, na)) > MEC2_PLANE_TOL * wp ||
                fabs(gs_v3_dot(gs_v3_sub(b1, a0), na)) > MEC2_PLANE_TOL * wp)
                continue;
            if (!into_face(m, b->face[0], b0, tb, &db) || gs_v3_dot(db, da) > -cpar)
                continue;
            u0 = gs_v3_dot(gs_v3_sub(b0, a0), t);
            u1 = gs_v3_dot(gs_v3_sub(b1, a0), t);
            if (u0 > u1) {
                double s = u0;
                u0 = u1;
                u1 = s;
            }
            if (u0 < 0)
                u0 = 0;
            if (u1 > La)
                u1 = La;
            if (!(u1 > u0))
                continue;
            if (!gs_mec2_pair_coeffs(t, na, wp, v->theta_rad, v->phi_rad, w, &wt))
                continue;
            mec2->pairs++;
            ns = (long)ceil((u1 - u0) / step);
            if (ns < 1)
                ns = 1;
            if (ns > MEC2_MAX_SAMPLES)
                ns = MEC2_MAX_SAMPLES;
            for (i = 0; i < ns; i++) {
                gs_vec3 x1 = gs_v3_add(a0, gs_v3_scale(t, u0 + (u1 - u0) * (i + 0.5) / ns)), x2 = gs_v3_add(x1, qp);
                int vis = gs_mec_point_visible(m, a->face[0], v, fb, x1) && gs_mec_point_visible(m, b->face[0], v, fb, x2);
                if (vis && run < 0)
                    run = i;
                if (run >= 0 && (!vis || i == ns - 1)) {
                    long end = vis ? i + 1 : i;
                    double s0 = u0 + (u1 - u0) * run / ns, s1 = u0 + (u1 - u0) * end / ns;
                    gs_vec3 p0 = gs_v3_add(a0, gs_v3_scale(t, s0)), p1 = gs_v3_add(a0, gs_v3_scale(t, s1));
                    double hq = 0.5 * gs_v3_dot(qp, v->ez);
                    double h0 = gs_v3_dot(p0, v->ez) + hq, h1 = gs_v3_dot(p1, v->ez) + hq;
                    if ((st = push(mec2, 0.5 * (h0 + h1), h1 - h0, wt, w, s1 - s0, err)))
                        return st;
                    run = -1;
                }
            }
        }
    }
    return GS_OK;
}

void gs_mec2_integral(const gs_mec2 *mec2, const double *freq_hz, size_t nfreq, double complex *acc)
{
    size_t f, i;
    for (f = 0; f < nfreq; f++) {
        double k = 2.0 * GS_PI * freq_hz[f] / GS_C0;
        double complex sv = 0, sh = 0, sx = 0;
        for (i = 0; i < mec2->n; i++) {
            double u = k * mec2->dh_m[i], q = fabs(u) < 1e-4 ? 1.0 - u * u / 6.0 : sin(u) / u;
            double kw = k * mec2->wt_m[i];
            double complex e = q / sqrt(kw) * cexp(I * (2.0 * k * mec2->h_m[i] + 0.75 * GS_PI - kw));
            const double *w = mec2->w + 3 * i;
            sv += w[0] * e;
            sh += w[1] * e;
            sx += w[2] * e;
        }
        acc[3 * f] += sv;
        acc[3 * f + 1] += sh;
        acc[3 * f + 2] += sx;
    }
}
