/*
 * Term "facets": flat faces by the exact PO integral over their visible polygons
 * (include/grecosim/aspect.h, docs/validation.md "Facets").
 *
 * PO over a flat face F seen from the radar direction r is, in the image plane (screen x, y,
 * height h = r . x toward the radar, linear over the face),
 *     I_F = integral over the visible part of F's projection of e^{j 2 k h(x, y)} dx dy,
 * which is what the pixel sum approximates pixel by pixel.  Over a triangle T with heights h_i,
 *     integral_T e^{j q h} dA = 2 A_T e[j q h_0, j q h_1, j q h_2]
 * (Hermite-Genocchi: the second divided difference of exp, A_T the screen area; Gordon's closed
 * form is the same number written edge by edge).  It is evaluated without cancellation
 * (facet_tri_dd): the heights sorted, D = q (h_2 - h_0); for D < FACET_SERIES_SPAN the series
 * e^{j q h_0} sum_n j^n H_n(d_1, d_2) / (n + 2)!  (H_n the complete homogeneous polynomial of the
 * phase differences d_i = q (h_i - h_0); it stops once its terms fall below 2^-56, 11 terms at
 * D = 1/4); otherwise (e[1,2] - e[0,1]) / (j D) with e[a,b] = e^{j (y_a + y_b)/2}
 * sinc((y_b - y_a)/2), the difference taken across the largest span, so that it loses at most
 * log2(1/D) <= 2 bits (the sincs themselves by their series below 0.1).
 *
 * Visibility comes from the face-ID frame (the machine's colour-index mode: each pixel names the
 * face it shows).  For each flat face, the pixel centres inside its projection are looked up:
 *   - all show the face itself (or a neighbour at the same height, within the depth tolerance):
 *     fully visible, the whole triangle exactly;
 *   - some show faces g nearer the radar: occluders.  The visible polygon is the face's triangle
 *     minus, for each occluder, the part of g's projection where g's plane is nearer than the
 *     face's (a convex polygon: g's triangle cut by the line where the two planes cross), cut out
 *     piece by piece in screen space (a convex piece minus a convex polygon is at most one convex
 *     piece per edge of the polygon); each piece is integrated exactly by its fan.  Exact up to
 *     occluders that hide no pixel centre of the face (slivers below a pixel);
 *   - none show it: hidden;
 *   - no pixel centre inside (a sub-pixel face): visible unless the pixel at its centroid shows a
 *     nearer face;
 *   - more than FACET_MAX_OCC occluders or FACET_MAX_PIECES pieces: the squares of the pixels
 *     that show the face, each integrated exactly on the face's plane (pixel_squares: the pixel
 *     quadrature with the model's plane; the boundary to the pixel), so a flat face never needs
 *     the decoded normals of the GRECO frame.
 * The faces so integrated have their pixels taken out of the pixel sum (GS_PIX_FACET), and their
 * sub-pixel edge corrections are dropped (subpixel_edges).
 *
 * Flat: a face is flat when its model says so - a mesh without vertex normals, or a face whose
 * three vertex normals are within FACET_FLAT_COS of its face normal.  Curved faces (smooth meshes,
 * NURBS tessellations, the built-in curved targets) keep the pixel path, and a mesh may mix both
 * per face.  Flat faces are never tapered by the silhouette window (GS_PIX_FLAT), whatever the
 * mode: the crease test no longer guesses curvature from colours on them.
 *
 * Frequencies: per triangle the sums above at each frequency; for a uniform sweep the three
 * phasors e^{j q h_0}, e^{j q (h_1 - h_0)/2}, e^{j q (h_2 - h_1)/2} advance by one complex product
 * per step (reseeded from sin/cos every FACET_RESEED steps, at fixed positions, so any thread
 * count gives the same bits).
 */
#include "term.h"

#include "../geom/weld.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FACET_FLAT_COS 0.999999   /* vertex normal within 0.08 degrees of the face normal: flat */
#define FACET_MAX_OCC 48          /* occluders per face beyond which the face goes to pixels */
#define FACET_MAX_PIECES 512      /* visible pieces per face beyond which the face goes to pixels */
#define FACET_MAXV 24             /* vertices of a piece */
#define FACET_RESEED 32           /* sweep steps between exact phasors */
#define FACET_SERIES_SPAN 0.25    /* phase spans (rad) below which the triangle integral is the series */
#define FACET_TOL_STEPS 8.0       /* depth tolerance: z steps ... */
#define FACET_TOL_PIXEL 0.02      /* ... plus this fraction of a pixel times the slopes */
#define FACET_MIN_NZ 1e-6         /* |n . r| below it: edge-on, no plane in the image */
#define FACET_COPLANAR_M 1e-9     /* an occluder must be nearer by this much, m (coplanar faces do not
                                     hide each other) */
#define FACET_MIN_EDGE 1e-9       /* region edges shorter than this many pixels are repeated vertices */

#define TRI_STRIDE 5

