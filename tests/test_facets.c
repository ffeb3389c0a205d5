/*
 * The facet term against exact facet PO computed here, independently of the code under test.
 *
 * References (all in this file):
 *   - a triangle's integral of e^{j q . x} by Gordon's edge form (divergence theorem in the face's
 *     plane), itself checked against a 120 x 120 Gauss-Legendre quadrature (Duffy map) on a few
 *     triangles;
 *   - convex bodies: PO = sum over lit faces (outward n . r > 0) of (n . r) x that integral;
 *   - non-convex bodies and open plates: each face's visible polygon found here by clipping its
 *     image against every other face's image where that face is nearer (screen space, no frame),
 *     integrated by the same edge form in the image plane.
 * Compared: the chain (gs_eval, the rcs command's defaults but --edges none, since exact facet PO
 * has no edge currents) at 3 and 10 GHz, random aspects, 8, 16 and 32 pixels per wavelength;
 * where the reference is within 30 dB of the body's peak (4 pi A^2 / lambda^2 of its largest
 * face): 0.05 dB for convex bodies, 0.1 dB with shadowing, 0.05 dB for the folded plates at
 * theta 0..85.  A uniform sweep of 256 frequencies (the recurrence) against each frequency
 * evaluated directly: 0.01 dB.
 */
#include "grecosim/run.h"
#include "testutil.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define C0 299792458.0

/* The facet term's triangle integral (src/greco/term_facet.c, not in a public header). */
double complex gs_facet_triangle(double area, const double h[3], double q);

/* ---- meshes ---- */

static void add_tri(gs_mesh *m, gs_vec3 a, gs_vec3 b, gs_vec3 c)
{
    uint32_t ia, ib, ic;
    gs_mesh_add_vertex(m, a, gs_v3(0, 0, 1), &ia);
    gs_mesh_add_vertex(m, b, gs_v3(0, 0, 1), &ib);
    gs_mesh_add_vertex(m, c, gs_v3(0, 0, 1), &ic);
    gs_mesh_add_face(m, ia, ib, ic, 0);
}

static void add_quad(gs_mesh *m, gs_vec3 a, gs_vec3 b, gs_vec3 c, gs_vec3 d)
{
    add_tri(m, a, b, c);
    add_tri(m, a, c, d);
}

static void flat(gs_mesh *m)
{
    free(m->nrm);
    m->nrm = NULL;
}

/* Axis-aligned box [lo, hi], outward CCW faces. */
static void add_box(gs_mesh *m, gs_vec3 lo, gs_vec3 hi)
{
    gs_vec3 p[8];
    int i;
    for (i = 0; i < 8; i++)
        p[i] = gs_v3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
    add_quad(m, p[0], p[2], p[3], p[1]); /* -z */
    add_quad(m, p[4], p[5], p[7], p[6]); /* +z */
    add_quad(m, p[0], p[1], p[5], p[4]); /* -y */
    add_quad(m, p[2], p[6], p[7], p[3]); /* +y */
    add_quad(m, p[0], p[4], p[6], p[2]); /* -x */
    add_quad(m, p[1], p[3], p[7], p[5]); /* +x */
}

