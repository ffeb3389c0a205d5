/*
 * Principal curvatures from the pixel image (depth and decoded normals) and the GO estimate
 * pi |R1 R2| at specular points.  See include/grecosim/curvature.h for the method; formulas from
 * REFERENCES section 2 (image-space K and H, GO at a specular point).
 */
#include "grecosim/curvature.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define NT_MAX 21                 /* up to the quintic in (s, t), terms by degree: 1 s t s2 st t2 s3 ... */
#define MAX_SEEDS 64              /* specular candidate plateaus fitted, smallest slope first */
#define WIN_SIDE (2 * GS_CURV_MAX_PX + 1)
#define GS_CURV_QUINTIC_RES 2.0  /* cubic residual variance, in units of the rounding's, that calls for the quintic */
#define NORMAL_JUMP 0.25          /* |n_a - n_b| between neighbours above this: a crease or another surface */

const char *gs_go_kind_name(gs_go_kind k)
{
    switch (k) {
    case GS_GO_POINT:
        return "point";
    case GS_GO_SINGLY:
        return "singly";
    case GS_GO_FLAT:
        return "flat";
    default:
        return "none";
    }
}

/* The frame and its decode tables. */
typedef struct curv_ctx {
    const gs_frame *fb;
    const gs_view *v;
    uint32_t zc;
    double hscale;   /* m per depth code */
    double qs;       /* largest colour rounding of a normal component, 1 / (2^b - 1) */
    double lut[1 << 12];
    unsigned char *wmark; /* WIN_SIDE^2 marks of the fit window */
    uint32_t *wqueue;     /* WIN_SIDE^2 queue of the fit window's flood */
} curv_ctx;

/* Decoded unit normal and height of pixel p; 0 if uncovered. */
static int pix_get(const curv_ctx *c, size_t p, double n[3], double *h)
{
    const uint16_t *rgb = c->fb->rgb + 3 * p;
    double len;
    if (c->fb->z[p] == c->zc)
        return 0;
    n[0] = c->lut[rgb[0]];
    n[1] = c->lut[rgb[1]];
    n[2] = c->lut[rgb[2]];
    len = sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0.0) {
        n[0] = n[1] = 0.0;
        n[2] = 1.0;
    } else {
        n[0] /= len;
        n[1] /= len;
        n[2] /= len;
    }
    *h = c->v->hmax_m - (double)c->fb->z[p] * c->hscale;
    return 1;
}

static void ctx_init(curv_ctx *c, const gs_frame *fb, const gs_view *v)
{
    unsigned k, nc = 1u << (fb->colour_bits < 12 ? fb->colour_bits : 12);
    double cmax = (double)((1u << fb->colour_bits) - 1);
    c->fb = fb;
    c->v = v;
    c->zc = gs_frame_zclear(fb);
    c->hscale = (v->hmax_m - v->hmin_m) / (double)c->zc;
    c->qs = 1.0 / cmax;
    for (k = 0; k < nc; k++)
        c->lut[k] = 2.0 * (double)k / cmax - 1.0;
    c->wmark = NULL;
    c->wqueue = NULL;
}

/* Principal curvatures of the surface -z at a point with slopes p, q and second derivatives of z,
 * REFERENCES section 2, sorted by magnitude. */
static void principal(double p, double q, double zxx, double zxy, double zyy, double *k1, double *k2)
{
    double w = 1.0 + p * p + q * q;
    double K = (zxx * zyy - zxy * zxy) / (w * w);
    double H = -((1 + q * q) * zxx - 2 * p * q * zxy + (1 + p * p) * zyy) / (2 * pow(w, 1.5));
    double d = H * H - K, s = d > 0 ? sqrt(d) : 0.0, a = H + s, b = H - s;
    if (fabs(a) >= fabs(b)) {
        *k1 = a;
        *k2 = b;
    } else {
        *k1 = b;
        *k2 = a;
    }
}

/* Cholesky solve of the n x n system A x = b (A symmetric, row-major NT_MAX stride, overwritten by
 * its factor on the first call with factor = 1).  Returns 0 if A is not positive definite. */
static int chol_factor(double A[NT_MAX][NT_MAX], int n)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        double d = A[j][j];
        for (k = 0; k < j; k++)
            d -= A[j][k] * A[j][k];
        if (!(d > 1e-12 * (A[j][j] > 0 ? A[j][j] : 1.0)) || !(d > 0))
            return 0;
        A[j][j] = sqrt(d);
        for (i = j + 1; i < n; i++) {
            double s = A[i][j];
            for (k = 0; k < j; k++)
                s -= A[i][k] * A[j][k];
            A[i][j] = s / A[j][j];
        }
    }
    return 1;
}

static void chol_solve(double L[NT_MAX][NT_MAX], int n, const double *b, double *x)
{
    int i, k;
    for (i = 0; i < n; i++) {
        double s = b[i];
        for (k = 0; k < i; k++)
            s -= L[i][k] * x[k];
        x[i] = s / L[i][i];
    }
    for (i = n - 1; i >= 0; i--) {
        double s = x[i];
        for (k = i + 1; k < n; k++)
            s -= L[k][i] * x[k];
        x[i] = s / L[i][i];
    }
}