typedef struct facet_state {
    unsigned char *flat;       /* nfaces: the face is flat in the model */
    int any_flat, any_curved;
    int closed;                /* +1 / -1: the mesh is closed and consistently wound, faces CCW about
                                  the outward (+1) or inward (-1) normal; 0: open or not consistent */
    size_t nfaces;
    /* per aspect */
    unsigned char *pixmap;     /* npix GS_PIX_* */
    size_t pixcap;
    unsigned char *exact;      /* nfaces: integrated here this aspect */
    uint32_t *own;             /* nfaces: pixels showing the face */
    uint32_t *stamp;           /* nfaces: occluder de-duplication */
    double *pl;                /* 4 * nfaces: h0, gx, gy (absolute screen metres), ok */
    /* the triangles integrated: screen area (m^2), sorted heights (m), and the face (as a double) */
    double *tri;               /* TRI_STRIDE * ntri */
    double complex *w3;        /* 3 * ntri material weights (materials), or unused */
    struct poly *pieces;       /* 2 * FACET_MAX_PIECES: clip_face's work space */
    size_t w3cap;
    size_t ntri, tricap;
    size_t n_full, n_clipped, n_hidden, n_pixels;
} facet_state;

/* ---- the exact triangle integral ---- */

/* sin(u)/u without cancellation. */
static double sinc_s(double u)
{
    double u2 = u * u;
    if (fabs(u) < 0.1)
        return 1.0 - u2 / 6.0 * (1.0 - u2 / 20.0 * (1.0 - u2 / 42.0 * (1.0 - u2 / 72.0 * (1.0 - u2 / 110.0))));
    return sin(u) / u;
}

/* e[j y0, j y1, j y2] for y0 <= y1 <= y2 by the series (y2 - y0 < 1), times e^{-j y0} left out:
 * returns sum_n j^n H_n(d1, d2) / (n + 2)!. */
static double complex dd_series(double d1, double d2)
{
    /* j^n cycles 1, j, -1, -j: the even terms real, the odd imaginary; |H_n| <= (n + 1) d2^n, so
     * the sum stops once (n + 1) d2^n / (n + 2)! is below 2^-56 (at n = 18 for d2 < 1) */
    double re = 0.5, im = 0, h = 1.0, p1 = 1.0, dn = 1.0, fact = 2.0; /* n = 0: H_0 / 2! */
    int n;
    for (n = 1; n <= 18; n++) {
        double t;
        p1 *= d1;
        dn *= d2;
        h = d2 * h + p1; /* H_n(d1, d2) = d2 H_{n-1} + d1^n */
        fact *= (double)(n + 2);
        t = h / fact;
        switch (n & 3) {
        case 0: re += t; break;
        case 1: im += t; break;
        case 2: re -= t; break;
        default: im -= t; break;
        }
        if ((double)(n + 1) * dn < 1.4e-17 * fact)
            break;
    }
    return re + I * im;
}

/*
 * PURPOSE  integral over a triangle of e^{j q h}, h linear, from its screen area and heights.
 * INPUT    area: screen area, m^2; h[0] <= h[1] <= h[2]: heights, m; q = 2k, rad/m; the phasors
 *          e0 = e^{j q h0}, ea = e^{j q (h1 - h0)/2}, eb = e^{j q (h2 - h1)/2} (exact or from the
 *          sweep's recurrence).
 * OUTPUT   the integral, m^2.
 */
static double complex facet_tri_dd(double area, const double *h, double q, double complex e0, double complex ea,
                                   double complex eb)
{
    double D = q * (h[2] - h[0]);
    double a = 0.5 * q * (h[1] - h[0]), b = 0.5 * q * (h[2] - h[1]);
    double complex f01, f12;
    if (D < FACET_SERIES_SPAN)
        return 2.0 * area * e0 * dd_series(2.0 * a, D);
    /* e[0,1] = e^{j(y0+y1)/2} sinc(a), e[1,2] = e^{j(y1+y2)/2} sinc(b) */
    f01 = e0 * ea * (fabs(a) < 0.1 ? sinc_s(a) : cimag(ea) / a);
    f12 = e0 * ea * ea * eb * (fabs(b) < 0.1 ? sinc_s(b) : cimag(eb) / b);
    return (-2.0 * area / D) * I * (f12 - f01); /* / (j D), without a complex division */
}

static double complex cis(double x) { return cos(x) + I * sin(x); }

double complex gs_facet_triangle(double area, const double h[3], double q);
/* The integral of e^{j q h} over a triangle of screen area `area` (m^2) with heights h (any
 * order), directly: what the term sums per triangle (exported for the tests' cross-checks of the
 * sweep, not in a public header). */
double complex gs_facet_triangle(double area, const double h[3], double q)
{
    double s[3] = {h[0], h[1], h[2]}, t;
    if (s[0] > s[1]) t = s[0], s[0] = s[1], s[1] = t;
    if (s[1] > s[2]) t = s[1], s[1] = s[2], s[2] = t;
    if (s[0] > s[1]) t = s[0], s[0] = s[1], s[1] = t;
    return facet_tri_dd(area, s, q, cis(q * s[0]), cis(0.5 * q * (s[1] - s[0])), cis(0.5 * q * (s[2] - s[1])));
}

/* ---- polygons in screen space (metres, relative to the face's first vertex) ---- */

