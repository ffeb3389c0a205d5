/*
 * The antenna analysis (include/grecosim/antenna.h; docs/antennas.md): the feed's view on the
 * accelerator, its pixels decoded into points, normals and PO currents, blockage, and the
 * radiation integral.
 *
 * Pixel -> point.  The feed's view is a perspective view from the phase centre (gs_view_fit_persp)
 * whose depth codes give the eye depth w (gs_view_eye_depth); pixel (i, j)'s ray s has
 * sec = sqrt(1 + tx^2 + ty^2), so the point is r = eye + w sec s at distance rho = w sec.
 * Normal: the colour (gs_hw_decode_normal) in the view's axes; the two-sided frame shows the
 * normal facing the feed.  Pixel area on the surface: dA = rho^2 dOmega / |n . s| with the pixel's
 * solid angle dOmega = pixel^2 / sec^3 (tangent units).
 *
 * PO currents.  The feed's field at r is e(s) e^{-jk rho} / rho, H = s x E / eta0, J = 2 n x H
 * (REFERENCES section 8); what is kept per pixel is a = eta0 J dA e^{jk rho}
 * = 2 n x (s x e) rho dOmega / |n . s| and the phase k rho.
 *
 * Radiation.  rE e^{jkR} = -j k / (4 pi) r x (r x N) = j k / (4 pi) N_perp,
 * N = sum_p a_p e^{j (k r . r_p - k rho_p)}, plus the feed's own far field e(r) e^{jk r . r_feed}.
 */
#include "grecosim/antenna.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ANT_BLOCK 256 /* pixels per block of the radiation sum (the arrays are padded to whole blocks) */
#define ANT_FRONT_MIN 0.5 /* the feed must see the reflector's front (n_z > 0) over this share of its area */

void gs_antenna_release(gs_antenna *a)
{
    int k;
    gs_frame_release(&a->fr_refl);
    gs_frame_release(&a->fr_block);
    for (k = 0; k < GS_ANT_MAX_VIEWS - 1; k++) {
        gs_frame_release(&a->xrefl[k]);
        gs_frame_release(&a->xblock[k]);
    }
    free(a->px.x);
    free(a->px.y);
    free(a->px.z);
    for (k = 0; k < 3; k++) {
        free(a->px.ar[k]);
        free(a->px.ai[k]);
    }
    free(a->px.kr);
    free(a->px.da_m2);
    free(a->px.nz);
    free(a->px.g_domega);
    free(a->px.blk_feed);
    free(a->px.blk_out);
    memset(&a->px, 0, sizeof a->px);
}

static gs_status px_alloc(gs_ant_pixels *p, size_t n, gs_err *err)
{
    int k, ok = 1;
    /* padded to whole blocks of zeros (no current, weight 0), for the fixed-length loops below */
    size_t m = (n / ANT_BLOCK + 1) * ANT_BLOCK;
    p->x = calloc(m, sizeof *p->x);
    p->y = calloc(m, sizeof *p->y);
    p->z = calloc(m, sizeof *p->z);
    for (k = 0; k < 3; k++) {
        p->ar[k] = calloc(m, sizeof *p->ar[k]);
        p->ai[k] = calloc(m, sizeof *p->ai[k]);
        ok = ok && p->ar[k] && p->ai[k];
    }
    p->kr = calloc(m, sizeof *p->kr);
    p->da_m2 = calloc(m, sizeof *p->da_m2);
    p->nz = calloc(m, sizeof *p->nz);
    p->g_domega = calloc(m, sizeof *p->g_domega);
    p->blk_feed = calloc(m, 1);
    p->blk_out = calloc(m, 1);
    if (!ok || !p->x || !p->y || !p->z || !p->kr || !p->da_m2 || !p->nz || !p->g_domega || !p->blk_feed ||
        !p->blk_out)
        return gs_err_set(err, GS_ERR_NOMEM, "antenna: %zu pixels: out of memory", n);
    return GS_OK;
}