/* Convex hull of n points (incremental, O(n^2)), outward CCW faces. */
static int hull(gs_mesh *m, const gs_vec3 *p, int n)
{
    int (*f)[3] = malloc(sizeof *f * 4 * (size_t)n), nf = 0, i, j, k;
    int (*nf2)[3] = malloc(sizeof *nf2 * 4 * (size_t)n);
    unsigned char *vis = malloc(4 * (size_t)n);
    gs_vec3 c = gs_v3_scale(gs_v3_add(gs_v3_add(p[0], p[1]), gs_v3_add(p[2], p[3])), 0.25);
    int init[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
    for (i = 0; i < 4; i++) {
        gs_vec3 nn = gs_v3_cross(gs_v3_sub(p[init[i][1]], p[init[i][0]]), gs_v3_sub(p[init[i][2]], p[init[i][0]]));
        f[nf][0] = init[i][0];
        if (gs_v3_dot(nn, gs_v3_sub(p[init[i][0]], c)) > 0) {
            f[nf][1] = init[i][1];
            f[nf][2] = init[i][2];
        } else {
            f[nf][1] = init[i][2];
            f[nf][2] = init[i][1];
        }
        nf++;
    }
    for (k = 4; k < n; k++) {
        int any = 0, m2 = 0;
        for (i = 0; i < nf; i++) {
            gs_vec3 nn = gs_v3_cross(gs_v3_sub(p[f[i][1]], p[f[i][0]]), gs_v3_sub(p[f[i][2]], p[f[i][0]]));
            vis[i] = gs_v3_dot(nn, gs_v3_sub(p[k], p[f[i][0]])) > 1e-12;
            any |= vis[i];
        }
        if (!any)
            continue;
        for (i = 0; i < nf; i++) {
            if (!vis[i]) {
                memcpy(nf2[m2++], f[i], sizeof f[i]);
                continue;
            }
            /* horizon edges: edges of visible faces whose other face is not visible */
            for (j = 0; j < 3; j++) {
                int a = f[i][j], b = f[i][(j + 1) % 3], o, e, shared = 0;
                for (o = 0; o < nf && !shared; o++)
                    if (o != i && !vis[o])
                        for (e = 0; e < 3; e++)
                            if (f[o][e] == b && f[o][(e + 1) % 3] == a)
                                shared = 1;
                if (shared) {
                    nf2[m2][0] = a;
                    nf2[m2][1] = b;
                    nf2[m2][2] = k;
                    m2++;
                }
            }
        }
        memcpy(f, nf2, sizeof *f * (size_t)m2);
        nf = m2;
    }
    for (i = 0; i < nf; i++)
        add_tri(m, p[f[i][0]], p[f[i][1]], p[f[i][2]]);
    free(f);
    free(nf2);
    free(vis);
    return nf;
}

/* n-sided faceted cylinder (cone with r_top 0) of radius r, height h, closed. */
static void prism(gs_mesh *m, int n, double r, double rtop, double h)
{
    int i;
    for (i = 0; i < n; i++) {
        double a0 = 2 * GS_PI * i / n, a1 = 2 * GS_PI * ((i + 1) % n) / n; /* the seam welds */
        gs_vec3 b0 = gs_v3(r * cos(a0), r * sin(a0), -h / 2), b1 = gs_v3(r * cos(a1), r * sin(a1), -h / 2);
        gs_vec3 t0 = gs_v3(rtop * cos(a0), rtop * sin(a0), h / 2), t1 = gs_v3(rtop * cos(a1), rtop * sin(a1), h / 2);
        if (rtop > 0) {
            add_quad(m, b0, b1, t1, t0);
            add_tri(m, gs_v3(0, 0, h / 2), t0, t1);
        } else {
            add_tri(m, b0, b1, t0);
        }
        add_tri(m, gs_v3(0, 0, -h / 2), b1, b0);
    }
}

/* ---- references ---- */

static double complex cisd(double x) { return cos(x) + I * sin(x); }

/* integral over triangle (a, b, c) of e^{j q . x} dA, Gordon's edge form; q in rad/m. */
static double complex gordon(gs_vec3 a, gs_vec3 b, gs_vec3 c, gs_vec3 q)
{
    gs_vec3 P[3] = {a, b, c}, n = gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(c, a));
    double area = 0.5 * gs_v3_norm(n), L = 0, qt2;
    gs_vec3 qt;
    double complex sum = 0;
    int e;
    n = gs_v3_scale(n, 1.0 / gs_v3_norm(n));
    qt = gs_v3_sub(q, gs_v3_scale(n, gs_v3_dot(q, n)));
    qt2 = gs_v3_dot(qt, qt);
    for (e = 0; e < 3; e++)
        L = fmax(L, gs_v3_norm(gs_v3_sub(P[(e + 1) % 3], P[e])));
    if (qt2 * L * L < 1e-8) {
        gs_vec3 cen = gs_v3_scale(gs_v3_add(gs_v3_add(a, b), c), 1.0 / 3);
        return area * cisd(gs_v3_dot(q, cen));
    }
    for (e = 0; e < 3; e++) {
        gs_vec3 p0 = P[e], p1 = P[(e + 1) % 3], d = gs_v3_sub(p1, p0);
        gs_vec3 mid = gs_v3_scale(gs_v3_add(p0, p1), 0.5), nu = gs_v3_cross(d, n); /* outward, |d| long */
        double u = 0.5 * gs_v3_dot(q, d), s = fabs(u) < 1e-6 ? 1 - u * u / 6 : sin(u) / u;
        sum += gs_v3_dot(qt, nu) * s * cisd(gs_v3_dot(q, mid));
    }
    return sum / (I * qt2);
}