typedef struct poly {
    int n;      /* vertices */
    double x[FACET_MAXV], y[FACET_MAXV];
} poly;

/* Keep the part of p with a x + b y + c >= 0; returns 0 if it would need more than FACET_MAXV
 * vertices (p is then unchanged and the caller gives up on the face). */
static int clip_half(poly *p, double a, double b, double c)
{
    poly o;
    int i;
    o.n = 0;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        double si = a * p->x[i] + b * p->y[i] + c, sj = a * p->x[j] + b * p->y[j] + c;
        if (si >= 0) {
            if (o.n == FACET_MAXV)
                return 0;
            o.x[o.n] = p->x[i];
            o.y[o.n++] = p->y[i];
        }
        if ((si >= 0) != (sj >= 0)) {
            double t = si / (si - sj);
            if (o.n == FACET_MAXV)
                return 0;
            o.x[o.n] = p->x[i] + t * (p->x[j] - p->x[i]);
            o.y[o.n++] = p->y[i] + t * (p->y[j] - p->y[i]);
        }
    }
    *p = o;
    return 1;
}

static double poly_area(const poly *p)
{
    double a = 0;
    int i;
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        a += p->x[i] * p->y[j] - p->x[j] * p->y[i];
    }
    return 0.5 * a;
}

/* ---- the state ---- */

static int facets_active(const gs_aspect_opts *o, const gs_mesh *mesh)
{
    (void)o;
    (void)mesh;
    return 1;
}

static int closed_sign(const gs_mesh *m);

static gs_status facets_open(void *state, const gs_mesh *mesh, const gs_aspect_opts *o, gs_err *err)
{
    facet_state *s = state;
    size_t f;
    (void)o;
    s->nfaces = mesh->nfaces;
    s->flat = malloc(mesh->nfaces ? mesh->nfaces : 1);
    if (!s->flat)
        return gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory");
    for (f = 0; f < mesh->nfaces; f++) {
        int flat = 1, k;
        if (mesh->nrm) {
            gs_vec3 n = gs_mesh_face_normal(mesh, f);
            for (k = 0; k < 3; k++) {
                uint32_t vi = mesh->tri[f][k];
                gs_vec3 vn = vi < mesh->nverts ? mesh->nrm[vi] : n;
                double len = gs_v3_norm(vn);
                if (!(len > 0) || gs_v3_dot(vn, n) / len < FACET_FLAT_COS)
                    flat = 0;
            }
        }
        s->flat[f] = (unsigned char)flat;
        s->any_flat |= flat;
        s->any_curved |= !flat;
    }
    s->closed = s->any_flat ? closed_sign(mesh) : 0;
    return GS_OK;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

/* +1 / -1 if every edge of the mesh (vertices welded by position) is used exactly once in each
 * direction (closed, consistently wound), the sign that of the enclosed volume; 0 otherwise (or
 * out of memory: the open-mesh rules then apply, which are right for any mesh). */
static int closed_sign(const gs_mesh *m)
{
    uint32_t *rep = NULL;
    uint64_t *e = NULL;
    size_t f, i, n = 3 * m->nfaces;
    double vol = 0;
    int ok = m->nfaces >= 4, k;
    if (!ok || !(rep = malloc(m->nverts * sizeof *rep)) || !(e = malloc(n * sizeof *e)) ||
        gs_weld_positions(m->pos, m->nverts, rep)) {
        free(rep);
        free(e);
        return 0;
    }
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
        vol += gs_v3_dot(a, gs_v3_cross(b, c));
        for (k = 0; k < 3; k++)
            e[3 * f + k] = (uint64_t)rep[m->tri[f][k]] << 32 | rep[m->tri[f][(k + 1) % 3]];
    }
    qsort(e, n, sizeof *e, cmp_u64);
    for (i = 0; i < n && ok; i++) {
        uint64_t rev = e[i] << 32 | e[i] >> 32;
        if ((i + 1 < n && e[i + 1] == e[i]) || (uint32_t)e[i] == (uint32_t)(e[i] >> 32) ||
            !bsearch(&rev, e, n, sizeof *e, cmp_u64))
            ok = 0;
    }
    free(rep);
    free(e);
    return ok && vol != 0 ? (vol > 0 ? 1 : -1) : 0;
}

static void facets_release(void *state)
{
    facet_state *s = state;
    free(s->flat);
    free(s->pixmap);
    free(s->exact);
    free(s->own);
    free(s->stamp);
    free(s->pl);
    free(s->tri);
    free(s->w3);
    free(s->pieces);
}

int gs_term_facets_covers_all(const void *state, const gs_aspect_opts *o)
{
    const facet_state *s = state;
    return s->any_flat && !s->any_curved && o->facets.mode != GS_FACETS_PIXELS &&
           (o->po.quad == GS_QUAD_SINC || o->facets.mode == GS_FACETS_EXACT);
}

int gs_term_facets_wants_frame(const void *state)
{
    const facet_state *s = state;
    /* the flat map needs the frame only where flat and curved faces mix; the exact path always */
    return s->any_flat;
}

