/*
 * The GRECO PO integral on an OpenCL device (include/grecosim/po_cl.h, src/greco/po.cl,
 * docs/performance.md).
 */
#include "grecosim/po_cl.h"
#include "grecosim/file.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef GS_HAVE_OPENCL

#define GS_CL_NONE "OpenCL: this build has no OpenCL (install ocl-icd-opencl-dev and an ICD such as pocl-opencl-icd)"

gs_status gs_cl_open(gs_cl **ctx, gs_err *err)
{
    if (ctx)
        *ctx = NULL;
    return gs_err_set(err, GS_ERR_ARG, GS_CL_NONE);
}

void gs_cl_close(gs_cl *ctx) { (void)ctx; }

const char *gs_cl_device_name(const gs_cl *ctx)
{
    (void)ctx;
    return "";
}

int gs_cl_fp64(const gs_cl *ctx)
{
    (void)ctx;
    return 0;
}

gs_status gs_po_integral_cl(gs_cl *ctx, const gs_po_frame *pf, gs_quad quad, const double *freq_hz, size_t nfreq,
                            double complex *I_out, gs_err *err)
{
    (void)ctx, (void)pf, (void)quad, (void)freq_hz, (void)nfreq, (void)I_out;
    return gs_err_set(err, GS_ERR_ARG, GS_CL_NONE);
}

gs_status gs_po_integral_sweep_cl(gs_cl *ctx, const gs_po_frame *pf, gs_quad quad, double f0_hz, double df_hz,
                                  size_t nfreq, double complex *I_out, gs_err *err)
{
    (void)ctx, (void)pf, (void)quad, (void)f0_hz, (void)df_hz, (void)nfreq, (void)I_out;
    return gs_err_set(err, GS_ERR_ARG, GS_CL_NONE);
}

gs_status gs_cl_trig_check(gs_cl *ctx, const double *x, size_t n, double *s, double *c, gs_err *err)
{
    (void)ctx, (void)x, (void)n, (void)s, (void)c;
    return gs_err_set(err, GS_ERR_ARG, GS_CL_NONE);
}

#else /* GS_HAVE_OPENCL */

#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

#include <errno.h>
#include <math.h>
#include <sys/stat.h>
#include <unistd.h>

/* po.cl, embedded at build time (the Makefile writes $(BUILD)/gen/po_cl_src.h from
 * src/greco/po.cl: gs_po_cl_src[], NUL-terminated), so an installed binary needs no file. */
#include "po_cl_src.h"

/* Pixels per lane (work-item) aimed at, the most lanes, frequencies per kernel launch.  These fix
 * the summation order: changing them changes the last bits of the results. */
#define GS_CL_PIX_PER_LANE 256
#define GS_CL_MAX_LANES 16384
#define GS_CL_FCHUNK 64
#define GS_CL_LANE_ROUND 64
/* The sweep kernel (gs_po_sweep): pixels per vector (GS_SWEEP_VW in po.cl), the fewest pixels per
 * work-item, the most work-items on a CPU device and on any other.  They fix the summation order
 * too.  On a CPU device each work-item's accumulators (2 nfreq vectors, 32 KiB at 256
 * frequencies) stay in its core's L1 while it runs; with 1024 work-items their 18-33 MB went
 * through main memory on every call, and the two PoCL threads together were only 1.3 x one
 * (measured, almond at 256 frequencies).  64 work-items of one item per work-group keep two
 * to a few dozen cores busy with a footprint of 2 MiB. */
#define GS_CL_SWEEP_VW 8
#define GS_CL_SWEEP_MIN_PPL 256
#define GS_CL_SWEEP_MAX_LANES 1024
#define GS_CL_SWEEP_MAX_LANES_CPU 64

enum { B_H, B_SX, B_SY, B_W, B_K2, B_KD, B_PART, B_SPART, B_COUNT };

struct gs_cl {
    cl_platform_id platform;
    cl_device_id device;
    cl_context context;
    cl_command_queue queue;
    cl_program program;
    cl_kernel kernel;
    cl_kernel ksweep;        /* gs_po_sweep (double devices only) */
    cl_kernel ktrig;         /* gs_trig_check (double devices only) */
    int fp64;
    int cpu;                 /* CL_DEVICE_TYPE_CPU: the sweep kernel's CPU partition */
    size_t real_size;        /* sizeof(double) or sizeof(float) on the device */
    cl_mem buf[B_COUNT];
    size_t buf_cap[B_COUNT]; /* bytes */
    void *stage;             /* host staging (float conversion, partials) */
    size_t stage_cap;
    double *part;            /* partials read back, doubles */
    size_t part_cap;
    char name[512];
};

static gs_status cl_fail(gs_err *err, const char *what, cl_int rc)
{
    return gs_err_set(err, GS_ERR_INTERNAL, "OpenCL: %s failed (error %d)", what, (int)rc);
}


static char *read_text(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    char *s = NULL;
    long n;
    if (!f)
        return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (s = malloc((size_t)n + 1)) != NULL) {
        if (fread(s, 1, (size_t)n, f) != (size_t)n) {
            free(s);
            s = NULL;
        } else {
            s[n] = 0;
            *len = (size_t)n;
        }
    }
    fclose(f);
    return s;
}

