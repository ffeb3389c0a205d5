/* The command line: the CSV contract, images, help, and bad input (one line on stderr, exit 2,
 * no output file left behind). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char out[1 << 16];




/* A bad invocation: exit 2, exactly one line starting "grecosim: ", no file in the output dir. */
static void bad(const char *args, const char *expect)
{
    char cmd[8192], dir[1024];
    int rc, before;
    snprintf(dir, sizeof dir, "%s/bad", gt_tmpdir());
    before = gt_count_files(dir);
    snprintf(cmd, sizeof cmd, "%s rcs %s --out %s/o.csv --plot %s/o.svg", gt_build_path("grecosim"), args, dir, dir);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && gt_count_lines(out) == 1 && strncmp(out, "grecosim: ", 10) == 0 && (!expect || strstr(out, expect)) &&
                 gt_count_files(dir) == before,
             "rcs %s -> exit %d, %d line(s), message: %.*s", args, rc, gt_count_lines(out), (int)strcspn(out, "\n"), out);
}

int main(void)
{
    char cmd[8192], path[1024], dir[1024];
    int rc;
    const char *cli = gt_build_path("grecosim");
    FILE *f;

    snprintf(dir, sizeof dir, "%s/bad", gt_tmpdir());
    snprintf(cmd, sizeof cmd, "mkdir -p %s", dir);
    gt_run(cmd, NULL, 0);

    /* good runs */
    /* (k a from 63: no term leaves its regime, so nothing on stderr) */
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=1 --freq 3e9:4e9:0.5e9 --theta 0:90:45 --pol all", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strncmp(out, "theta_deg,phi_deg,freq_hz,pol,rcs_m2,rcs_dbsm", 45) == 0,
             "rcs to stdout: exit %d, header '%.*s'", rc, (int)strcspn(out, "\n"), out);
    gt_check(gt_count_lines(out) == 1 + 3 * 3 * 4, "rcs: 3 aspects x 3 frequencies x 4 pols = 36 rows + header (got %d lines)", gt_count_lines(out));
    gt_check(strstr(out, ",HV,0.0000000000e+00,,") != NULL, "rcs: PEC cross-pol printed as 0 m^2 and an empty (missing) dBsm");
    snprintf(cmd, sizeof cmd, "%s rcs --target plate --freq 3e9 --phi 0:10:5 --out %s/p.csv --plot %s/p.svg", cli, gt_tmpdir(),
             gt_tmpdir());
    rc = gt_run(cmd, out, sizeof out);
    snprintf(path, sizeof path, "%s/p.svg", gt_tmpdir());
    gt_check(rc == 0 && gt_exists(path) && strstr(out, "wrote"), "rcs --out --plot: exit %d, svg written, summary printed", rc);
    f = fopen(path, "r");
    if (f) {
        size_t n = fread(out, 1, sizeof out - 1, f);
        out[n] = 0;
        fclose(f);
        gt_check(strstr(out, "<svg") && strstr(out, "RCS (dBsm)") && strstr(out, "phi (deg)") && strstr(out, "<path") &&
                     strstr(out, " d=\"M"),
                 "svg has axes labelled 'phi (deg)' and 'RCS (dBsm)' and a line (a path, broken where the RCS is zero)");
    }
    snprintf(cmd, sizeof cmd, "%s render --target cylinder --theta 90 --res 64 --colour %s/c.ppm --depth %s/d.pgm", cli,
             gt_tmpdir(), gt_tmpdir());
    rc = gt_run(cmd, out, sizeof out);
    snprintf(path, sizeof path, "%s/c.ppm", gt_tmpdir());
    f = fopen(path, "rb");
    {
        int w = 0, h = 0, mx = 0;
        if (f) {
            if (fscanf(f, "P6 %d %d %d", &w, &h, &mx) != 3)
                w = 0;
            fclose(f);
        }
        gt_check(rc == 0 && w > 0 && h > 0 && mx == 255, "render: exit %d, colour P6 %dx%d maxval %d", rc, w, h, mx);
    }
    snprintf(path, sizeof path, "%s/d.pgm", gt_tmpdir());
    f = fopen(path, "rb");
    {
        int w = 0, h = 0, mx = 0;
        if (f) {
            if (fscanf(f, "P5 %d %d %d", &w, &h, &mx) != 3)
                w = 0;
            fclose(f);
        }
        gt_check(w > 0 && h > 0 && mx == 65535, "render: depth P5 %dx%d maxval %d", w, h, mx);
    }
    snprintf(cmd, sizeof cmd, "%s targets", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "sphere") && strstr(out, "plate") && strstr(out, "disc") && strstr(out, "cylinder") &&
                 strstr(out, "ellipsoid") && strstr(out, "dihedral") && strstr(out, "trihedral") && strstr(out, "almond") &&
                 strstr(out, "ogive"),
             "targets lists all nine built-in targets");
    snprintf(cmd, sizeof cmd, "%s rcs --help", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "--freq") && strstr(out, "--ppw") && strstr(out, "--quad") && strstr(out, "--max-res") &&
                 strstr(out, "--machine") && strstr(out, "Hz") && strstr(out, "degrees"),
             "rcs --help describes the flags with units");
    snprintf(cmd, sizeof cmd, "%s --help", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "rcs") && strstr(out, "render") && strstr(out, "targets"), "--help lists the commands");

    /* bad input */
    snprintf(path, sizeof path, "%s/trunc.stl", gt_tmpdir());
    gt_write_file(path, "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n");
    snprintf(cmd, sizeof cmd, "--model %s --freq 1e9", path);
    bad(cmd, "trunc.stl");
    snprintf(path, sizeof path, "%s/bad.obj", gt_tmpdir());
    gt_write_file(path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    snprintf(cmd, sizeof cmd, "--model %s --freq 1e9", path);
    bad(cmd, "bad.obj:4");
    snprintf(path, sizeof path, "%s/bad.ini", gt_tmpdir());
    gt_write_file(path, "[framebuffer]\nz_bits = 24\nwobble = 3\n");
    snprintf(cmd, sizeof cmd, "--target sphere --freq 1e9 --machine %s", path);
    bad(cmd, "bad.ini:3");
    bad("--target blob --freq 1e9", "blob");
    bad("--target sphere:q=1 --freq 1e9", "q");
    bad("--target sphere:r=-1 --freq 1e9", NULL);
    bad("--target sphere:r=nan --freq 1e9", NULL);
    bad("--target sphere --freq 0", "--freq");
    bad("--target sphere --freq nan", "--freq");
    bad("--target sphere --freq -1e9", "--freq");
    bad("--target sphere --freq 1e9 --bogus 3", "--bogus");
    bad("--target sphere", "--freq");
    bad("--target sphere --model x.stl --freq 1e9", NULL);
    bad("--model /nonexistent/x.stl --freq 1e9", "/nonexistent/x.stl");
    bad("--target sphere --freq 1e9 --pol XX", "XX");
    bad("--target sphere --freq 1e9 --theta 0:90:-1", "--theta");
    bad("--target sphere --freq 1e9 --ppw 0", "--ppw");
    bad("--target sphere --freq 1e9 --quad simpson", "simpson");
    bad("--target sphere --freq 1e9 --res 12x", "--res");
    bad("--target sphere --freq 1e9 --machine /nonexistent.ini", "/nonexistent.ini");
    snprintf(cmd, sizeof cmd, "%s frobnicate", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && gt_count_lines(out) == 1, "unknown command -> exit %d: %.*s", rc, (int)strcspn(out, "\n"), out);
    snprintf(cmd, sizeof cmd, "%s render --target sphere --res 32 --colour %s/x.jpg", cli, dir);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && gt_count_lines(out) == 1 && gt_count_files(dir) == 0, "render to .jpg -> exit %d: %.*s", rc, (int)strcspn(out, "\n"), out);
    /* an output folder that does not exist: error, nothing written */
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere --freq 1e9 --out /nonexistent/dir/x.csv", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && gt_count_lines(out) == 1, "unwritable --out -> exit %d: %.*s", rc, (int)strcspn(out, "\n"), out);
    return gt_finish("test_cli");
}