/*
 * PURPOSE  Mark the pixels whose outgoing ray toward the boresight (+z) meets a blocker.
 * METHOD   The blockers rendered orthographically from +z (gs_view_fit at theta = 0 over the
 *          reflector and the blockers, the same pixel size as lambda / ppw); a point is blocked
 *          when the blocker frame covers its (x, y) and the blocker's height exceeds the point's
 *          by more than a pixel.  One direction for the whole pattern: see docs/antennas.md for
 *          the error this allows off boresight.
 */
static gs_status mask_outgoing(gs_antenna *a, gs_err *err)
{
    gs_mesh all;
    gs_view vb;
    gs_view_req req;
    gs_frame fb;
    gs_status st;
    size_t p;
    double lambda = GS_C0 / a->set.freq_hz;
    memset(&fb, 0, sizeof fb);
    gs_mesh_init(&all);
    if ((st = gs_mesh_append(&all, a->refl)) || (st = gs_mesh_append(&all, a->block))) {
        gs_mesh_release(&all);
        return gs_err_set(err, st, "antenna: out of memory");
    }
    memset(&req, 0, sizeof req);
    req.freq_hz = a->set.freq_hz;
    req.ppw = a->set.ppw > 0 ? a->set.ppw : 8;
    req.max_res = a->set.max_res > 0 ? a->set.max_res : GS_HW_MAX_VIEWPORT;
    req.margin_px = 1;
    st = gs_view_fit(&vb, &all, 0, 0, &req, NULL, err);
    gs_mesh_release(&all);
    if (st)
        return st;
    if ((st = a->set.render(a->set.m, a->block, &vb, &fb, NULL, err)))
        return st;
    for (p = 0; p < a->px.n; p++) {
        gs_vec3 r = gs_v3(a->px.x[p], a->px.y[p], a->px.z[p]);
        double sx = gs_v3_dot(r, vb.ex), sy = gs_v3_dot(r, vb.ey), h = gs_v3_dot(r, vb.ez);
        long i = (long)floor((sx - vb.x0_m) / vb.pixel_m), j = (long)floor((sy - vb.y0_m) / vb.pixel_m);
        size_t q;
        if (i < 0 || j < 0 || i >= vb.width || j >= vb.height)
            continue;
        q = (size_t)j * (size_t)vb.width + (size_t)i;
        if (gs_frame_covered(&fb, q) && gs_view_height(&vb, &fb, fb.z[q]) > h + vb.pixel_m)
            a->px.blk_out[p] = 1;
    }
    (void)lambda;
    gs_frame_release(&fb);
    return GS_OK;
}

/* View k of the feed (0: a->view) and its frames. */
static gs_view *view_k(gs_antenna *a, int k) { return k ? &a->xview[k - 1] : &a->view; }
static gs_frame *refl_k(gs_antenna *a, int k) { return k ? &a->xrefl[k - 1] : &a->fr_refl; }
static gs_frame *block_k(gs_antenna *a, int k) { return k ? &a->xblock[k - 1] : &a->fr_block; }

/* 1 if pixel (x, y) of view k is one the analysis counts: every pixel of a single view; in a cube
 * map those whose centre ray lies in the face's window -1 <= t < 1. */
static int counted(const gs_antenna *a, const gs_view *v, int x, int y)
{
    double tx, ty;
    if (a->nviews == 1)
        return 1;
    gs_view_pixel_xy(v, x, y, &tx, &ty);
    return tx >= -1 && tx < 1 && ty >= -1 && ty < 1;
}

/*
 * PURPOSE  The feed's views: one perspective view fitted to the reflector, or, when the reflector
 *          spans more than GS_VIEW_MAX_HALF_ANGLE_DEG from the feed's aim, the faces of a cube map
 *          about the feed (its aim, the opposite and four sides) that have the reflector in front.
 *          The near plane of each is moved in front of the nearest blocker.
 */
