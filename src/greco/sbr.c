/*
 * Multiple reflections: shooting and bouncing rays seeded from the frame buffer, the PO integral
 * over each ray tube's footprint at every bounce from the second on.  See include/grecosim/sbr.h
 * for the formulas.
 *
 * Sources: H. Ling, R.-C. Chou and S.-W. Lee, "Shooting and bouncing rays: calculating the RCS of
 * an arbitrarily shaped cavity", IEEE Trans. AP 37(2):194-205, 1989 (rays, tubes, polarisation
 * through the bounces); the PO integral at each bounce point over the tube's footprint as in the
 * SBR codes that followed it (Xpatch); J. M. Rius, M. Ferrando, L. Jofre, "GRECO: graphical
 * electromagnetic computing for RCS prediction in real time", IEEE AP Magazine 35(2):7-17, 1993
 * (the first bounce from the frame and z-buffer).  The far field of J and M in the project's
 * normalisation (sigma = |S|^2, S = sqrt(4 pi) R e^{jkR} p . E_s for a unit incident field, time
 * convention e^{+jwt}):  S_pq = -j k / (2 sqrt(pi)) p . Integral (eta J + M x r) e^{jk r.x} dS,
 * with the plane wave of polarisation q arriving along -r with phase e^{jk r.x}.
 */
#include "grecosim/sbr.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Launch points and hit points are moved off their surface by this fraction of the mesh's
 * bounding-box diagonal (plus a few depth steps at launch) before the next ray starts: far above
 * the double-precision hit error and Embree's single-precision one, far below a wavelength. */
#define GS_SBR_OFFSET_REL 1e-6
/* Smallest |n . d| used for the footprint: grazing hits get a footprint of at most 1000 tubes. */
#define GS_SBR_MIN_COS 1e-3
/* A hit within a pixel of the launch point on a face whose normal is within acos(this) of the
 * reverse of the launch normal is the launch surface seen from behind (see trace_ray). */
#define GS_SBR_SELF_COS 0.9
/* Largest tangent-plane slope for sub-pixel launch points (as in the PO decode). */
#define GS_SBR_MAX_SLOPE 1000.0

typedef struct cvec {
    double complex x, y, z;
} cvec;

static cvec cv_real(gs_vec3 a)
{
    cvec r = {a.x, a.y, a.z};
    return r;
}

