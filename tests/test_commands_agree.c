/* Every command that reports RCS evaluates the one aspect pipeline: for every built-in target at
 * 5 aspects, with the default chain (edge currents included) and with --edges none, the VV and HH
 * dBsm of 'grecosim compare' (side A, the fast renderer), of 'grecosim preview --frames 1 --json'
 * (under Xvfb, where there is a display or xvfb-run and the build has GLFW) and of the library
 * guide's example docs/examples/rcs_sweep.c equal the 'grecosim rcs' row to its printed digit
 * (%.4f dBsm). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static const char *targets[] = {"sphere:r=0.3",      "plate:a=0.3,b=0.3",         "disc:r=0.2",
                                "cylinder:r=0.1,l=0.4", "ellipsoid:a=0.3,b=0.15,c=0.1", "dihedral:a=0.3,b=0.3",
                                "trihedral:a=0.3",   "almond",                    "ogive"};
static const double aspects[5][2] = {{0, 0}, {30, 20}, {60, 45}, {90, 90}, {120, 150}};
#define FREQ 3e9

static char out[1 << 16];

/* VV and HH of the rcs command's CSV (theta, phi, freq, pol, m2, dBsm, ...). */
static int rcs_db(const char *spec, double th, double ph, const char *extra, char vv[32], char hh[32])
{
    char cmd[1024], *l;
    snprintf(cmd, sizeof cmd, "{ %s rcs --target %s --freq %g --theta %g --phi %g --pol VV,HH %s 2>/dev/null; }",
             gt_build_path("grecosim"), spec, FREQ, th, ph, extra);
    if (gt_run(cmd, out, sizeof out) != 0)
        return -1;
    vv[0] = hh[0] = 0;
    for (l = strchr(out, '\n'); l && l[1]; l = strchr(l + 1, '\n')) {
        char pol[8], db[32];
        int k = 0;
        db[0] = 0;
        /* rcs_dbsm is empty for a zero cross-section: kept as "-inf" here */
        if (sscanf(l + 1, "%*[^,],%*[^,],%*[^,],%7[^,],%*[^,],%n", pol, &k) == 1 && k > 0) {
            if (sscanf(l + 1 + k, "%31[^,]", db) != 1)
                strcpy(db, "-inf");
            strcpy(strcmp(pol, "VV") == 0 ? vv : hh, db);
        }
    }
    return vv[0] && hh[0] ? 0 : -1;
}

