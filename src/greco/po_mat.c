/*
 * Physical optics with materials: the polarimetric pixel sum (include/grecosim/greco.h,
 * "materials"; docs/conventions.md, "Materials").
 *
 * For a surface element with unit normal n lit by a plane wave from r, the PO currents of the
 * total (incident + locally reflected) field, J = n x (H_i + H_r) and M = -n x (E_i + E_r) (for a
 * resistive sheet J = n x (H_above - H_below), M = 0), radiate back toward r the field
 *     e_p . E_s = -j k/(4 pi R) e^{-jkR} sum over the surface of 2 (n . r) W_pq e^{j 2 k r.x} dS,
 *     W = -(Gamma_TE s s^T + Gamma_TM p p^T),  s = unit(n x r), p = r x s,
 * in the local TE/TM basis diag(-Gamma_TE, -Gamma_TM): a TE (TM) incident wave scatters back
 * TE (TM) only, by symmetry of the plane of incidence; PEC (Gamma = -1) gives W = I and the PEC
 * chain's S = -j (2 sqrt(pi)/lambda) I.  W is symmetric (S_HV = S_VH) and does not depend on the
 * frequency, so each pixel's weights are computed once per frame and the three sums VV, HH, HV
 * are taken per frequency with the PEC chain's pixel terms (bit for bit the same when W = I).
 *
 * Silhouette term: the PEC term comes from the endpoint integral, per unit length of contour,
 * (1/R) integral_0^inf s e^{j 2 k s} ds = -1/(4 k^2 R) (s the height below the silhouette, c =
 * n . r = s/R).  With a material the integrand carries W(c = s/R); turning the path to s = j t /
 * (2k) (W is analytic and bounded where Re c, Im c >= 0 for a passive material) gives
 *     -1/(4 k^2 R) integral_0^inf t e^{-t} W(j t / (2 k R)) dt,
 * taken by an 8-point Gauss-Laguerre rule: the term of the PEC chain times that mean of W
 * (exact to all orders of the endpoint expansion; W(0) in the limit k R |eta| >> 1, the PEC
 * value where k R |eta| << 1).  Sub-pixel edge polygons lie in a face's plane: weighted by W
 * at that plane's normal with the face's material.
 */
#include "grecosim/greco.h"
#include "grecosim/idpass.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct gs_po_mat {
    const gs_mesh *mesh;
    int nclass;                /* distinct materials among the faces */
    gs_material *cls;          /* nclass materials */
    uint16_t *face_class;      /* mesh->nfaces classes */
    gs_idpass ip;              /* the ID pass (nclass > 1) */
    double complex *w;         /* 3 weights (VV, HH, HV) per covered pixel */
    size_t wcap;
    double complex *ew;        /* 3 weights per edge polygon */
    size_t ewcap;
    double lt[GS_PO_MAT_LAGUERRE], lw[GS_PO_MAT_LAGUERRE];
};

void gs_po_mat_laguerre(int n, double *t, double *w)
{
    /* generalised Gauss-Laguerre, alpha = 1: Newton on L_n^(1) from the usual starting guesses
     * (Numerical Recipes' gaulag), weights Gamma(n + alpha) / (Gamma(n) n L_n' L_{n-1}) */
    const double alf = 1.0;
    double z = 0, sum = 0;
    int i, j, it;
    for (i = 0; i < n; i++) {
        double p1 = 1, p2 = 0, p3, pp = 1, z1;
        if (i == 0)
            z = (1.0 + alf) * (3.0 + 0.92 * alf) / (1.0 + 2.4 * n + 1.8 * alf);
        else if (i == 1)
            z += (15.0 + 6.25 * alf) / (1.0 + 0.9 * alf + 2.5 * n);
        else {
            double ai = i - 1;
            z += ((1.0 + 2.55 * ai) / (1.9 * ai) + 1.26 * ai * alf / (1.0 + 3.5 * ai)) * (z - t[i - 2]) /
                 (1.0 + 0.3 * alf);
        }
        for (it = 0; it < 100; it++) {
            p1 = 1.0;
            p2 = 0.0;
            for (j = 1; j <= n; j++) {
                p3 = p2;
                p2 = p1;
                p1 = ((2 * j - 1 + alf - z) * p2 - (j - 1 + alf) * p3) / j;
            }
            pp = (n * p1 - (n + alf) * p2) / z;
            z1 = z;
            z = z1 - p1 / pp;
            if (fabs(z - z1) <= 1e-14 * fabs(z))
                break;
        }
        t[i] = z;
        w[i] = -exp(lgamma(alf + n) - lgamma((double)n)) / (pp * n * p2);
        sum += w[i];
    }
    for (i = 0; i < n; i++)
        w[i] /= sum;
}