static gs_status push_tri(facet_state *s, size_t face, double area, double h0, double h1, double h2, gs_err *err)
{
    double *t, x;
    if (s->ntri == s->tricap) {
        size_t nc = s->tricap ? 2 * s->tricap : 1024;
        double *p = realloc(s->tri, TRI_STRIDE * nc * sizeof *p);
        if (!p)
            return gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory");
        s->tri = p;
        s->tricap = nc;
    }
    if (h0 > h1) x = h0, h0 = h1, h1 = x;
    if (h1 > h2) x = h1, h1 = h2, h2 = x;
    if (h0 > h1) x = h0, h0 = h1, h1 = x;
    t = s->tri + TRI_STRIDE * s->ntri++;
    t[0] = area;
    t[1] = h0;
    t[2] = h1;
    t[3] = h2;
    t[4] = (double)face; /* exact below 2^53 */
    return GS_OK;
}

/* A convex piece (relative coordinates, origin (ox, oy)) on face plane pl: its fan pushed. */
static gs_status push_piece(facet_state *s, size_t face, const poly *p, const double *pl, double ox, double oy,
                            gs_err *err)
{
    int i;
    gs_status st;
    double h0 = pl[0] + pl[1] * (p->x[0] + ox) + pl[2] * (p->y[0] + oy);
    for (i = 1; i + 1 < p->n; i++) {
        double a = 0.5 * fabs((p->x[i] - p->x[0]) * (p->y[i + 1] - p->y[0]) - (p->x[i + 1] - p->x[0]) * (p->y[i] - p->y[0]));
        double h1 = pl[0] + pl[1] * (p->x[i] + ox) + pl[2] * (p->y[i] + oy);
        double h2 = pl[0] + pl[1] * (p->x[i + 1] + ox) + pl[2] * (p->y[i + 1] + oy);
        if (a > 0 && (st = push_tri(s, face, a, h0, h1, h2, err)))
            return st;
    }
    return GS_OK;
}

/* Screen coordinates (m) of face f's vertices. */
static void face_xy(const gs_mesh *m, const gs_view *v, size_t f, double X[3], double Y[3], double H[3])
{
    int k;
    for (k = 0; k < 3; k++) {
        gs_vec3 p = m->pos[m->tri[f][k]];
        X[k] = gs_v3_dot(p, v->ex);
        Y[k] = gs_v3_dot(p, v->ey);
        H[k] = gs_v3_dot(p, v->ez);
    }
}

/* Face f's triangle as a CCW polygon relative to (ox, oy). */
static void face_poly(const double X[3], const double Y[3], double ox, double oy, poly *p)
{
    double a2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    int k;
    p->n = 3;
    for (k = 0; k < 3; k++) {
        int q = a2 >= 0 ? k : 2 - k;
        p->x[k] = X[q] - ox;
        p->y[k] = Y[q] - oy;
    }
}

/*
 * PURPOSE  Face f's visible polygon: the triangle minus each occluder's nearer part, integrated
 *          piece by piece into s->tri.
 * OUTPUT   1 done, 0 too many pieces (nothing pushed: the face goes to pixels); GS_ERR_NOMEM < 0.
 */
static int clip_face(facet_state *s, const gs_mesh *m, const gs_view *v, size_t f, const uint32_t *occ, int nocc,
                     gs_err *err)
{
    const double D = v->pixel_m;
    double X[3], Y[3], H[3], ox, oy;
    const double *pf = s->pl + 4 * f;
    poly *pieces, *next;
    int np = 1, g, i, k;
    size_t t0 = s->ntri;
    face_xy(m, v, f, X, Y, H);
    ox = X[0];
    oy = Y[0];
    if (!s->pieces && !(s->pieces = malloc(2 * FACET_MAX_PIECES * sizeof *s->pieces))) {
        gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory");
        return -1;
    }
    pieces = s->pieces; /* the state's, reused from face to face */
    next = pieces + FACET_MAX_PIECES;
    face_poly(X, Y, ox, oy, &pieces[0]);
    for (g = 0; g < nocc && np > 0; g++) {
        const double *pg = s->pl + 4 * occ[g];
        double GX[3], GY[3], GH[3];
        poly r;
        int nn = 0;
        face_xy(m, v, occ[g], GX, GY, GH);
        face_poly(GX, GY, ox, oy, &r);
        /* where g is nearer: (h_g - h_f)(x + ox, y + oy) > 0 */
        {
            double a = pg[1] - pf[1], b = pg[2] - pf[2], c = (pg[0] - pf[0]) + a * ox + b * oy - FACET_COPLANAR_M;
            if (!clip_half(&r, a, b, c))
                goto overflow;
        }
        if (r.n < 3 || !(fabs(poly_area(&r)) > 0))
            continue;
        for (i = 0; i < np; i++) {
            poly p = pieces[i];
            for (k = 0; k < r.n && p.n >= 3; k++) {
                int q = (k + 1) % r.n;
                double a = -(r.y[q] - r.y[k]), b = r.x[q] - r.x[k], c = -(a * r.x[k] + b * r.y[k]);
                poly out = p;
                if (!(fabs(a) + fabs(b) > FACET_MIN_EDGE * D))
                    continue; /* a repeated vertex of the region: no edge to cut along */
                if (!clip_half(&out, -a, -b, -c) || !clip_half(&p, a, b, c))
                    goto overflow;
                if (out.n >= 3 && fabs(poly_area(&out)) > 0) {
                    if (nn == FACET_MAX_PIECES)
                        goto overflow;
                    next[nn++] = out;
                }
            }
        }
        memcpy(pieces, next, (size_t)nn * sizeof *pieces);
        np = nn;
    }
    for (i = 0; i < np; i++)
        if (push_piece(s, f, &pieces[i], pf, ox, oy, err))
            return -1;
    return 1;
overflow:
    s->ntri = t0;
    return 0;
}