/* Exponents of s and t of the basis terms, by total degree. */
static const unsigned char term_a[NT_MAX] = {0, 1, 0, 2, 1, 0, 3, 2, 1, 0, 4, 3, 2, 1, 0, 5, 4, 3, 2, 1, 0};
static const unsigned char term_b[NT_MAX] = {0, 0, 1, 0, 1, 2, 0, 1, 2, 3, 0, 1, 2, 3, 4, 0, 1, 2, 3, 4, 5};

static void basis(double u, double v, double *f)
{
    double pu[6], pv[6];
    int k;
    pu[0] = pv[0] = 1;
    for (k = 1; k < 6; k++) {
        pu[k] = pu[k - 1] * u;
        pv[k] = pv[k - 1] * v;
    }
    for (k = 0; k < NT_MAX; k++)
        f[k] = pu[term_a[k]] * pv[term_b[k]];
}

/* The fit's window: the ellipse with semi-axes l1 (along the unit vector e1) and l2 (along
 * e2 = e1 rotated +90 deg), pixels, about the centre pixel.  The fit's coordinates are
 * s = (d . e1) / l1, t = (d . e2) / l2 for the offset d in pixels, so each direction is resolved
 * on its own scale (an elongated ellipsoid's two radii differ by 16 times at 90 deg). */
typedef struct curv_win {
    int l1, l2;
    double e1x, e1y;
} curv_win;

/* One fit of the slopes and the depth over the smooth connected patch of the window about
 * (i0, j0). */
typedef struct curv_fit {
    size_t npix;
    double sx0, sy0;           /* fitted slopes n_x/n_z, n_y/n_z at the centre */
    double g[2][2];            /* d(sx, sy)/d(x, y), 1/m: g[0][1] = d sx / dy */
    double se1, se2;           /* standard errors of a slope derivative along e1, e2, 1/m */
    double zx, zy, zxx, zxy, zyy; /* from the depth fit, at the centre (m, 1/m) */
    double rho[2];             /* relative change of the curvature along e1, e2 from the centre to
                                  the window's ends, by the fit (dimensionless) */
    int order;                 /* degree of the fitted polynomials: 2, 3 or 5 */
} curv_fit;

/* The slope gradient d(sx, sy)/d(x, y) (1/m) of the fitted cubics cx, cy (nt terms) at (s, t). */
static void fit_gradient(const double *cx, const double *cy, int nt, double J[2][2], double s, double t,
                         double g[2][2])
{
    const double *c[2] = {cx, cy};
    int m;
    for (m = 0; m < 2; m++) {
        double ds = 0, dt = 0;
        int k;
        for (k = 1; k < nt; k++) {
            int a = term_a[k], b = term_b[k];
            if (a)
                ds += c[m][k] * a * pow(s, a - 1) * pow(t, b);
            if (b)
                dt += c[m][k] * b * pow(s, a) * pow(t, b - 1);
        }
        g[m][0] = ds * J[0][0] + dt * J[1][0];
        g[m][1] = ds * J[0][1] + dt * J[1][1];
    }
}

/* e^T sym(g) e: the normal curvature (1/m, convex positive) along the unit vector e. */
static double normal_curv(double g[2][2], double ex, double ey)
{
    return g[0][0] * ex * ex + (g[0][1] + g[1][0]) * ex * ey + g[1][1] * ey * ey;
}

/* The least-squares solution with the first nt basis terms from the accumulated normal
 * equations, with the residual variances of the slope along e1 and along e2 (sum b^2 - c . A^T b
 * over np - nt) and (A^-1)_{ss}, (A^-1)_{tt} for the standard errors of the two derivatives that
 * give k1 and k2.  Returns 0 if there are too few pixels or A is singular. */
typedef struct curv_sol {
    int nt;
    double cx[NT_MAX], cy[NT_MAX], ch[NT_MAX];
    double r1, r2, var[2];
} curv_sol;

static int solve_order(double A[NT_MAX][NT_MAX], const double *bx, const double *by, const double *bh, size_t np,
                       int nt, double ssx, double ssy, double sxy, double e1x, double e1y, curv_sol *o)
{
    double L[NT_MAX][NT_MAX], e[NT_MAX], col[NT_MAX], r1, r2;
    int t, k;
    if (np < (size_t)(2 * nt))
        return 0;
    memcpy(L, A, sizeof L);
    if (!chol_factor(L, nt))
        return 0;
    o->nt = nt;
    chol_solve(L, nt, bx, o->cx);
    chol_solve(L, nt, by, o->cy);
    chol_solve(L, nt, bh, o->ch);
    r1 = e1x * e1x * ssx + 2 * e1x * e1y * sxy + e1y * e1y * ssy;
    r2 = e1y * e1y * ssx - 2 * e1x * e1y * sxy + e1x * e1x * ssy;
    for (t = 0; t < nt; t++) {
        r1 -= (e1x * o->cx[t] + e1y * o->cy[t]) * (e1x * bx[t] + e1y * by[t]);
        r2 -= (-e1y * o->cx[t] + e1x * o->cy[t]) * (-e1y * bx[t] + e1x * by[t]);
    }
    o->r1 = r1 > 0 ? r1 / (double)(np - nt) : 0;
    o->r2 = r2 > 0 ? r2 / (double)(np - nt) : 0;
    for (k = 1; k <= 2; k++) {
        memset(e, 0, sizeof e);
        e[k] = 1;
        chol_solve(L, nt, e, col);
        o->var[k - 1] = col[k];
    }
    return 1;
}

