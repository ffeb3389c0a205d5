/*
 * The PO pixel sum over a uniform frequency sweep (docs/performance.md).
 *
 * At k_m = k_0 + m dk every factor of a pixel's term is a linear recurrence in m:
 *   e^{j 2 k_m h}               the rotation z_{m+1} = z_m e^{j 2 dk h};
 *   sinc(k_m a) = s_m / k_m,    s_m = sin(k_m a) / a by the three-term sine recurrence in
 *                               Reinsch's form (seed_axis), well conditioned for every a,
 *                               including a = 0 (s = k, sinc = 1);
 * so the term is D^2 w z_m s^x_m s^y_m / k_m^2 and costs 11 vector operations per 8 pixels and
 * frequency instead of a sincos and two sines per pixel.  The states are seeded exactly (libm)
 * every GS_PO_SWEEP_RESEED frequencies, which bounds the rounding drift; pixels go CH at a time
 * through vector code (AVX-512 or AVX2 + FMA where the CPU has them, chosen at run time;
 * GS_SWEEP_NO_AVX512 set in the environment keeps to AVX2), in fixed blocks of GS_PO_SWEEP_BLOCK
 * pixels that threads may share (gs_po_integral_sweep_mt: the same bits for any thread count).
 */
#include "grecosim/greco.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

/* Pixels per chunk; the states of a chunk live in registers through all the frequencies. */
#define CH 16

/* The states and constants of CH pixels; w is folded into the x state (or into z). */
typedef struct lane_state {
    double zr[CH], zi[CH], rr[CH], ri[CH]; /* e^{j 2 k h}, e^{j 2 dk h} */
    double sx[CH], dx[CH], lx[CH];         /* x sinc recurrence (Reinsch) */
    double sy[CH], dy[CH], ly[CH];         /* y sinc recurrence */
} lane_state;

/* The Reinsch form of s_m = w sin(k_m a) / a (= w k_m sinc(k_m a)) at k_m = k0 + m dk:
 *   d_{m+1} = d_m + l s_m,  s_{m+1} = s_m + d_{m+1},
 * with d_m = s_m - s_{m-1} = w dk cos(k_m a - t/2) sinc(t/2) and l = -4 sin^2(t/2) = -t^2 sinc^2(t/2),
 * t = dk a: s_{m+1} = (2 + l) s_m - s_{m-1} = 2 cos(t) s_m - s_{m-1}, the three-term recurrence of a
 * sine, written so that nothing is lost as t -> 0 (a = 0: s = k, d = dk, l = 0). */
/* sin(u) / u, 1 - u^2/6 for |u| < 1e-4 (as the direct sum's sinc) */
static double sinc1(double u) { return fabs(u) < 1e-4 ? 1.0 - u * u / 6.0 : sin(u) / u; }

static void seed_axis(double a, double w, double k0, double dk, double *s, double *d, double *l)
{
    double t = dk * a, sh = sinc1(0.5 * t);
    /* three libm calls (sin, sin, cos); the kernel in po.cl, whose sincos gives both at once,
     * takes cos(k0 a - t/2) from the angle sum instead (two sincos): with libm that was slower */
    *s = w * k0 * sinc1(k0 * a);
    *d = w * dk * cos((k0 - 0.5 * dk) * a) * sh;
    *l = -(t * sh) * (t * sh);
}

/* Seed lanes [0, cnt) from pixels p0.. at k0; the lanes beyond get weight 0. */
static void seed(const gs_po_frame *pf, gs_quad quad, size_t p0, int cnt, double k0, double dk, lane_state *st)
{
    int l;
    memset(st, 0, sizeof *st);
    for (l = 0; l < cnt; l++) {
        size_t p = p0 + (size_t)l;
        double h = pf->h_m[p], w = pf->has_w ? pf->w[p] : 1.0, wz = quad == GS_QUAD_SINC ? 1.0 : w;
        st->zr[l] = wz * cos(2.0 * k0 * h);
        st->zi[l] = wz * sin(2.0 * k0 * h);
        st->rr[l] = cos(2.0 * dk * h);
        st->ri[l] = sin(2.0 * dk * h);
        if (quad == GS_QUAD_SINC) {
            seed_axis(pf->pixel_m * pf->sx[p], w, k0, dk, &st->sx[l], &st->dx[l], &st->lx[l]);
            seed_axis(pf->pixel_m * pf->sy[p], 1.0, k0, dk, &st->sy[l], &st->dy[l], &st->ly[l]);
        }
    }
}