static int same_material(const gs_material *a, const gs_material *b)
{
    if (a->kind != b->kind)
        return 0;
    if (a->kind == GS_MAT_IMPEDANCE)
        return a->eta == b->eta;
    if (a->kind == GS_MAT_RESISTIVE)
        return a->rs == b->rs;
    return 1;
}

gs_status gs_po_mat_open(gs_po_mat **out, const gs_mesh *mesh, const gs_material *mats, gs_err *err)
{
    gs_po_mat *pm = calloc(1, sizeof *pm);
    size_t f, nm = mesh->nmats ? mesh->nmats : 1, k;
    int *map = NULL;
    *out = NULL;
    if (!pm)
        return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory");
    gs_idpass_init(&pm->ip);
    pm->mesh = mesh;
    pm->cls = malloc(nm * sizeof *pm->cls);
    pm->face_class = malloc((mesh->nfaces ? mesh->nfaces : 1) * sizeof *pm->face_class);
    map = malloc(nm * sizeof *map);
    if (!pm->cls || !pm->face_class || !map) {
        free(map);
        gs_po_mat_close(pm);
        return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory");
    }
    for (k = 0; k < nm; k++)
        map[k] = -1;
    for (f = 0; f < mesh->nfaces; f++) {
        size_t id = mesh->mat ? mesh->mat[f] : 0;
        if (id >= nm)
            id = 0;
        if (map[id] < 0) {
            int c;
            for (c = 0; c < pm->nclass; c++)
                if (same_material(&pm->cls[c], &mats[id]))
                    break;
            if (c == pm->nclass)
                pm->cls[pm->nclass++] = mats[id];
            map[id] = c;
        }
        pm->face_class[f] = (uint16_t)map[id];
    }
    if (pm->nclass == 0) {
        pm->cls[0].kind = GS_MAT_PEC;
        pm->nclass = 1;
    }
    free(map);
    gs_po_mat_laguerre(GS_PO_MAT_LAGUERRE, pm->lt, pm->lw);
    *out = pm;
    return GS_OK;
}

void gs_po_mat_close(gs_po_mat *pm)
{
    if (!pm)
        return;
    gs_idpass_release(&pm->ip);
    free(pm->cls);
    free(pm->face_class);
    free(pm->w);
    free(pm->ew);
    free(pm);
}

int gs_po_mat_classes(const gs_po_mat *pm) { return pm->nclass; }

void gs_po_mat_id_stats(const gs_po_mat *pm, gs_render_stats *rs)
{
    if (pm->nclass > 1)
        *rs = pm->ip.stats;
    else
        memset(rs, 0, sizeof *rs);
}

static gs_status grow(double complex **a, size_t *cap, size_t n, gs_err *err)
{
    double complex *p;
    if (n <= *cap)
        return GS_OK;
    p = realloc(*a, 3 * n * sizeof *p);
    if (!p)
        return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory for %zu weights", n);
    *a = p;
    *cap = n;
    return GS_OK;
}

/* The same sinc as po.c's (the PEC chain's pixel terms, bit for bit). */
static double sinc(double u)
{
    if (fabs(u) < 1e-4)
        return 1.0 - u * u / 6.0;
    return sin(u) / u;
}

