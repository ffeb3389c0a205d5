/* Data folders (include/grecosim/data.h) and the OpenCL environment (issue 19): --machine NAME
 * from $GRECOSIM_DATA before the source tree (a copy of vgx.ini renamed in a temporary folder),
 * from the source tree without it, a path as given, an unknown name refused naming the folders;
 * hwbench --calibration from $GRECOSIM_DATA (a one-row table in the temporary folder);
 * GRECOSIM_KERNELS pointing at a folder without po.cl, GS_CL_PLATFORM=abc, GS_CL_DEVICE=-1 and
 * GS_CL_FP32=yes refused with exit 2 (OpenCL builds). */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char out[1 << 16];

int main(void)
{
    char cmd[8192], dir[512], path[1200], features[512] = "";
    char cli[4096];
    const char *wl = "--workload quads:count=100,pixels=16,lit=1";
    FILE *f;
    int rc;

    /* absolute (a check runs from another folder); gt_build_path has one static buffer */
    if (!realpath(gt_build_path("grecosim"), cli))
        return gt_skip("no build/grecosim");
    if ((f = fopen(gt_build_path("features"), "r"))) {
        size_t k = fread(features, 1, sizeof features - 1, f);
        features[k] = 0;
        fclose(f);
    }
    snprintf(dir, sizeof dir, "%s/data", gt_tmpdir());
    snprintf(cmd, sizeof cmd, "mkdir -p %s/machines && sed 's/^name = .*/name = VGX from GRECOSIM_DATA/' "
                              "hw/machines/vgx.ini > %s/machines/vgx.ini && cp hw/machines/gt.ini %s/machines/ && "
                              "grep '^gt.ini  *quads' hw/machines/calibration.txt > %s/machines/calibration.txt",
             dir, dir, dir, dir);
    gt_check(gt_run(cmd, out, sizeof out) == 0, "a data folder with a renamed vgx.ini and a one-row calibration table");

    snprintf(cmd, sizeof cmd, "GRECOSIM_DATA=%s %s hwbench --machine vgx %s", dir, cli, wl);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "machine VGX from GRECOSIM_DATA,"), "--machine vgx with GRECOSIM_DATA: its copy (%.60s)",
             out);
    snprintf(cmd, sizeof cmd, "env -u GRECOSIM_DATA %s hwbench --machine vgx.ini %s", cli, wl);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "machine POWERVision VGX,"), "--machine vgx.ini without it: the source tree's (%.40s)", out);
    snprintf(cmd, sizeof cmd, "GRECOSIM_DATA=%s %s hwbench --machine hw/machines/vgx.ini %s", dir, cli, wl);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "machine POWERVision VGX,"), "--machine hw/machines/vgx.ini: the path as given");
    snprintf(cmd, sizeof cmd, "GRECOSIM_DATA=%s %s hwbench --machine nosuch %s", dir, cli, wl);
    rc = gt_run(cmd, out, sizeof out);
    snprintf(path, sizeof path, "machines/nosuch.ini: not found in the data folders (%s, ", dir);
    gt_check(rc == 2 && strstr(out, path) && gt_count_lines(out) == 1, "--machine nosuch: exit %d, %s", rc, out);
    snprintf(cmd, sizeof cmd, "%s hwbench --machine nosuch/x.ini %s", cli, wl);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && strstr(out, "nosuch/x.ini: No such file"), "--machine nosuch/x.ini: exit %d, %s", rc, out);
    snprintf(cmd, sizeof cmd, "cd %s && GRECOSIM_DATA=%s %s hwbench --calibration", gt_tmpdir(), dir, cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "1 workloads, 0 outside"), "hwbench --calibration from GRECOSIM_DATA, run elsewhere: %s",
             strstr(out, "workloads") ? strstr(out, "workloads") - 2 : out);

    if (!strstr(features, "opencl=yes")) {
        printf("skip the OpenCL environment checks: no OpenCL in this build\n");
    } else {
        static const char *bad[][2] = {{"GS_CL_PLATFORM=abc", "GS_CL_PLATFORM='abc' must be a whole number >= 0"},
                                       {"GS_CL_DEVICE=-1", "GS_CL_DEVICE='-1' must be a whole number >= 0"},
                                       {"GS_CL_FP32=yes", "GS_CL_FP32='yes' must be 0 or 1"},
                                       {"GRECOSIM_KERNELS=/nonexistent", "GRECOSIM_KERNELS=/nonexistent: cannot read"}};
        size_t i;
        for (i = 0; i < sizeof bad / sizeof *bad; i++) {
            snprintf(cmd, sizeof cmd, "%s %s rcs --target sphere:r=0.5 --freq 3e9 --compute opencl", bad[i][0], cli);
            rc = gt_run(cmd, out, sizeof out);
            gt_check(rc == 2 && strstr(out, bad[i][1]) && gt_count_lines(out) == 1, "%s rcs --compute opencl: exit %d, %s",
                     bad[i][0], rc, out);
        }
        /* a fresh XDG_CACHE_HOME is also PoCL's: its cold compile leaks inside libpocl, which a
         * sanitizer build would report (detect_leaks=0 for this run; ignored without ASan) */
        snprintf(cmd, sizeof cmd,
                 "ASAN_OPTIONS=\"detect_leaks=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}\" XDG_CACHE_HOME=%s/xdg env -u GS_CL_CACHE %s rcs --target sphere:r=0.5 --freq 3e9 "
                 "--compute opencl",
                 gt_tmpdir(), cli);
        rc = gt_run(cmd, out, sizeof out);
        snprintf(cmd, sizeof cmd, "ls %s/xdg/grecosim/po-*.bin", gt_tmpdir());
        gt_check(rc == 0 && strstr(out, "grecosim: OpenCL: ") && gt_run(cmd, NULL, 0) == 0,
                 "rcs --compute opencl names the device and caches the kernel in $XDG_CACHE_HOME/grecosim");
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_data_cli");
}