/* The kernel source: $GRECOSIM_KERNELS/po.cl when that is set (a kernel under development; a
 * directory without po.cl is an error), else the copy embedded in the library. */
static gs_status load_source(char **src, size_t *len, gs_err *err)
{
    char path[4096];
    const char *env = getenv("GRECOSIM_KERNELS");
    if (env && *env) {
        snprintf(path, sizeof path, "%s/po.cl", env);
        if ((*src = read_text(path, len)) != NULL)
            return GS_OK;
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: GRECOSIM_KERNELS=%s: cannot read %s: %s", env, path, strerror(errno));
    }
    *len = sizeof gs_po_cl_src - 1;
    if (!(*src = malloc(*len + 1)))
        return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory");
    memcpy(*src, gs_po_cl_src, *len + 1);
    return GS_OK;
}

/* The binary cache's folder: $GS_CL_CACHE, else $XDG_CACHE_HOME/grecosim, else
 * $HOME/.cache/grecosim (the XDG base directory rule); 0 when there is none (no cache). */
static int cache_dir(char *dir, size_t cap)
{
    const char *c = getenv("GS_CL_CACHE"), *x = getenv("XDG_CACHE_HOME"), *h = getenv("HOME");
    size_t n;
    if (c && *c)
        n = (size_t)snprintf(dir, cap, "%s", c);
    else if (x && x[0] == '/')
        n = (size_t)snprintf(dir, cap, "%s/grecosim", x);
    else if (h && h[0] == '/')
        n = (size_t)snprintf(dir, cap, "%s/.cache/grecosim", h);
    else
        return 0;
    return n < cap;
}

static void dev_info_str(cl_device_id d, cl_device_info what, char *buf, size_t cap)
{
    if (clGetDeviceInfo(d, what, cap, buf, NULL) != CL_SUCCESS)
        buf[0] = 0;
    buf[cap - 1] = 0;
}

/* mkdir -p; errors ignored (the cache is optional). */
static void make_dirs(const char *dir)
{
    char tmp[4096];
    size_t i, n = strlen(dir);
    if (n == 0 || n >= sizeof tmp)
        return;
    memcpy(tmp, dir, n + 1);
    for (i = 1; i <= n; i++)
        if (tmp[i] == '/' || tmp[i] == 0) {
            char c = tmp[i];
            tmp[i] = 0;
            (void)mkdir(tmp, 0777);
            tmp[i] = c;
        }
}

/* Cache file: "GSCL1\n", the key's length and the key (device, driver, options, source), the
 * binary's length and the binary. */
static unsigned char *cache_load(const char *path, const char *key, size_t keylen, size_t *binlen)
{
    FILE *f = fopen(path, "rb");
    char magic[6];
    size_t kl = 0, bl = 0;
    unsigned char *bin = NULL;
    char *k = NULL;
    if (!f)
        return NULL;
    if (fread(magic, 1, 6, f) == 6 && memcmp(magic, "GSCL1\n", 6) == 0 && fread(&kl, sizeof kl, 1, f) == 1 &&
        kl == keylen && (k = malloc(kl)) != NULL && fread(k, 1, kl, f) == kl && memcmp(k, key, kl) == 0 &&
        fread(&bl, sizeof bl, 1, f) == 1 && bl > 0 && bl < ((size_t)1 << 30) && (bin = malloc(bl)) != NULL) {
        if (fread(bin, 1, bl, f) != bl) {
            free(bin);
            bin = NULL;
        }
    }
    free(k);
    fclose(f);
    *binlen = bl;
    return bin;
}

static void cache_store(const char *dir, const char *path, const char *key, size_t keylen, const unsigned char *bin,
                        size_t binlen)
{
    char tmp[4300];
    FILE *f;
    int ok;
    make_dirs(dir);
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.%ld.tmp", path, (long)getpid()) >= sizeof tmp || !(f = fopen(tmp, "wb")))
        return;
    ok = fwrite("GSCL1\n", 1, 6, f) == 6 && fwrite(&keylen, sizeof keylen, 1, f) == 1 &&
         fwrite(key, 1, keylen, f) == keylen && fwrite(&binlen, sizeof binlen, 1, f) == 1 &&
         fwrite(bin, 1, binlen, f) == binlen;
    ok = fclose(f) == 0 && ok;
    if (!ok || rename(tmp, path) != 0)
        (void)remove(tmp);
}