/* A face with too many occluders or pieces: the squares of the pixels that show it (within its
 * pixel box i0..i1, j0..j1 widened by one), each integrated exactly on the face's plane (two
 * triangles: the tangent-plane pixel quadrature with the model's plane instead of the decoded
 * normal), so that flat faces never need the pixel sum. */
static gs_status pixel_squares(facet_state *s, const gs_frame *fb, const int32_t *id, const gs_view *v, size_t f,
                               long i0, long i1, long j0, long j1, gs_err *err)
{
    const double *pl = s->pl + 4 * f, D = v->pixel_m;
    long i, j;
    gs_status st;
    i0 = i0 > 0 ? i0 - 1 : 0;
    j0 = j0 > 0 ? j0 - 1 : 0;
    i1 = i1 + 1 < fb->width ? i1 + 1 : fb->width - 1;
    j1 = j1 + 1 < fb->height ? j1 + 1 : fb->height - 1;
    for (j = j0; j <= j1; j++)
        for (i = i0; i <= i1; i++) {
            double x = v->x0_m + i * D, y = v->y0_m + j * D, h00, h10, h01, h11;
            if (id[(size_t)j * fb->width + (size_t)i] != (int32_t)f)
                continue;
            h00 = pl[0] + pl[1] * x + pl[2] * y;
            h10 = h00 + pl[1] * D;
            h01 = h00 + pl[2] * D;
            h11 = h10 + pl[2] * D;
            if ((st = push_tri(s, f, 0.5 * D * D, h00, h10, h11, err)) ||
                (st = push_tri(s, f, 0.5 * D * D, h00, h11, h01, err)))
                return st;
        }
    s->exact[f] = 1;
    s->n_pixels++;
    return GS_OK;
}

static gs_status grow(facet_state *s, size_t npix, gs_err *err)
{
    if (!s->exact) {
        size_t n = s->nfaces ? s->nfaces : 1;
        s->exact = malloc(n);
        s->own = malloc(n * sizeof *s->own);
        s->stamp = malloc(n * sizeof *s->stamp);
        s->pl = malloc(4 * n * sizeof *s->pl);
        if (!s->exact || !s->own || !s->stamp || !s->pl)
            return gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory for %zu faces", s->nfaces);
    }
    if (npix > s->pixcap) {
        unsigned char *p = realloc(s->pixmap, npix);
        if (!p)
            return gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory for %zu pixels", npix);
        s->pixmap = p;
        s->pixcap = npix;
    }
    return GS_OK;
}