static double complex cv_dot(gs_vec3 a, cvec b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static cvec cv_add(cvec a, cvec b)
{
    cvec r = {a.x + b.x, a.y + b.y, a.z + b.z};
    return r;
}

static cvec cv_scale_real(gs_vec3 a, double complex s)
{
    cvec r = {s * a.x, s * a.y, s * a.z};
    return r;
}

/* a x b with a real. */
static cvec cv_rcross(gs_vec3 a, cvec b)
{
    cvec r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    return r;
}

/* a x b with b real. */
static cvec cv_crossr(cvec a, gs_vec3 b)
{
    cvec r = {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
    return r;
}

/* Inline copies of gs_v3_norm / gs_v3_unit for the per-ray loop (the library's are out of line). */
static inline double v3_norm(gs_vec3 a)
{
    return sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
}

static inline gs_vec3 v3_unit(gs_vec3 a)
{
    double n = v3_norm(a);
    return n > 0 ? gs_v3_scale(a, 1.0 / n) : gs_v3(0, 0, 0);
}

static gs_vec3 mirror(gs_vec3 v, gs_vec3 n)
{
    return gs_v3_sub(v, gs_v3_scale(n, 2.0 * gs_v3_dot(n, v)));
}

void gs_sbr_init(gs_sbr *s)
{
    memset(s, 0, sizeof *s);
}

void gs_sbr_release(gs_sbr *s)
{
    free(s->path_m);
    free(s->fx_m);
    free(s->fy_m);
    free(s->amp);
    free(s->bounce);
    free(s->face);
    gs_sbr_init(s);
}

static gs_status sbr_grow(gs_sbr *s, gs_err *err)
{
    size_t cap = s->cap ? 2 * s->cap : 4096;
    double *p = realloc(s->path_m, cap * sizeof *p), *fx, *fy;
    double complex *a;
    unsigned char *b;
    uint32_t *fc;
    if (p)
        s->path_m = p;
    fx = p ? realloc(s->fx_m, cap * sizeof *fx) : NULL;
    if (fx)
        s->fx_m = fx;
    fy = fx ? realloc(s->fy_m, cap * sizeof *fy) : NULL;
    if (fy)
        s->fy_m = fy;
    a = fy ? realloc(s->amp, 4 * cap * sizeof *a) : NULL;
    if (a)
        s->amp = a;
    b = a ? realloc(s->bounce, cap) : NULL;
    if (b)
        s->bounce = b;
    fc = b ? realloc(s->face, cap * sizeof *fc) : NULL;
    if (!fc)
        return gs_err_set(err, GS_ERR_NOMEM, "multiple reflections: out of memory for %zu contributions", cap);
    s->face = fc;
    s->cap = cap;
    return GS_OK;
}

/* The state of one ray between bounces. */
typedef struct ray_state {
    gs_vec3 x;        /* the point it leaves from (on the surface), m */
    gs_vec3 d;        /* unit direction */
    gs_vec3 dp[2];    /* the tube's edges: position differentials at x (on the surface), m */
    gs_vec3 dd[2];    /* and direction differentials (across d), dimensionless */
    cvec A[2];        /* field vectors for transmit V, H (unit incident field, no spreading) */
    double L;         /* length travelled from the launch point, m */
    double side;      /* signed cross-section at the last surface, times (-1)^reflections, m^2 */
    int refl;         /* reflections so far */
    int caustics;     /* caustics passed (sign changes of side) */
    int launch_dn;    /* 1: the launch surface's normal derivative is still to be applied to dd
                         (done only for rays that hit something: most leave the target) */
    gs_vec3 n0, top;  /* launch normal, and a point on the radar's side above the launch point */
} ray_state;

/* Derivative of the unit shading normal along the surface displacement dpv on face t (vertex
 * normals nrm, interpolated linearly and renormalised); sgn = -1 where the normal was turned to
 * face the ray.  Zero for faces whose vertex normals agree (flat faces). */
static gs_vec3 normal_derivative(const gs_mesh *m, const uint32_t *t, double b1, double b2, gs_vec3 dpv, double sgn)
{
    gs_vec3 p0 = m->pos[t[0]], e1 = gs_v3_sub(m->pos[t[1]], p0), e2 = gs_v3_sub(m->pos[t[2]], p0);
    gs_vec3 n0 = m->nrm[t[0]], dn1 = gs_v3_sub(m->nrm[t[1]], n0), dn2 = gs_v3_sub(m->nrm[t[2]], n0), mm, dm, nu;
    double a = gs_v3_dot(e1, e1), b = gs_v3_dot(e1, e2), c = gs_v3_dot(e2, e2), det = a * c - b * b, len;
    double p1 = gs_v3_dot(e1, dpv), p2 = gs_v3_dot(e2, dpv), db1, db2;
    if (gs_v3_dot(dn1, dn1) == 0 && gs_v3_dot(dn2, dn2) == 0)
        return gs_v3(0, 0, 0);
    if (!(fabs(det) > 0))
        return gs_v3(0, 0, 0);
    db1 = (c * p1 - b * p2) / det;
    db2 = (a * p2 - b * p1) / det;
    mm = gs_v3_add(n0, gs_v3_add(gs_v3_scale(dn1, b1), gs_v3_scale(dn2, b2)));
    len = v3_norm(mm);
    if (!(len > 0))
        return gs_v3(0, 0, 0);
    nu = gs_v3_scale(mm, 1.0 / len);
    dm = gs_v3_add(gs_v3_scale(dn1, db1), gs_v3_scale(dn2, db2));
    return gs_v3_scale(gs_v3_sub(dm, gs_v3_scale(nu, gs_v3_dot(nu, dm))), sgn / len);
}

/* The direction differentials after reflection about n (unit) with normal differentials dn[]:
 * R = d - 2 (d.n) n, dR = dD - 2 [(d.n) dN + (dD.n + d.dN) n] (Igehy, "Tracing ray
 * differentials", SIGGRAPH 1999). */
static void reflect_differentials(gs_vec3 d, gs_vec3 n, const gs_vec3 dn[2], gs_vec3 dd[2])
{
    int i;
    for (i = 0; i < 2; i++)
        dd[i] = gs_v3_sub(dd[i], gs_v3_scale(gs_v3_add(gs_v3_scale(dn[i], gs_v3_dot(d, n)),
                                                       gs_v3_scale(n, gs_v3_dot(dd[i], n) + gs_v3_dot(d, dn[i]))),
                                             2.0));
}

/* Reflect the fields A (arriving along d) at the surface with unit normal n (n . d < 0) and
 * material mat: B, the new direction *dr. */
static void reflect(const gs_material *mat, gs_vec3 n, gs_vec3 d, const cvec A[2], cvec B[2], gs_vec3 *dr)
{
    double cos_ti = -gs_v3_dot(n, d);
    gs_vec3 s = gs_v3_cross(d, n), p, mp;
    double complex gte, gtm;
    int q;
    if (v3_norm(s) < 1e-9) {
        /* normal incidence: Gamma_TE = Gamma_TM, any s across n will do */
        gs_vec3 a = fabs(n.x) < 0.9 ? gs_v3(1, 0, 0) : gs_v3(0, 1, 0);
        s = gs_v3_cross(a, n);
    }
    s = v3_unit(s);
    p = gs_v3_cross(s, d);
    mp = mirror(p, n);
    gs_material_reflection(mat, cos_ti, &gte, &gtm);
    for (q = 0; q < 2; q++)
        B[q] = cv_add(cv_scale_real(s, gte * cv_dot(s, A[q])), cv_scale_real(mp, gtm * cv_dot(p, A[q])));
    *dr = mirror(d, n);
}

static double clamp_slope(double s)
{
    return s > GS_SBR_MAX_SLOPE ? GS_SBR_MAX_SLOPE : s < -GS_SBR_MAX_SLOPE ? -GS_SBR_MAX_SLOPE : s;
}

typedef struct trace_ctx {
    gs_sbr *s;
    const gs_tracer *tr;
    const gs_mesh *m;
    const gs_material *mats;
    const gs_view *v;
    int bounces;
    double delta;     /* tube side, m */
    double eps;       /* surface offset, m */
    gs_vec3 r, V, H;  /* radar direction and the polarisation basis */
} trace_ctx;

static const gs_material pec = {GS_MAT_PEC, 0, 0};

static const gs_material *face_material(const trace_ctx *c, uint32_t f)
{
    if (!c->mats || !c->m->mat)
        return &pec;
    if (c->m->mat[f] >= c->m->nmats)
        return &c->mats[0];
    return &c->mats[c->m->mat[f]];
}

/* The ray from its launch state through bounces 2..N. */
static gs_status trace_ray(trace_ctx *c, ray_state *ry, double x0r, gs_vec3 n_launch, double launch_eps,
                           gs_err *err)
{
    const gs_mesh *m = c->m;
    gs_vec3 off = n_launch;
    double off_eps = launch_eps;
    int b;
    gs_status st;

    for (b = 2; b <= c->bounces; b++) {
        gs_ray_hit hit;
        gs_vec3 org = gs_v3_add(ry->x, gs_v3_scale(off, off_eps)), x, ng, ns, dr, p[3];
        const uint32_t *t;
        const gs_material *mat;
        cvec B[2];
        double cosd, nsgn, spread;
        int visible, q;

        int retry;
        for (retry = 0;; retry++) {
            if (!gs_tracer_intersect(c->tr, org, ry->d, INFINITY, &hit))
                return GS_OK;
            x = gs_v3_add(org, gs_v3_scale(ry->d, hit.t));
            t = m->tri[hit.face];
            p[0] = m->pos[t[0]];
            p[1] = m->pos[t[1]];
            p[2] = m->pos[t[2]];
            ng = v3_unit(gs_v3_cross(gs_v3_sub(p[1], p[0]), gs_v3_sub(p[2], p[0])));
            if (gs_v3_dot(ng, ry->d) > 0)
                ng = gs_v3_scale(ng, -1.0); /* the side the ray arrives on (two-sided surfaces) */
            /* a launch point a little below its own face (the frame's depth is not exact to
             * the last micrometre: rasteriser snapping, float transforms) meets that face from
             * behind at once; such a hit, within a pixel and on a face turned against the
             * launch normal, is the launch surface itself: go on past it */
            if (b > 2 || retry >= 4 || hit.t >= c->v->pixel_m || gs_v3_dot(ng, n_launch) > -GS_SBR_SELF_COS)
                break;
            org = gs_v3_add(x, gs_v3_scale(ry->d, c->eps));
            c->s->self_hits++;
        }
        c->s->reached[b]++;
        if (ry->launch_dn) {
            /* the spreading from the launch surface: the face under the launch point, from a ray
             * from the radar's side */
            gs_ray_hit ph;
            gs_vec3 dn[2] = {gs_v3(0, 0, 0), gs_v3(0, 0, 0)}, d0 = gs_v3_scale(c->r, -1.0);
            ry->launch_dn = 0;
            if (gs_tracer_intersect(c->tr, ry->top, d0, INFINITY, &ph)) {
                const uint32_t *tf = m->tri[ph.face];
                gs_vec3 nf = gs_v3_add(gs_v3_add(gs_v3_scale(m->nrm[tf[0]], 1.0 - ph.b1 - ph.b2),
                                                 gs_v3_scale(m->nrm[tf[1]], ph.b1)),
                                       gs_v3_scale(m->nrm[tf[2]], ph.b2));
                double sg = gs_v3_dot(nf, ry->n0) < 0 ? -1.0 : 1.0;
                dn[0] = normal_derivative(m, tf, ph.b1, ph.b2, ry->dp[0], sg);
                dn[1] = normal_derivative(m, tf, ph.b1, ph.b2, ry->dp[1], sg);
                reflect_differentials(d0, ry->n0, dn, ry->dd);
            }
        }
        {
            double tt = v3_norm(gs_v3_sub(x, ry->x));
            ry->L += tt;
            /* the tube's edges carried to the facet: dP' = dP + t dD - d ((dP + t dD).n_g / (d.n_g)) */
            for (q = 0; q < 2; q++) {
                gs_vec3 w = gs_v3_add(ry->dp[q], gs_v3_scale(ry->dd[q], tt));
                ry->dp[q] = gs_v3_sub(w, gs_v3_scale(ry->d, gs_v3_dot(w, ng) / gs_v3_dot(ry->d, ng)));
            }
        }
        ns = ng;
        nsgn = 0;
        if (m->nrm) {
            double w0 = 1.0 - hit.b1 - hit.b2;
            gs_vec3 ni = gs_v3_add(gs_v3_add(gs_v3_scale(m->nrm[t[0]], w0), gs_v3_scale(m->nrm[t[1]], hit.b1)),
                                   gs_v3_scale(m->nrm[t[2]], hit.b2));
            double sg = 1.0;
            ni = v3_unit(ni);
            if (gs_v3_dot(ni, ng) < 0)
                ni = gs_v3_scale(ni, -1.0), sg = -1.0;
            if (gs_v3_dot(ni, ry->d) < 0)
                ns = ni, nsgn = sg; /* else the smooth normal turns from the ray: keep the facet's */
        }
        mat = face_material(c, hit.face);
        reflect(mat, ns, ry->d, ry->A, B, &dr);
        cosd = -gs_v3_dot(ns, ry->d);
        /* the tube's cross-section here, its spreading since the launch (energy conserved along the
         * tube: |E| ~ sqrt(delta^2 / area)) and the caustics passed (a sign change of the area
         * beyond the mirror's: each multiplies the field by e^{+j pi/2}) */
        {
            double sec = gs_v3_dot(gs_v3_cross(ry->dp[0], ry->dp[1]), ry->d), side = (ry->refl & 1) ? -sec : sec;
            double a0 = c->delta * c->delta, asec = fabs(sec) > 1e-6 * a0 ? fabs(sec) : 1e-6 * a0;
            if ((side > 0) != (ry->side > 0))
                ry->caustics++;
            ry->side = side;
            spread = sqrt(a0 / asec);
        }
        /* the radar sees the hit if its side of the face looks at it and nothing is in between */
        visible = gs_v3_dot(ng, c->r) > 0 &&
                  !gs_tracer_occluded(c->tr, gs_v3_add(x, gs_v3_scale(ng, c->eps)), c->r, INFINITY);
        if (visible) {
            /* the footprint is the parallelogram of the tube's edges on the facet; over it the phase
             * is k (r - d) . u, the arriving wave's and the radiated one's (r - d' would do on a flat
             * face, not where the smooth normal differs from the facet's) */
            double dA = v3_norm(gs_v3_cross(ry->dp[0], ry->dp[1])) * spread;
            double complex turn = ry->caustics & 2 ? -1.0 : 1.0;
            gs_vec3 g = gs_v3_sub(c->r, ry->d);
            size_t i;
            (void)cosd;
            if (ry->caustics & 1)
                turn *= I;
            if (c->s->n == c->s->cap && (st = sbr_grow(c->s, err)))
                return st;
            i = c->s->n++;
            c->s->path_m[i] = x0r + gs_v3_dot(c->r, x) - ry->L;
            c->s->fx_m[i] = 0.5 * gs_v3_dot(g, ry->dp[0]);
            c->s->fy_m[i] = 0.5 * gs_v3_dot(g, ry->dp[1]);
            c->s->bounce[i] = (unsigned char)b;
            c->s->face[i] = hit.face;
            for (q = 0; q < 2; q++) {
                /* eta J = n x (d x A + d' x B), M = -n x (A + B); p . (eta J + M x r) */
                cvec ej = cv_rcross(ns, cv_add(cv_rcross(ry->d, ry->A[q]), cv_rcross(dr, B[q])));
                cvec mm = cv_rcross(ns, cv_add(ry->A[q], B[q]));
                cvec tot = cv_add(ej, cv_crossr(mm, gs_v3_scale(c->r, -1.0)));
                double complex av = cv_dot(c->V, tot) * dA * turn, ah = cv_dot(c->H, tot) * dA * turn;
                if (q == 0) { /* transmit V */
                    c->s->amp[4 * i + GS_POL_VV] = av;
                    c->s->amp[4 * i + GS_POL_HV] = ah;
                } else {      /* transmit H */
                    c->s->amp[4 * i + GS_POL_VH] = av;
                    c->s->amp[4 * i + GS_POL_HH] = ah;
                }
            }
        } else {
            c->s->hidden++;
        }
        if (b == c->bounces || gs_v3_dot(dr, ng) <= 0)
            return GS_OK; /* the last bounce, or the smooth normal sends the ray into the face */
        ry->A[0] = B[0];
        ry->A[1] = B[1];
        {
            gs_vec3 dn[2] = {gs_v3(0, 0, 0), gs_v3(0, 0, 0)};
            if (nsgn != 0) {
                dn[0] = normal_derivative(m, t, hit.b1, hit.b2, ry->dp[0], nsgn);
                dn[1] = normal_derivative(m, t, hit.b1, hit.b2, ry->dp[1], nsgn);
            }
            reflect_differentials(ry->d, ns, dn, ry->dd);
        }
        ry->refl++;
        ry->d = dr;
        ry->x = x;
        off = ng;
        off_eps = c->eps;
    }
    return GS_OK;
}

gs_status gs_sbr_trace(gs_sbr *s, const gs_tracer *tr, const gs_mesh *m, const gs_material *mats, const gs_frame *fb,
                       const gs_view *v, int bounces, double lambda_min_m, double rays_per_wavelength, gs_err *err)
{
    trace_ctx c;
    gs_vec3 lo, hi;
    uint32_t zc = gs_frame_zclear(fb);
    double depth_step = (v->hmax_m - v->hmin_m) / (double)zc, launch_eps, rpw, nsub_d;
    int i, j, a, bb, nsub, need_face, smooth;
    size_t b;
    gs_status st;

    s->n = 0;
    s->rays = 0;
    s->hidden = 0;
    s->self_hits = 0;
    for (b = 0; b <= GS_SBR_MAX_BOUNCES; b++)
        s->reached[b] = 0;
    if (bounces < 2 || bounces > GS_SBR_MAX_BOUNCES)
        return gs_err_set(err, GS_ERR_ARG, "multiple reflections: %d bounces is outside 2..%d", bounces,
                          GS_SBR_MAX_BOUNCES);
    if (!(lambda_min_m > 0) || !isfinite(lambda_min_m))
        return gs_err_set(err, GS_ERR_ARG, "multiple reflections: wavelength %g m is not positive", lambda_min_m);
    rpw = rays_per_wavelength > 0 ? rays_per_wavelength : GS_SBR_RAYS_PER_WAVELENGTH;
    nsub_d = ceil(rpw * v->pixel_m / lambda_min_m - 1e-9);
    nsub = nsub_d < 1 ? 1 : nsub_d > GS_SBR_MAX_SUB ? GS_SBR_MAX_SUB : (int)nsub_d;
    s->sub = nsub;
    gs_mesh_bounds(m, &lo, &hi);
    memset(&c, 0, sizeof c);
    c.s = s;
    c.tr = tr;
    c.m = m;
    c.mats = mats;
    c.v = v;
    c.bounces = bounces;
    c.delta = v->pixel_m / nsub;
    c.eps = GS_SBR_OFFSET_REL * v3_norm(gs_v3_sub(hi, lo));
    c.r = v->ez;
    c.V = gs_v3_scale(v->ey, -1.0); /* theta-hat */
    c.H = v->ex;                    /* phi-hat */
    /* launch points sit on the z-buffer's quantised depth, sub-pixel ones on the decoded tangent
     * plane (whose direction errs by up to 0.4 deg at 8 colour bits) */
    launch_eps = c.eps + 4.0 * depth_step + (nsub > 1 ? 0.01 * v->pixel_m : 0.0);
    need_face = mats && m->mat && m->nmats > 1;
    /* a mesh with vertex normals that differ within some face is curved: the launch tubes spread */
    smooth = 0;
    if (m->nrm) {
        size_t f;
        for (f = 0; f < m->nfaces && !smooth; f++) {
            const uint32_t *tf = m->tri[f];
            gs_vec3 a0 = m->nrm[tf[0]], a1 = m->nrm[tf[1]], a2 = m->nrm[tf[2]];
            smooth = a0.x != a1.x || a0.y != a1.y || a0.z != a1.z || a0.x != a2.x || a0.y != a2.y || a0.z != a2.z;
        }
    }
    { /* the rays this frame launches, counted before any is traced (docs/limits.md) */
        size_t pix, covered = 0, npix = (size_t)fb->width * (size_t)fb->height;
        for (pix = 0; pix < npix; pix++)
            covered += fb->z[pix] != zc;
        if ((double)covered * nsub * nsub > GS_SBR_MAX_RAYS)
            return gs_err_set(err, GS_ERR_RANGE,
                              "multiple reflections: %.3g rays (%zu pixels x %d x %d sub-rays; limit %.3g, docs/limits.md): "
                              "lower --ray-density or the image size",
                              (double)covered * nsub * nsub, covered, nsub, nsub, GS_SBR_MAX_RAYS);
    }
    for (j = 0; j < fb->height; j++)
        for (i = 0; i < fb->width; i++) {
            size_t pix = (size_t)j * fb->width + (size_t)i;
            double nsc[3], h, px, py, sx, sy;
            gs_vec3 n0;
            if (fb->z[pix] == zc)
                continue;
            gs_hw_decode_normal(fb, pix, nsc);
            if (!(nsc[2] > 0))
                continue;
            h = gs_view_height(v, fb, fb->z[pix]);
            gs_view_pixel_xy(v, i, j, &px, &py);
            sx = clamp_slope(nsc[0] / nsc[2]);
            sy = clamp_slope(nsc[1] / nsc[2]);
            n0 = gs_v3_add(gs_v3_add(gs_v3_scale(v->ex, nsc[0]), gs_v3_scale(v->ey, nsc[1])),
                           gs_v3_scale(v->ez, nsc[2]));
            for (bb = 0; bb < nsub; bb++)
                for (a = 0; a < nsub; a++) {
                    double al = ((a + 0.5) / nsub - 0.5) * v->pixel_m, be = ((bb + 0.5) / nsub - 0.5) * v->pixel_m;
                    double hh = h - sx * al - sy * be;
                    gs_vec3 o = gs_v3_add(gs_v3_add(gs_v3_scale(v->ex, px + al), gs_v3_scale(v->ey, py + be)),
                                          gs_v3_scale(v->ez, hh));
                    const gs_material *mat = mats ? &mats[0] : &pec; /* one material: no lookup */
                    ray_state ry;
                    cvec B[2];
                    if (need_face) {
                        /* which face the pixel shows: a ray from the radar side */
                        gs_ray_hit ph;
                        gs_vec3 top = gs_v3_add(o, gs_v3_scale(v->ez, v->hmax_m - hh + v->pixel_m));
                        mat = gs_tracer_intersect(tr, top, gs_v3_scale(v->ez, -1.0), INFINITY, &ph)
                                  ? face_material(&c, ph.face)
                                  : &mats[0];
                    }
                    gs_vec3 d0 = gs_v3_scale(v->ez, -1.0), dn[2] = {gs_v3(0, 0, 0), gs_v3(0, 0, 0)};
                    int q;
                    ry.x = o;
                    ry.d = d0;
                    ry.A[0] = cv_real(c.V);
                    ry.A[1] = cv_real(c.H);
                    ry.L = 0;
                    /* the tube: the square delta x delta across the incident plane wave, on the
                     * pixel's tangent plane; its spreading from the launch surface's curvature,
                     * taken from the mesh under the launch point (smooth meshes) */
                    ry.dp[0] = gs_v3_scale(v->ex, c.delta);
                    ry.dp[1] = gs_v3_scale(v->ey, c.delta);
                    for (q = 0; q < 2; q++) {
                        ry.dp[q] = gs_v3_sub(ry.dp[q], gs_v3_scale(d0, gs_v3_dot(ry.dp[q], n0) / gs_v3_dot(d0, n0)));
                        ry.dd[q] = gs_v3(0, 0, 0);
                    }
                    ry.side = -c.delta * c.delta;
                    ry.refl = 0;
                    ry.caustics = 0;
                    ry.launch_dn = smooth;
                    ry.n0 = n0;
                    ry.top = gs_v3_add(o, gs_v3_scale(v->ez, v->hmax_m - hh + v->pixel_m));
                    reflect(mat, n0, ry.d, ry.A, B, &ry.d);
                    reflect_differentials(d0, n0, dn, ry.dd); /* a plane wave: dd = 0 until launch_dn */
                    ry.refl = 1;
                    ry.A[0] = B[0];
                    ry.A[1] = B[1];
                    s->rays++;
                    if ((st = trace_ray(&c, &ry, gs_v3_dot(c.r, o), n0, launch_eps, err)))
                        return st;
                }
        }
    return GS_OK;
}

static double sinc(double u)
{
    if (fabs(u) < 1e-4)
        return 1.0 - u * u / 6.0;
    return sin(u) / u;
}

static double complex term_exact(const gs_sbr *s, size_t i, double k);

void gs_sbr_add(const gs_sbr *s, double freq_hz, gs_smatrix *S)
{
    double k = 2.0 * GS_PI * freq_hz / GS_C0;
    double complex acc[GS_NPOL] = {0, 0, 0, 0}, c = -I * k / (2.0 * sqrt(GS_PI));
    size_t i;
    int p;
    for (i = 0; i < s->n; i++) {
        double complex e = term_exact(s, i, k);
        const double complex *a = s->amp + 4 * i;
        for (p = 0; p < GS_NPOL; p++)
            acc[p] += a[p] * e;
    }
    for (p = 0; p < GS_NPOL; p++)
        S->s[p] += c * acc[p];
}

/* One frequency's contribution weights, exact: e^{j k P} sinc(k fx) sinc(k fy). */
static double complex term_exact(const gs_sbr *s, size_t i, double k)
{
    double ph = k * s->path_m[i], w = sinc(k * s->fx_m[i]) * sinc(k * s->fy_m[i]);
    return w * (cos(ph) + I * sin(ph));
}

/* sinc(u) for |u| <= GS_SBR_SERIES_U by its series to u^4: the next term, u^6/5040, is below
 * 4e-12 there. */
#define GS_SBR_SERIES_U 0.05
static double sinc_series(double u)
{
    double u2 = u * u;
    return 1.0 - u2 / 6.0 + u2 * u2 / 120.0;
}

gs_status gs_sbr_add_sweep(const gs_sbr *s, double f0_hz, double df_hz, size_t nf, gs_rcs_row *rows, gs_err *err)
{
    double *acc; /* nf x 8: re, im of each polarisation */
    double *k;
    size_t i, f;
    int p;
    if (nf == 0)
        return GS_OK;
    if (!(f0_hz > 0) || !isfinite(f0_hz) || !isfinite(df_hz) || !(f0_hz + (double)(nf - 1) * df_hz > 0))
        return gs_err_set(err, GS_ERR_ARG, "multiple reflections: sweep %g Hz + n x %g Hz is not positive", f0_hz, df_hz);
    acc = calloc(8 * nf, sizeof *acc);
    k = malloc(nf * sizeof *k);
    if (!acc || !k) {
        free(acc);
        free(k);
        return gs_err_set(err, GS_ERR_NOMEM, "multiple reflections: out of memory for %zu frequencies", nf);
    }
    for (f = 0; f < nf; f++)
        k[f] = 2.0 * GS_PI * (f0_hz + (double)f * df_hz) / GS_C0;
    for (i = 0; i < s->n; i++) {
        const double complex *a = s->amp + 4 * i;
        double ar[GS_NPOL], ai[GS_NPOL];
        double kmax = k[0] > k[nf - 1] ? k[0] : k[nf - 1], dk = k[1 < nf ? 1 : 0] - k[0];
        double P = s->path_m[i], fx = s->fx_m[i], fy = s->fy_m[i];
        /* the footprint factor by its series wherever |k f| stays small (rays sent back toward
         * the radar: almost all that matter); else sin(k f) by recurrence too */
        int series = fabs(kmax * fx) <= GS_SBR_SERIES_U && fabs(kmax * fy) <= GS_SBR_SERIES_U;
        double zr = 0, zi = 0, dzr = cos(dk * P), dzi = sin(dk * P);
        double xr = 0, xi = 0, dxr = cos(dk * fx), dxi = sin(dk * fx);
        double yr = 0, yi = 0, dyr = cos(dk * fy), dyi = sin(dk * fy);
        for (p = 0; p < GS_NPOL; p++) {
            ar[p] = creal(a[p]);
            ai[p] = cimag(a[p]);
        }
        for (f = 0; f < nf; f++) {
            double w, tr, ti, *ac = acc + 8 * f;
            if (f % GS_SBR_SWEEP_RESEED == 0) {
                /* reseed the recurrences from libm */
                zr = cos(k[f] * P), zi = sin(k[f] * P);
                if (!series)
                    xr = cos(k[f] * fx), xi = sin(k[f] * fx), yr = cos(k[f] * fy), yi = sin(k[f] * fy);
            } else {
                double t = zr * dzr - zi * dzi;
                zi = zr * dzi + zi * dzr;
                zr = t;
                if (!series) {
                    t = xr * dxr - xi * dxi;
                    xi = xr * dxi + xi * dxr;
                    xr = t;
                    t = yr * dyr - yi * dyi;
                    yi = yr * dyi + yi * dyr;
                    yr = t;
                }
            }
            if (series) {
                w = sinc_series(k[f] * fx) * sinc_series(k[f] * fy);
            } else {
                double ux = k[f] * fx, uy = k[f] * fy;
                w = (fabs(ux) <= GS_SBR_SERIES_U ? sinc_series(ux) : xi / ux) *
                    (fabs(uy) <= GS_SBR_SERIES_U ? sinc_series(uy) : yi / uy);
            }
            tr = w * zr;
            ti = w * zi;
            for (p = 0; p < GS_NPOL; p++) {
                ac[2 * p] += ar[p] * tr - ai[p] * ti;
                ac[2 * p + 1] += ar[p] * ti + ai[p] * tr;
            }
        }
    }
    for (f = 0; f < nf; f++) {
        double complex c = -I * k[f] / (2.0 * sqrt(GS_PI));
        for (p = 0; p < GS_NPOL; p++)
            rows[f].S.s[p] += c * (acc[8 * f + 2 * p] + I * acc[8 * f + 2 * p + 1]);
    }
    free(acc);
    free(k);
    return GS_OK;
}
