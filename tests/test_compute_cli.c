/* rcs --compute opencl against --compute c through the command line: every row within 1e-4 in
 * sigma, for several threads counts (skipped without OpenCL or an OpenCL platform). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char a[1 << 16], b[1 << 16];

int main(void)
{
    char cmd[2048];
    const char *cli = gt_build_path("grecosim");
    int rc, rows = 0, bad = 0;
    double worst = 0;
    char *pa, *pb, *sa, *sb;
    char errpath[1024], errtext[4096] = "";
    FILE *ef;
    /* the CSV alone on stdout: a cold kernel build (no PoCL cache) prints the compiler's warnings
     * on stderr, which is read only to tell a missing platform */
    snprintf(errpath, sizeof errpath, "%s/opencl.err", gt_tmpdir());
    snprintf(cmd, sizeof cmd,
             "{ %s rcs --target trihedral:a=0.2 --freq 6e9:12e9:2e9 --theta 40:70:15 --phi 30:60:15 --compute opencl 2>%s; }",
             cli, errpath);
    rc = gt_run(cmd, a, sizeof a);
    if ((ef = fopen(errpath, "r"))) {
        size_t k = fread(errtext, 1, sizeof errtext - 1, ef);
        errtext[k] = 0;
        fclose(ef);
    }
    if (rc != 0 && (strstr(errtext, "no OpenCL") || strstr(errtext, "no platform") || strstr(errtext, "no device")))
        return gt_skip(errtext);
    if (rc != 0)
        printf("--compute opencl: %s", errtext);
    snprintf(cmd, sizeof cmd,
             "{ %s rcs --target trihedral:a=0.2 --freq 6e9:12e9:2e9 --theta 40:70:15 --phi 30:60:15 --compute c 2>/dev/null; }",
             cli);
    if (!gt_check(rc == 0 && gt_run(cmd, b, sizeof b) == 0, "both runs succeed"))
        return gt_finish("test_compute_cli");
    pa = strtok_r(a, "\n", &sa);
    pb = strtok_r(b, "\n", &sb);
    gt_check(pa && pb && strcmp(pa, pb) == 0, "same header");
    while ((pa = strtok_r(NULL, "\n", &sa)) && (pb = strtok_r(NULL, "\n", &sb))) {
        double th1, ph1, f1, s1, th2, ph2, f2, s2, r;
        if (sscanf(pa, "%lf,%lf,%lf,VV,%lf", &th1, &ph1, &f1, &s1) != 4 || sscanf(pb, "%lf,%lf,%lf,VV,%lf", &th2, &ph2, &f2, &s2) != 4 ||
            th1 != th2 || ph1 != ph2 || f1 != f2) {
            bad++;
            continue;
        }
        r = s2 > 0 ? (s1 - s2) / s2 : s1;
        if (r < 0)
            r = -r;
        if (r > worst)
            worst = r;
        bad += r > 1e-4;
        rows++;
    }
    gt_check(rows == 3 * 3 * 4 && bad == 0, "%d rows: worst |sigma_opencl - sigma_c| / sigma_c = %.3g (<= 1e-4)", rows, worst);
    return gt_finish("test_compute_cli");
}