static gs_status facets_prepare(void *state, gs_aspect_ctx *c, gs_err *err)
{
    facet_state *s = state;
    const gs_aspect_in *in = c->in;
    const gs_mesh *m = c->mesh;
    const gs_view *v = in->v;
    const gs_frame *fb = in->fb;
    const int32_t *id = in->face_id;
    const int mode = c->o->facets.mode;
    const double D = v->pixel_m, zstep = (v->hmax_m - v->hmin_m) / (double)gs_frame_zclear(fb);
    size_t npix = (size_t)fb->width * (size_t)fb->height, p, f;
    uint32_t occ[FACET_MAX_OCC];
    gs_status st;

    s->ntri = 0;
    s->n_full = s->n_clipped = s->n_hidden = s->n_pixels = 0;
    c->all_flat = s->any_flat && !s->any_curved;
    if (!id) {
        if (mode == GS_FACETS_EXACT && s->any_flat)
            return gs_err_set(err, GS_ERR_ARG,
                              "--facets exact: no face-ID frame (the renderer has no colour-index mode, or the mesh's "
                              "%zu faces are more than the machine's colour index names): use --facets auto",
                              s->nfaces);
        return GS_OK; /* every face by pixels; all_flat still turns the window off */
    }
    if ((st = grow(s, npix, err)))
        return st;
    memset(s->exact, 0, s->nfaces);
    memset(s->own, 0, s->nfaces * sizeof *s->own);
    memset(s->stamp, 0, s->nfaces * sizeof *s->stamp);
    for (p = 0; p < npix; p++)
        if (id[p] >= 0 && (size_t)id[p] < s->nfaces)
            s->own[id[p]]++;
    for (f = 0; f < s->nfaces; f++) {
        double *pl = s->pl + 4 * f;
        gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], cc = m->pos[m->tri[f][2]];
        gs_vec3 n = gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(cc, a));
        double len = gs_v3_norm(n), nx, ny, nz;
        pl[3] = 0;
        if (!(len > 0))
            continue;
        n = gs_v3_scale(n, 1.0 / len);
        nx = gs_v3_dot(n, v->ex);
        ny = gs_v3_dot(n, v->ey);
        nz = gs_v3_dot(n, v->ez);
        if (fabs(nz) < FACET_MIN_NZ)
            continue;
        pl[0] = gs_v3_dot(n, a) / nz;
        pl[1] = -nx / nz;
        pl[2] = -ny / nz;
        pl[3] = 1;
    }
    if (mode != GS_FACETS_PIXELS && (c->model || mode == GS_FACETS_EXACT))
        for (f = 0; f < s->nfaces; f++) {
            double X[3], Y[3], H[3], *pl = s->pl + 4 * f, xmin, xmax, ymin, ymax, a2, tolf;
            long i0, i1, j0, j1, i, j;
            size_t inside = 0, mine = 0;
            int nocc = 0, over = 0, k;
            if (!s->flat[f])
                continue;
            face_xy(m, v, f, X, Y, H);
            a2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
            if (s->closed && a2 * s->closed <= 0) {
                /* the back of a closed body (screen CCW = facing the radar): never seen */
                s->exact[f] = 1;
                s->n_hidden++;
                continue;
            }
            if (!pl[3] || a2 == 0) {
                /* edge-on: no area in the image; its pixels (if any) are a sliver: exact is 0 */
                s->exact[f] = 1;
                continue;
            }
            tolf = FACET_TOL_STEPS * zstep + FACET_TOL_PIXEL * D * (1 + hypot(pl[1], pl[2]));
            xmin = fmin(X[0], fmin(X[1], X[2]));
            xmax = fmax(X[0], fmax(X[1], X[2]));
            ymin = fmin(Y[0], fmin(Y[1], Y[2]));
            ymax = fmax(Y[0], fmax(Y[1], Y[2]));
            i0 = (long)ceil((xmin - v->x0_m) / D - 0.5);
            i1 = (long)floor((xmax - v->x0_m) / D - 0.5);
            j0 = (long)ceil((ymin - v->y0_m) / D - 0.5);
            j1 = (long)floor((ymax - v->y0_m) / D - 0.5);
            if (i0 < 0) i0 = 0;
            if (j0 < 0) j0 = 0;
            if (i1 > fb->width - 1) i1 = fb->width - 1;
            if (j1 > fb->height - 1) j1 = fb->height - 1;
            for (j = j0; j <= j1 && !over; j++)
                for (i = i0; i <= i1; i++) {
                    double x = v->x0_m + (i + 0.5) * D, y = v->y0_m + (j + 0.5) * D, e[3];
                    int32_t g;
                    for (k = 0; k < 3; k++) {
                        int q = (k + 1) % 3;
                        e[k] = ((X[q] - X[k]) * (y - Y[k]) - (Y[q] - Y[k]) * (x - X[k])) * (a2 > 0 ? 1 : -1);
                    }
                    if (e[0] < 0 || e[1] < 0 || e[2] < 0)
                        continue;
                    inside++;
                    g = id[(size_t)j * fb->width + (size_t)i];
                    if (g == (int32_t)f) {
                        mine++;
                        continue;
                    }
                    if (g < 0 || (size_t)g >= s->nfaces || !s->pl[4 * (size_t)g + 3] || s->stamp[g] == f + 1)
                        continue;
                    {
                        const double *pg = s->pl + 4 * (size_t)g;
                        double dh = (pg[0] + pg[1] * x + pg[2] * y) - (pl[0] + pl[1] * x + pl[2] * y);
                        double tol = tolf + FACET_TOL_PIXEL * D * hypot(pg[1], pg[2]);
                        if (dh <= tol)
                            continue;
                    }
                    s->stamp[g] = (uint32_t)f + 1;
                    if (nocc == FACET_MAX_OCC) {
                        over = 1;
                        break;
                    }
                    occ[nocc++] = (uint32_t)g;
                }
            if (over) {
                if ((st = pixel_squares(s, fb, id, v, f, i0, i1, j0, j1, err)))
                    return st;
                continue;
            }
            if (inside == 0) {
                /* sub-pixel face: visible unless its centroid's pixel shows a nearer face */
                double x = (X[0] + X[1] + X[2]) / 3, y = (Y[0] + Y[1] + Y[2]) / 3;
                long ic = (long)floor((x - v->x0_m) / D), jc = (long)floor((y - v->y0_m) / D);
                int hidden = 0;
                if (ic >= 0 && jc >= 0 && ic < fb->width && jc < fb->height) {
                    int32_t g = id[(size_t)jc * fb->width + (size_t)ic];
                    if (g >= 0 && (size_t)g < s->nfaces && g != (int32_t)f && s->pl[4 * (size_t)g + 3]) {
                        /* the shown face at its own sample (the pixel centre) against the face's
                         * nearest corner, allowing the shown face's slope across the pixel */
                        const double *pg = s->pl + 4 * (size_t)g;
                        double xs = v->x0_m + (ic + 0.5) * D, ys = v->y0_m + (jc + 0.5) * D;
                        double dh = (pg[0] + pg[1] * xs + pg[2] * ys) - fmax(H[0], fmax(H[1], H[2]));
                        hidden = dh > tolf + D * hypot(pg[1], pg[2]);
                    }
                }
                s->exact[f] = 1;
                if (hidden) {
                    s->n_hidden++;
                } else {
                    if ((st = push_tri(s, f, 0.5 * fabs(a2), H[0], H[1], H[2], err)))
                        return st;
                    s->n_full++;
                }
                continue;
            }
            if (nocc == 0) {
                s->exact[f] = 1;
                if ((st = push_tri(s, f, 0.5 * fabs(a2), H[0], H[1], H[2], err)))
                    return st;
                s->n_full++;
                continue;
            }
            if (mine == 0) {
                s->exact[f] = 1; /* hidden (up to slivers between pixel centres) */
                s->n_hidden++;
                continue;
            }
            {
                int r = clip_face(s, m, v, f, occ, nocc, err);
                if (r < 0)
                    return GS_ERR_NOMEM;
                if (r == 0) {
                    if ((st = pixel_squares(s, fb, id, v, f, i0, i1, j0, j1, err)))
                        return st;
                    continue;
                }
                s->exact[f] = 1;
                s->n_clipped++;
            }
        }
    for (p = 0; p < npix; p++) {
        int32_t g = id[p];
        unsigned char b = 0;
        if (g >= 0 && (size_t)g < s->nfaces) {
            if (s->flat[g])
                b |= GS_PIX_FLAT;
            if (s->exact[g])
                b |= GS_PIX_FACET;
        }
        s->pixmap[p] = b;
    }
    c->pixmap = s->pixmap;
    c->facet_face = s->exact;
    c->facet_state = s;

    return GS_OK;
}