/* acc_r/acc_i[m * W + l] += the terms z_m s^x_m s^y_m (sinc) or z_m (plain) of lanes l, l + W,
 * l + 2 W, ... of the chunk, m < nb, l < W: the CH / W vectors of the chunk run one after another
 * through the nb frequencies and add into the same W accumulators per frequency, which keeps the
 * accumulators small (2 nb W doubles: 32 KiB for 256 frequencies with AVX-512) and in L1.  VT holds
 * W doubles, ATTR picks the instruction set. */
#define LOADV(v, src) memcpy(&(v), (src), sizeof(v))
#define SWEEP_KERNELS(SUFFIX, ATTR, VT, W)                                                                    \
    ATTR static void run_sinc_##SUFFIX(const lane_state *st, size_t nb, double *acc_r, double *acc_i)        \
    {                                                                                                        \
        int j;                                                                                               \
        for (j = 0; j < CH; j += (W)) {                                                                      \
            VT zr, zi, rr, ri, sx, dx, lx, sy, dy, ly;                                                       \
            size_t m;                                                                                        \
            LOADV(zr, st->zr + j); LOADV(zi, st->zi + j); LOADV(rr, st->rr + j); LOADV(ri, st->ri + j);      \
            LOADV(sx, st->sx + j); LOADV(dx, st->dx + j); LOADV(lx, st->lx + j);                             \
            LOADV(sy, st->sy + j); LOADV(dy, st->dy + j); LOADV(ly, st->ly + j);                             \
            for (m = 0; m < nb; m++) {                                                                       \
                VT t = sx * sy, ar, ai, nzr;                                                                 \
                LOADV(ar, acc_r + m * (W));                                                               \
                LOADV(ai, acc_i + m * (W));                                                               \
                ar += t * zr;                                                                                \
                ai += t * zi;                                                                                \
                memcpy(acc_r + m * (W), &ar, sizeof ar);                                                  \
                memcpy(acc_i + m * (W), &ai, sizeof ai);                                                  \
                nzr = zr * rr - zi * ri;                                                                     \
                zi = zr * ri + zi * rr;                                                                      \
                zr = nzr;                                                                                    \
                dx += lx * sx;                                                                               \
                sx += dx;                                                                                    \
                dy += ly * sy;                                                                               \
                sy += dy;                                                                                    \
            }                                                                                                \
        }                                                                                                    \
    }                                                                                                        \
    ATTR static void run_plain_##SUFFIX(const lane_state *st, size_t nb, double *acc_r, double *acc_i)       \
    {                                                                                                        \
        int j;                                                                                               \
        for (j = 0; j < CH; j += (W)) {                                                                      \
            VT zr, zi, rr, ri;                                                                               \
            size_t m;                                                                                        \
            LOADV(zr, st->zr + j); LOADV(zi, st->zi + j); LOADV(rr, st->rr + j); LOADV(ri, st->ri + j);      \
            for (m = 0; m < nb; m++) {                                                                       \
                VT ar, ai, nzr;                                                                              \
                LOADV(ar, acc_r + m * (W));                                                               \
                LOADV(ai, acc_i + m * (W));                                                               \
                ar += zr;                                                                                    \
                ai += zi;                                                                                    \
                memcpy(acc_r + m * (W), &ar, sizeof ar);                                                  \
                memcpy(acc_i + m * (W), &ai, sizeof ai);                                                  \
                nzr = zr * rr - zi * ri;                                                                     \
                zi = zr * ri + zi * rr;                                                                      \
                zr = nzr;                                                                                    \
            }                                                                                                \
        }                                                                                                    \
    }

typedef void (*run_fn)(const lane_state *st, size_t nb, double *acc_r, double *acc_i);

/* the kernels, their vector width (the accumulators per frequency) */
typedef struct kernels {
    run_fn sinc, plain;
    int w;
} kernels;

#if defined(__GNUC__)
/* 8 doubles (one zmm register) with AVX-512, 4 (one ymm) with AVX2, 2 (xmm) with SSE2 or the
 * portable build: vector types of the register's width, so that gcc keeps the states in registers
 * (with a 16-double type it kept them on the stack, a load and a store per state and step) */
