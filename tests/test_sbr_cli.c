/* rcs --bounces, --tracer, --ray-density through the command line: bad values give one line and
 * exit status 2 and leave no output file; a trihedral at boresight with --bounces 3 prints the
 * closed-form peak (4 pi a^4 / (3 lambda^2), computed here) within 0.5 dB where --bounces 1
 * does not come near it; --tracer embree is refused cleanly in a build without Embree. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/bvh.h"
#include "testutil.h"

static char out[1 << 16];

static int one_line(const char *s)
{
    const char *nl = strchr(s, '\n');
    return nl && nl[1] == 0;
}

/* sigma (m^2) of the first data row of a CSV on stdout, NAN if none. */
static double first_sigma(const char *csv)
{
    const char *l = strchr(csv, '\n');
    double th, ph, f, s;
    char pol[8];
    if (!l || sscanf(l + 1, "%lf,%lf,%lf,%2[A-Z],%lf", &th, &ph, &f, pol, &s) != 5)
        return NAN;
    return s;
}

int main(void)
{
    const char *cli = gt_build_path("grecosim");
    char cmd[2048], path[1024];
    static const char *bad[][2] = {
        {"--bounces 0", "--bounces"},        {"--bounces 17", "--bounces"},
        {"--bounces two", "--bounces"},      {"--tracer kd", "--tracer"},
        {"--ray-density -1", "--ray-density"}, {"--ray-density 5000", "--ray-density"},
    };
    size_t i;
    int rc;
    double lam = 299792458.0 / 3e9, peak = 4 * 3.14159265358979323846 * pow(1.5, 4) / (3 * lam * lam), s1, s3;

    snprintf(path, sizeof path, "%s/t.csv", gt_tmpdir());
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        remove(path);
        snprintf(cmd, sizeof cmd, "%s rcs --target trihedral:a=0.2 --freq 6e9 --theta 55 --phi 45 %s --out %s", cli, bad[i][0],
                 path);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && one_line(out) && strstr(out, bad[i][1]) && !gt_exists(path),
                 "rcs %s: exit %d (2), one line naming %s, no file: %s", bad[i][0], rc, bad[i][1], out);
    }
    snprintf(cmd, sizeof cmd, "%s rcs --target trihedral:a=0.2 --freq 6e9 --theta 55 --phi 45 --bounces 2 --tracer embree", cli);
    rc = gt_run(cmd, out, sizeof out);
    if (gs_tracer_have_embree())
        gt_check(rc == 0, "--tracer embree runs in this build (exit %d)", rc);
    else
        gt_check(rc == 2 && one_line(out) && strstr(out, "Embree"), "--tracer embree without Embree: exit %d (2), %s", rc, out);

    snprintf(cmd, sizeof cmd, "%s rcs --target trihedral:a=1.5 --freq 3e9 --theta 54.7356103 --phi 45 --bounces 3 --tracer bvh", cli);
    rc = gt_run(cmd, out, sizeof out);
    s3 = first_sigma(out);
    snprintf(cmd, sizeof cmd, "%s rcs --target trihedral:a=1.5 --freq 3e9 --theta 54.7356103 --phi 45", cli);
    gt_run(cmd, out, sizeof out);
    s1 = first_sigma(out);
    gt_check(rc == 0 && fabs(10 * log10(s3 / peak)) <= 0.5 && 10 * log10(s1 / peak) < -20,
             "trihedral a=1.5 at 3 GHz, boresight: --bounces 3 %.3f dBsm, closed form %.3f (<= 0.5 dB); --bounces 1 %.3f",
             10 * log10(s3), 10 * log10(peak), 10 * log10(s1));

    snprintf(cmd, sizeof cmd, "%s rcs --target trihedral:a=0.2 --freq 6e9 --theta 55 --phi 45 --bounces 2 --out %s", cli, path);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "multiple reflections: up to 2 bounces, tracer"),
             "rcs --bounces 2 --out: the summary names the bounces and the tracer");
    snprintf(cmd, sizeof cmd, "%s rcs --help", cli);
    gt_run(cmd, out, sizeof out);
    gt_check(strstr(out, "--bounces") && strstr(out, "--tracer") && strstr(out, "--ray-density"),
             "rcs --help lists --bounces, --tracer, --ray-density");
    gt_cleanup_tmpdir();
    return gt_finish("test_sbr_cli");
}