/* ---- the sums ---- */

typedef struct facet_part {
    const facet_state *s;
    const double complex *w3;  /* weights, or NULL */
    const gs_aspect_in *in;
    int sweep;                 /* the recurrence (a uniform sweep of 4 or more, po.sweep_direct 0) */
    size_t f0, f1;             /* frequencies [f0, f1) */
    double complex *out;
} facet_part;

/* Accumulate triangle t's value at step f: into out[f], or with weights w3 into out[3 f + q]. */
static inline void acc(double complex *out, const double complex *w3, size_t t, size_t f, double complex v)
{
    if (!w3) {
        out[f] += v;
        return;
    }
    out[3 * f] += w3[3 * t] * v;
    out[3 * f + 1] += w3[3 * t + 1] * v;
    out[3 * f + 2] += w3[3 * t + 2] * v;
}

/* Frequencies [f0, f1) directly (sin/cos per triangle and frequency). */
static void sum_direct(const facet_state *s, const double complex *w3, const double *freq_hz, size_t f0, size_t f1,
                       double complex *out)
{
    size_t f, t;
    for (f = f0; f < f1; f++) {
        double q = 4.0 * GS_PI * freq_hz[f] / GS_C0;
        for (t = 0; t < s->ntri; t++) {
            const double *tr = s->tri + TRI_STRIDE * t;
            acc(out, w3, t, f,
                facet_tri_dd(tr[0], tr + 1, q, cis(q * tr[1]), cis(0.5 * q * (tr[2] - tr[1])),
                             cis(0.5 * q * (tr[3] - tr[2]))));
        }
    }
}

/* A uniform sweep, steps [f0, f1) with f0 a multiple of FACET_RESEED: per block of FACET_RESEED
 * steps the phasors from sin/cos at the block's first step, then one product per step. */
static void sum_sweep(const facet_state *s, const double complex *w3, const double *freq_hz, double df_hz, size_t f0,
                      size_t f1, double complex *out)
{
    size_t b, f, t;
    const double dq = 4.0 * GS_PI * df_hz / GS_C0;
    for (b = f0; b < f1; b += FACET_RESEED) {
        size_t e = b + FACET_RESEED < f1 ? b + FACET_RESEED : f1;
        double qb = 4.0 * GS_PI * freq_hz[b] / GS_C0;
        for (t = 0; t < s->ntri; t++) {
            const double *tr = s->tri + TRI_STRIDE * t;
            double ha = 0.5 * (tr[2] - tr[1]), hb = 0.5 * (tr[3] - tr[2]), span = tr[3] - tr[1];
            /* facet_tri_dd's divisions as products: 1/a = 1/(q ha), 1/D = 1/(q span) */
            double iha = ha > 0 ? 1.0 / ha : 0, ihb = hb > 0 ? 1.0 / hb : 0, isp = span > 0 ? 1.0 / span : 0;
            double complex e0 = cis(qb * tr[1]), ea = cis(qb * ha), eb = cis(qb * hb);
            double complex r0 = cis(dq * tr[1]), ra = cis(dq * ha), rb = cis(dq * hb);
            for (f = b; f < e; f++) {
                double q = qb + (double)(f - b) * dq, iq = 1.0 / q, a = q * ha, bb = q * hb;
                double complex v;
                if (q * span < FACET_SERIES_SPAN || fabs(a) < 0.1 || fabs(bb) < 0.1) {
                    v = facet_tri_dd(tr[0], tr + 1, q, e0, ea, eb);
                } else {
                    double complex p01 = e0 * ea, p12 = p01 * ea * eb;
                    double complex d = p12 * (cimag(eb) * ihb * iq) - p01 * (cimag(ea) * iha * iq);
                    v = (-2.0 * tr[0] * isp * iq) * I * d;
                }
                acc(out, w3, t, f, v);
                e0 *= r0;
                ea *= ra;
                eb *= rb;
            }
        }
    }
}