gs_status gs_po_mat_aspect(gs_po_mat *pm, const gs_machine *mach, gs_renderer_fn render, const gs_view *v,
                           const gs_frame *fb, const gs_po_frame *pf, gs_quad quad, const gs_rim *rim,
                           const gs_edgefix *ef, const double *freq_hz, size_t nfreq, gs_rcs_row *rows,
                           gs_err *err)
{
    size_t i, f;
    double d2 = pf->pixel_m * pf->pixel_m;
    gs_status st;

    if (pm->nclass > 1 && (st = gs_idpass_render(&pm->ip, mach, pm->mesh, pm->face_class, pm->nclass, v, render, err)))
        return st;
    if (pm->nclass > 1 && (pm->ip.fb.width != fb->width || pm->ip.fb.height != fb->height))
        return gs_err_set(err, GS_ERR_INTERNAL, "material ID pass: frame %dx%d, GRECO frame %dx%d", pm->ip.fb.width,
                          pm->ip.fb.height, fb->width, fb->height);
    if ((st = grow(&pm->w, &pm->wcap, pf->n, err)))
        return st;
    for (i = 0; i < pf->n; i++) {
        int c = 0;
        double n[3];
        if (pm->nclass > 1 && (c = gs_idpass_class(&pm->ip, pf->pix[i])) < 0)
            return gs_err_set(err, GS_ERR_INTERNAL,
                              "material ID pass: pixel %zu is covered in the GRECO frame but has no material code",
                              pf->pix[i]);
        gs_hw_decode_normal(fb, pf->pix[i], n);
        gs_material_po_weight(&pm->cls[c], n, pm->w + 3 * i);
    }
    if (ef) {
        if ((st = grow(&pm->ew, &pm->ewcap, ef->n, err)))
            return st;
        for (i = 0; i < ef->n; i++) {
            double n[3], len = sqrt(1.0 + ef->gx[i] * ef->gx[i] + ef->gy[i] * ef->gy[i]);
            int32_t fc = ef->face[i];
            const gs_material *m = &pm->cls[fc >= 0 && (size_t)fc < pm->mesh->nfaces ? pm->face_class[fc] : 0];
            /* h = h0 + gx x + gy y: the plane's normal toward the radar is (-gx, -gy, 1) */
            n[0] = -ef->gx[i] / len;
            n[1] = -ef->gy[i] / len;
            n[2] = 1.0 / len;
            gs_material_po_weight(m, n, pm->ew + 3 * i);
        }
    }
    for (f = 0; f < nfreq; f++) {
        double k = 2.0 * GS_PI * freq_hz[f] / GS_C0, kd = k * pf->pixel_m, lambda = GS_C0 / freq_hz[f];
        double acc[6] = {0, 0, 0, 0, 0, 0}; /* re, im of VV, HH, HV */
        double complex Ipq[3], co;
        int q;
        for (i = 0; i < pf->n; i++) {
            double ph = 2.0 * k * pf->h_m[i];
            double w = quad == GS_QUAD_SINC ? sinc(kd * pf->sx[i]) * sinc(kd * pf->sy[i]) : 1.0;
            double t, u;
            const double complex *W = pm->w + 3 * i;
            if (pf->has_w)
                w *= pf->w[i];
            t = w * cos(ph);
            u = w * sin(ph);
            for (q = 0; q < 3; q++) {
                double wr = creal(W[q]), wi = cimag(W[q]);
                acc[2 * q] += wr * t - wi * u;
                acc[2 * q + 1] += wr * u + wi * t;
            }
        }
        for (q = 0; q < 3; q++)
            Ipq[q] = d2 * (acc[2 * q] + I * acc[2 * q + 1]);
        if (rim) {
            double complex racc[3] = {0, 0, 0};
            size_t s;
            for (s = 0; s < rim->n; s++) {
                double complex term = gs_rim_term(rim, freq_hz[f], s), W[3] = {1, 1, 0};
                int32_t fc = rim->face[s];
                const gs_material *m = &pm->cls[fc >= 0 && (size_t)fc < pm->mesh->nfaces ? pm->face_class[fc] : 0];
                if (!gs_material_is_pec(m)) {
                    int g;
                    W[0] = W[1] = W[2] = 0;
                    for (g = 0; g < GS_PO_MAT_LAGUERRE; g++) {
                        double complex Wg[3], c = I * pm->lt[g] * rim->kap[s] / (2.0 * k);
                        gs_material_po_weight_c(m, c, rim->ox[s], rim->oy[s], Wg);
                        for (q = 0; q < 3; q++)
                            W[q] += pm->lw[g] * Wg[q];
                    }
                }
                for (q = 0; q < 3; q++)
                    racc[q] += W[q] * term;
            }
            for (q = 0; q < 3; q++)
                Ipq[q] += racc[q];
        }
        if (ef) {
            double complex eacc[3] = {0, 0, 0};
            for (i = 0; i < ef->n; i++) {
                double complex term = gs_edgefix_term(ef, freq_hz[f], i);
                for (q = 0; q < 3; q++)
                    eacc[q] += pm->ew[3 * i + (size_t)q] * term;
            }
            for (q = 0; q < 3; q++)
                Ipq[q] += eacc[q];
        }
        co = -I * (2.0 * sqrt(GS_PI) / lambda);
        rows[f].S.s[GS_POL_VV] = co * Ipq[0];
        rows[f].S.s[GS_POL_HH] = co * Ipq[1];
        rows[f].S.s[GS_POL_HV] = co * Ipq[2];
        rows[f].S.s[GS_POL_VH] = co * Ipq[2];
    }
    return GS_OK;
}