int main(void)
{
    size_t t, a, e, agree_cmp = 0, agree_ex = 0, agree_pv = 0, n = 0, npv = 0;
    int preview = 0;
    char prefix[256] = "";
    FILE *feat;
    char features[512] = "";

    if ((feat = fopen(gt_build_path("features"), "r"))) {
        size_t k = fread(features, 1, sizeof features - 1, feat);
        features[k] = 0;
        fclose(feat);
    }
    if (strstr(features, "glfw=yes")) {
        const char *disp = getenv("DISPLAY");
        if (disp && *disp)
            preview = 1;
        else if (system("command -v xvfb-run >/dev/null 2>&1") == 0) {
            preview = 1;
            snprintf(prefix, sizeof prefix, "ASAN_OPTIONS=\"detect_leaks=0${ASAN_OPTIONS:+:$ASAN_OPTIONS}\" xvfb-run -a -s \"-screen 0 640x480x24\" ");
        }
    }
    if (!preview)
        printf("preview: no GLFW build or no display: compared rcs, compare and the example only\n");
    for (t = 0; t < sizeof targets / sizeof *targets; t++)
        for (e = 0; e < 2; e++) {
            const char *extra = e ? "--edges none" : "";
            char script[1 << 14] = "", path[512];
            size_t len = 0;
            char rv[5][32], rh[5][32];
            int ok[5];
            for (a = 0; a < 5; a++) {
                double th = aspects[a][0], ph = aspects[a][1];
                char cmd[1024], cv[32] = "", ch[32] = "", xv[32] = "", xh[32] = "";
                const char *s;
                ok[a] = rcs_db(targets[t], th, ph, extra, rv[a], rh[a]) == 0;
                if (!gt_check(ok[a], "%s (%g, %g) %s: rcs ran", targets[t], th, ph, extra))
                    continue;
                n++;
                snprintf(cmd, sizeof cmd, "{ %s compare --target %s --freq %g --theta %g --phi %g --a fast --b fast %s 2>/dev/null; }",
                         gt_build_path("grecosim"), targets[t], FREQ, th, ph, extra);
                gt_run(cmd, out, sizeof out);
                if ((s = strstr(out, "RCS VV at ")) && (s = strstr(s, ": A ")))
                    sscanf(s, ": A %31s", cv);
                if ((s = strstr(out, "RCS HH at ")) && (s = strstr(s, ": A ")))
                    sscanf(s, ": A %31s", ch);
                snprintf(cmd, sizeof cmd, "%s %s %g %g %g%s", gt_build_path("examples/rcs_sweep"), targets[t], th, ph,
                         FREQ, e ? " none" : "");
                gt_run(cmd, out, sizeof out);
                sscanf(out, "%*[^,],%*[^,],%*[^,],%31[^,],%31[^\n]", xv, xh);
                agree_cmp += strcmp(cv, rv[a]) == 0 && strcmp(ch, rh[a]) == 0;
                agree_ex += strcmp(xv, rv[a]) == 0 && strcmp(xh, rh[a]) == 0;
                if (strcmp(cv, rv[a]) || strcmp(ch, rh[a]) || strcmp(xv, rv[a]) || strcmp(xh, rh[a]))
                    printf("differ: %s (%g, %g) %s: rcs %s/%s, compare %s/%s, example %s/%s\n", targets[t], th, ph,
                           extra, rv[a], rh[a], cv, ch, xv, xh);
                if (preview)
                    len += (size_t)snprintf(script + len, sizeof script - len,
                                            "%s preview --target %s --freq %g --theta %g --phi %g --size 320x240 "
                                            "--frames 1 --json %s/pv%zu.json %s >/dev/null 2>&1; ",
                                            gt_build_path("grecosim"), targets[t], FREQ, th, ph, gt_tmpdir(), a, extra);
            }
            if (!preview)
                continue;
            {
                /* one X server for the five aspects */
                char cmd[1 << 15];
                snprintf(path, sizeof path, "%s/pv.sh", gt_tmpdir());
                gt_write_file(path, script);
                snprintf(cmd, sizeof cmd, "%ssh %s", prefix, path);
                gt_run(cmd, NULL, 0);
            }
            for (a = 0; a < 5; a++) {
                FILE *f;
                char js[1024] = "", pv[32] = "", ph[32] = "";
                const char *s;
                double x;
                if (!ok[a])
                    continue;
                snprintf(path, sizeof path, "%s/pv%zu.json", gt_tmpdir(), a);
                if ((f = fopen(path, "r"))) {
                    size_t k = fread(js, 1, sizeof js - 1, f);
                    js[k] = 0;
                    fclose(f);
                    remove(path);
                }
                /* a zero cross-section: null in JSON, -inf in the CSV */
                if ((s = strstr(js, "\"VV\": ")) && sscanf(s, "\"VV\": %lf", &x) == 1)
                    snprintf(pv, sizeof pv, "%.4f", x);
                else if (strstr(js, "\"VV\": null"))
                    strcpy(pv, "-inf");
                if ((s = strstr(js, "\"HH\": ")) && sscanf(s, "\"HH\": %lf", &x) == 1)
                    snprintf(ph, sizeof ph, "%.4f", x);
                else if (strstr(js, "\"HH\": null"))
                    strcpy(ph, "-inf");
                npv++;
                agree_pv += strcmp(pv, rv[a]) == 0 && strcmp(ph, rh[a]) == 0;
                if (strcmp(pv, rv[a]) || strcmp(ph, rh[a]))
                    printf("differ: %s (%g, %g) %s: rcs %s/%s, preview %s/%s (%s)\n", targets[t], aspects[a][0],
                           aspects[a][1], extra, rv[a], rh[a], pv, ph, js);
            }
        }
    gt_check(n == 2 * 5 * sizeof targets / sizeof *targets && agree_cmp == n,
             "compare side A equals rcs (VV and HH, %%.4f dBsm) at %zu of %zu target x aspect x chain cases", agree_cmp, n);
    gt_check(agree_ex == n, "docs/examples/rcs_sweep equals rcs at %zu of %zu cases", agree_ex, n);
    if (preview)
        gt_check(npv == n && agree_pv == n, "preview --json equals rcs at %zu of %zu cases", agree_pv, npv);
    return gt_finish("test_commands_agree");
}
