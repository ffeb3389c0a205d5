/*
 * grecosim optimise on the command line: the history CSV (header, one row per evaluation), the
 * JSON result (its keys), the plots, a problem file (same result as the flags; a bad line named
 * FILE:LINE), --resume (a run resumed from the first rows of a history gives the same history as
 * one uninterrupted run, byte for byte) and bad input (one line, exit 2, no output file left):
 * unknown variable, LOW > HIGH, START outside, unknown method, infeasible start.
 * A NURBS body from IGES (a prolate spheroid 0.1 x 0.1 x 0.3 m written by convert), three rings of
 * control points as variables, volume within 1 % and length along z fixed: the nose-on sector's
 * objective falls by at least 5 dB (COBYLA, 15 evaluations; with NLopt only), and the written
 * best.igs, read back and tessellated here, has its volume (divergence theorem, summed here) within
 * 1 % (+ the tessellation's area x chord) and its length along z 0.6 m.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/nurbs_model.h"
#include "testutil.h"

#include <math.h>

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

static double json_num(const char *js, const char *key)
{
    const char *p = strstr(js, key);
    return p ? strtod(p + strlen(key), NULL) : NAN;
}

static void nurbs_case(const char *d, const char *g)
{
#ifndef GS_HAVE_NLOPT
    (void)d, (void)g;
    printf("skip the NURBS body: no NLopt in this build\n");
#else
    char cmd[8192], body[1024], best[1024], js[1024], *j;
    gs_nurbs_model md;
    gs_mesh m;
    gs_err err = {{0}};
    int rc;
    snprintf(body, sizeof body, "%s/body.igs", d);
    snprintf(best, sizeof best, "%s/best.igs", d);
    snprintf(js, sizeof js, "%s/body.json", d);
    snprintf(cmd, sizeof cmd,
             "%s convert --target ellipsoid:a=0.1,b=0.1,c=0.3,repr=nurbs --out %s && %s optimise --model %s "
             "--var e=-0.2:0.3:0 --var k1=-0.3:0.3:0 --var k3=-0.6:0.3:0 --var-cp 'e=body.igs#1:*,2:rxy' "
             "--var-cp 'k1=body.igs#1:*,1:rxy' --var-cp 'k3=body.igs#1:*,3:rxy' --sector theta=0:10:5,phi=0,freq=3e9 "
             "--constraint 'volume=0.012566371~1.2566e-4' --constraint 'length:z=0.6~1e-3' --method nlopt:cobyla "
             "--max-evals 15 --chord 1e-3 --model-out %s --json %s",
             g, body, g, body, best, js);
    rc = gt_run(cmd, out, sizeof out);
    printf("%s", out);
    j = slurp(js);
    if (gt_check(rc == 0 && j, "NURBS body optimised (exit %d)", rc)) {
        double s0 = json_num(j, "\"start_objective\": "), s1 = json_num(j, "\"best_objective\": ");
        gt_check(s0 - s1 >= 5, "NURBS body: nose-on objective %.4f -> %.4f dB, %.2f dB down (>= 5)", s0, s1, s0 - s1);
    }
    free(j);
    gs_nurbs_model_init(&md);
    gs_mesh_init(&m);
    if (gt_check(gs_iges_read(best, &md, NULL, NULL, NULL, &err) == GS_OK &&
                     gs_nurbs_model_tessellate(&md, 2e-4, &m, NULL, &err) == GS_OK,
                 "best.igs read back and tessellated (%s)", err.msg)) {
        double vol = 0, area = 0, zlo = INFINITY, zhi = -INFINITY, v0 = 4.0 / 3 * 3.14159265358979323846 * 0.003;
        size_t f, i;
        for (f = 0; f < m.nfaces; f++) {
            gs_vec3 a = m.pos[m.tri[f][0]], b = m.pos[m.tri[f][1]], c = m.pos[m.tri[f][2]];
            gs_vec3 ab = gs_v3_sub(b, a), ac = gs_v3_sub(c, a);
            vol += gs_v3_dot(a, gs_v3_cross(b, c)) / 6;
            area += 0.5 * gs_v3_norm(gs_v3_cross(ab, ac));
        }
        for (i = 0; i < m.nverts; i++) {
            zlo = m.pos[i].z < zlo ? m.pos[i].z : zlo;
            zhi = m.pos[i].z > zhi ? m.pos[i].z : zhi;
        }
        gt_check(fabs(vol - v0) <= 0.01 * v0 + area * 2e-4,
                 "best.igs: volume %.6g m^3 vs %.6g (%.3f %%; within 1 %% + area x chord %.2g)", vol, v0,
                 100 * (vol - v0) / v0, area * 2e-4);
        gt_check(fabs(zhi - zlo - 0.6) <= 1e-3 + 4e-4, "best.igs: length along z %.6f m (0.6 +- 1e-3 + 2 chord)",
                 zhi - zlo);
    }
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
#endif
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
    nurbs_case(d, g);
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