/* The same by a 120 x 120 Gauss-Legendre rule through the Duffy map (for checking gordon). */
static double complex quadrature(gs_vec3 a, gs_vec3 b, gs_vec3 c, gs_vec3 q)
{
    enum { N = 120 };
    static double x[N], w[N];
    static int done;
    double area2 = gs_v3_norm(gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(c, a)));
    double complex sum = 0;
    int i, j;
    if (!done) {
        for (i = 0; i < N; i++) { /* Newton on P_N */
            double z = cos(GS_PI * (i + 0.75) / (N + 0.5)), pp = 0, z1;
            do {
                double p1 = 1, p2 = 0;
                int k;
                for (k = 1; k <= N; k++) {
                    double p3 = p2;
                    p2 = p1;
                    p1 = ((2 * k - 1) * z * p2 - (k - 1) * p3) / k;
                }
                pp = N * (z * p1 - p2) / (z * z - 1);
                z1 = z;
                z = z1 - p1 / pp;
            } while (fabs(z - z1) > 1e-15);
            x[i] = 0.5 * (z + 1);
            w[i] = 1.0 / ((1 - z * z) * pp * pp) * 2 * 0.5;
        }
        done = 1;
    }
    for (i = 0; i < N; i++)
        for (j = 0; j < N; j++) {
            double s = x[i], t = x[i] * x[j];
            gs_vec3 pt = gs_v3_add(a, gs_v3_add(gs_v3_scale(gs_v3_sub(b, a), s), gs_v3_scale(gs_v3_sub(c, b), t)));
            sum += w[i] * w[j] * s * cisd(gs_v3_dot(q, pt));
        }
    return area2 * sum;
}

static gs_vec3 radar(double th_deg, double ph_deg)
{
    double t = th_deg * GS_PI / 180, p = ph_deg * GS_PI / 180;
    return gs_v3(sin(t) * cos(p), sin(t) * sin(p), cos(t));
}

static gs_vec3 vtx(const gs_mesh *m, size_t f, int k) { return m->pos[m->tri[f][k]]; }

/* Exact facet PO of a convex body: lit faces, (n . r) x integral (m^2). */
static double complex po_convex(const gs_mesh *m, gs_vec3 r, double f_hz)
{
    gs_vec3 q = gs_v3_scale(r, 4 * GS_PI * f_hz / C0);
    double complex sum = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 n = gs_v3_cross(gs_v3_sub(vtx(m, f, 1), vtx(m, f, 0)), gs_v3_sub(vtx(m, f, 2), vtx(m, f, 0)));
        double nr = gs_v3_dot(n, r) / gs_v3_norm(n);
        if (nr > 0)
            sum += nr * gordon(vtx(m, f, 0), vtx(m, f, 1), vtx(m, f, 2), q);
    }
    return sum;
}

/* ---- visible polygons by clipping, in the image plane (screen x = phi-hat, y = -theta-hat) ---- */

#define PV 64
typedef struct pg {
    int n;
    double x[PV], y[PV];
} pg;

static void clip(pg *p, double a, double b, double c) /* keep a x + b y + c >= 0 */
{
    pg o;
    int i;
    o.n = 0;
    for (i = 0; i < p->n && o.n < PV - 1; i++) {
        int j = (i + 1) % p->n;
        double si = a * p->x[i] + b * p->y[i] + c, sj = a * p->x[j] + b * p->y[j] + c;
        if (si >= 0) {
            o.x[o.n] = p->x[i];
            o.y[o.n++] = p->y[i];
        }
        if ((si >= 0) != (sj >= 0)) {
            double t = si / (si - sj);
            o.x[o.n] = p->x[i] + t * (p->x[j] - p->x[i]);
            o.y[o.n++] = p->y[i] + t * (p->y[j] - p->y[i]);
        }
    }
    *p = o;
}

static double area_pg(const pg *p)
{
    double a = 0;
    int i;
    for (i = 0; i < p->n; i++)
        a += p->x[i] * p->y[(i + 1) % p->n] - p->x[(i + 1) % p->n] * p->y[i];
    return 0.5 * a;
}