static void *part_work(void *arg)
{
    facet_part *p = arg;
    const gs_aspect_in *in = p->in;
    if (p->sweep)
        sum_sweep(p->s, p->w3, in->freq_hz, in->df_hz, p->f0, p->f1, p->out);
    else
        sum_direct(p->s, p->w3, in->freq_hz, p->f0, p->f1, p->out);
    return NULL;
}

/* The sums at every frequency into out (nfreq, or 3 nfreq with weights w3), zeroed first, on
 * shares of whole reseed blocks: the same bits for any thread count. */
static void facet_sums(const facet_state *s, const double complex *w3, const gs_aspect_ctx *c, double complex *out)
{
    const gs_aspect_in *in = c->in;
    int sweep = in->uniform && in->nfreq >= 4 && !c->o->po.sweep_direct;
    facet_part part[GS_MAX_THREADS];
    size_t nf = in->nfreq, blocks, b0;
    int nthr = in->threads < 1 ? 1 : in->threads > GS_MAX_THREADS ? GS_MAX_THREADS : in->threads, k;
    memset(out, 0, (w3 ? 3 : 1) * nf * sizeof *out);
    blocks = (nf + FACET_RESEED - 1) / FACET_RESEED;
    if ((size_t)nthr > blocks)
        nthr = (int)blocks;
    for (k = 0, b0 = 0; k < nthr; k++) {
        size_t nb = blocks / (size_t)nthr + ((size_t)k < blocks % (size_t)nthr);
        part[k].s = s;
        part[k].w3 = w3;
        part[k].in = in;
        part[k].sweep = sweep;
        part[k].f0 = b0 * FACET_RESEED;
        part[k].f1 = (b0 + nb) * FACET_RESEED < nf ? (b0 + nb) * FACET_RESEED : nf;
        part[k].out = out;
        b0 += nb;
    }
    gs_run_parallel(nthr, part_work, part, sizeof *part);
}

static gs_status facets_add(void *state, gs_aspect_ctx *c, gs_err *err)
{
    facet_state *s = state;
    double complex *sum;
    size_t f, nf = c->in->nfreq;
    if (s->ntri == 0 || c->polarimetric)
        return GS_OK; /* with materials: gs_term_facets_add_pol, from the materials term */
    if (!(sum = malloc(nf * sizeof *sum)))
        return gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory");
    facet_sums(s, NULL, c, sum);
    for (f = 0; f < nf; f++)
        c->ipo[f] += sum[f];
    free(sum);
    return GS_OK;
}

gs_status gs_term_facets_add_pol(const void *state, gs_aspect_ctx *c, const gs_po_mat *pm, gs_err *err)
{
    facet_state *s = (facet_state *)state;
    double complex *sum;
    size_t f, t, nf = c->in->nfreq;
    if (!s || s->ntri == 0)
        return GS_OK;
    if (s->ntri > s->w3cap) {
        double complex *w = realloc(s->w3, 3 * s->ntri * sizeof *w);
        if (!w)
            return gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory");
        s->w3 = w;
        s->w3cap = s->ntri;
    }
    for (t = 0; t < s->ntri; t++) {
        size_t face = (size_t)s->tri[TRI_STRIDE * t + 4];
        const double *pl = s->pl + 4 * face;
        double len = sqrt(1.0 + pl[1] * pl[1] + pl[2] * pl[2]), n[3];
        /* h = h0 + gx x + gy y: the face's normal toward the radar is (-gx, -gy, 1) */
        n[0] = -pl[1] / len;
        n[1] = -pl[2] / len;
        n[2] = 1.0 / len;
        gs_po_mat_face_weight(pm, face, n, s->w3 + 3 * t);
    }
    if (!(sum = malloc(3 * nf * sizeof *sum)))
        return gs_err_set(err, GS_ERR_NOMEM, "facets: out of memory");
    facet_sums(s, s->w3, c, sum);
    for (f = 0; f < nf; f++) {
        double complex co = -I * (2.0 * sqrt(GS_PI) * c->in->freq_hz[f] / GS_C0);
        c->rows[f].S.s[GS_POL_VV] += co * sum[3 * f];
        c->rows[f].S.s[GS_POL_HH] += co * sum[3 * f + 1];
        c->rows[f].S.s[GS_POL_HV] += co * sum[3 * f + 2];
        c->rows[f].S.s[GS_POL_VH] += co * sum[3 * f + 2];
    }
    free(sum);
    return GS_OK;
}

const gs_term gs_term_facets = {"facets", GS_TERM_SURFACE, sizeof(facet_state), facets_active, facets_open,
                                facets_prepare, facets_add, facets_release};