/* The normal equations (lower triangle of A) and right-hand sides of the first nt basis terms over
 * the np pixels of the window's queue (local indices in the (2 lb + 1)^2 box about (i0, j0)); sq
 * receives the sums of sx^2, sy^2 and sx sy. */
static void accumulate(const curv_ctx *c, int i0, int j0, const curv_win *win, int lb, size_t np, int nt, double h0,
                       double A[NT_MAX][NT_MAX], double *bx, double *by, double *bh, double sq[3])
{
    int side = 2 * lb + 1, t, k, w = c->fb->width;
    double il1 = 1.0 / win->l1, il2 = 1.0 / win->l2, f[NT_MAX];
    size_t q;
    memset(A, 0, sizeof(double) * NT_MAX * NT_MAX);
    memset(bx, 0, sizeof(double) * NT_MAX);
    memset(by, 0, sizeof(double) * NT_MAX);
    memset(bh, 0, sizeof(double) * NT_MAX);
    sq[0] = sq[1] = sq[2] = 0;
    for (q = 0; q < np; q++) {
        int di = (int)(c->wqueue[q] % side) - lb, dj = (int)(c->wqueue[q] / side) - lb;
        double n[3], h, sx, sy, s = (di * win->e1x + dj * win->e1y) * il1, tt = (-di * win->e1y + dj * win->e1x) * il2;
        pix_get(c, (size_t)(j0 + dj) * w + (size_t)(i0 + di), n, &h);
        sx = n[0] / n[2];
        sy = n[1] / n[2];
        basis(s, tt, f);
        for (t = 0; t < nt; t++) {
            for (k = 0; k <= t; k++)
                A[t][k] += f[t] * f[k];
            bx[t] += f[t] * sx;
            by[t] += f[t] * sy;
            bh[t] += f[t] * (h - h0);
        }
        sq[0] += sx * sx;
        sq[1] += sy * sy;
        sq[2] += sx * sy;
    }
}