/* Image-plane integral of e^{j qh (h0 + gx x + gy y)} over a CCW polygon (edge form). */
static double complex pg_integral(const pg *p, double h0, double gx, double gy, double qh)
{
    double ax = qh * gx, ay = qh * gy, a2 = ax * ax + ay * ay, diam = 0;
    double complex sum = 0;
    int i;
    for (i = 0; i < p->n; i++)
        diam = fmax(diam, hypot(p->x[i] - p->x[0], p->y[i] - p->y[0]));
    if (a2 * diam * diam < 1e-10) {
        double cx = 0, cy = 0;
        for (i = 0; i < p->n; i++)
            cx += p->x[i] / p->n, cy += p->y[i] / p->n;
        return area_pg(p) * cisd(qh * (h0 + gx * cx + gy * cy));
    }
    for (i = 0; i < p->n; i++) {
        int j = (i + 1) % p->n;
        double ex = p->x[j] - p->x[i], ey = p->y[j] - p->y[i], mx = 0.5 * (p->x[i] + p->x[j]),
               my = 0.5 * (p->y[i] + p->y[j]);
        double an = ax * ey - ay * ex, u = 0.5 * (ax * ex + ay * ey), s = fabs(u) < 1e-6 ? 1 - u * u / 6 : sin(u) / u;
        sum += an * s * cisd(ax * mx + ay * my);
    }
    return sum / (I * a2) * cisd(qh * h0);
}

typedef struct img {
    double x[3], y[3], h[3], h0, gx, gy;
    int ok;
} img;

static img image_of(const gs_mesh *m, size_t f, gs_vec3 ex, gs_vec3 ey, gs_vec3 ez)
{
    img o;
    double a2, det;
    int k;
    for (k = 0; k < 3; k++) {
        gs_vec3 p = vtx(m, f, k);
        o.x[k] = gs_v3_dot(p, ex);
        o.y[k] = gs_v3_dot(p, ey);
        o.h[k] = gs_v3_dot(p, ez);
    }
    a2 = (o.x[1] - o.x[0]) * (o.y[2] - o.y[0]) - (o.x[2] - o.x[0]) * (o.y[1] - o.y[0]);
    o.ok = fabs(a2) > 1e-14;
    if (a2 < 0) { /* CCW */
        double t;
        t = o.x[1], o.x[1] = o.x[2], o.x[2] = t;
        t = o.y[1], o.y[1] = o.y[2], o.y[2] = t;
        t = o.h[1], o.h[1] = o.h[2], o.h[2] = t;
    }
    det = fabs(a2);
    o.gx = o.gy = o.h0 = 0;
    if (o.ok) {
        double dx1 = o.x[1] - o.x[0], dy1 = o.y[1] - o.y[0], dx2 = o.x[2] - o.x[0], dy2 = o.y[2] - o.y[0];
        double dh1 = o.h[1] - o.h[0], dh2 = o.h[2] - o.h[0];
        o.gx = (dh1 * dy2 - dh2 * dy1) / det;
        o.gy = (dh2 * dx1 - dh1 * dx2) / det;
        o.h0 = o.h[0] - o.gx * o.x[0] - o.gy * o.y[0];
    }
    return o;
}

/* PO with shadowing: every face's visible polygon (its image minus the parts of every other
 * face's image where that face is nearer), integrated in the image plane. */
static double complex po_visible(const gs_mesh *m, double th, double ph, double f_hz)
{
    double t = th * GS_PI / 180, p = ph * GS_PI / 180, qh = 4 * GS_PI * f_hz / C0;
    gs_vec3 ez = radar(th, ph), ex = gs_v3(-sin(p), cos(p), 0), ey = gs_v3(-cos(t) * cos(p), -cos(t) * sin(p), sin(t));
    img *im = malloc(m->nfaces * sizeof *im);
    pg *pieces = malloc(4096 * sizeof *pieces), *next = malloc(4096 * sizeof *next);
    double complex sum = 0;
    size_t f, g;
    ey = gs_v3_scale(ey, -1); /* screen y = -theta-hat */
    for (f = 0; f < m->nfaces; f++)
        im[f] = image_of(m, f, ex, ey, ez);
    for (f = 0; f < m->nfaces; f++) {
        int np = 1, i, k;
        if (!im[f].ok)
            continue;
        pieces[0].n = 3;
        for (k = 0; k < 3; k++)
            pieces[0].x[k] = im[f].x[k], pieces[0].y[k] = im[f].y[k];
        for (g = 0; g < m->nfaces && np > 0; g++) {
            pg r;
            int nn = 0;
            if (g == f || !im[g].ok)
                continue;
            r.n = 3;
            for (k = 0; k < 3; k++)
                r.x[k] = im[g].x[k], r.y[k] = im[g].y[k];
            clip(&r, im[g].gx - im[f].gx, im[g].gy - im[f].gy, im[g].h0 - im[f].h0 - 1e-9);
            if (r.n < 3 || area_pg(&r) < 1e-16)
                continue;
            for (i = 0; i < np; i++) {
                pg q = pieces[i];
                for (k = 0; k < r.n && q.n >= 3; k++) {
                    int k2 = (k + 1) % r.n;
                    double a = -(r.y[k2] - r.y[k]), b = r.x[k2] - r.x[k], c = -(a * r.x[k] + b * r.y[k]);
                    pg out = q;
                    if (!(fabs(a) + fabs(b) > 1e-13))
                        continue; /* a repeated vertex */
                    clip(&out, -a, -b, -c);
                    clip(&q, a, b, c);
                    if (out.n >= 3 && area_pg(&out) > 1e-18 && nn < 4096)
                        next[nn++] = out;
                }
            }
            memcpy(pieces, next, (size_t)nn * sizeof *pieces);
            np = nn;
        }
        for (i = 0; i < np; i++)
            sum += pg_integral(&pieces[i], im[f].h0, im[f].gx, im[f].gy, qh);
    }
    free(im);
    free(pieces);
    free(next);
    return sum;
}