static gs_status build_program(gs_cl *c, gs_err *err)
{
    char *src = NULL, *key = NULL, drv[256], ver[256], dir[4096], path[4200] = "", opts[64];
    int have_cache = cache_dir(dir, sizeof dir);
    size_t srclen = 0, keylen, binlen = 0, namelen = strlen(c->name);
    unsigned char *bin = NULL;
    unsigned long long h;
    cl_int rc, brc = CL_SUCCESS;
    gs_status st;

    if ((st = load_source(&src, &srclen, err)) != GS_OK)
        return st;
    snprintf(opts, sizeof opts, "-DGS_FP64=%d", c->fp64);
    dev_info_str(c->device, CL_DRIVER_VERSION, drv, sizeof drv);
    dev_info_str(c->device, CL_DEVICE_VERSION, ver, sizeof ver);
    keylen = namelen + strlen(drv) + strlen(ver) + strlen(opts) + srclen + 4;
    if (!(key = malloc(keylen + 1))) {
        free(src);
        return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory");
    }
    snprintf(key, keylen + 1, "%s\n%s\n%s\n%s\n", c->name, drv, ver, opts);
    memcpy(key + (keylen - srclen), src, srclen);
    key[keylen] = 0;
    h = gs_fnv64(1469598103934665603ull, key, keylen);
    if (have_cache)
        snprintf(path, sizeof path, "%s/po-%016llx.bin", dir, h);

    if (have_cache && (bin = cache_load(path, key, keylen, &binlen)) != NULL) {
        const unsigned char *bp = bin;
        c->program = clCreateProgramWithBinary(c->context, 1, &c->device, &binlen, &bp, &brc, &rc);
        if (rc == CL_SUCCESS && brc == CL_SUCCESS &&
            clBuildProgram(c->program, 1, &c->device, opts, NULL, NULL) == CL_SUCCESS)
            goto built;
        if (c->program)
            clReleaseProgram(c->program);
        c->program = NULL;
    }
    {
        const char *sp = src;
        c->program = clCreateProgramWithSource(c->context, 1, &sp, &srclen, &rc);
    }
    if (rc != CL_SUCCESS) {
        st = cl_fail(err, "clCreateProgramWithSource", rc);
        goto out;
    }
    if ((rc = clBuildProgram(c->program, 1, &c->device, opts, NULL, NULL)) != CL_SUCCESS) {
        char log[2048] = "";
        size_t i;
        clGetProgramBuildInfo(c->program, c->device, CL_PROGRAM_BUILD_LOG, sizeof log - 1, log, NULL);
        log[sizeof log - 1] = 0;
        for (i = 0; log[i]; i++)
            if (log[i] == '\n' || log[i] == '\r')
                log[i] = ' ';
        st = gs_err_set(err, GS_ERR_INTERNAL, "OpenCL: building po.cl failed (error %d): %.400s", (int)rc, log);
        goto out;
    }
    { /* store the binary; failures are ignored */
        size_t bl = 0;
        unsigned char *b;
        if (clGetProgramInfo(c->program, CL_PROGRAM_BINARY_SIZES, sizeof bl, &bl, NULL) == CL_SUCCESS && bl > 0 &&
            (b = malloc(bl)) != NULL) {
            if (have_cache && clGetProgramInfo(c->program, CL_PROGRAM_BINARIES, sizeof b, &b, NULL) == CL_SUCCESS)
                cache_store(dir, path, key, keylen, b, bl);
            free(b);
        }
    }
built:
    c->kernel = clCreateKernel(c->program, "gs_po_partial", &rc);
    if (rc == CL_SUCCESS && c->fp64)
        c->ksweep = clCreateKernel(c->program, "gs_po_sweep", &rc);
    if (rc == CL_SUCCESS && c->fp64)
        c->ktrig = clCreateKernel(c->program, "gs_trig_check", &rc);
    st = rc == CL_SUCCESS ? GS_OK : cl_fail(err, "clCreateKernel", rc);
out:
    free(bin);
    free(key);
    free(src);
    return st;
}

/* An index variable: 0 when unset or empty, 1 with *out set, -1 (the message in err) when it is
 * not a whole number >= 0. */
static int env_index(const char *name, long *out, gs_err *err)
{
    const char *s = getenv(name);
    if (!s || !*s)
        return 0;
    if (gs_parse_int(s, out) || *out < 0) {
        gs_err_set(err, GS_ERR_ARG, "OpenCL: %s='%s' must be a whole number >= 0 (an index in clinfo -l order)", name, s);
        return -1;
    }
    return 1;
}