static int fit_at(curv_ctx *c, int i0, int j0, const curv_win *win, curv_fit *out)
{
    const gs_frame *fb = c->fb;
    int w = fb->width, lb = win->l1 > win->l2 ? win->l1 : win->l2, side = 2 * lb + 1, nt;
    double A[NT_MAX][NT_MAX], bx[NT_MAX], by[NT_MAX], bh[NT_MAX];
    const double *cx, *cy, *ch;
    curv_sol sol;
    double sq[3], D = c->v->pixel_m, h0, n0[3];
    double e1x = win->e1x, e1y = win->e1y, il1 = 1.0 / win->l1, il2 = 1.0 / win->l2;
    /* d(s, t)/d(x, y) in 1/m */
    double J[2][2] = {{e1x * il1 / D, e1y * il1 / D}, {-e1y * il2 / D, e1x * il2 / D}};
    size_t head = 0, tail = 0, np = 0;

    if (i0 < 0 || j0 < 0 || i0 >= w || j0 >= fb->height)
        return 0;
    if (!pix_get(c, (size_t)j0 * w + i0, n0, &h0) || n0[2] < GS_CURV_NZ_MIN)
        return 0;
    memset(c->wmark, 0, (size_t)side * side);
    c->wqueue[tail++] = (uint32_t)(lb * side + lb);
    c->wmark[lb * side + lb] = 1;
    while (head < tail) {
        uint32_t q = c->wqueue[head++];
        int di = (int)(q % side) - lb, dj = (int)(q / side) - lb, d;
        size_t p = (size_t)(j0 + dj) * w + (size_t)(i0 + di);
        double n[3], h, sx, sy;
        static const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
        pix_get(c, p, n, &h);
        sx = n[0] / n[2];
        sy = n[1] / n[2];
        np++;
        for (d = 0; d < 4; d++) {
            int ei = di + nb[d][0], ej = dj + nb[d][1], gi = i0 + ei, gj = j0 + ej;
            size_t pp;
            double m[3], hm, jump, es, et;
            if (gi < 0 || gj < 0 || gi >= w || gj >= fb->height || ei < -lb || ei > lb || ej < -lb || ej > lb)
                continue;
            es = (ei * e1x + ej * e1y) * il1;
            et = (-ei * e1y + ej * e1x) * il2;
            if (es * es + et * et > 1.0 || c->wmark[(ej + lb) * side + ei + lb])
                continue;
            pp = (size_t)gj * w + (size_t)gi;
            if (!pix_get(c, pp, m, &hm) || m[2] < GS_CURV_NZ_MIN)
                continue;
            /* a smooth surface: the height step within what the two slopes allow, no normal jump */
            jump = D * (1.0 + fabs(sx) + fabs(sy) + fabs(m[0] / m[2]) + fabs(m[1] / m[2]));
            if (fabs(hm - h) > jump)
                continue;
            if ((m[0] - n[0]) * (m[0] - n[0]) + (m[1] - n[1]) * (m[1] - n[1]) + (m[2] - n[2]) * (m[2] - n[2]) >
                NORMAL_JUMP * NORMAL_JUMP)
                continue;
            c->wmark[(ej + lb) * side + ei + lb] = 1;
            c->wqueue[tail++] = (uint32_t)((ej + lb) * side + ei + lb);
        }
    }
    /* the cubic (the quadratic with few pixels); the quintic where the cubic leaves residuals
     * above the colour rounding (variance qs^2 / 3 per slope component) and pixels enough */
    /* the normal equations over the flooded pixels (wqueue[0..np)), first for the cubic only */
    accumulate(c, i0, j0, win, lb, np, 10, h0, A, bx, by, bh, sq);
    if (!solve_order(A, bx, by, bh, np, np >= 4 * 10 ? 10 : 6, sq[0], sq[1], sq[2], e1x, e1y, &sol))
        return 0;
    if ((sol.r1 > GS_CURV_QUINTIC_RES * c->qs * c->qs / 3 || sol.r2 > GS_CURV_QUINTIC_RES * c->qs * c->qs / 3) &&
        np >= 4 * NT_MAX) {
        curv_sol s5;
        accumulate(c, i0, j0, win, lb, np, NT_MAX, h0, A, bx, by, bh, sq);
        if (solve_order(A, bx, by, bh, np, NT_MAX, sq[0], sq[1], sq[2], e1x, e1y, &s5))
            sol = s5;
    }
    nt = sol.nt;
    cx = sol.cx;
    cy = sol.cy;
    ch = sol.ch;
    out->order = nt == NT_MAX ? 5 : nt == 10 ? 3 : 2;
    out->se1 = sqrt(sol.r1 * sol.var[0]) * il1 / D;
    out->se2 = sqrt(sol.r2 * sol.var[1]) * il2 / D;
    out->npix = np;
    out->sx0 = cx[0];
    out->sy0 = cy[0];
    /* chain rule: d/dx = ds/dx d/ds + dt/dx d/dt */
    fit_gradient(cx, cy, nt, J, 0, 0, out->g);
    {
        /* how fast the curvature changes: each axis' normal curvature at its two ends */
        double ea[2][2] = {{e1x, e1y}, {-e1y, e1x}}, ge[2][2];
        int a, sg;
        for (a = 0; a < 2; a++) {
            double k0 = normal_curv(out->g, ea[a][0], ea[a][1]), r = 0;
            for (sg = -1; sg <= 1; sg += 2) {
                fit_gradient(cx, cy, nt, J, a == 0 ? sg : 0, a == 1 ? sg : 0, ge);
                r = fmax(r, fabs(normal_curv(ge, ea[a][0], ea[a][1]) - k0));
            }
            out->rho[a] = r / fmax(fabs(k0), 1e-300);
        }
    }
    out->zx = ch[1] * J[0][0] + ch[2] * J[1][0];
    out->zy = ch[1] * J[0][1] + ch[2] * J[1][1];
    {
        /* Hessian: J^T [[2 c_ss, c_st], [c_st, 2 c_tt]] J */
        double Hs[2][2] = {{2 * ch[3], ch[4]}, {ch[4], 2 * ch[5]}}, Hx[2][2];
        int a, b2, m1, m2;
        for (a = 0; a < 2; a++)
            for (b2 = 0; b2 < 2; b2++) {
                Hx[a][b2] = 0;
                for (m1 = 0; m1 < 2; m1++)
                    for (m2 = 0; m2 < 2; m2++)
                        Hx[a][b2] += J[m1][a] * Hs[m1][m2] * J[m2][b2];
            }
        out->zxx = Hx[0][0];
        out->zxy = Hx[0][1];
        out->zyy = Hx[1][1];
    }
    return 1;
}

/* Fill pt from a fit centred at (i, j) with window win; *e1 receives the unit principal
 * direction of k1 (screen x, y). */
