/* The radar products through the command line: rcs --bistatic (CSV columns, monostatic-only terms
 * refused), rcs --plot (gaps at zero values, polar, images of 2-D sweeps, a single point said so),
 * grecosim isar and hrrp (CSV rows, PNG, the h5 refusal, bad flags), --help listing the flags.
 * Bad input: one line, exit status 2, no output file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/file.h"
#include "grecosim/radar.h"
#include "testutil.h"

static char out[1 << 20];

static int one_line(const char *s)
{
    const char *nl = strchr(s, '\n');
    return nl && nl[1] == 0;
}

/* The file's text (malloc'd), or NULL. */
static char *slurp(const char *path)
{
    char *b = NULL;
    size_t n;
    gs_err err;
    return gs_read_file(path, &b, &n, &err) ? NULL : b;
}

int main(void)
{
    const char *cli = gt_build_path("grecosim"), *tmp = gt_tmpdir();
    char cmd[4096], path[1024], path2[1024];
    int rc;

    /* ---- bistatic CSV ---- */
    snprintf(cmd, sizeof cmd,
             "%s rcs --target plate:a=0.5,b=0.5 --freq 3e9 --bistatic --tx-theta 20 --rx specular --rx-theta -2:2:2 "
             "--pol VV,HV",
             cli);
    rc = gt_run(cmd, out, sizeof out);
    {
        const char *hdr = "theta_deg,phi_deg,rx_theta_deg,rx_phi_deg,freq_hz,pol,rcs_m2,rcs_dbsm,re,im,warnings\n",
                   *h = strstr(out, hdr), *l2 = h ? strchr(h, '\n') : NULL;
        double th, ph, rt, rp, f;
        int n = l2 ? sscanf(l2 + 1, "%lf,%lf,%lf,%lf,%lf", &th, &ph, &rt, &rp, &f) : 0;
        gt_check(rc == 0 &&
                     h && gt_count_lines(h) == 1 + 3 * 2 && n == 5 && th == 20 && rt == 18 && rp == 180,
                 "rcs --bistatic --rx specular --rx-theta -2:2:2: header with rx_theta_deg,rx_phi_deg after phi_deg, "
                 "6 rows, the first at rx (18, 180) (rc %d, %d lines, %d fields, rx %g %g)",
                 rc, h ? gt_count_lines(h) : 0, n, rt, rp);
    }
    snprintf(cmd, sizeof cmd, "%s rcs --target plate:a=0.5,b=0.5 --freq 3e9 --theta 20", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strncmp(out, "theta_deg,phi_deg,freq_hz,pol,", 30) == 0,
             "monostatic rcs: the header has no rx columns");
    {
        static const char *bad[][2] = {
            {"--rx-theta 10", "--rx-theta"},
            {"--bistatic --edges mec", "--edges"},
            {"--bistatic --bounces 2", "--bounces"},
            {"--bistatic --go-check", "--go-check"},
            {"--bistatic --silhouette on", "--silhouette"},
            {"--bistatic --rx sideways", "--rx"},
            {"--bistatic --theta 10 --tx-theta 20", "--tx-theta"},
            {"--bistatic --rx-phi 1:2:-1", "--rx-phi"},
            {"--polar", "--polar"},
            {"--plot P --xlim 5:1", "--xlim"},
        };
        size_t i;
        for (i = 0; i < sizeof bad / sizeof *bad; i++) {
            char flags[1400], *q;
            snprintf(path, sizeof path, "%s/bad%zu.csv", tmp, i);
            snprintf(flags, sizeof flags, "%s", bad[i][0]);
            if ((q = strstr(flags, "--plot P"))) {
                snprintf(path2, sizeof path2, "%s/bad%zu.svg", tmp, i);
                snprintf(flags, sizeof flags, "--plot %s --xlim 5:1", path2);
            }
            snprintf(cmd, sizeof cmd, "%s rcs --target plate:a=0.5,b=0.5 --freq 3e9 %s --out %s 2>&1", cli, flags, path);
            rc = gt_run(cmd, out, sizeof out);
            gt_check(rc == 2 && one_line(out) && strstr(out, bad[i][1]) && !gt_exists(path),
                     "rcs %s: exit %d, one line naming %s, no file: %.*s", bad[i][0], rc, bad[i][1],
                     (int)strcspn(out, "\n"), out);
        }
    }

    /* ---- plots ---- */
    snprintf(path, sizeof path, "%s/gaps.svg", tmp);
    snprintf(cmd, sizeof cmd, "%s rcs --target plate:a=0.5,b=0.5 --freq 3e9 --theta 0:30:1 --pol VV,HV --plot %s --out %s/g.csv --quiet 2>&1",
             cli, path, tmp);
    rc = gt_run(cmd, out, sizeof out);
    {
        char *svg = slurp(path), *hv = svg ? strstr(svg, "stroke=\"#d62728\"") : NULL, *d = hv ? strstr(hv, " d=\"") : NULL;
        /* the plate's HV is exactly zero: -inf dBsm everywhere, so its path is empty (no line on the axis) */
        gt_check(rc == 0 && svg && strstr(svg, "gaps: zero (-inf dB)") && d && strncmp(d, " d=\"\"", 5) == 0,
                 "rcs --plot with HV = 0 (-inf dBsm): the HV line is all gaps (an empty path), the legend says so");
        free(svg);
    }
    snprintf(path, sizeof path, "%s/polar.svg", tmp);
    snprintf(cmd, sizeof cmd, "%s rcs --target plate:a=0.5,b=0.5 --freq 3e9 --theta -40:40:1 --plot %s --polar --title \"A plate\" --ylim -20:20 --out %s/p.csv --quiet 2>&1",
             cli, path, tmp);
    rc = gt_run(cmd, out, sizeof out);
    {
        char *svg = slurp(path);
        gt_check(rc == 0 && svg && strstr(svg, "<circle") && strstr(svg, ">A plate<") && strstr(svg, "-20 at the centre"),
                 "rcs --plot --polar --title --ylim: rings, the title, the centre at -20 dB");
        free(svg);
    }
    snprintf(path, sizeof path, "%s/one.svg", tmp);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.5 --freq 3e9 --plot %s --out %s/o.csv --quiet 2>&1", cli, path, tmp);
    rc = gt_run(cmd, out, sizeof out);
    {
        char *svg = slurp(path);
        gt_check(rc == 0 && svg && strstr(svg, "a single point: theta 0, phi 0, 3 GHz"),
                 "rcs --plot of one aspect and one frequency: the plot says it is a single point");
        free(svg);
    }
    snprintf(path, sizeof path, "%s/img.svg", tmp);
    snprintf(cmd, sizeof cmd, "%s rcs --target plate:a=0.5,b=0.5 --freq 3e9 --theta 0:20:5 --phi 0:90:30 --plot %s --out %s/i.csv --quiet 2>&1",
             cli, path, tmp);
    rc = gt_run(cmd, out, sizeof out);
    {
        char *svg = slurp(path);
        gt_check(rc == 0 && svg && strstr(svg, "dBsm</text>") && strstr(svg, "phi (deg)") && strstr(svg, "theta (deg)") &&
                     strstr(svg, "crispEdges"),
                 "rcs --plot of a theta x phi sweep: an image with theta up, phi across and a dBsm colour bar");
        free(svg);
    }
    snprintf(path, sizeof path, "%s/freq.svg", tmp);
    snprintf(cmd, sizeof cmd, "%s rcs --target plate:a=0.5,b=0.5 --freq 2e9:4e9:0.25e9 --theta 5 --plot %s --out %s/f.csv --quiet 2>&1",
             cli, path, tmp);
    rc = gt_run(cmd, out, sizeof out);
    {
        char *svg = slurp(path);
        gt_check(rc == 0 && svg && strstr(svg, "frequency (GHz)"), "rcs --plot of one aspect over frequency: RCS against frequency");
        free(svg);
    }

    /* ---- isar, hrrp ---- */
    if (!gs_radar_available()) {
        gt_skip("no FFTW: isar and hrrp not checked");
    } else {
        snprintf(path, sizeof path, "%s/s.csv", tmp);
        snprintf(path2, sizeof path2, "%s/s.png", tmp);
        snprintf(cmd, sizeof cmd,
                 "%s isar --target sphere:r=0.1 --freq 8e9:10e9:0.25e9 --phi -2:2:1 --pad 2 --csv %s --out %s --quiet 2>&1",
                 cli, path, path2);
        rc = gt_run(cmd, out, sizeof out);
        {
            char *csv = slurp(path), *png = slurp(path2);
            int lines = csv ? gt_count_lines(csv) : 0, zero = csv && strstr(csv, ",0.0000\n") != NULL;
            gt_check(rc == 0 && csv && strncmp(csv, "down_m,cross_m,db\n", 18) == 0 && lines == 1 + 18 * 10 && zero &&
                         png && gt_file_size(path2) > 8 && memcmp(png, "\x89PNG", 4) == 0,
                     "isar --csv --out .png: header down_m,cross_m,db, 9 x 2 by 5 x 2 cells (%d rows), 0 dB at the "
                     "peak, a PNG (rc %d)",
                     lines - 1, rc);
            free(csv);
            free(png);
        }
        snprintf(path, sizeof path, "%s/h.csv", tmp);
        snprintf(cmd, sizeof cmd, "%s hrrp --target sphere:r=0.1 --freq 8e9:10e9:0.25e9 --phi 0:2:1 --pad 2 --csv %s --quiet 2>&1",
                 cli, path);
        rc = gt_run(cmd, out, sizeof out);
        {
            char *csv = slurp(path);
            gt_check(rc == 0 && csv && strncmp(csv, "phi_deg,range_m,db\n", 19) == 0 && gt_count_lines(csv) == 1 + 3 * 18,
                     "hrrp --csv: header phi_deg,range_m,db, 3 angles x 18 range cells");
            free(csv);
        }
        {
            static const char *bad[][2] = {
                {"--phi -2:2:1 --out X.h5", "not yet"},
                {"--phi -2:2:1 --window kaiser --csv X.csv", "--window"},
                {"--phi -2:2:1 --window taylor:nbar=1 --csv X.csv", "nbar"},
                {"--phi 0 --csv X.csv", "--phi"},
                {"--phi -2:2:1 --pad 40 --csv X.csv", "--pad"},
                {"--phi -2:2:1 --centre 1,2 --csv X.csv", "--centre"},
                {"--phi -2:2:1 --out X.gif", "--out"},
                {"--phi -2:2:1", "nothing to write"},
            };
            size_t i;
            for (i = 0; i < sizeof bad / sizeof *bad; i++) {
                char flags[512], *x;
                snprintf(flags, sizeof flags, "%s", bad[i][0]);
                snprintf(path, sizeof path, "%s/b%zu", tmp, i);
                if ((x = strstr(flags, "X."))) {
                    char tail[64];
                    snprintf(tail, sizeof tail, "%s", x + 1);
                    snprintf(x, sizeof flags - (size_t)(x - flags), "%s%s", path, tail);
                    strcat(path, tail);
                }
                snprintf(cmd, sizeof cmd, "%s isar --target sphere:r=0.1 --freq 8e9:10e9:0.25e9 %s 2>&1", cli, flags);
                rc = gt_run(cmd, out, sizeof out);
                gt_check(rc == 2 && one_line(out) && strstr(out, bad[i][1]) && !gt_exists(path),
                         "isar %s: exit %d, one line naming '%s', no file: %.*s", bad[i][0], rc, bad[i][1],
                         (int)strcspn(out, "\n"), out);
            }
        }
    }

    /* ---- --help ---- */
    {
        static const char *rcs_flags[] = {"--bistatic", "--tx-theta", "--tx-phi", "--rx-theta", "--rx-phi", "--rx ",
                                          "--polar", "--title", "--xlim", "--ylim"};
        static const char *isar_flags[] = {"--freq", "--phi", "--theta", "--window", "--pad", "--centre",
                                           "--dynamic-range", "--out", "--csv", "--plot", "--pol", "--title"};
        size_t i, miss = 0;
        snprintf(cmd, sizeof cmd, "%s rcs --help 2>&1", cli);
        gt_run(cmd, out, sizeof out);
        for (i = 0; i < sizeof rcs_flags / sizeof *rcs_flags; i++)
            miss += strstr(out, rcs_flags[i]) == NULL;
        snprintf(cmd, sizeof cmd, "%s isar --help 2>&1", cli);
        gt_run(cmd, out, sizeof out);
        for (i = 0; i < sizeof isar_flags / sizeof *isar_flags; i++)
            miss += strstr(out, isar_flags[i]) == NULL;
        snprintf(cmd, sizeof cmd, "%s hrrp --help 2>&1", cli);
        gt_run(cmd, out, sizeof out);
        for (i = 0; i < sizeof isar_flags / sizeof *isar_flags; i++)
            miss += strstr(out, isar_flags[i]) == NULL;
        gt_check(miss == 0, "rcs, isar and hrrp --help list every new flag (%zu missing)", miss);
    }
    rc = gt_finish("test_radar_cli");
    gt_cleanup_tmpdir();
    return rc;
}