gs_status gs_cl_open(gs_cl **out, gs_err *err)
{
    cl_platform_id plats[64];
    cl_device_id devs[64];
    cl_uint np = 0, nd = 0, i;
    cl_int rc;
    long pi = -1, di = -1;
    int have_p = env_index("GS_CL_PLATFORM", &pi, err), have_d = have_p < 0 ? 0 : env_index("GS_CL_DEVICE", &di, err);
    const char *f32 = getenv("GS_CL_FP32");
    char pname[200], dname[200], ext[8192];
    gs_cl *c;
    gs_status st;

    *out = NULL;
    if (have_p < 0 || have_d < 0)
        return GS_ERR_ARG;
    if (f32 && *f32 && strcmp(f32, "0") != 0 && strcmp(f32, "1") != 0)
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: GS_CL_FP32='%s' must be 0 or 1", f32);
    rc = clGetPlatformIDs(64, plats, &np);
    if (rc != CL_SUCCESS || np == 0)
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: no platform");
    if (have_p && (pi < 0 || (cl_uint)pi >= np))
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: GS_CL_PLATFORM=%ld out of range (%u platforms)", pi, np);
    if (!(c = calloc(1, sizeof *c)))
        return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory");
    if (have_p || have_d) {
        c->platform = plats[have_p ? pi : 0];
        if ((rc = clGetDeviceIDs(c->platform, CL_DEVICE_TYPE_ALL, 64, devs, &nd)) != CL_SUCCESS || nd == 0) {
            free(c);
            return gs_err_set(err, GS_ERR_ARG, "OpenCL: platform %ld has no device", have_p ? pi : 0);
        }
        if (have_d && (di < 0 || (cl_uint)di >= nd)) {
            free(c);
            return gs_err_set(err, GS_ERR_ARG, "OpenCL: GS_CL_DEVICE=%ld out of range (%u devices)", di, nd);
        }
        if (have_d)
            c->device = devs[di];
        else if (clGetDeviceIDs(c->platform, CL_DEVICE_TYPE_GPU, 1, &c->device, NULL) != CL_SUCCESS)
            c->device = devs[0];
    } else {
        for (i = 0; i < np && !c->device; i++)
            if (clGetDeviceIDs(plats[i], CL_DEVICE_TYPE_GPU, 1, &c->device, NULL) == CL_SUCCESS && c->device)
                c->platform = plats[i];
            else
                c->device = NULL;
        if (!c->device) {
            c->platform = plats[0];
            if (clGetDeviceIDs(c->platform, CL_DEVICE_TYPE_ALL, 1, &c->device, NULL) != CL_SUCCESS || !c->device) {
                free(c);
                return gs_err_set(err, GS_ERR_ARG, "OpenCL: no device");
            }
        }
    }
    if (clGetPlatformInfo(c->platform, CL_PLATFORM_NAME, sizeof pname, pname, NULL) != CL_SUCCESS)
        pname[0] = 0;
    pname[sizeof pname - 1] = 0;
    dev_info_str(c->device, CL_DEVICE_NAME, dname, sizeof dname);
    snprintf(c->name, sizeof c->name, "%s / %s", pname, dname);
    dev_info_str(c->device, CL_DEVICE_EXTENSIONS, ext, sizeof ext);
    c->fp64 = strstr(ext, "cl_khr_fp64") != NULL && !(f32 && *f32 && strcmp(f32, "0") != 0);
    c->real_size = c->fp64 ? sizeof(double) : sizeof(float);
    {
        cl_device_type ty = 0;
        c->cpu = clGetDeviceInfo(c->device, CL_DEVICE_TYPE, sizeof ty, &ty, NULL) == CL_SUCCESS &&
                 (ty & CL_DEVICE_TYPE_CPU) != 0;
    }

    c->context = clCreateContext(NULL, 1, &c->device, NULL, NULL, &rc);
    if (rc != CL_SUCCESS) {
        st = cl_fail(err, "clCreateContext", rc);
        goto fail;
    }
    c->queue = clCreateCommandQueue(c->context, c->device, 0, &rc);
    if (rc != CL_SUCCESS) {
        st = cl_fail(err, "clCreateCommandQueue", rc);
        goto fail;
    }
    if ((st = build_program(c, err)) != GS_OK)
        goto fail;
    *out = c;
    return GS_OK;
fail:
    gs_cl_close(c);
    return st;
}

void gs_cl_close(gs_cl *c)
{
    int b;
    if (!c)
        return;
    for (b = 0; b < B_COUNT; b++)
        if (c->buf[b])
            clReleaseMemObject(c->buf[b]);
    if (c->kernel)
        clReleaseKernel(c->kernel);
    if (c->ktrig)
        clReleaseKernel(c->ktrig);
    if (c->ksweep)
        clReleaseKernel(c->ksweep);
    if (c->program)
        clReleaseProgram(c->program);
    if (c->queue)
        clReleaseCommandQueue(c->queue);
    if (c->context)
        clReleaseContext(c->context);
    free(c->stage);
    free(c->part);
    free(c);
}

const char *gs_cl_device_name(const gs_cl *c) { return c ? c->name : ""; }

int gs_cl_fp64(const gs_cl *c) { return c ? c->fp64 : 0; }

/* Grow buffer b to at least bytes (never shrinks). */
static gs_status ensure_buf(gs_cl *c, int b, size_t bytes, cl_mem_flags flags, gs_err *err)
{
    cl_int rc;
    if (bytes == 0)
        bytes = 16;
    if (c->buf[b] && c->buf_cap[b] >= bytes)
        return GS_OK;
    if (c->buf[b])
        clReleaseMemObject(c->buf[b]);
    c->buf_cap[b] = 0;
    c->buf[b] = clCreateBuffer(c->context, flags, bytes, NULL, &rc);
    if (rc != CL_SUCCESS) {
        c->buf[b] = NULL;
        return gs_err_set(err, rc == CL_MEM_OBJECT_ALLOCATION_FAILURE || rc == CL_OUT_OF_RESOURCES ||
                                       rc == CL_INVALID_BUFFER_SIZE
                                   ? GS_ERR_NOMEM
                                   : GS_ERR_INTERNAL,
                          "OpenCL: device buffer of %zu bytes: error %d", bytes, (int)rc);
    }
    c->buf_cap[b] = bytes;
    return GS_OK;
}