static void point_from_fit(const curv_ctx *c, int i, int j, const curv_win *win, const curv_fit *ft,
                           gs_curv_point *pt, double e1[2])
{
    double D = c->v->pixel_m, n[3], h, kres1, kres2;
    double zxx = -ft->g[0][0], zyy = -ft->g[1][1], zxy = -0.5 * (ft->g[0][1] + ft->g[1][0]);
    pt->i = i;
    pt->j = j;
    gs_view_pixel_xy(c->v, i, j, &pt->x_m, &pt->y_m);
    pix_get(c, (size_t)j * c->fb->width + i, n, &h);
    pt->h_m = h;
    principal(-ft->sx0, -ft->sy0, zxx, zxy, zyy, &pt->k1, &pt->k2);
    principal(ft->zx, ft->zy, ft->zxx, ft->zxy, ft->zyy, &pt->k1_depth, &pt->k2_depth);
    /* principal direction of k1: eigenvector of the symmetric matrix -[[zxx, zxy], [zxy, zyy]]
     * (at the specular point, where the slopes vanish, the shape operator) */
    {
        double a = -zxx, b = -zxy, d = -zyy, ex = b, ey = pt->k1 - a, len;
        /* of the two forms of the eigenvector, the better conditioned */
        if (fabs(pt->k1 - d) + fabs(b) > fabs(ex) + fabs(ey)) {
            ex = pt->k1 - d;
            ey = b;
        }
        len = sqrt(ex * ex + ey * ey);
        if (len > 0) {
            e1[0] = ex / len;
            e1[1] = ey / len;
        } else if (fabs(a) >= fabs(d)) {
            e1[0] = 1;
            e1[1] = 0;
        } else {
            e1[0] = 0;
            e1[1] = 1;
        }
    }
    pt->window_m = (win->l1 > win->l2 ? win->l1 : win->l2) * D;
    pt->npix = ft->npix;
    pt->fit_order = ft->order;
    /* resolution along each axis of the window: one colour rounding step across it, or
     * GS_CURV_SE_FACTOR standard errors */
    kres1 = c->qs / (win->l1 * D);
    if (GS_CURV_SE_FACTOR * ft->se1 > kres1)
        kres1 = GS_CURV_SE_FACTOR * ft->se1;
    kres2 = c->qs / (win->l2 * D);
    if (GS_CURV_SE_FACTOR * ft->se2 > kres2)
        kres2 = GS_CURV_SE_FACTOR * ft->se2;
    pt->kres = kres2;
    pt->R1_m = fabs(pt->k1) >= kres1 ? 1.0 / pt->k1 : INFINITY;
    pt->R2_m = fabs(pt->k2) >= kres2 && !isinf(pt->R1_m) ? 1.0 / pt->k2 : INFINITY;
    if (isinf(pt->R1_m)) {
        pt->kind = GS_GO_FLAT;
        pt->go_m2 = NAN;
    } else if (isinf(pt->R2_m)) {
        pt->kind = GS_GO_SINGLY;
        pt->go_m2 = NAN;
    } else {
        pt->kind = GS_GO_POINT;
        pt->go_m2 = GS_PI * fabs(pt->R1_m * pt->R2_m);
    }
}

/* Window semi-axis (pixels) for a curvature of magnitude k (1/m). */
static int window_px(const curv_ctx *c, double k)
{
    double l = k > 0 ? GS_CURV_ALPHA / k / c->v->pixel_m : 1e9;
    if (!(l < GS_CURV_MAX_PX))
        return GS_CURV_MAX_PX;
    if (l < GS_CURV_MIN_PX)
        return GS_CURV_MIN_PX;
    return (int)lround(l);
}

/* Axis length (pixels): at most lk (from the curvature), and the current l scaled so that the
 * curvature's relative change rho along it becomes GS_CURV_RHO_MAX (growing at most twofold). */
static int rho_limit(int lk, int l, double rho, double lnoise)
{
    double f = rho > 0 ? GS_CURV_RHO_MAX / rho : 2.0, t = l * (f < 2.0 ? f : 2.0);
    if (t < lnoise)
        t = lnoise;
    if (t < lk)
        lk = (int)lround(t);
    return lk < GS_CURV_MIN_PX ? GS_CURV_MIN_PX : lk;
}

/* The fit at (i, j) with the window iterated to semi-axes GS_CURV_ALPHA / |k| along the principal
 * directions; move = 1 also walks the centre to the stationary point of the slopes.  Returns 0 if
 * no fit, 1 with pt filled; *off_px receives the remaining distance to the stationary point
 * (pixels; 0 where it is undefined). */
