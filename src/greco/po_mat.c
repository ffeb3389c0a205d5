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
 *
 * Material boundaries that are no edge of the model are placed to sub-pixel accuracy (the part
 * of each crossed pixel on the other face's side, weighted by the difference of the weights),
 * and inside the silhouette band a pixel whose material differs from the one at the silhouette
 * keeps the part of its term that the window tapers away (see band_classes).
 */
#include "grecosim/greco.h"
#include "edgefix_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A material boundary: an edge shared by faces of two classes. */
typedef struct seam_edge {
    gs_vec3 a, b;              /* end points, m */
    int32_t face[2];
} seam_edge;

struct gs_po_mat {
    const gs_mesh *mesh;
    int nclass;                /* distinct materials among the faces */
    gs_material *cls;          /* nclass materials */
    uint16_t *face_class;      /* mesh->nfaces classes */
    const int16_t *idc;        /* this aspect's class per frame pixel, from the ID pass (nclass > 1) */
    double complex *w;         /* 3 weights (VV, HH, HV) per covered pixel */
    size_t wcap;
    double complex *ew;        /* 3 weights per edge polygon */
    size_t ewcap;
    double lt[GS_PO_MAT_LAGUERRE], lw[GS_PO_MAT_LAGUERRE];
    /* material boundaries that are no edge of the model (nclass > 1) */
    size_t nseam;
    seam_edge *seam;
    gs_edgefix sp;             /* this aspect's boundary correction polygons */
    size_t spcap;
    double complex *sw;        /* 3 weights per polygon */
    size_t swcap;
    const unsigned char *skip; /* mesh->nfaces: faces the facet term integrates (no seam polygons), or NULL */
    int *rimcls;               /* per frame pixel: the class at the silhouette its band ends in */
    int *order;                /* band pixels by increasing n_z */
    size_t rimcap;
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

/* ---- material boundaries to sub-pixel accuracy ----
 *
 * A boundary between two materials that is no edge of the model (edges are corrected by
 * gs_edgefix, each polygon with its face's weight) is left on the pixel grid by the ID pass: a
 * pixel takes the material of the face at its centre.  As gs_edgefix does for edges, every pixel
 * the boundary crosses gets the part on the other face's side, clipped to the boundary's slab,
 * integrated exactly over that face's plane with weight W(other) - W(pixel's), both at that
 * plane's normal. */

static gs_status grow(double complex **a, size_t *cap, size_t n, gs_err *err);

typedef struct half_edge {
    double key[6];             /* the end points, lexicographically ordered */
    int32_t face;
} half_edge;

static int cmp_vec(const gs_vec3 *a, const gs_vec3 *b)
{
    if (a->x != b->x)
        return a->x < b->x ? -1 : 1;
    if (a->y != b->y)
        return a->y < b->y ? -1 : 1;
    if (a->z != b->z)
        return a->z < b->z ? -1 : 1;
    return 0;
}

static int cmp_half(const void *pa, const void *pb)
{
    const half_edge *a = pa, *b = pb;
    int k;
    for (k = 0; k < 6; k++)
        if (a->key[k] != b->key[k])
            return a->key[k] < b->key[k] ? -1 : 1;
    return a->face < b->face ? -1 : a->face > b->face;
}

static int cmp_pair(const void *pa, const void *pb)
{
    const int32_t *a = pa, *b = pb;
    if (a[0] != b[0])
        return a[0] < b[0] ? -1 : 1;
    return a[1] < b[1] ? -1 : a[1] > b[1];
}

static gs_status find_seams(gs_po_mat *pm, gs_err *err)
{
    const gs_mesh *m = pm->mesh;
    size_t nh = 3 * m->nfaces, i, f, npair = 0, cap = 0;
    half_edge *h = malloc((nh ? nh : 1) * sizeof *h);
    int32_t(*pairs)[2] = malloc((m->nedges ? m->nedges : 1) * sizeof *pairs);
    if (!h || !pairs) {
        free(h);
        free(pairs);
        return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory");
    }
    /* the model's own two-face edges (creases): gs_edgefix corrects those */
    for (i = 0; i < m->nedges; i++)
        if (m->edges[i].face[1] >= 0) {
            int32_t a = m->edges[i].face[0], b = m->edges[i].face[1];
            pairs[npair][0] = a < b ? a : b;
            pairs[npair][1] = a < b ? b : a;
            npair++;
        }
    qsort(pairs, npair, sizeof *pairs, cmp_pair);
    for (f = 0; f < m->nfaces; f++) {
        int k;
        for (k = 0; k < 3; k++) {
            const gs_vec3 *p = &m->pos[m->tri[f][k]], *q = &m->pos[m->tri[f][(k + 1) % 3]];
            half_edge *e = &h[3 * f + (size_t)k];
            if (cmp_vec(p, q) > 0) {
                const gs_vec3 *t = p;
                p = q;
                q = t;
            }
            e->key[0] = p->x, e->key[1] = p->y, e->key[2] = p->z;
            e->key[3] = q->x, e->key[4] = q->y, e->key[5] = q->z;
            e->face = (int32_t)f;
        }
    }
    qsort(h, nh, sizeof *h, cmp_half);
    for (i = 0; i + 1 < nh; i++) {
        int32_t fa = h[i].face, fb = h[i + 1].face, key[2];
        if (memcmp(h[i].key, h[i + 1].key, sizeof h[i].key) != 0)
            continue;
        if (pm->face_class[fa] == pm->face_class[fb])
            continue;
        key[0] = fa < fb ? fa : fb;
        key[1] = fa < fb ? fb : fa;
        if (npair && bsearch(key, pairs, npair, sizeof *pairs, cmp_pair))
            continue;
        if (pm->nseam == cap) {
            size_t nc = cap ? 2 * cap : 64;
            seam_edge *ns = realloc(pm->seam, nc * sizeof *ns);
            if (!ns) {
                free(h);
                free(pairs);
                return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory");
            }
            pm->seam = ns;
            cap = nc;
        }
        pm->seam[pm->nseam].a = gs_v3(h[i].key[0], h[i].key[1], h[i].key[2]);
        pm->seam[pm->nseam].b = gs_v3(h[i].key[3], h[i].key[4], h[i].key[5]);
        pm->seam[pm->nseam].face[0] = fa;
        pm->seam[pm->nseam].face[1] = fb;
        pm->nseam++;
        i++; /* this pair is used */
    }
    free(h);
    free(pairs);
    return GS_OK;
}

/* Screen plane of face f (gs_edgefix_face_plane) and its unit normal toward the radar. */
static int face_plane(const gs_mesh *m, size_t f, const gs_view *v, double *h0, double *gx, double *gy, double n[3])
{
    double len;
    if (!gs_edgefix_face_plane(m, f, v, h0, gx, gy))
        return 0;
    len = sqrt(1 + *gx * *gx + *gy * *gy);
    n[0] = -*gx / len;
    n[1] = -*gy / len;
    n[2] = 1 / len;
    return 1;
}

/* A material-boundary polygon with its weight difference W (three polarisations). */
static gs_status seam_push(gs_po_mat *pm, const double *poly, int nv, double h0, double gx, double gy,
                           const double complex W[3], gs_err *err)
{
    size_t i = pm->sp.n;
    int k;
    gs_status st = gs_edgefix_push(&pm->sp, &pm->spcap, poly, nv, h0, gx, gy, 1.0, -1, err);
    if (st || pm->sp.n == i)
        return st;
    if ((st = grow(&pm->sw, &pm->swcap, pm->spcap, err)))
        return st;
    for (k = 0; k < 3; k++)
        pm->sw[3 * i + (size_t)k] = W[k];
    return GS_OK;
}

static gs_status seam_extract(gs_po_mat *pm, const gs_view *v, const gs_frame *fb, gs_err *err)
{
    const gs_mesh *m = pm->mesh;
    double D = v->pixel_m, zstep = (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb);
    size_t s;
    gs_status st;
    pm->sp.n = 0;
    for (s = 0; s < pm->nseam; s++) {
        const seam_edge *se = &pm->seam[s];
        double A[2], B[2], len, pl[2][3], nrm[2][3], tx, ty;
        int fside[2], ok[2], k, cls[2];
        long i, j, i0, i1, j0, j1;
        A[0] = gs_v3_dot(se->a, v->ex);
        A[1] = gs_v3_dot(se->a, v->ey);
        B[0] = gs_v3_dot(se->b, v->ex);
        B[1] = gs_v3_dot(se->b, v->ey);
        len = hypot(B[0] - A[0], B[1] - A[1]);
        if (!(len > 1e-6 * D))
            continue;
        tx = (B[0] - A[0]) / len;
        ty = (B[1] - A[1]) / len;
        for (k = 0; k < 2; k++) {
            size_t f = (size_t)se->face[k];
            cls[k] = pm->face_class[f];
            ok[k] = face_plane(m, f, v, &pl[k][0], &pl[k][1], &pl[k][2], nrm[k]);
            fside[k] = gs_edgefix_face_side(m, f, v, A, B) > 0 ? 1 : -1;
        }
        /* a fold seen edge-on or both faces on one side: no boundary in the image to place */
        if (!ok[0] || !ok[1] || fside[0] == fside[1])
            continue;
        i0 = (long)floor((fmin(A[0], B[0]) - v->x0_m) / D) - 1;
        i1 = (long)floor((fmax(A[0], B[0]) - v->x0_m) / D) + 1;
        j0 = (long)floor((fmin(A[1], B[1]) - v->y0_m) / D) - 1;
        j1 = (long)floor((fmax(A[1], B[1]) - v->y0_m) / D) + 1;
        if (i0 < 0)
            i0 = 0;
        if (j0 < 0)
            j0 = 0;
        if (i1 >= fb->width)
            i1 = fb->width - 1;
        if (j1 >= fb->height)
            j1 = fb->height - 1;
        for (j = j0; j <= j1; j++)
            for (i = i0; i <= i1; i++) {
                double x0 = v->x0_m + (double)i * D, y0 = v->y0_m + (double)j * D, xc = x0 + 0.5 * D, yc = y0 + 0.5 * D;
                double s1 = gs_edgefix_side(A, B, x0, y0), s2 = gs_edgefix_side(A, B, x0 + D, y0);
                double s3 = gs_edgefix_side(A, B, x0 + D, y0 + D), s4 = gs_edgefix_side(A, B, x0, y0 + D);
                size_t p = (size_t)j * (size_t)fb->width + (size_t)i;
                double poly[2 * (GS_EDGEFIX_MAXV + 4)], hp, tol, nxl, nyl;
                double complex Wo[3], Wp[3], dW[3];
                int owner, other, cp, n, q;
                if ((s1 > 0 && s2 > 0 && s3 > 0 && s4 > 0) || (s1 < 0 && s2 < 0 && s3 < 0 && s4 < 0))
                    continue;
                if (!gs_frame_covered(fb, p))
                    continue;
                cp = pm->idc[p];
                if (cp == cls[0])
                    owner = 0;
                else if (cp == cls[1])
                    owner = 1;
                else
                    continue; /* something else shows here */
                other = 1 - owner;
                /* the pixel must show the owner's plane (not a nearer or farther surface) */
                hp = gs_view_height(v, fb, fb->z[p]);
                tol = 8.0 * zstep + 0.01 * D * (1 + hypot(pl[owner][1], pl[owner][2])) + D * 0.5 *
                      (fabs(pl[owner][1] - pl[other][1]) + fabs(pl[owner][2] - pl[other][2]));
                if (fabs(hp - (pl[owner][0] + pl[owner][1] * xc + pl[owner][2] * yc)) > tol)
                    continue;
                poly[0] = x0, poly[1] = y0, poly[2] = x0 + D, poly[3] = y0;
                poly[4] = x0 + D, poly[5] = y0 + D, poly[6] = x0, poly[7] = y0 + D;
                n = gs_edgefix_clip_half(poly, 4, tx, ty, -(tx * A[0] + ty * A[1]));
                n = gs_edgefix_clip_half(poly, n, -tx, -ty, tx * B[0] + ty * B[1]);
                if (n < 3)
                    continue;
                /* the part on the other face's side */
                nxl = -(B[1] - A[1]) * fside[other];
                nyl = (B[0] - A[0]) * fside[other];
                n = gs_edgefix_clip_half(poly, n, nxl, nyl, -(nxl * A[0] + nyl * A[1]));
                if (n < 3)
                    continue;
                gs_material_po_weight(&pm->cls[cls[other]], nrm[other], Wo);
                gs_material_po_weight(&pm->cls[cls[owner]], nrm[other], Wp);
                for (q = 0; q < 3; q++)
                    dW[q] = Wo[q] - Wp[q];
                if ((st = seam_push(pm, poly, n, pl[other][0], pl[other][1], pl[other][2], dW, err)))
                    return st;
            }
    }
    return GS_OK;
}

gs_status gs_po_mat_open(gs_po_mat **out, const gs_mesh *mesh, const gs_material *mats, gs_err *err)
{
    gs_po_mat *pm = calloc(1, sizeof *pm);
    size_t f, nm = mesh->nmats ? mesh->nmats : 1, k;
    int *map = NULL;
    *out = NULL;
    if (!pm)
        return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory");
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
    gs_edgefix_init(&pm->sp);
    if (pm->nclass > 1 && find_seams(pm, err)) {
        gs_po_mat_close(pm);
        return GS_ERR_NOMEM;
    }
    *out = pm;
    return GS_OK;
}

void gs_po_mat_close(gs_po_mat *pm)
{
    if (!pm)
        return;
    free(pm->cls);
    free(pm->face_class);
    free(pm->w);
    free(pm->ew);
    free(pm->seam);
    gs_edgefix_release(&pm->sp);
    free(pm->sw);
    free(pm->rimcls);
    free(pm->order);
    free(pm);
}

int gs_po_mat_face_classes(const gs_po_mat *pm, const uint16_t **face_class)
{
    if (face_class)
        *face_class = pm->face_class;
    return pm->nclass;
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


/* ---- material boundaries inside the silhouette band ----
 *
 * On curved surfaces the pixel sum is tapered by the window w(n_z) and the tapered-away part,
 * (1 - w) W T summed over the band, is represented by the silhouette term, weighted with the
 * material of the face at the silhouette (W_r).  Where a band pixel's material differs from the
 * one at the end of its band, (1 - w) (W - W_r) T is not represented: it is added back by
 * giving the pixel the weight (W - (1 - w) W_r) / w (its term already carries w).  The
 * silhouette's class for each band pixel is carried inward from the silhouette: pixels with
 * n_z < GS_PO_WIN_NZ1 in order of increasing n_z take the class of their outward neighbour (the
 * one in the direction of the in-plane normal) when it continues the surface, else their own. */
#define BAND_BUCKETS 1024

static gs_status band_classes(gs_po_mat *pm, const gs_view *v, const gs_frame *fb, gs_err *err)
{
    size_t npix = (size_t)fb->width * (size_t)fb->height, p, nb = 0, cnt[BAND_BUCKETS + 1], k;
    double cmax = (double)((1u << fb->colour_bits) - 1), zstep = (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb);
    if (npix > pm->rimcap) {
        int *a = realloc(pm->rimcls, npix * sizeof *a), *b;
        if (a)
            pm->rimcls = a;
        b = a ? realloc(pm->order, npix * sizeof *b) : NULL;
        if (!b)
            return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory for %zu pixels", npix);
        pm->order = b;
        pm->rimcap = npix;
    }
    memset(cnt, 0, sizeof cnt);
    for (p = 0; p < npix; p++) {
        double nz;
        pm->rimcls[p] = -1;
        if (!gs_frame_covered(fb, p))
            continue;
        nz = 2.0 * fb->rgb[3 * p + 2] / cmax - 1.0;
        if (nz < GS_PO_WIN_NZ1)
            cnt[(int)(fmax(nz, 0.0) / GS_PO_WIN_NZ1 * BAND_BUCKETS)]++;
    }
    /* counting sort by n_z */
    for (k = 0, nb = 0; k <= BAND_BUCKETS; k++) {
        size_t c = cnt[k];
        cnt[k] = nb;
        nb += c;
    }
    for (p = 0; p < npix; p++) {
        double nz;
        if (!gs_frame_covered(fb, p))
            continue;
        nz = 2.0 * fb->rgb[3 * p + 2] / cmax - 1.0;
        if (nz < GS_PO_WIN_NZ1)
            pm->order[cnt[(int)(fmax(nz, 0.0) / GS_PO_WIN_NZ1 * BAND_BUCKETS)]++] = (int)p;
    }
    for (k = 0; k < nb; k++) {
        size_t pp = (size_t)pm->order[k], q;
        int i = (int)(pp % (size_t)fb->width), j = (int)(pp / (size_t)fb->width), di, dj, own = pm->idc[pp];
        double n[3], rho, hp, hq;
        gs_hw_decode_normal(fb, pp, n);
        rho = hypot(n[0], n[1]);
        pm->rimcls[pp] = own;
        if (!(rho > 0))
            continue;
        di = (int)lround(n[0] / rho);
        dj = (int)lround(n[1] / rho);
        if (i + di < 0 || j + dj < 0 || i + di >= fb->width || j + dj >= fb->height)
            continue;
        q = (size_t)(j + dj) * (size_t)fb->width + (size_t)(i + di);
        if (!gs_frame_covered(fb, q) || pm->rimcls[q] < 0)
            continue;
        /* the same surface: its height within the slope's reach of one step */
        hp = gs_view_height(v, fb, fb->z[pp]);
        hq = gs_view_height(v, fb, fb->z[q]);
        if (fabs(hq - hp) > 2.0 * v->pixel_m * (1.0 + rho / fmax(n[2], 1e-3)) + 8 * zstep)
            continue;
        pm->rimcls[pp] = pm->rimcls[q];
    }
    return GS_OK;
}

gs_status gs_po_mat_aspect(gs_po_mat *pm, const gs_view *v, const gs_frame *fb, const int16_t *id_class,
                           const gs_po_frame *pf, gs_quad quad, const gs_rim *rim, const gs_edgefix *ef,
                           const double *freq_hz, size_t nfreq, gs_rcs_row *rows, gs_err *err)
{
    size_t i, f;
    double d2 = pf->pixel_m * pf->pixel_m;
    gs_status st;
    int band;

    if (pm->nclass > 1 && !id_class)
        return gs_err_set(err, GS_ERR_INTERNAL, "materials: %d classes but no ID pass", pm->nclass);
    pm->idc = id_class;
    if (pm->nclass > 1 && pm->nseam && quad == GS_QUAD_SINC && ef && (st = seam_extract(pm, v, fb, err)))
        return st;
    if (pm->nclass > 1 && pm->nseam && quad == GS_QUAD_SINC && ef && pm->skip)
        gs_edgefix_drop_faces(&pm->sp, pm->skip);
    band = pm->nclass > 1 && pf->has_w && rim;
    if (band && (st = band_classes(pm, v, fb, err)))
        return st;
    if ((st = grow(&pm->w, &pm->wcap, pf->n, err)))
        return st;
    for (i = 0; i < pf->n; i++) {
        int c = 0;
        double n[3];
        if (pm->nclass > 1 && (c = pm->idc[pf->pix[i]]) < 0)
            return gs_err_set(err, GS_ERR_INTERNAL,
                              "material ID pass: pixel %zu is covered in the GRECO frame but has no material code",
                              pf->pix[i]);
        gs_hw_decode_normal(fb, pf->pix[i], n);
        gs_material_po_weight(&pm->cls[c], n, pm->w + 3 * i);
        if (band && pf->w[i] < 1.0 && pm->rimcls[pf->pix[i]] >= 0 && pm->rimcls[pf->pix[i]] != c) {
            double complex Wr[3];
            double wi = pf->w[i];
            int q;
            gs_material_po_weight(&pm->cls[pm->rimcls[pf->pix[i]]], n, Wr);
            for (q = 0; q < 3; q++)
                pm->w[3 * i + (size_t)q] = (pm->w[3 * i + (size_t)q] - (1.0 - wi) * Wr[q]) / wi;
        }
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
        double k = 2.0 * GS_PI * freq_hz[f] / GS_C0, lambda = GS_C0 / freq_hz[f];
        double acc[6] = {0, 0, 0, 0, 0, 0}; /* re, im of VV, HH, HV */
        double complex Ipq[3], co;
        int q;
        for (i = 0; i < pf->n; i += GS_PO_BLOCK) {
            size_t nb = pf->n - i < GS_PO_BLOCK ? pf->n - i : GS_PO_BLOCK, j;
            double tb[GS_PO_BLOCK], ub[GS_PO_BLOCK];
            gs_po_block(pf, quad, k, i, nb, tb, ub); /* the PEC sum's terms, bit for bit */
            for (j = 0; j < nb; j++) {
                const double complex *W = pm->w + 3 * (i + j);
                double t = tb[j], u = ub[j];
                for (q = 0; q < 3; q++) {
                    double wr = creal(W[q]), wi = cimag(W[q]);
                    acc[2 * q] += wr * t - wi * u;
                    acc[2 * q + 1] += wr * u + wi * t;
                }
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
        if (pm->nclass > 1 && pm->nseam && quad == GS_QUAD_SINC && ef) {
            double complex sacc[3] = {0, 0, 0};
            for (i = 0; i < pm->sp.n; i++) {
                double complex term = gs_edgefix_term(&pm->sp, freq_hz[f], i);
                for (q = 0; q < 3; q++)
                    sacc[q] += pm->sw[3 * i + (size_t)q] * term;
            }
            for (q = 0; q < 3; q++)
                Ipq[q] += sacc[q];
        }
        co = -I * (2.0 * sqrt(GS_PI) / lambda);
        rows[f].S.s[GS_POL_VV] = co * Ipq[0];
        rows[f].S.s[GS_POL_HH] = co * Ipq[1];
        rows[f].S.s[GS_POL_HV] = co * Ipq[2];
        rows[f].S.s[GS_POL_VH] = co * Ipq[2];
    }
    return GS_OK;
}

void gs_po_mat_skip_faces(gs_po_mat *pm, const unsigned char *skip) { pm->skip = skip; }

void gs_po_mat_face_weight(const gs_po_mat *pm, size_t face, const double n[3], double complex W[3])
{
    gs_material_po_weight(&pm->cls[face < pm->mesh->nfaces ? pm->face_class[face] : 0], n, W);
}
