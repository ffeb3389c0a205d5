/*
 * The OpenCL kernels (src/greco/po.cl) compile without a warning: built cold (an empty PoCL cache
 * in a fresh folder) without "-w", for the double and the float variants, the build log and what
 * the compiler printed on this process's stderr are searched for "warning".  The library builds
 * with "-w" (src/greco/po_cl.c), so a warning added to po.cl would reach no user's terminal: this
 * test is where it shows.  Skips (77) without OpenCL or without a platform.
 */
#include "testutil.h"

#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if GS_HAVE_OPENCL
#define CL_TARGET_OPENCL_VERSION 120
#include <CL/cl.h>

static char src[1 << 20], logbuf[1 << 16], errtext[1 << 16];

/* Build po.cl with opts; the build log into logbuf and the process's stderr during the build into
 * errtext.  Returns the clBuildProgram status. */
static cl_int build(cl_context ctx, cl_device_id dev, size_t len, const char *opts)
{
    const char *sp = src;
    char path[4200];
    cl_int rc;
    cl_program pr;
    int saved, fd;
    FILE *f;
    size_t n;
    snprintf(path, sizeof path, "%s/stderr-%s.txt", gt_tmpdir(), strstr(opts, "=1") ? "fp64" : "fp32");
    fflush(stderr);
    saved = dup(2);
    fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    dup2(fd, 2);
    close(fd);
    pr = clCreateProgramWithSource(ctx, 1, &sp, &len, &rc);
    if (rc == CL_SUCCESS) {
        rc = clBuildProgram(pr, 1, &dev, opts, NULL, NULL);
        logbuf[0] = 0;
        clGetProgramBuildInfo(pr, dev, CL_PROGRAM_BUILD_LOG, sizeof logbuf - 1, logbuf, NULL);
        logbuf[sizeof logbuf - 1] = 0;
        clReleaseProgram(pr);
    }
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    errtext[0] = 0;
    if ((f = fopen(path, "r"))) {
        n = fread(errtext, 1, sizeof errtext - 1, f);
        errtext[n] = 0;
        fclose(f);
    }
    return rc;
}
#endif

int main(void)
{
#if !GS_HAVE_OPENCL
    return gt_skip("this build has no OpenCL (install ocl-icd-opencl-dev and an ICD such as pocl-opencl-icd)");
#else
    char path[4200], cache[4200];
    cl_platform_id plat;
    cl_device_id dev;
    cl_uint np = 0;
    cl_int rc;
    cl_context ctx;
    FILE *f;
    size_t len;
    int v;
    snprintf(cache, sizeof cache, "%s/pocl-cache", gt_tmpdir());
    setenv("POCL_CACHE_DIR", cache, 1); /* cold: nothing built before */
    snprintf(path, sizeof path, "src/greco/po.cl"); /* make test runs from the source tree */
    if (!(f = fopen(path, "rb")))
        return gt_check(0, "%s readable", path), gt_finish("test_cl_kernel_warnings");
    len = fread(src, 1, sizeof src - 1, f);
    fclose(f);
    if (clGetPlatformIDs(1, &plat, &np) != CL_SUCCESS || np == 0)
        return gt_skip("no OpenCL platform");
    if (clGetDeviceIDs(plat, CL_DEVICE_TYPE_ALL, 1, &dev, NULL) != CL_SUCCESS)
        return gt_skip("no OpenCL device");
    ctx = clCreateContext(NULL, 1, &dev, NULL, NULL, &rc);
    if (rc != CL_SUCCESS)
        return gt_skip("no OpenCL context");
    for (v = 0; v <= 1; v++) {
        const char *opts = v ? "-DGS_FP64=1" : "-DGS_FP64=0";
        rc = build(ctx, dev, len, opts);
        gt_check(rc == CL_SUCCESS, "po.cl %s builds (status %d)", opts, (int)rc);
        gt_check(!strstr(logbuf, "warning") && !strstr(errtext, "warning"),
                 "po.cl %s: no warning in the build log (%zu bytes) or on stderr (%zu bytes)%s%.300s%s%.300s", opts,
                 strlen(logbuf), strlen(errtext), logbuf[0] ? ": " : "", logbuf, errtext[0] ? " | " : "", errtext);
    }
    clReleaseContext(ctx);
    gt_cleanup_tmpdir();
    return gt_finish("test_cl_kernel_warnings");
#endif
}