static int fit_point(curv_ctx *c, int i, int j, int move, gs_curv_point *pt, double *off_px)
{
    curv_win win = {GS_CURV_START_PX, GS_CURV_START_PX, 1.0, 0.0};
    int it;
    curv_fit ft;
    double off = 0, e1[2];
    for (it = 0; it < 10; it++) {
        curv_win nw;
        if (!fit_at(c, i, j, &win, &ft))
            return 0;
        point_from_fit(c, i, j, &win, &ft, pt, e1);
        off = 0;
        if (move && pt->kind == GS_GO_POINT) {
            /* stationary point: (sx0, sy0) + g d = 0 */
            double det = ft.g[0][0] * ft.g[1][1] - ft.g[0][1] * ft.g[1][0], D = c->v->pixel_m;
            if (det != 0) {
                double dx = -(ft.g[1][1] * ft.sx0 - ft.g[0][1] * ft.sy0) / det / D;
                double dy = -(-ft.g[1][0] * ft.sx0 + ft.g[0][0] * ft.sy0) / det / D;
                off = sqrt(dx * dx + dy * dy);
                pt->x_m += dx * D;
                pt->y_m += dy * D;
                /* the slopes' zero beyond twice the window: no stationary point near this seed */
                if (off >= 2.0 * (win.l1 > win.l2 ? win.l1 : win.l2)) {
                    *off_px = off;
                    return 1;
                }
                if (off > 1.0) {
                    int ni = i + (int)lround(dx), nj = j + (int)lround(dy);
                    size_t p = (size_t)nj * c->fb->width + (size_t)ni;
                    if (ni >= 0 && nj >= 0 && ni < c->fb->width && nj < c->fb->height && c->fb->z[p] != c->zc) {
                        i = ni;
                        j = nj;
                        continue;
                    }
                }
            }
        }
        nw.l1 = window_px(c, pt->kind == GS_GO_FLAT ? 0 : fabs(pt->k1));
        nw.l2 = window_px(c, pt->kind != GS_GO_POINT ? 0 : fabs(pt->k2));
        /* and no longer than the curvature stays nearly constant: rho ~ l for a curvature that
         * changes along the axis (the ellipsoid away from its vertices) */
        nw.l1 = rho_limit(nw.l1, win.l1, ft.rho[0], GS_CURV_NOISE_CODES * c->qs / (fabs(pt->k1) * c->v->pixel_m));
        nw.l2 = rho_limit(nw.l2, win.l2, ft.rho[1], GS_CURV_NOISE_CODES * c->qs / (fabs(pt->k2) * c->v->pixel_m));
        nw.e1x = e1[0];
        nw.e1y = e1[1];
        /* converged: the same axes, the directions within 3 deg (or a circle) */
        if (nw.l1 == win.l1 && nw.l2 == win.l2 && (nw.l1 == nw.l2 || fabs(nw.e1x * win.e1y - nw.e1y * win.e1x) < 0.05))
            break;
        win = nw;
    }
    *off_px = off;
    return 1;
}

int gs_curv_at(const gs_frame *fb, const gs_view *v, int i, int j, gs_curv_point *pt)
{
    curv_ctx *c = malloc(sizeof *c);
    gs_curv_point tmp;
    double off;
    int ok = 0;
    if (!c)
        return 0;
    ctx_init(c, fb, v);
    c->wmark = malloc((size_t)WIN_SIDE * WIN_SIDE);
    c->wqueue = malloc((size_t)WIN_SIDE * WIN_SIDE * sizeof *c->wqueue);
    if (c->wmark && c->wqueue && fit_point(c, i, j, 0, &tmp, &off)) {
        *pt = tmp;
        ok = 1;
    }
    free(c->wmark);
    free(c->wqueue);
    free(c);
    return ok;
}

/* A plateau of specular candidates. */
typedef struct seed {
    double tmin;
    int i, j;
} seed;

static int seed_cmp(const void *a, const void *b)
{
    const seed *x = a, *y = b;
    return x->tmin < y->tmin ? -1 : x->tmin > y->tmin;
}

static int point_cmp(const void *a, const void *b)
{
    const gs_curv_point *x = a, *y = b;
    double gx = x->kind == GS_GO_POINT ? x->go_m2 : INFINITY, gy = y->kind == GS_GO_POINT ? y->go_m2 : INFINITY;
    return gx > gy ? -1 : gx < gy;
}

static double tan2(const curv_ctx *c, size_t p)
{
    double n[3], h;
    if (!pix_get(c, p, n, &h))
        return INFINITY;
    return n[0] * n[0] + n[1] * n[1];
}