typedef double v8d __attribute__((vector_size(8 * sizeof(double))));
typedef double v4d __attribute__((vector_size(4 * sizeof(double))));
typedef double v2d __attribute__((vector_size(2 * sizeof(double))));
SWEEP_KERNELS(generic, , v2d, 2)
#if !defined(__clang__) && defined(__x86_64__)
#define GS_SWEEP_X86 1
SWEEP_KERNELS(avx2, __attribute__((target("avx2,fma"), optimize("fp-contract=fast"))), v4d, 4)
SWEEP_KERNELS(avx512, __attribute__((target("avx512f,fma"), optimize("fp-contract=fast"))), v8d, 8)
#endif
#else
SWEEP_KERNELS(generic, , double, 1)
#endif

static kernels pick_kernels(void)
{
#if defined(__GNUC__)
    kernels k = {run_sinc_generic, run_plain_generic, 2};
#else
    kernels k = {run_sinc_generic, run_plain_generic, 1};
#endif
#if defined(GS_SWEEP_X86)
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && !getenv("GS_SWEEP_NO_AVX512")) {
        k.sinc = run_sinc_avx512;
        k.plain = run_plain_avx512;
        k.w = 8;
    } else if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        k.sinc = run_sinc_avx2;
        k.plain = run_plain_avx2;
        k.w = 4;
    }
#endif
    return k;
}

const char *gs_po_sweep_isa(void)
{
    kernels k = pick_kernels();
    return k.w == 8 ? "avx512f+fma" : k.w == 4 ? "avx2+fma" : "generic";
}

/* One call's work, shared by its threads: pixel blocks of GS_PO_SWEEP_BLOCK, each summed into its own
 * per-frequency partials part[blk][2 m + {0, 1}], m < nb, for the launch block of frequencies
 * [b0, b0 + nb) at k0; threads take the pixel blocks in turn from next. */
typedef struct sweep_job {
    const gs_po_frame *pf;
    gs_quad quad;
    kernels kr;
    double k0, dk;
    size_t nb, nb_max, nblk;
    double *part;
    size_t next;
    pthread_mutex_t lock;
    int threaded;
} sweep_job;

typedef struct sweep_worker {
    sweep_job *job;
    double *acc; /* 2 nb_max w */
} sweep_worker;

static void sum_block(const sweep_job *j, size_t blk, double *acc)
{
    const gs_po_frame *pf = j->pf;
    size_t p0 = blk * GS_PO_SWEEP_BLOCK, p1 = p0 + GS_PO_SWEEP_BLOCK < pf->n ? p0 + GS_PO_SWEEP_BLOCK : pf->n, p, m;
    size_t w = (size_t)j->kr.w, nb = j->nb;
    double *out = j->part + blk * 2 * j->nb_max;
    memset(acc, 0, 2 * nb * w * sizeof *acc);
    for (p = p0; p < p1; p += CH) {
        lane_state st;
        int cnt = p1 - p < CH ? (int)(p1 - p) : CH;
        seed(pf, j->quad, p, cnt, j->k0, j->dk, &st);
        (j->quad == GS_QUAD_SINC ? j->kr.sinc : j->kr.plain)(&st, nb, acc, acc + nb * w);
    }
    for (m = 0; m < nb; m++) {
        double re = 0, im = 0;
        size_t l;
        for (l = 0; l < w; l++) {
            re += acc[m * w + l];
            im += acc[(nb + m) * w + l];
        }
        out[2 * m] = re;
        out[2 * m + 1] = im;
    }
}

static void *sweep_work(void *arg)
{
    sweep_worker *wk = arg;
    sweep_job *j = wk->job;
    for (;;) {
        size_t blk;
        if (j->threaded)
            pthread_mutex_lock(&j->lock);
        blk = j->next++;
        if (j->threaded)
            pthread_mutex_unlock(&j->lock);
        if (blk >= j->nblk)
            break;
        sum_block(j, blk, wk->acc);
    }
    return NULL;
}