static void *ensure_host(void **p, size_t *cap, size_t bytes)
{
    if (*cap < bytes) {
        void *q = realloc(*p, bytes);
        if (!q)
            return NULL;
        *p = q;
        *cap = bytes;
    }
    return *p;
}

/* Upload n values of a to buffer b, as double or (after subtracting off) as float. */
static gs_status upload(gs_cl *c, int b, const double *a, size_t n, double off, gs_err *err)
{
    cl_int rc;
    const void *src = a;
    if (!c->fp64) {
        float *s = ensure_host(&c->stage, &c->stage_cap, n * sizeof *s);
        size_t i;
        if (!s)
            return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory for %zu values", n);
        for (i = 0; i < n; i++)
            s[i] = (float)(a[i] - off);
        src = s;
    }
    rc = clEnqueueWriteBuffer(c->queue, c->buf[b], CL_TRUE, 0, n * c->real_size, src, 0, NULL, NULL);
    return rc == CL_SUCCESS ? GS_OK : cl_fail(err, "clEnqueueWriteBuffer", rc);
}

gs_status gs_po_integral_cl(gs_cl *c, const gs_po_frame *pf, gs_quad quad, const double *freq_hz, size_t nfreq,
                            double complex *I_out, gs_err *err)
{
    size_t n, nlanes, gsz[2], f0, rs, i, npart;
    double d2, h0 = 0;
    cl_uint n_u, nl_u;
    cl_int sinc_q, has_w, rc;
    gs_status st;
    const cl_mem_flags ro = CL_MEM_READ_ONLY;

    if (!c || !pf || (nfreq && (!freq_hz || !I_out)))
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: PO integral: missing context or argument");
    n = pf->n;
    d2 = pf->pixel_m * pf->pixel_m;
    if (n == 0 || nfreq == 0) {
        for (i = 0; i < nfreq; i++)
            I_out[i] = 0;
        return GS_OK;
    }
    if (n > 0xffffffffu)
        return gs_err_set(err, GS_ERR_RANGE, "OpenCL: PO integral: %zu pixels (at most 2^32 - 1)", n);
    rs = c->real_size;
    nlanes = (n + GS_CL_PIX_PER_LANE - 1) / GS_CL_PIX_PER_LANE;
    if (nlanes > GS_CL_MAX_LANES)
        nlanes = GS_CL_MAX_LANES;
    npart = 2 * nlanes * GS_CL_FCHUNK;
    sinc_q = quad == GS_QUAD_SINC;
    has_w = pf->has_w && pf->w;
    if ((st = ensure_buf(c, B_H, n * rs, ro, err)) || (st = ensure_buf(c, B_SX, n * rs, ro, err)) ||
        (st = ensure_buf(c, B_SY, n * rs, ro, err)) || (st = ensure_buf(c, B_W, n * rs, ro, err)) ||
        (st = ensure_buf(c, B_K2, GS_CL_FCHUNK * rs, ro, err)) ||
        (st = ensure_buf(c, B_KD, GS_CL_FCHUNK * rs, ro, err)) ||
        (st = ensure_buf(c, B_PART, npart * rs, CL_MEM_WRITE_ONLY, err)))
        return st;
    if (!ensure_host((void **)&c->part, &c->part_cap, npart * sizeof(double)))
        return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory for %zu partial sums", npart);
    if (!c->fp64) {
        /* heights relative to the middle of the frame's range: the float phase then spans only
         * the target's depth; e^{j 2 k h0} is applied in double below */
        double lo = pf->h_m[0], hi = pf->h_m[0];
        for (i = 1; i < n; i++) {
            lo = pf->h_m[i] < lo ? pf->h_m[i] : lo;
            hi = pf->h_m[i] > hi ? pf->h_m[i] : hi;
        }
        h0 = 0.5 * (lo + hi);
    }
    if ((st = upload(c, B_H, pf->h_m, n, h0, err)) ||
        (sinc_q && ((st = upload(c, B_SX, pf->sx, n, 0, err)) || (st = upload(c, B_SY, pf->sy, n, 0, err)))) ||
        (has_w && (st = upload(c, B_W, pf->w, n, 0, err))))
        return st;
    n_u = (cl_uint)n;
    nl_u = (cl_uint)nlanes;
    rc = clSetKernelArg(c->kernel, 0, sizeof(cl_mem), &c->buf[B_H]);
    rc |= clSetKernelArg(c->kernel, 1, sizeof(cl_mem), &c->buf[B_SX]);
    rc |= clSetKernelArg(c->kernel, 2, sizeof(cl_mem), &c->buf[B_SY]);
    rc |= clSetKernelArg(c->kernel, 3, sizeof(cl_mem), &c->buf[B_W]);
    rc |= clSetKernelArg(c->kernel, 4, sizeof(cl_mem), &c->buf[B_K2]);
    rc |= clSetKernelArg(c->kernel, 5, sizeof(cl_mem), &c->buf[B_KD]);
    rc |= clSetKernelArg(c->kernel, 6, sizeof n_u, &n_u);
    rc |= clSetKernelArg(c->kernel, 7, sizeof nl_u, &nl_u);
    rc |= clSetKernelArg(c->kernel, 8, sizeof sinc_q, &sinc_q);
    rc |= clSetKernelArg(c->kernel, 9, sizeof has_w, &has_w);
    rc |= clSetKernelArg(c->kernel, 10, sizeof(cl_mem), &c->buf[B_PART]);
    if (rc != CL_SUCCESS)
        return cl_fail(err, "clSetKernelArg", rc);
    gsz[0] = (nlanes + GS_CL_LANE_ROUND - 1) / GS_CL_LANE_ROUND * GS_CL_LANE_ROUND;
    for (f0 = 0; f0 < nfreq; f0 += GS_CL_FCHUNK) {
        size_t nf = nfreq - f0 < GS_CL_FCHUNK ? nfreq - f0 : GS_CL_FCHUNK, fi, l;
        double k2[GS_CL_FCHUNK], kd[GS_CL_FCHUNK];
        float k2f[GS_CL_FCHUNK], kdf[GS_CL_FCHUNK];
        for (fi = 0; fi < nf; fi++) {
            double k = 2.0 * GS_PI * freq_hz[f0 + fi] / GS_C0;
            k2[fi] = 2.0 * k;
            kd[fi] = k * pf->pixel_m;
            k2f[fi] = (float)k2[fi];
            kdf[fi] = (float)kd[fi];
        }
        rc = clEnqueueWriteBuffer(c->queue, c->buf[B_K2], CL_TRUE, 0, nf * rs, c->fp64 ? (void *)k2 : (void *)k2f, 0,
                                  NULL, NULL);
        if (rc == CL_SUCCESS)
            rc = clEnqueueWriteBuffer(c->queue, c->buf[B_KD], CL_TRUE, 0, nf * rs,
                                      c->fp64 ? (void *)kd : (void *)kdf, 0, NULL, NULL);
        if (rc != CL_SUCCESS)
            return cl_fail(err, "clEnqueueWriteBuffer", rc);
        gsz[1] = nf;
        if ((rc = clEnqueueNDRangeKernel(c->queue, c->kernel, 2, NULL, gsz, NULL, 0, NULL, NULL)) != CL_SUCCESS) {
            clFinish(c->queue);
            return cl_fail(err, "clEnqueueNDRangeKernel", rc);
        }
        if (c->fp64) {
            rc = clEnqueueReadBuffer(c->queue, c->buf[B_PART], CL_TRUE, 0, 2 * nlanes * nf * rs, c->part, 0, NULL,
                                     NULL);
        } else {
            float *s = ensure_host(&c->stage, &c->stage_cap, 2 * nlanes * nf * sizeof *s);
            if (!s) {
                clFinish(c->queue);
                return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory for %zu partial sums", npart);
            }
            rc = clEnqueueReadBuffer(c->queue, c->buf[B_PART], CL_TRUE, 0, 2 * nlanes * nf * rs, s, 0, NULL, NULL);
            for (i = 0; rc == CL_SUCCESS && i < 2 * nlanes * nf; i++)
                c->part[i] = s[i];
        }
        if (rc != CL_SUCCESS)
            return cl_fail(err, "clEnqueueReadBuffer", rc);
        /* the fixed-order final sum, lane 0 first */
        for (fi = 0; fi < nf; fi++) {
            const double *p = c->part + 2 * fi * nlanes;
            double re = 0, im = 0;
            for (l = 0; l < nlanes; l++) {
                re += p[2 * l];
                im += p[2 * l + 1];
            }
            if (c->fp64) {
                I_out[f0 + fi] = d2 * (re + I * im);
            } else {
                double ph = k2[fi] * h0;
                I_out[f0 + fi] = d2 * (re + I * im) * (cos(ph) + I * sin(ph));
            }
        }
    }
    return GS_OK;
}