static gs_status feed_views(gs_antenna *a, const gs_view_req *req, gs_err *err)
{
    const gs_feed *feed = a->feed;
    gs_status st;
    gs_err e2;
    int k;
    a->nviews = 1;
    st = gs_view_fit_persp(&a->view, a->refl, feed->pos_m, feed->ez, req, &a->capped, &e2);
    if (st && !strstr(e2.msg, "deg from the eye's axis")) {
        if (err)
            *err = e2;
        return st;
    }
    if (st) {
        const gs_vec3 ax[6] = {feed->ez, gs_v3_scale(feed->ez, -1), feed->ex, gs_v3_scale(feed->ex, -1), feed->ey,
                               gs_v3_scale(feed->ey, -1)};
        const gs_vec3 xd[6] = {feed->ex, feed->ex, feed->ez, feed->ez, feed->ex, feed->ex};
        a->nviews = 0;
        for (k = 0; k < 6; k++) {
            gs_view *v = view_k(a, a->nviews);
            if (gs_view_persp_face(v, a->refl, feed->pos_m, ax[k], xd[k], req, &e2) == GS_OK)
                a->nviews++;
        }
        if (a->nviews == 0)
            return gs_err_set(err, GS_ERR_ARG, "antenna: the feed sees nothing of the reflector");
    }
    if (a->block)
        for (k = 0; k < a->nviews; k++) {
            gs_view *v = view_k(a, k);
            size_t i;
            for (i = 0; i < a->block->nverts; i++) {
                double w = -gs_v3_dot(gs_v3_sub(a->block->pos[i], v->eye_m), v->ez);
                if (w > 0 && w < v->near_m)
                    v->near_m = fmax(w * (1 - 1.0 / 1024), v->far_m / 4096.0);
            }
        }
    return GS_OK;
}