gs_status gs_po_integral_sweep_mt(const gs_po_frame *pf, gs_quad quad, double f0_hz, double df_hz, size_t nfreq,
                                  double complex *I_out, int threads, gs_err *err)
{
    size_t nb_max = nfreq < GS_PO_SWEEP_RESEED ? nfreq : GS_PO_SWEEP_RESEED, b, m, k;
    double d2;
    sweep_job j;
    sweep_worker wk[GS_MAX_THREADS];
    int nthr, t;
    gs_status st = GS_OK;
    if (!pf || (nfreq > 0 && !I_out))
        return gs_err_set(err, GS_ERR_ARG, "PO sweep: no frame or no output");
    if (quad != GS_QUAD_SINC && quad != GS_QUAD_PLAIN)
        return gs_err_set(err, GS_ERR_ARG, "PO sweep: unknown quadrature %d", (int)quad);
    if (nfreq == 0)
        return GS_OK;
    if (!isfinite(f0_hz) || !isfinite(df_hz) || !(f0_hz > 0) ||
        !(f0_hz + (double)(nfreq - 1) * df_hz > 0))
        return gs_err_set(err, GS_ERR_ARG, "PO sweep: frequencies %g + i * %g Hz (i < %zu) must be finite and positive",
                          f0_hz, df_hz, nfreq);
    if (pf->n > 0 && (!pf->h_m || (quad == GS_QUAD_SINC && (!pf->sx || !pf->sy)) || (pf->has_w && !pf->w)))
        return gs_err_set(err, GS_ERR_ARG, "PO sweep: frame arrays missing");
    memset(&j, 0, sizeof j);
    j.pf = pf;
    j.quad = quad;
    j.kr = pick_kernels();
    j.dk = 2.0 * GS_PI * df_hz / GS_C0;
    j.nb_max = nb_max;
    j.nblk = (pf->n + GS_PO_SWEEP_BLOCK - 1) / GS_PO_SWEEP_BLOCK;
    nthr = threads < 1 ? 1 : threads > GS_MAX_THREADS ? GS_MAX_THREADS : threads;
    if ((size_t)nthr > j.nblk)
        nthr = j.nblk > 0 ? (int)j.nblk : 1;
    j.part = malloc((j.nblk > 0 ? j.nblk : 1) * 2 * nb_max * sizeof *j.part);
    for (t = 0; t < nthr; t++)
        wk[t].job = &j, wk[t].acc = NULL;
    for (t = 0; t < nthr && j.part; t++)
        if (!(wk[t].acc = malloc(2 * nb_max * (size_t)j.kr.w * sizeof *wk[t].acc)))
            break;
    if (!j.part || t < nthr) {
        st = gs_err_set(err, GS_ERR_NOMEM, "PO sweep: out of memory for %zu frequencies", nb_max);
        goto done;
    }
    if (nthr > 1 && pthread_mutex_init(&j.lock, NULL) != 0)
        nthr = 1;
    j.threaded = nthr > 1;
    d2 = pf->pixel_m * pf->pixel_m;
    for (b = 0; b < nfreq; b += nb_max) {
        j.nb = nfreq - b < nb_max ? nfreq - b : nb_max;
        j.k0 = 2.0 * GS_PI * (f0_hz + (double)b * df_hz) / GS_C0;
        j.next = 0;
        /* this thread is one of the workers; the others run beside it */
        gs_run_parallel(nthr, sweep_work, wk, sizeof *wk);
        /* the blocks in order: the same sum for any number of threads */
        for (m = 0; m < j.nb; m++) {
            double re = 0, im = 0, kk = 2.0 * GS_PI * (f0_hz + (double)(b + m) * df_hz) / GS_C0;
            double sc = quad == GS_QUAD_SINC ? d2 / (kk * kk) : d2;
            for (k = 0; k < j.nblk; k++) {
                re += j.part[k * 2 * nb_max + 2 * m];
                im += j.part[k * 2 * nb_max + 2 * m + 1];
            }
            I_out[b + m] = sc * (re + I * im);
        }
    }
    if (j.threaded)
        pthread_mutex_destroy(&j.lock);
done:
    for (t = 0; t < nthr; t++)
        free(wk[t].acc);
    free(j.part);
    return st;
}

gs_status gs_po_integral_sweep(const gs_po_frame *pf, gs_quad quad, double f0_hz, double df_hz, size_t nfreq,
                               double complex *I_out, gs_err *err)
{
    return gs_po_integral_sweep_mt(pf, quad, f0_hz, df_hz, nfreq, I_out, 1, err);
}
