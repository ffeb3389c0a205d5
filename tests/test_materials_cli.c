/* grecosim rcs with materials: --material (repeatable) and --materials FILE on an OBJ model with
 * usemtl and on built-in targets, the full S matrix in the CSV, and bad input (one line on
 * stderr, exit 2, no output file). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char out[1 << 16];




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

/* Read a CSV (header + rows) into a static buffer; returns its text or NULL. */
static char *slurp(const char *path)
{
    static char buf[1 << 16];
    FILE *f = fopen(path, "r");
    size_t n;
    if (!f)
        return NULL;
    n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    return buf;
}

int main(void)
{
    char cmd[8192], obj[1024], mat[1024], csv1[1024], csv2[1024], dir[1024], badmat[1024];
    const char *tmp = gt_tmpdir();
    char *text, first[1 << 16];
    int rc;

    snprintf(dir, sizeof dir, "%s/bad", tmp);
    snprintf(cmd, sizeof cmd, "mkdir -p %s", dir);
    if (system(cmd) != 0)
        return 1;
    /* a 1 m x 0.8 m plate in z = 0, x < 0 in "metal", x > 0 in "ram" */
    snprintf(obj, sizeof obj, "%s/halves.obj", tmp);
    gt_write_file(obj, "v -0.5 -0.4 0\nv 0 -0.4 0\nv 0 0.4 0\nv -0.5 0.4 0\nv 0.5 -0.4 0\nv 0.5 0.4 0\n"
                    "usemtl metal\nf 1 2 3\nf 1 3 4\nusemtl ram\nf 2 5 6\nf 2 6 3\n");
    snprintf(mat, sizeof mat, "%s/halves.mat", tmp);
    gt_write_file(mat, "# the two halves\nmetal = pec\nram = resistive:rs=0.5\nspare = impedance:eta=1\n");
    snprintf(badmat, sizeof badmat, "%s/bad.mat", tmp);
    gt_write_file(badmat, "metal = pec\nram = resistive:rs=-2\n");
    snprintf(csv1, sizeof csv1, "%s/flags.csv", tmp);
    snprintf(csv2, sizeof csv2, "%s/file.csv", tmp);

    snprintf(cmd, sizeof cmd,
             "%s rcs --model %s --freq 3e9 --theta 0:30:10 --pol all --material metal=pec --material ram=resistive:rs=0.5 "
             "--out %s --quiet",
             gt_build_path("grecosim"), obj, csv1);
    rc = gt_run(cmd, out, sizeof out);
    text = slurp(csv1);
    gt_check(rc == 0 && text && gt_count_lines(text) == 1 + 4 * 4 && strstr(text, ",HV,") && strstr(text, ",VH,") && out[0] == 0,
             "two --material flags on an OBJ with usemtl: exit %d, %d CSV lines (header + 4 aspects x 4 pols), no messages (%s)",
             rc, text ? gt_count_lines(text) : -1, out);
    if (text)
        strcpy(first, text);
    else
        first[0] = 0;
    {
        /* S_HV = S_VH on every row, and VV differs from HH off normal incidence (TM vs TE) */
        double th, ph, f, sig, re, im, hv[2] = {0, 0};
        char pol[8];
        const char *p = strchr(first, '\n');
        int rows = 0, recip = 1, split = 0, n = 0;
        double vv = 0;
        /* the dBsm field is empty where sigma is exactly 0 (docs/conventions.md): skipped by strchr */
        while (p && sscanf(p + 1, "%lf,%lf,%lf,%2s,%lf,%n", &th, &ph, &f, pol, &sig, &n) == 5 && n > 0) {
            const char *q = strchr(p + 1 + n, ',');
            if (!q || sscanf(q + 1, "%lf,%lf", &re, &im) != 2)
                break;
            rows++;
            if (strcmp(pol, "VV") == 0)
                vv = sig;
            if (strcmp(pol, "HH") == 0 && th > 5 && fabs(10 * log10(sig / vv)) > 0.05)
                split = 1;
            if (strcmp(pol, "HV") == 0)
                hv[0] = re, hv[1] = im;
            if (strcmp(pol, "VH") == 0 && (re != hv[0] || im != hv[1]))
                recip = 0;
            p = strchr(p + 1, '\n');
        }
        gt_check(rows == 16 && recip && split, "CSV rows %d: S_HV = S_VH on every aspect, VV and HH differ off normal incidence",
                 rows);
    }
    snprintf(cmd, sizeof cmd, "%s rcs --model %s --freq 3e9 --theta 0:30:10 --pol all --materials %s --out %s --quiet",
             gt_build_path("grecosim"), obj, mat, csv2);
    rc = gt_run(cmd, out, sizeof out);
    text = slurp(csv2);
    gt_check(rc == 0 && text && strcmp(text, first) == 0 && strstr(out, "'spare' is not in the model") && gt_count_lines(out) == 1,
             "--materials FILE gives the same CSV as the flags; one warning for the unused entry: %.*s", (int)strcspn(out, "\n"),
             out);
    snprintf(cmd, sizeof cmd, "%s rcs --model %s --freq 3e9 --pol all --material ram=resistive:rs=0.5 --out %s --quiet",
             gt_build_path("grecosim"), obj, csv2);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "'metal' of the model has no") && gt_count_lines(out) == 1,
             "a model material without an entry is PEC, with a warning: %.*s", (int)strcspn(out, "\n"), out);
    snprintf(cmd, sizeof cmd,
             "%s rcs --target plate:a=1,b=1 --freq 3e9 --theta 0 --material default=impedance:eta=0.5 --pol VV,HH,HV",
             gt_build_path("grecosim"));
    rc = gt_run(cmd, out, sizeof out);
    {
        /* eta = 0.5 at normal incidence: Gamma = -1/3, 30.998 - 9.542 = 21.456 dBsm */
        double sig = 0, ref = 10 * log10(1258.4532) + 20 * log10(1.0 / 3.0);
        char *p = strstr(out, ",VV,");
        if (p)
            sscanf(p + 4, "%lf", &sig);
        gt_check(rc == 0 && p && fabs(10 * log10(sig) - ref) < 0.02,
                 "built-in plate with --material default=impedance:eta=0.5: VV %.4f dBsm vs 21.456 (-1/3 of the PEC 30.998)",
                 p ? 10 * log10(sig) : NAN);
    }

    {
        char a[4096];
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material metal=steel", obj);
        bad(a, "unknown material kind 'steel'");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material ram=impedance:eta=abc", obj);
        bad(a, "eta 'abc'");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material ram=impedance:eta=-0.5+1j", obj);
        bad(a, "negative real part");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material ram", obj);
        bad(a, "NAME=KIND");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material wing=pec", obj);
        bad(a, "no material of that name");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material ram=pec --material ram=resistive:rs=1", obj);
        bad(a, "given twice");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --materials %s/none.mat", obj, tmp);
        bad(a, "none.mat");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --materials %s", obj, badmat);
        bad(a, "bad.mat:2:");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material metal=pec --material ram=resistive:rs=0.5 --compute opencl", obj);
        bad(a, "--compute opencl");
        snprintf(a, sizeof a, "--model %s --freq 3e9 --material=", obj);
        bad(a, "empty value");
        bad("--target plate --freq 3e9 --freq 4e9", "given twice");
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_materials_cli");
}
