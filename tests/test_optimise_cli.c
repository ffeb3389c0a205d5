/*
 * grecosim optimise on the command line: the history CSV (header, one row per evaluation), the
 * JSON result (its keys), the plots, a problem file (same result as the flags; a bad line named
 * FILE:LINE), --resume (a run resumed from the first rows of a history gives the same history as
 * one uninterrupted run, byte for byte) and bad input (one line, exit 2, no output file left):
 * unknown variable, LOW > HIGH, START outside, unknown method, infeasible start.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char out[1 << 16];

#define PROBLEM                                                                                                        \
    "--target 'ellipsoid:a=$a,b=$r,c=$r' --var a=0.15:0.3:0.2 --var r=0.05:0.15:0.1 "                                 \
    "--sector cone=10,step=10,freq=10e9 --constraint 'volume=0.0083775804~2.5e-5' --chord 2e-4 --ppw 8 --edges none"

static void bad(const char *args, const char *expect)
{
    char cmd[8192], dir[1024];
    int rc, before;
    snprintf(dir, sizeof dir, "%s", gt_tmpdir());
    before = gt_count_files(dir);
    snprintf(cmd, sizeof cmd, "%s optimise %s --out %s/bad.csv --json %s/bad.json 2>&1", gt_build_path("grecosim"),
             args, dir, dir);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && gt_count_lines(out) == 1 && strncmp(out, "grecosim: ", 10) == 0 &&
                 (!expect || strstr(out, expect)) && gt_count_files(dir) == before,
             "optimise %.60s... -> exit %d, %d line(s), message: %.*s", args, rc, gt_count_lines(out),
             (int)strcspn(out, "\n"), out);
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *buf;
    long n;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fseek(f, 0, SEEK_SET);
    buf = calloc((size_t)n + 1, 1);
    if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    return buf;
}

int main(void)
{
    char cmd[8192], p[6][1024], *a, *b;
    const char *d = gt_tmpdir(), *g = gt_build_path("grecosim");
    int rc;
    snprintf(p[0], sizeof p[0], "%s/h.csv", d);
    snprintf(p[1], sizeof p[1], "%s/r.json", d);
    snprintf(p[2], sizeof p[2], "%s/h.svg", d);
    snprintf(p[3], sizeof p[3], "%s/rcs.svg", d);
    snprintf(p[4], sizeof p[4], "%s/best.stl", d);
    snprintf(cmd, sizeof cmd,
             "%s optimise " PROBLEM " --method nlopt:cobyla --max-evals 30 --out %s --json %s --plot %s --rcs-plot %s "
             "--model-out %s",
             g, p[0], p[1], p[2], p[3], p[4]);
    rc = gt_run(cmd, out, sizeof out);
    printf("%s", out);
    if (rc == 2 && strstr(out, "needs NLopt"))
        snprintf(cmd, sizeof cmd,
                 "%s optimise " PROBLEM " --method powell --max-evals 30 --out %s --json %s --plot %s --rcs-plot %s "
                 "--model-out %s",
                 g, p[0], p[1], p[2], p[3], p[4]),
            rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "feasible"), "optimise ran: exit %d", rc);
    a = slurp(p[0]);
    gt_check(a && strncmp(a, "eval,iter,step,mu,a,r,objective_db,merit,volume,volume_bound,feasible\n", 70) == 0 &&
                 gt_count_lines(a) >= 2,
             "history: header and %d rows", a ? gt_count_lines(a) - 1 : -1);
    free(a);
    a = slurp(p[1]);
    gt_check(a && strstr(a, "\"best_objective\"") && strstr(a, "\"best_vars\": {\"a\": ") && strstr(a, "\"constraints\"") &&
                 strstr(a, "\"feasible\": true") && strstr(a, "\"evaluations\"") && strstr(a, "\"method\""),
             "JSON: best_objective, best_vars, constraints, feasible, evaluations, method");
    free(a);
    gt_check(gt_file_size(p[2]) > 500 && gt_file_size(p[3]) > 500 && gt_file_size(p[4]) > 84,
             "history plot, RCS plot and best model written (%ld, %ld, %ld bytes)", gt_file_size(p[2]),
             gt_file_size(p[3]), gt_file_size(p[4]));

    /* resume: 12 rows straight vs 5 rows then resumed to 12 */
    {
        char h1[1024], h2[1024], h3[1024], cut[1024];
        snprintf(h1, sizeof h1, "%s/straight.csv", d);
        snprintf(h2, sizeof h2, "%s/first.csv", d);
        snprintf(h3, sizeof h3, "%s/resumed.csv", d);
        snprintf(cut, sizeof cut, "%s/cut.csv", d);
        snprintf(cmd, sizeof cmd, "%s optimise " PROBLEM " --method fletcher-reeves --max-evals 12 --out %s --quiet", g,
                 h1);
        gt_run(cmd, out, sizeof out);
        snprintf(cmd, sizeof cmd,
                 "%s optimise " PROBLEM " --method fletcher-reeves --max-evals 12 --out %s --quiet && head -6 %s > %s", g,
                 h2, h2, cut);
        gt_run(cmd, out, sizeof out);
        snprintf(cmd, sizeof cmd,
                 "%s optimise " PROBLEM " --method fletcher-reeves --max-evals 12 --resume %s --out %s --quiet", g, cut,
                 h3);
        rc = gt_run(cmd, out, sizeof out);
        a = slurp(h1);
        b = slurp(h3);
        gt_check(rc == 0 && a && b && strcmp(a, b) == 0 && gt_count_lines(a) == 13,
                 "resumed from 5 rows: the same 12-row history as the straight run, byte for byte (exit %d)", rc);
        free(a);
        free(b);
    }
    /* a problem file gives what the flags give */
    {
        char pf[1024], h4[1024];
        snprintf(pf, sizeof pf, "%s/p.txt", d);
        snprintf(h4, sizeof h4, "%s/fromfile.csv", d);
        gt_write_file(pf, "# ellipsoid of fixed volume\ntarget ellipsoid:a=$a,b=$r,c=$r\nvar a=0.15:0.3:0.2\n"
                          "var r=0.05:0.15:0.1\nsector cone=10,step=10,freq=10e9\n"
                          "constraint volume=0.0083775804~2.5e-5\nchord 2e-4\nppw 8\nedges none\n"
                          "method fletcher-reeves\nmax-evals 12\n");
        snprintf(cmd, sizeof cmd, "%s optimise --problem %s --out %s --quiet", g, pf, h4);
        rc = gt_run(cmd, out, sizeof out);
        a = slurp(h4);
        snprintf(p[5], sizeof p[5], "%s/straight.csv", d);
        b = slurp(p[5]);
        gt_check(rc == 0 && a && b && strcmp(a, b) == 0, "problem file: the same history as the flags (exit %d)", rc);
        free(a);
        free(b);
        gt_write_file(pf, "var a=0.15:0.3:0.2\n\nbogus 3\n");
        snprintf(cmd, sizeof cmd, "--problem %s", pf);
        bad(cmd, "p.txt:3: unknown key 'bogus'");
        gt_write_file(pf, "var a=0.15:0.3:0.2\nvar r=0.3:0.1:0.2\n");
        bad(cmd, "p.txt:2: --var 'r=0.3:0.1:0.2': LOW 0.3 must be below HIGH 0.1");
    }
    bad("--target 'sphere:r=$q' --var a=0.1:0.3:0.2 --sector freq=1e9", "unknown variable $q");
    bad("--target 'sphere:r=$a' --var a=0.3:0.1:0.2 --sector freq=1e9", "must be below HIGH");
    bad("--target 'sphere:r=$a' --var a=0.1:0.3:0.5 --sector freq=1e9", "outside");
    bad("--target 'sphere:r=$a' --var a=0.1:0.3:0.2 --sector freq=1e9 --method newton", "unknown method");
    bad("--target 'sphere:r=$a' --var a=0.1:0.3:0.2 --sector freq=1e9 --constraint 'volume>=1'", "infeasible start");
    bad("--target 'sphere:r=$a' --var a=0.1:0.3:0.2 --sector freq=1e9 --constraint 'mass>=1'", "unknown measure");
    bad("--target 'sphere:r=$a' --var a=0.1:0.3:0.2 --sector phi=0", "freq=F is required");
    gt_cleanup_tmpdir();
    return gt_finish("test_optimise_cli");
}