/* ---- the chain ---- */

static double max_face_area(const gs_mesh *m)
{
    double a = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++)
        a = fmax(a, 0.5 * gs_v3_norm(gs_v3_cross(gs_v3_sub(vtx(m, f, 1), vtx(m, f, 0)), gs_v3_sub(vtx(m, f, 2), vtx(m, f, 0)))));
    return a;
}

static double sigma_of(double complex Ipo, double f_hz)
{
    double lam = C0 / f_hz;
    return 4 * GS_PI * creal(Ipo * conj(Ipo)) / (lam * lam);
}

/* The chain's sigma (VV, m^2) at one aspect and frequency, ppw pixels per wavelength. */
static double chain_sigma(const gs_mesh *m, double th, double ph, double f_hz, double ppw, int facets)
{
    gs_machine mach;
    gs_rcs_job job;
    gs_eval *e;
    gs_rcs_row row;
    gs_err err;
    double s = NAN;
    gs_machine_default(&mach);
    gs_rcs_job_init(&job, m, &mach);
    job.freq_hz = gs_sweep_point(f_hz);
    job.req.ppw = ppw;
    job.threads = 1;
    job.terms.edge_currents.mode = GS_EDGES_NONE;
    job.terms.facets.mode = facets;
    if (gs_eval_open(&e, &job, &err)) {
        printf("eval_open: %s\n", err.msg);
        return NAN;
    }
    if (gs_eval_aspect(e, th, ph, NULL, &row, NULL, &err) == GS_OK)
        s = creal(row.S.s[GS_POL_VV] * conj(row.S.s[GS_POL_VV]));
    else
        printf("eval: %s\n", err.msg);
    gs_eval_close(e);
    return s;
}

static double db(double x) { return 10 * log10(x); }

/* One body: random aspects, both frequencies, three resolutions. */
static void body(const char *name, const gs_mesh *m, int convex, double tol_db, int naspects, uint64_t seed)
{
    static const double freqs[2] = {3e9, 10e9}, ppws[3] = {8, 16, 32};
    double worst = 0, amax = max_face_area(m);
    int n = 0, a, fi, pi, skipped = 0;
    char where[160] = "";
    for (a = 0; a < naspects; a++) {
        double th = acos(1 - 2 * gt_urand(&seed)) * 180 / GS_PI, ph = 360 * gt_urand(&seed);
        for (fi = 0; fi < 2; fi++) {
            double f = freqs[fi], lam = C0 / f, peak = 4 * GS_PI * amax * amax / (lam * lam);
            double ref = sigma_of(convex ? po_convex(m, radar(th, ph), f) : po_visible(m, th, ph, f), f);
            if (db(ref) < db(peak) - 30) {
                skipped++;
                continue;
            }
            for (pi = 0; pi < 3; pi++) {
                double got = chain_sigma(m, th, ph, f, ppws[pi], GS_FACETS_AUTO), d = fabs(db(got) - db(ref));
                n++;
                if (getenv("FACETS_VERBOSE"))
                    printf("  %s: theta %.2f phi %.2f %g GHz %g ppw: %.4f vs %.4f (pixels %.4f)\n", name, th, ph, f / 1e9,
                           ppws[pi], db(got), db(ref), db(chain_sigma(m, th, ph, f, ppws[pi], GS_FACETS_PIXELS)));
                if (!(d <= worst)) {
                    worst = d;
                    snprintf(where, sizeof where, "theta %.2f phi %.2f %g GHz %g px/lambda: %.4f vs %.4f dBsm", th,
                             ph, f / 1e9, ppws[pi], db(got), db(ref));
                }
            }
        }
    }
    gt_check(n > 0 && worst <= tol_db,
             "%s (%zu faces): %d comparisons within 30 dB of peak (%d aspect-frequencies below it skipped): worst "
             "%.4f dB (tolerance %.2f) at %s", name, m->nfaces, n, skipped, worst, tol_db, where);
}