gs_status gs_go_estimate(const gs_frame *fb, const gs_view *v, gs_go_est *go, gs_err *err)
{
    int w = fb->width, hgt = fb->height, i, j;
    size_t npix = (size_t)w * (size_t)hgt, p, nseed = 0, capseed = 0, k;
    unsigned char *cand = NULL;
    float *tmap = NULL; /* |n_xy|^2 per pixel, INFINITY where uncovered */
    uint32_t *memb = NULL;
    size_t capm = 0;
    seed *seeds = NULL;
    curv_ctx *c = NULL;
    gs_status st = GS_OK;
    double tol2 = GS_CURV_SPEC_TOL * GS_CURV_SPEC_TOL;

    go->n = 0;
    go->go_m2 = NAN;
    go->kind = GS_GO_NONE;
    if (npix == 0)
        return GS_OK;
    c = malloc(sizeof *c);
    if (c)
        c->wmark = NULL, c->wqueue = NULL;
    cand = calloc(npix, 1);
    tmap = malloc(npix * sizeof *tmap);
    if (!c || !cand || !tmap) {
        st = gs_err_set(err, GS_ERR_NOMEM, "GO check: out of memory for %zu pixels", npix);
        goto done;
    }
    ctx_init(c, fb, v);
    c->wmark = malloc((size_t)WIN_SIDE * WIN_SIDE);
    c->wqueue = malloc((size_t)WIN_SIDE * WIN_SIDE * sizeof *c->wqueue);
    if (!c->wmark || !c->wqueue) {
        st = gs_err_set(err, GS_ERR_NOMEM, "GO check: out of memory");
        goto done;
    }
    for (p = 0; p < npix; p++)
        tmap[p] = (float)tan2(c, p);
    /* candidates: covered pixels with |n_xy|^2 <= tol^2 and no 8-neighbour with a smaller one */
    for (j = 0, p = 0; j < hgt; j++)
        for (i = 0; i < w; i++, p++) {
            double t = tmap[p];
            int di, dj, ok = t <= tol2;
            for (dj = -1; dj <= 1 && ok; dj++)
                for (di = -1; di <= 1 && ok; di++) {
                    if ((di || dj) && i + di >= 0 && i + di < w && j + dj >= 0 && j + dj < hgt &&
                        tmap[p + (ptrdiff_t)dj * w + di] < t)
                        ok = 0;
                }
            cand[p] = (unsigned char)ok;
        }
    /* plateaus: 8-connected components of candidates; seed = the smallest |n_xy| nearest the centroid */
    for (p = 0; p < npix; p++) {
        size_t head = 0, tail = 0, m;
        double si = 0, sj = 0, tmin = INFINITY, best = INFINITY;
        seed s;
        if (cand[p] != 1)
            continue;
        if (capm == 0) {
            capm = 1024;
            if (!(memb = malloc(capm * sizeof *memb))) {
                st = gs_err_set(err, GS_ERR_NOMEM, "GO check: out of memory");
                goto done;
            }
        }
        memb[tail++] = (uint32_t)p;
        cand[p] = 2;
        while (head < tail) {
            uint32_t q = memb[head++];
            int qi = (int)(q % (uint32_t)w), qj = (int)(q / (uint32_t)w), di, dj;
            double t = tmap[q];
            si += qi;
            sj += qj;
            if (t < tmin)
                tmin = t;
            for (dj = -1; dj <= 1; dj++)
                for (di = -1; di <= 1; di++) {
                    size_t r;
                    if (qi + di < 0 || qi + di >= w || qj + dj < 0 || qj + dj >= hgt)
                        continue;
                    r = (size_t)(qj + dj) * w + (size_t)(qi + di);
                    if (cand[r] != 1)
                        continue;
                    if (tail == capm) {
                        uint32_t *nm = realloc(memb, 2 * capm * sizeof *nm);
                        if (!nm) {
                            st = gs_err_set(err, GS_ERR_NOMEM, "GO check: out of memory");
                            goto done;
                        }
                        memb = nm;
                        capm *= 2;
                    }
                    cand[r] = 2;
                    memb[tail++] = (uint32_t)r;
                }
        }
        si /= (double)tail;
        sj /= (double)tail;
        s.tmin = tmin;
        s.i = s.j = 0;
        for (m = 0; m < tail; m++) {
            int qi = (int)(memb[m] % (uint32_t)w), qj = (int)(memb[m] / (uint32_t)w);
            double d2 = (qi - si) * (qi - si) + (qj - sj) * (qj - sj);
            if (tmap[memb[m]] == tmin && d2 < best) {
                best = d2;
                s.i = qi;
                s.j = qj;
            }
        }
        if (nseed == capseed) {
            size_t nc = capseed ? 2 * capseed : 16;
            seed *ns = realloc(seeds, nc * sizeof *ns);
            if (!ns) {
                st = gs_err_set(err, GS_ERR_NOMEM, "GO check: out of memory");
                goto done;
            }
            seeds = ns;
            capseed = nc;
        }
        seeds[nseed++] = s;
    }
    if (nseed > 1)
        qsort(seeds, nseed, sizeof *seeds, seed_cmp);
    /* fit each plateau; a stationary point found twice (within half the window) is kept once */
    for (k = 0; k < nseed && k < MAX_SEEDS; k++) {
        gs_curv_point pt;
        double off;
        size_t q;
        int dup = 0;
        /* a plateau inside the fit window of a point already found would walk to it again */
        for (q = 0; q < go->n && !dup; q++) {
            double dx = go->pt[q].x_m - (v->x0_m + (seeds[k].i + 0.5) * v->pixel_m);
            double dy = go->pt[q].y_m - (v->y0_m + (seeds[k].j + 0.5) * v->pixel_m);
            double r = go->pt[q].window_m;
            dup = go->pt[q].kind == GS_GO_POINT && dx * dx + dy * dy <= r * r;
        }
        if (dup)
            continue;
        if (!fit_point(c, seeds[k].i, seeds[k].j, 1, &pt, &off))
            continue;
        /* not a stationary point of the patch: the slopes' zero lies outside the fit */
        if (pt.kind == GS_GO_POINT && off > 2.0)
            continue;
        for (q = 0; q < go->n && !dup; q++) {
            double dx = go->pt[q].x_m - pt.x_m, dy = go->pt[q].y_m - pt.y_m;
            double r = 0.5 * (pt.window_m < go->pt[q].window_m ? pt.window_m : go->pt[q].window_m);
            if (pt.kind == GS_GO_POINT || go->pt[q].kind == GS_GO_POINT)
                dup = dx * dx + dy * dy <= r * r;
            else
                /* a line or a flat patch: the same if the fits' patches overlap much */
                dup = fabs(go->pt[q].h_m - pt.h_m) <= 4 * v->pixel_m + 2 * r * GS_CURV_SPEC_TOL &&
                      dx * dx + dy * dy <= 4 * r * r;
            /* the same point twice: keep the fit with more pixels */
            if (dup && pt.npix > go->pt[q].npix)
                go->pt[q] = pt;
        }
        if (dup || go->n == GS_CURV_MAX_POINTS)
            continue;
        go->pt[go->n++] = pt;
    }
    if (go->n) {
        double sum = 0;
        go->kind = GS_GO_POINT;
        for (k = 0; k < go->n; k++) {
            if (go->pt[k].kind > go->kind)
                go->kind = go->pt[k].kind;
            if (go->pt[k].kind == GS_GO_POINT)
                sum += go->pt[k].go_m2;
        }
        go->go_m2 = go->kind == GS_GO_POINT ? sum : NAN;
        qsort(go->pt, go->n, sizeof *go->pt, point_cmp);
    }
done:
    if (c) {
        free(c->wmark);
        free(c->wqueue);
    }
    free(c);
    free(cand);
    free(tmap);
    free(memb);
    free(seeds);
    return st;
}