gs_status gs_antenna_prepare(gs_antenna *a, const gs_ant_setup *set, const gs_mesh *refl, const gs_mesh *block,
                             const gs_feed *feed, gs_err *err)
{
    gs_view_req req;
    gs_status st;
    const int has_block = block && block->nfaces > 0;
    double front = 0, total = 0;
    size_t i, n;
    int x, y, k;

    memset(a, 0, sizeof *a);
    a->set = *set;
    a->refl = refl;
    a->block = has_block ? block : NULL;
    a->feed = feed;
    if (!(set->freq_hz > 0))
        return gs_err_set(err, GS_ERR_ARG, "antenna: frequency must be positive");
    memset(&req, 0, sizeof req);
    req.freq_hz = set->freq_hz;
    req.ppw = set->ppw > 0 ? set->ppw : 8;
    req.res = set->res;
    req.max_res = set->max_res > 0 ? set->max_res : GS_HW_MAX_VIEWPORT;
    req.margin_px = 1;
    if ((st = feed_views(a, &req, err)))
        return st;
    for (k = 0, n = 0; k < a->nviews; k++) {
        gs_view *v = view_k(a, k);
        gs_render_stats rs;
        if ((st = set->render(set->m, refl, v, refl_k(a, k), &rs, err)))
            goto fail;
        a->st_refl.tris_in += rs.tris_in;
        a->st_refl.tris_setup += rs.tris_setup;
        a->st_refl.fragments += rs.fragments;
        a->st_refl.writes += rs.writes;
        a->st_refl.sim_cycles += rs.sim_cycles;
        a->st_refl.sim_frame_s += rs.sim_frame_s;
        if (has_block && (st = set->render(set->m, block, v, block_k(a, k), NULL, err)))
            goto fail;
        for (y = 0; y < v->height; y++)
            for (x = 0; x < v->width; x++)
                n += gs_frame_covered(refl_k(a, k), (size_t)y * (size_t)v->width + (size_t)x) && counted(a, v, x, y);
    }
    if (n == 0) {
        st = gs_err_set(err, GS_ERR_ARG, "antenna: the feed at (%g, %g, %g) sees nothing of the reflector",
                        feed->pos_m.x, feed->pos_m.y, feed->pos_m.z);
        goto fail;
    }
    if ((st = px_alloc(&a->px, n, err)))
        goto fail;

    n = 0;
    for (k = 0; k < a->nviews; k++) {
    const gs_view *v = view_k(a, k);
    const gs_frame *fr = refl_k(a, k), *fbk = block_k(a, k);
    for (y = 0; y < v->height; y++)
        for (x = 0; x < v->width; x++) {
            size_t q = (size_t)y * (size_t)v->width + (size_t)x;
            double sec, w, rho, dom, cosi, ns[3], g;
            double complex e[3], h[3], jv[3];
            gs_vec3 s, nn, r;
            int c;
            if (!gs_frame_covered(fr, q) || !counted(a, v, x, y))
                continue;
            gs_view_pixel_ray(v, x, y, &s, &sec);
            w = gs_view_eye_depth(v, fr, fr->z[q]);
            rho = w * sec;
            r = gs_v3_add(v->eye_m, gs_v3_scale(s, rho));
            gs_hw_decode_normal(fr, q, ns);
            nn = gs_v3_unit(gs_v3_add(gs_v3_add(gs_v3_scale(v->ex, ns[0]), gs_v3_scale(v->ey, ns[1])),
                                      gs_v3_scale(v->ez, ns[2])));
            cosi = -gs_v3_dot(nn, s);
            if (cosi < 1e-3)
                cosi = 1e-3; /* grazing: the decoded normal's quantisation; dA bounded */
            dom = gs_view_pixel_solid_angle(v, x, y);
            gs_feed_field(feed, s, e);
            /* h = s x e; J' = 2 n x h */
            h[0] = s.y * e[2] - s.z * e[1];
            h[1] = s.z * e[0] - s.x * e[2];
            h[2] = s.x * e[1] - s.y * e[0];
            jv[0] = 2 * (nn.y * h[2] - nn.z * h[1]);
            jv[1] = 2 * (nn.z * h[0] - nn.x * h[2]);
            jv[2] = 2 * (nn.x * h[1] - nn.y * h[0]);
            a->px.x[n] = r.x;
            a->px.y[n] = r.y;
            a->px.z[n] = r.z;
            for (c = 0; c < 3; c++) {
                double complex ak = jv[c] * rho * dom / cosi;
                a->px.ar[c][n] = creal(ak);
                a->px.ai[c][n] = cimag(ak);
            }
            a->px.kr[n] = feed->k * rho;
            a->px.da_m2[n] = rho * rho * dom / cosi;
            a->px.nz[n] = nn.z;
            g = 2 * GS_PI * creal(e[0] * conj(e[0]) + e[1] * conj(e[1]) + e[2] * conj(e[2])) / GS_ETA0;
            a->px.g_domega[n] = g * dom;
            if (has_block && gs_frame_covered(fbk, q) && fbk->z[q] < fr->z[q])
                a->px.blk_feed[n] = 1;
            total += a->px.da_m2[n];
            if (nn.z > 0)
                front += a->px.da_m2[n];
            n++;
        }
    }
    a->px.n = n;
    if (front < ANT_FRONT_MIN * total) {
        st = gs_err_set(err, GS_ERR_ARG,
                        "antenna: the feed at (%g, %g, %g) is behind the reflector (it sees the back of %.0f%% of "
                        "what it lights)",
                        feed->pos_m.x, feed->pos_m.y, feed->pos_m.z, 100 * (1 - front / total));
        goto fail;
    }
    for (i = 0; i < n; i++) {
        if (a->px.nz[i] <= 0)
            continue; /* the back, seen past the rim: no reflection counted */
        a->eps_s += a->px.g_domega[i] / (4 * GS_PI);
        a->area_m2 += a->px.da_m2[i];
        a->aperture_m2 += a->px.da_m2[i] * a->px.nz[i];
    }
    if (has_block && (st = mask_outgoing(a, err)))
        goto fail;
    return GS_OK;
fail:
    gs_antenna_release(a);
    return st;
}

/* ---- the radiation integral, C back end ---- */

/* sin and cos of x, branch-free (vectorisable): x reduced to [-pi, pi] by the nearest multiple of
 * 2 pi (two-part constant), a quarter of it by Taylor series to degree 11 / 12 (error < 1e-11 on
 * [-pi/4, pi/4]), then the double angle twice. */
