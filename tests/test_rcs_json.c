/* rcs --json FILE: the same rows as the CSV of the same run (every CSV field rebuilt here into
 * the JSON row it must be, an empty field as null), the settings given, the warnings of stderr,
 * the timing; refused without .json, nothing left on a failed run. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char csv[1 << 16], err[1 << 14], js[1 << 17];

static int read_file(const char *path, char *buf, size_t cap)
{
    FILE *f = fopen(path, "r");
    size_t n;
    if (!f)
        return -1;
    n = fread(buf, 1, cap - 1, f);
    buf[n] = 0;
    fclose(f);
    return 0;
}

/* The JSON row the CSV line must give (its 12 fields with --go-check). */
static void expect_row(char *line, char *out, size_t cap)
{
    static const char *keys[] = {"theta_deg", "phi_deg", "freq_hz", "pol", "rcs_m2", "rcs_dbsm",
                                 "re", "im", "go_m2", "go_dbsm", "go_kind", "warnings"};
    char *f[12], *p = line;
    size_t len = 0;
    int k;
    for (k = 0; k < 12; k++) {
        f[k] = p;
        p = k < 11 ? strchr(p, ',') : p + strlen(p);
        if (!p) {
            out[0] = 0;
            return;
        }
        if (k < 11)
            *p++ = 0;
    }
    len += (size_t)snprintf(out + len, cap - len, "{");
    for (k = 0; k < 12; k++) {
        int str = k == 3 || k == 10 || k == 11;
        if (str)
            len += (size_t)snprintf(out + len, cap - len, "%s\"%s\": \"%s\"", k ? ", " : "", keys[k], f[k]);
        else
            len += (size_t)snprintf(out + len, cap - len, "%s\"%s\": %s", k ? ", " : "", keys[k], f[k][0] ? f[k] : "null");
    }
    snprintf(out + len, cap - len, "}");
}

int main(void)
{
    char cmd[2048], path[1024], *line, *save = NULL;
    const char *cli = gt_build_path("grecosim");
    int rc, rows = 0, same = 0;

    snprintf(path, sizeof path, "%s/run.json", gt_tmpdir());
    /* a sphere of k a 3 (the silhouette term faded: a warning) and the plate's zero cross-pol */
    snprintf(cmd, sizeof cmd,
             "{ %s rcs --target sphere:r=0.05 --freq 2.5GHz:3GHz:0.5GHz --theta 0:60:30 --pol VV,HV --go-check "
             "--threads 1 --json %s 2>%s/err.txt; }",
             cli, path, gt_tmpdir());
    rc = gt_run(cmd, csv, sizeof csv);
    snprintf(cmd, sizeof cmd, "%s/err.txt", gt_tmpdir());
    read_file(cmd, err, sizeof err);
    gt_check(rc == 0 && read_file(path, js, sizeof js) == 0, "rcs --json %s: exit %d, written", path, rc);
    for (line = strtok_r(strchr(csv, '\n') + 1, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        char want[1024];
        expect_row(line, want, sizeof want);
        rows++;
        same += want[0] && strstr(js, want) != NULL;
        if (!want[0] || !strstr(js, want))
            printf("row %d not in the JSON: %s\n", rows, want);
    }
    gt_check(rows == 3 * 2 * 2 && same == rows, "every CSV row is a JSON row with the same numbers: %d of %d", same, rows);
    gt_check(strstr(js, "\"rcs_dbsm\": null") != NULL, "a zero cross-section's dBsm is null (an empty CSV field)");
    gt_check(strstr(js, "\"target\": \"sphere:r=0.05\"") && strstr(js, "\"pol\": [\"VV\", \"HV\"]") &&
                 strstr(js, "\"freq_hz\": {\"start\": 2500000000, \"stop\": 3000000000, \"step\": 500000000, \"n\": 2}") &&
                 strstr(js, "\"go_check\": true") && strstr(js, "\"threads\": 1"),
             "settings: target, pol, the frequency sweep, go_check, threads");
    {
        /* each warning line of stderr is in "warnings" */
        char *w = err, *nl;
        int nw = 0, found = 0;
        while ((w = strstr(w, "grecosim: warning: ")) != NULL) {
            char text[512];
            w += strlen("grecosim: warning: ");
            nl = strchr(w, '\n');
            snprintf(text, sizeof text, "\"%.*s\"", (int)(nl ? nl - w : (long)strlen(w)), w);
            nw++;
            found += strstr(js, text) != NULL;
        }
        gt_check(nw >= 1 && found == nw, "warnings: %d of the %d on stderr in the JSON", found, nw);
    }
    gt_check(strstr(js, "\"timing\": {\"wall_s\": ") && strstr(js, "\"render_s\": ") && strstr(js, "\"sum_s\": "),
             "timing: wall_s, render_s, sum_s");
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=1 --freq 3e9 --json %s/x.txt 2>&1", cli, gt_tmpdir());
    rc = gt_run(cmd, err, sizeof err);
    gt_check(rc == 2 && strstr(err, "must end in .json"), "--json x.txt: exit %d, %s", rc, err);
    snprintf(path, sizeof path, "%s/bad.json", gt_tmpdir());
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=1 --freq 3e9 --json %s --plot /nonexistent/dir/p.svg 2>&1", cli,
             path);
    rc = gt_run(cmd, err, sizeof err);
    gt_check(rc == 2 && !gt_exists(path), "a failed run leaves no JSON (exit %d)", rc);
    gt_cleanup_tmpdir();
    return gt_finish("test_rcs_json");
}