int main(void)
{
    gs_mesh m;
    uint64_t rs = 0xfacef00dULL;
    int i, nh;
    static const int hull_pts[3] = {12, 40, 102};

    /* the reference's triangle integral against quadrature */
    {
        gs_vec3 a = gs_v3(0.01, -0.02, 0.03), b = gs_v3(0.21, 0.05, -0.04), c = gs_v3(-0.05, 0.17, 0.08);
        double worst = 0;
        for (i = 0; i < 4; i++) {
            gs_vec3 q = gs_v3_scale(radar(20 + 20 * i, 10 + 70 * i), 4 * GS_PI * (i < 2 ? 3e9 : 10e9) / C0);
            double complex g = gordon(a, b, c, q), qd = quadrature(a, b, c, q);
            worst = fmax(worst, cabs(g - qd) / cabs(qd));
        }
        gt_check(worst < 1e-9, "reference: Gordon's edge form vs 120x120 Gauss-Legendre on a triangle, 4 directions at "
                 "3 and 10 GHz: worst relative difference %.2e (< 1e-9)", worst);
    }

    /* the term's triangle integral (series below a radian of phase span, the divided differences
     * above) against Gordon's form, phase spans from 1e-9 to 300 rad, one pair of heights nearly
     * equal, in the image plane (a triangle of the plane z = h(x, y), q along z) */
    {
        double worst = 0, wspan = 0;
        uint64_t r2 = 77;
        for (i = 0; i < 4000; i++) {
            double span = pow(10, gt_urange(&r2, -9, 2.5)), q = 400;
            double x[3], y[3], h[3], a2;
            double complex got, ref;
            int k;
            for (k = 0; k < 3; k++) {
                x[k] = gt_urange(&r2, -0.05, 0.05);
                y[k] = gt_urange(&r2, -0.05, 0.05);
                h[k] = gt_urange(&r2, 0, span / q);
            }
            if (i % 5 == 0)
                h[1] = h[0] + 1e-12 * span / q; /* a near pair */
            a2 = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
            if (fabs(a2) < 1e-4)
                continue;
            got = gs_facet_triangle(0.5 * fabs(a2), h, q);
            /* Gordon in 3D on the lifted triangle, projected: divide by n . z */
            {
                gs_vec3 A = gs_v3(x[0], y[0], h[0]), B = gs_v3(x[1], y[1], h[1]), C = gs_v3(x[2], y[2], h[2]);
                gs_vec3 n = gs_v3_cross(gs_v3_sub(B, A), gs_v3_sub(C, A));
                ref = gordon(A, B, C, gs_v3(0, 0, q)) * fabs(n.z) / gs_v3_norm(n);
            }
            if (cabs(got - ref) / cabs(ref) > worst) {
                worst = cabs(got - ref) / cabs(ref);
                wspan = span;
            }
        }
        gt_check(worst < 1e-9, "the term's triangle integral against Gordon's form, 4000 triangles, phase spans 1e-9 .. "
                 "300 rad: worst relative difference %.2e at span %.3g rad (< 1e-9)", worst, wspan);
    }

    gs_mesh_init(&m);
    add_box(&m, gs_v3(-0.1, -0.1, -0.1), gs_v3(0.1, 0.1, 0.1));
    flat(&m);
    body("cube 0.2 m", &m, 1, 0.05, 6, 11);
    gs_mesh_release(&m);

    for (i = 0; i < 3; i++) {
        gs_vec3 p[102];
        int k;
        for (k = 0; k < hull_pts[i]; k++) {
            double z = gt_urange(&rs, -1, 1), a = gt_urange(&rs, 0, 2 * GS_PI), r = sqrt(1 - z * z);
            p[k] = gs_v3(0.12 * r * cos(a), 0.09 * r * sin(a), 0.1 * z);
        }
        gs_mesh_init(&m);
        nh = hull(&m, p, hull_pts[i]);
        flat(&m);
        {
            char name[64];
            snprintf(name, sizeof name, "random convex hull of %d points (%d faces)", hull_pts[i], nh);
            body(name, &m, 1, 0.05, 5, 100 + (uint64_t)i);
        }
        gs_mesh_release(&m);
    }

    gs_mesh_init(&m);
    prism(&m, 24, 0.08, 0.08, 0.25);
    flat(&m);
    body("24-sided faceted cylinder r 0.08 h 0.25", &m, 1, 0.05, 5, 21);
    gs_mesh_release(&m);
    gs_mesh_init(&m);
    prism(&m, 24, 0.08, 0, 0.2);
    flat(&m);
    body("24-sided faceted cone r 0.08 h 0.2", &m, 1, 0.05, 5, 22);
    gs_mesh_release(&m);

    /* shadowing */
    gs_mesh_init(&m);
    add_quad(&m, gs_v3(0, -0.1, 0), gs_v3(0.2, -0.1, 0), gs_v3(0.2, 0.1, 0), gs_v3(0, 0.1, 0));
    add_quad(&m, gs_v3(0, -0.1, 0), gs_v3(0, 0.1, 0), gs_v3(0, 0.1, 0.15), gs_v3(0, -0.1, 0.15));
    flat(&m);
    body("dihedral 0.2 x 0.2 + 0.2 x 0.15 plates at 90 deg", &m, 0, 0.1, 8, 31);
    gs_mesh_release(&m);
    gs_mesh_init(&m);
    add_box(&m, gs_v3(-0.1, -0.05, -0.05), gs_v3(0.1, 0.05, 0.05));
    add_box(&m, gs_v3(-0.1, -0.05, 0.05), gs_v3(-0.02, 0.05, 0.15));
    flat(&m);
    body("L-shaped block (two boxes)", &m, 0, 0.1, 8, 32);
    gs_mesh_release(&m);
    gs_mesh_init(&m);
    add_quad(&m, gs_v3(-0.15, -0.15, 0), gs_v3(0.15, -0.15, 0), gs_v3(0.15, 0.15, 0), gs_v3(-0.15, 0.15, 0));
    add_box(&m, gs_v3(-0.04, -0.05, 0.002), gs_v3(0.06, 0.03, 0.07));
    flat(&m);
    body("box on a plate", &m, 0, 0.1, 8, 33);
    gs_mesh_release(&m);

    /* the folded plates: two 0.15 x 0.3 m plates meeting on a 0.3 m ridge along y, each tilted by
     * half the fold from the xy plane (an open roof), 3 GHz, phi 0, theta 0..85 */
    {
        static const double folds[4] = {5, 10, 20, 40};
        int fi, th;
        for (fi = 0; fi < 4; fi++) {
            double t = folds[fi] * GS_PI / 360, worst = 0, wth = 0, wgot = 0, wref = 0;
            gs_vec3 r0 = gs_v3(0, -0.15, 0), r1 = gs_v3(0, 0.15, 0);
            gs_vec3 a0 = gs_v3(0.15 * cos(t), -0.15, -0.15 * sin(t)), a1 = gs_v3(0.15 * cos(t), 0.15, -0.15 * sin(t));
            gs_vec3 b0 = gs_v3(-0.15 * cos(t), -0.15, -0.15 * sin(t)), b1 = gs_v3(-0.15 * cos(t), 0.15, -0.15 * sin(t));
            gs_mesh_init(&m);
            add_quad(&m, r0, a0, a1, r1);
            add_quad(&m, r0, r1, b1, b0);
            flat(&m);
            for (th = 0; th <= 85; th += 5) {
                double ref = sigma_of(po_visible(&m, th, 0, 3e9), 3e9);
                double got = chain_sigma(&m, th, 0, 3e9, 16, GS_FACETS_AUTO), d = fabs(db(got) - db(ref));
                if (d >= worst) {
                    worst = d;
                    wth = th;
                    wgot = db(got);
                    wref = db(ref);
                }
                if (th == 70 && fi == 1)
                    printf("  10 deg fold, theta 70: %.4f dBsm (exact facet PO %.4f; the issue's figure -23.46)\n", db(got),
                           db(ref));
            }
            gt_check(worst <= 0.05, "plates folded %g deg, 3 GHz, theta 0..85 every 5, defaults but --edges none: worst "
                     "%.4f dB (tolerance 0.05) at theta %g: %.4f vs %.4f dBsm", folds[fi], worst, wth, wgot, wref);
            gs_mesh_release(&m);
        }
    }

    /* a uniform sweep of 256 frequencies (the phasor recurrence) against the direct sums */
    {
        gs_vec3 p[102];
        gs_machine mach;
        gs_rcs_job job;
        gs_rcs_row *ra = NULL, *rb = NULL;
        size_t na = 0, nb = 0, k;
        gs_err err;
        double worst = 0;
        rs = 0x5eed5eedULL;
        for (k = 0; k < 102; k++) {
            double z = gt_urange(&rs, -1, 1), a = gt_urange(&rs, 0, 2 * GS_PI), r = sqrt(1 - z * z);
            p[k] = gs_v3(0.12 * r * cos(a), 0.09 * r * sin(a), 0.1 * z);
        }
        gs_mesh_init(&m);
        hull(&m, p, 102);
        flat(&m);
        gs_machine_default(&mach);
        gs_rcs_job_init(&job, &m, &mach);
        job.theta_deg = gs_sweep_point(37);
        job.phi_deg = gs_sweep_point(61);
        job.freq_hz.start = 8e9;
        job.freq_hz.step = 4e9 / 255;
        job.freq_hz.stop = 12e9;
        job.freq_hz.n = 256;
        job.terms.edge_currents.mode = GS_EDGES_NONE;
        if (gs_rcs_run(&job, &ra, &na, NULL, &err) == GS_OK) {
            job.terms.po.sweep_direct = 1;
            if (gs_rcs_run(&job, &rb, &nb, NULL, &err) == GS_OK && na == 256 && nb == 256)
                for (k = 0; k < na; k++) {
                    double sa = creal(ra[k].S.s[GS_POL_VV] * conj(ra[k].S.s[GS_POL_VV]));
                    double sb = creal(rb[k].S.s[GS_POL_VV] * conj(rb[k].S.s[GS_POL_VV]));
                    worst = fmax(worst, fabs(db(sa) - db(sb)));
                }
        }
        gt_check(na == 256 && nb == 256 && worst <= 0.01,
                 "200-face hull, 256 frequencies 8..12 GHz: the sweep's recurrence against the direct sums, worst %.2e dB "
                 "(tolerance 0.01)", worst);
        free(ra);
        free(rb);
        gs_mesh_release(&m);
    }

    /* gs_rcs_run leaves the GRECO frame out on an all-flat mesh (the face-ID frame's depth serves),
     * gs_eval keeps it: the rows must be the same bits, edge currents (z-buffer visibility) on */
    {
        gs_machine mach;
        gs_rcs_job job;
        gs_rcs_row *ra = NULL, rb[2];
        size_t na = 0;
        gs_err err;
        gs_eval *e;
        int same = 0;
        gs_mesh_init(&m);
        add_box(&m, gs_v3(-0.1, -0.05, -0.05), gs_v3(0.1, 0.05, 0.05));
        add_box(&m, gs_v3(-0.1, -0.05, 0.05), gs_v3(-0.02, 0.05, 0.15));
        flat(&m);
        gs_mesh_find_edges(&m, 30 * GS_PI / 180);
        gs_machine_default(&mach);
        gs_rcs_job_init(&job, &m, &mach);
        job.theta_deg = gs_sweep_point(52);
        job.phi_deg = gs_sweep_point(33);
        job.freq_hz.start = 8e9;
        job.freq_hz.stop = 10e9;
        job.freq_hz.step = 2e9;
        job.freq_hz.n = 2;
        if (gs_rcs_run(&job, &ra, &na, NULL, &err) == GS_OK && na == 2 && gs_eval_open(&e, &job, &err) == GS_OK) {
            if (gs_eval_aspect(e, 52, 33, NULL, rb, NULL, &err) == GS_OK)
                same = memcmp(ra, rb, sizeof rb) == 0;
            gs_eval_close(e);
        }
        gt_check(same, "L-block with edge currents: gs_rcs_run (face-ID frame alone) == gs_eval (with the GRECO frame), "
                 "bit for bit: %s", same ? "yes" : "no");
        free(ra);
        gs_mesh_release(&m);
    }

    return gt_finish("test_facets");
}