gs_status gs_curv_radii_map(const gs_frame *fb, const gs_view *v, int half_px, float *R1, float *R2, gs_err *err)
{
    int w = fb->width, hgt = fb->height, i, j, di, dj;
    double D = v->pixel_m, s2;
    curv_ctx *c;
    if (half_px < 1 || half_px > 32)
        return gs_err_set(err, GS_ERR_ARG, "curvature map: half window %d px is outside 1..32", half_px);
    if (!(c = malloc(sizeof *c)))
        return gs_err_set(err, GS_ERR_NOMEM, "curvature map: out of memory");
    ctx_init(c, fb, v);
    /* sum of u^2 over the square, u in pixels */
    s2 = (2.0 * half_px + 1) * half_px * (half_px + 1.0) * (2.0 * half_px + 1) / 3.0;
    for (j = 0; j < hgt; j++)
        for (i = 0; i < w; i++) {
            size_t p = (size_t)j * w + i;
            double n0[3], h0, sx0 = 0, sy0 = 0, gxx = 0, gxy = 0, gyx = 0, gyy = 0, k1, k2;
            int ok = pix_get(c, p, n0, &h0) && n0[2] >= GS_CURV_NZ_MIN && i >= half_px && j >= half_px &&
                     i + half_px < w && j + half_px < hgt;
            double m0 = ok ? fabs(n0[0] / n0[2]) + fabs(n0[1] / n0[2]) : 0;
            for (dj = -half_px; dj <= half_px && ok; dj++)
                for (di = -half_px; di <= half_px && ok; di++) {
                    size_t q = (size_t)(j + dj) * w + (size_t)(i + di);
                    double n[3], h, sx, sy;
                    if (!pix_get(c, q, n, &h) || n[2] < GS_CURV_NZ_MIN) {
                        ok = 0;
                        break;
                    }
                    sx = n[0] / n[2];
                    sy = n[1] / n[2];
                    /* a step in depth or normal larger than a smooth surface allows: an edge */
                    if (fabs(h - h0) > D * (abs(di) + abs(dj)) * (1.0 + fabs(sx) + fabs(sy) + m0) ||
                        (n[0] - n0[0]) * (n[0] - n0[0]) + (n[1] - n0[1]) * (n[1] - n0[1]) >
                            NORMAL_JUMP * NORMAL_JUMP * (abs(di) + abs(dj)) * (abs(di) + abs(dj))) {
                        ok = 0;
                        break;
                    }
                    sx0 += sx;
                    sy0 += sy;
                    gxx += di * sx;
                    gxy += dj * sx;
                    gyx += di * sy;
                    gyy += dj * sy;
                }
            if (!ok) {
                R1[p] = R2[p] = NAN;
                continue;
            }
            sx0 /= (2.0 * half_px + 1) * (2.0 * half_px + 1);
            sy0 /= (2.0 * half_px + 1) * (2.0 * half_px + 1);
            principal(-sx0, -sy0, -gxx / (s2 * D), -0.5 * (gxy + gyx) / (s2 * D), -gyy / (s2 * D), &k1, &k2);
            R1[p] = k1 != 0 ? (float)(1.0 / k1) : INFINITY;
            R2[p] = k2 != 0 ? (float)(1.0 / k2) : INFINITY;
        }
    free(c);
    return GS_OK;
}