gs_status gs_po_integral_sweep_cl(gs_cl *c, const gs_po_frame *pf, gs_quad quad, double f0_hz, double df_hz,
                                  size_t nfreq, double complex *I_out, gs_err *err)
{
    size_t n, ppl, nlanes, gsz, b, m, l, nb_max = nfreq < GS_PO_SWEEP_RESEED ? nfreq : GS_PO_SWEEP_RESEED;
    double d2, dk, pixel_m, *sum;
    cl_uint n_u, nl_u, ppl_u;
    cl_int sinc_q, has_w, rc;
    gs_status st;
    const cl_mem_flags ro = CL_MEM_READ_ONLY;
    const size_t vw = GS_CL_SWEEP_VW;

    if (!c || !pf || (nfreq > 0 && !I_out))
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: PO sweep: missing context or argument");
    if (quad != GS_QUAD_SINC && quad != GS_QUAD_PLAIN)
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: PO sweep: unknown quadrature %d", (int)quad);
    if (nfreq == 0)
        return GS_OK;
    if (!isfinite(f0_hz) || !isfinite(df_hz) || !(f0_hz > 0) || !(f0_hz + (double)(nfreq - 1) * df_hz > 0))
        return gs_err_set(err, GS_ERR_ARG,
                          "OpenCL: PO sweep: frequencies %g + i * %g Hz (i < %zu) must be finite and positive", f0_hz,
                          df_hz, nfreq);
    n = pf->n;
    if (n > 0 && (!pf->h_m || (quad == GS_QUAD_SINC && (!pf->sx || !pf->sy)) || (pf->has_w && !pf->w)))
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: PO sweep: frame arrays missing");
    if (!c->fp64 || !c->ksweep) {
        /* float device: the direct kernel at the same frequencies */
        double *fr = malloc(nfreq * sizeof *fr);
        if (!fr)
            return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory for %zu frequencies", nfreq);
        for (m = 0; m < nfreq; m++)
            fr[m] = f0_hz + (double)m * df_hz;
        st = gs_po_integral_cl(c, pf, quad, fr, nfreq, I_out, err);
        free(fr);
        return st;
    }
    if (n == 0) {
        for (m = 0; m < nfreq; m++)
            I_out[m] = 0;
        return GS_OK;
    }
    if (n > 0xffffffffu - 2 * GS_CL_SWEEP_MIN_PPL)
        return gs_err_set(err, GS_ERR_RANGE, "OpenCL: PO sweep: %zu pixels (at most 2^32 - 513)", n);
    /* the partition: a multiple of the vector width per lane, depending only on n and on whether
     * the device is a CPU */
    {
        size_t maxl = c->cpu ? GS_CL_SWEEP_MAX_LANES_CPU : GS_CL_SWEEP_MAX_LANES;
        ppl = (n + maxl - 1) / maxl;
    }
    if (ppl < GS_CL_SWEEP_MIN_PPL)
        ppl = GS_CL_SWEEP_MIN_PPL;
    ppl = (ppl + vw - 1) / vw * vw;
    nlanes = (n + ppl - 1) / ppl;
    sinc_q = quad == GS_QUAD_SINC;
    has_w = pf->has_w && pf->w;
    if ((st = ensure_buf(c, B_H, n * sizeof(double), ro, err)) ||
        (st = ensure_buf(c, B_SX, n * sizeof(double), ro, err)) ||
        (st = ensure_buf(c, B_SY, n * sizeof(double), ro, err)) ||
        (st = ensure_buf(c, B_W, n * sizeof(double), ro, err)) ||
        (st = ensure_buf(c, B_SPART, nlanes * nb_max * 2 * vw * sizeof(double), CL_MEM_READ_WRITE, err)) ||
        (st = ensure_buf(c, B_PART, nlanes * nb_max * 2 * sizeof(double), CL_MEM_WRITE_ONLY, err)))
        return st;
    if (!ensure_host((void **)&c->part, &c->part_cap, (nlanes * 2 + 2) * nb_max * sizeof(double)))
        return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory for %zu partial sums", nlanes * nb_max * 2);
    sum = c->part + nlanes * nb_max * 2;
    if ((st = upload(c, B_H, pf->h_m, n, 0, err)) ||
        (sinc_q && ((st = upload(c, B_SX, pf->sx, n, 0, err)) || (st = upload(c, B_SY, pf->sy, n, 0, err)))) ||
        (has_w && (st = upload(c, B_W, pf->w, n, 0, err))))
        return st;
    d2 = pf->pixel_m * pf->pixel_m;
    pixel_m = pf->pixel_m;
    dk = 2.0 * GS_PI * df_hz / GS_C0;
    n_u = (cl_uint)n;
    nl_u = (cl_uint)nlanes;
    ppl_u = (cl_uint)ppl;
    rc = clSetKernelArg(c->ksweep, 0, sizeof(cl_mem), &c->buf[B_H]);
    rc |= clSetKernelArg(c->ksweep, 1, sizeof(cl_mem), &c->buf[B_SX]);
    rc |= clSetKernelArg(c->ksweep, 2, sizeof(cl_mem), &c->buf[B_SY]);
    rc |= clSetKernelArg(c->ksweep, 3, sizeof(cl_mem), &c->buf[B_W]);
    rc |= clSetKernelArg(c->ksweep, 4, sizeof n_u, &n_u);
    rc |= clSetKernelArg(c->ksweep, 5, sizeof nl_u, &nl_u);
    rc |= clSetKernelArg(c->ksweep, 6, sizeof ppl_u, &ppl_u);
    rc |= clSetKernelArg(c->ksweep, 8, sizeof dk, &dk);
    rc |= clSetKernelArg(c->ksweep, 9, sizeof pixel_m, &pixel_m);
    rc |= clSetKernelArg(c->ksweep, 11, sizeof sinc_q, &sinc_q);
    rc |= clSetKernelArg(c->ksweep, 12, sizeof has_w, &has_w);
    rc |= clSetKernelArg(c->ksweep, 13, sizeof(cl_mem), &c->buf[B_SPART]);
    rc |= clSetKernelArg(c->ksweep, 14, sizeof(cl_mem), &c->buf[B_PART]);
    if (rc != CL_SUCCESS)
        return cl_fail(err, "clSetKernelArg", rc);
    /* a CPU device: one work-item per work-group, so that the runtime spreads them over its
     * threads (PoCL made 64 one group, on one thread); else the runtime's choice */
    gsz = c->cpu ? nlanes : (nlanes + GS_CL_LANE_ROUND - 1) / GS_CL_LANE_ROUND * GS_CL_LANE_ROUND;
    for (b = 0; b < nfreq; b += nb_max) {
        size_t nb = nfreq - b < nb_max ? nfreq - b : nb_max;
        double k0 = 2.0 * GS_PI * (f0_hz + (double)b * df_hz) / GS_C0;
        cl_uint nb_u = (cl_uint)nb;
        rc = clSetKernelArg(c->ksweep, 7, sizeof k0, &k0);
        rc |= clSetKernelArg(c->ksweep, 10, sizeof nb_u, &nb_u);
        if (rc != CL_SUCCESS)
            return cl_fail(err, "clSetKernelArg", rc);
        const size_t one = 1;
        if ((rc = clEnqueueNDRangeKernel(c->queue, c->ksweep, 1, NULL, &gsz, c->cpu ? &one : NULL, 0, NULL, NULL)) !=
            CL_SUCCESS) {
            clFinish(c->queue);
            return cl_fail(err, "clEnqueueNDRangeKernel", rc);
        }
        rc = clEnqueueReadBuffer(c->queue, c->buf[B_PART], CL_TRUE, 0, nlanes * nb * 2 * sizeof(double), c->part, 0,
                                 NULL, NULL);
        if (rc != CL_SUCCESS)
            return cl_fail(err, "clEnqueueReadBuffer", rc);
        /* the fixed-order final sum: lane 0 first (each lane's vector slots were added on the device) */
        memset(sum, 0, 2 * nb * sizeof *sum);
        for (l = 0; l < nlanes; l++) {
            const double *p = c->part + l * nb * 2;
            for (m = 0; m < nb; m++) {
                sum[2 * m] += p[2 * m];
                sum[2 * m + 1] += p[2 * m + 1];
            }
        }
        for (m = 0; m < nb; m++) {
            double k = 2.0 * GS_PI * (f0_hz + (double)(b + m) * df_hz) / GS_C0;
            double sc = sinc_q ? d2 / (k * k) : d2;
            I_out[b + m] = sc * (sum[2 * m] + I * sum[2 * m + 1]);
        }
    }
    return GS_OK;
}