static inline void ant_sincos(double x, double *s, double *c)
{
    const double inv2pi = 0.15915494309189535, c1 = 6.28318530717958623, c2 = 2.4492935982947064e-16;
    const double magic = 6755399441055744.0; /* 1.5 * 2^52: rounds to the nearest integer */
    double nq = (x * inv2pi + magic) - magic;
    double r = (x - nq * c1) - nq * c2;
    double h = 0.25 * r, h2 = h * h, sh, ch, s2, c2v;
    sh = h * (1 + h2 * (-1.0 / 6 + h2 * (1.0 / 120 + h2 * (-1.0 / 5040 + h2 * (1.0 / 362880 + h2 * (-1.0 / 39916800))))));
    ch = 1 + h2 * (-0.5 + h2 * (1.0 / 24 + h2 * (-1.0 / 720 + h2 * (1.0 / 40320 + h2 * (-1.0 / 3628800 + h2 / 479001600)))));
    s2 = 2 * sh * ch;
    c2v = ch * ch - sh * sh;
    *s = 2 * s2 * c2v;
    *c = c2v * c2v - s2 * s2;
}

typedef struct field_job {
    const gs_antenna *a;
    const gs_vec3 *dir;
    const double *wt; /* per pixel: 1 used, 0 dropped */
    size_t d0, d1;
    double complex *out;
} field_job;


/* N for directions [d0, d1): per direction, the pixels in blocks; each block's phases, then
 * their sines and cosines (plain array loops the compiler vectorises), then the six sums in two
 * interleaved lanes. */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && !defined(GS_NO_CLONES)
/* an AVX2 + FMA clone beside the baseline one, chosen at load time (GCC function multi-versioning) */
__attribute__((target_clones("avx2,fma", "default")))
#endif
static void *field_run(void *arg)
{
    field_job *j = arg;
    const gs_ant_pixels *p = &j->a->px;
    const double k = j->a->feed->k;
    double ph[ANT_BLOCK], sn[ANT_BLOCK], cs[ANT_BLOCK];
    size_t d;
    for (d = j->d0; d < j->d1; d++) {
        const double kx = k * j->dir[d].x, ky = k * j->dir[d].y, kz = k * j->dir[d].z;
        double acc[12];
        size_t i0, i;
        int c;
        memset(acc, 0, sizeof acc);
        for (i0 = 0; i0 < p->n; i0 += ANT_BLOCK) {
            enum { nb = ANT_BLOCK };
            const double *x = p->x + i0, *y = p->y + i0, *z = p->z + i0, *kr = p->kr + i0, *wt = j->wt + i0;
            for (i = 0; i < nb; i++)
                ph[i] = kx * x[i] + ky * y[i] + kz * z[i] - kr[i];
            for (i = 0; i < nb; i++) {
                double s, co;
                ant_sincos(ph[i], &s, &co);
                sn[i] = s * wt[i];
                cs[i] = co * wt[i];
            }
            for (c = 0; c < 3; c++) {
                const double *ar = p->ar[c] + i0, *ai = p->ai[c] + i0;
                double r0 = 0, r1 = 0, m0 = 0, m1 = 0;
                for (i = 0; i < nb; i += 2) {
                    r0 += ar[i] * cs[i] - ai[i] * sn[i];
                    m0 += ar[i] * sn[i] + ai[i] * cs[i];
                    r1 += ar[i + 1] * cs[i + 1] - ai[i + 1] * sn[i + 1];
                    m1 += ar[i + 1] * sn[i + 1] + ai[i + 1] * cs[i + 1];
                }
                acc[4 * c] += r0;
                acc[4 * c + 1] += r1;
                acc[4 * c + 2] += m0;
                acc[4 * c + 3] += m1;
            }
        }
        for (c = 0; c < 3; c++)
            j->out[3 * d + (size_t)c] = (acc[4 * c] + acc[4 * c + 1]) + I * (acc[4 * c + 2] + acc[4 * c + 3]);
    }
    return NULL;
}

gs_status gs_ant_field_cl(const gs_antenna *a, const gs_vec3 *dir, size_t ndir, const double *wt, double complex *N,
                          gs_err *err);

gs_status gs_antenna_field(const gs_antenna *a, const gs_vec3 *dir, size_t ndir, int blocked, int direct,
                           gs_ant_backend be, int threads, double complex *out, gs_err *err)
{
    double *wt;
    size_t i;
    gs_status st = GS_OK;
    const double k = a->feed->k;
    wt = calloc((a->px.n / ANT_BLOCK + 1) * ANT_BLOCK, sizeof *wt);
    if (!wt)
        return gs_err_set(err, GS_ERR_NOMEM, "antenna: out of memory");
    for (i = 0; i < a->px.n; i++)
        wt[i] = (a->px.nz[i] > 0 && !(blocked && (a->px.blk_feed[i] || a->px.blk_out[i]))) ? 1.0 : 0.0;
    if (be == GS_ANT_OPENCL) {
        st = gs_ant_field_cl(a, dir, ndir, wt, out, err);
    } else {
        field_job jobs[GS_PAR_MAX];
        int t, nt = threads < 1 ? 1 : threads > GS_PAR_MAX ? GS_PAR_MAX : threads;
        if ((size_t)nt > ndir)
            nt = ndir ? (int)ndir : 1;
        for (t = 0; t < nt; t++) {
            jobs[t].a = a;
            jobs[t].dir = dir;
            jobs[t].wt = wt;
            jobs[t].d0 = ndir * (size_t)t / (size_t)nt;
            jobs[t].d1 = ndir * (size_t)(t + 1) / (size_t)nt;
            jobs[t].out = out;
        }
        gs_run_parallel(nt, field_run, jobs, sizeof *jobs);
    }
    free(wt);
    if (st)
        return st;
    for (i = 0; i < ndir; i++) {
        const gs_vec3 r = dir[i];
        double complex *e = out + 3 * i, rn;
        int c;
        /* j k / (4 pi) N_perp */
        rn = r.x * e[0] + r.y * e[1] + r.z * e[2];
        e[0] = I * k / (4 * GS_PI) * (e[0] - rn * r.x);
        e[1] = I * k / (4 * GS_PI) * (e[1] - rn * r.y);
        e[2] = I * k / (4 * GS_PI) * (e[2] - rn * r.z);
        if (direct) {
            double complex ef[3], ph = cexp(I * k * gs_v3_dot(r, a->feed->pos_m));
            gs_feed_field(a->feed, r, ef);
            for (c = 0; c < 3; c++)
                e[c] += ef[c] * ph;
        }
    }
    return GS_OK;
}

double gs_ant_gain(const double complex e[3])
{
    return 2 * GS_PI * creal(e[0] * conj(e[0]) + e[1] * conj(e[1]) + e[2] * conj(e[2])) / GS_ETA0;
}

void gs_ant_ludwig3(const double complex e[3], double theta_rad, double phi_rad, double complex *co,
                    double complex *cx)
{
    gs_vec3 th = gs_theta_hat(theta_rad, phi_rad), ph = gs_phi_hat(theta_rad, phi_rad);
    double complex et = th.x * e[0] + th.y * e[1] + th.z * e[2], ep = ph.x * e[0] + ph.y * e[1] + ph.z * e[2];
    double c = cos(phi_rad), s = sin(phi_rad);
    *co = et * c - ep * s;
    *cx = et * s + ep * c;
}

double gs_antenna_eps_pol(const gs_antenna *a)
{
    double co = 0, all = 0;
    size_t i;
    for (i = 0; i < a->px.n; i++) {
        double dap, xr, xi, yr, yi;
        if (!(a->px.nz[i] > 0) || a->px.blk_feed[i] || a->px.blk_out[i])
            continue;
        dap = a->px.da_m2[i] * a->px.nz[i];
        if (!(dap > 0))
            continue;
        xr = a->px.ar[0][i], xi = a->px.ai[0][i], yr = a->px.ar[1][i], yi = a->px.ai[1][i];
        co += (xr * xr + xi * xi) / dap;
        all += (xr * xr + xi * xi + yr * yr + yi * yi) / dap;
    }
    return all > 0 ? co / all : 0;
}