gs_status gs_cl_trig_check(gs_cl *c, const double *x, size_t n, double *s, double *co, gs_err *err)
{
    cl_mem bx = NULL, bs = NULL, bc = NULL;
    size_t n8 = (n + 7) / 8 * 8, gsz = n8 / 8, i;
    double *tmp = NULL;
    cl_int rc = CL_SUCCESS;
    gs_status st = GS_OK;
    if (!c || (n && (!x || !s || !co)))
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: trig check: missing context or argument");
    if (!c->ktrig)
        return gs_err_set(err, GS_ERR_ARG, "OpenCL: trig check: needs a double device (cl_khr_fp64)");
    if (n == 0)
        return GS_OK;
    if (!(tmp = calloc(3 * n8, sizeof *tmp)))
        return gs_err_set(err, GS_ERR_NOMEM, "OpenCL: out of memory for %zu values", n);
    memcpy(tmp, x, n * sizeof *x);
    bx = clCreateBuffer(c->context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n8 * sizeof *tmp, tmp, &rc);
    if (rc == CL_SUCCESS)
        bs = clCreateBuffer(c->context, CL_MEM_WRITE_ONLY, n8 * sizeof *tmp, NULL, &rc);
    if (rc == CL_SUCCESS)
        bc = clCreateBuffer(c->context, CL_MEM_WRITE_ONLY, n8 * sizeof *tmp, NULL, &rc);
    if (rc == CL_SUCCESS) {
        rc = clSetKernelArg(c->ktrig, 0, sizeof(cl_mem), &bx);
        rc |= clSetKernelArg(c->ktrig, 1, sizeof(cl_mem), &bs);
        rc |= clSetKernelArg(c->ktrig, 2, sizeof(cl_mem), &bc);
    }
    if (rc == CL_SUCCESS)
        rc = clEnqueueNDRangeKernel(c->queue, c->ktrig, 1, NULL, &gsz, NULL, 0, NULL, NULL);
    if (rc == CL_SUCCESS)
        rc = clEnqueueReadBuffer(c->queue, bs, CL_TRUE, 0, n8 * sizeof *tmp, tmp + n8, 0, NULL, NULL);
    if (rc == CL_SUCCESS)
        rc = clEnqueueReadBuffer(c->queue, bc, CL_TRUE, 0, n8 * sizeof *tmp, tmp + 2 * n8, 0, NULL, NULL);
    if (rc != CL_SUCCESS) {
        clFinish(c->queue);
        st = cl_fail(err, "trig check", rc);
    } else {
        for (i = 0; i < n; i++) {
            s[i] = tmp[n8 + i];
            co[i] = tmp[2 * n8 + i];
        }
    }
    if (bx)
        clReleaseMemObject(bx);
    if (bs)
        clReleaseMemObject(bs);
    if (bc)
        clReleaseMemObject(bc);
    free(tmp);
    return st;
}

#endif /* GS_HAVE_OPENCL */
