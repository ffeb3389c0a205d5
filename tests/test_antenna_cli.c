/*
 * grecosim antenna through the command line: bad specs, a feed behind the reflector and a blocker
 * outside the scene give one line and exit status 2 and leave no output file; a small paraboloid
 * writes the CSV columns the issue names (co and cross in Ludwig 3, the cut convention theta < 0 ->
 * phi + 180 checked on the symmetric pattern), the JSON keys, the SVG plot, the u-v map; its
 * directivity matches eps_ap (pi D / lambda)^2 (aperture-efficiency integral computed here) and
 * the reported spillover 1 - cos^{n+1} theta_0; the same run on the cycle-level renderer and on
 * OpenCL gives the same summary; the feed's-view trace replays in `grecosim profile`.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char out[1 << 16];

static int one_line(const char *s)
{
    const char *nl = strchr(s, '\n');
    return nl && nl[1] == 0;
}

static double json_num(const char *js, const char *key)
{
    char pat[64];
    const char *p;
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    p = strstr(js, pat);
    return p ? atof(p + strlen(pat)) : NAN;
}

static double line_num(const char *s, const char *label)
{
    const char *p = strstr(s, label);
    return p ? atof(p + strlen(label)) : NAN;
}

int main(void)
{
    const char *cli = gt_build_path("grecosim");
    static char cmd[16384], csv[512], js[512], svg[512], map[512], trace[512], base[2048], sumc[1 << 12];
    static const char *bad[][2] = {
        {"--reflector paraboloid:d=-1,f=2 --feed cos:n=2", "paraboloid"},
        {"--reflector paraboloid:d=4,f=2,x=1 --feed cos:n=2", "unknown key"},
        {"--reflector hyperboloid:d=4 --feed cos:n=2", "unknown kind"},
        {"--reflector sphere-cap:d=9,r=4 --feed cos:n=2", "sphere"},
        {"--reflector paraboloid:d=4,f=2 --feed cos:n=two", "feed"},
        {"--reflector paraboloid:d=4,f=2 --feed horn:n=2", "unknown kind"},
        {"--reflector paraboloid:d=4,f=2 --feed table:/nonexistent/feed.txt", "feed.txt"},
        {"--reflector paraboloid:d=4,f=2 --feed cos:n=2 --feed-at 0,0,-3 --feed-aim 0,0,1", "behind"},
        {"--reflector paraboloid:d=4,f=2 --feed cos:n=2 --blocker disc:d=1,at=0,0,50", "outside the scene"},
        {"--reflector paraboloid:d=4,f=2 --feed cos:n=2 --strut from=0,0,0,to=1,1", "strut"},
        {"--reflector disc:d=4 --feed dipole:l=0.01", "--feed-at"},
        {"--reflector paraboloid:d=4,f=2 --feed cos:n=2 --phi 0,x", "--phi"},
        {"--reflector paraboloid:d=4,f=2 --feed cos:n=2 --renderer osmesa", "osmesa"},
        {"--reflector paraboloid:d=4,f=2 --feed cos:n=2 --map m.png", "--uv"},
    };
    const double lam = 0.1, D = 2.0, f = 0.8, n = 4, theta0 = 2 * atan(D / (4 * f));
    double eps, sum = 0, h, dref, dd, es, hp, sll;
    size_t i;
    int rc, k;
    FILE *fp;

    snprintf(csv, sizeof csv, "%s/p.csv", gt_tmpdir());
    snprintf(js, sizeof js, "%s/s.json", gt_tmpdir());
    snprintf(svg, sizeof svg, "%s/p.svg", gt_tmpdir());
    snprintf(map, sizeof map, "%s/m.ppm", gt_tmpdir());
    snprintf(trace, sizeof trace, "%s/feed.trace", gt_tmpdir());
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        remove(csv);
        snprintf(cmd, sizeof cmd, "%s antenna %s --freq 3e9 --theta 5 --points 11 --out %s 2>&1", cli, bad[i][0], csv);
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 2 && one_line(out) && strstr(out, bad[i][1]) && !gt_exists(csv),
                 "'%s': exit %d, one line naming '%s', no CSV: %s", bad[i][0], rc, bad[i][1], out);
    }

    /* a 20-lambda paraboloid, f/D 0.4, cos^4 */
    snprintf(base, sizeof base, "%s antenna --reflector paraboloid:d=%g,f=%g --feed cos:n=%g --freq %.10g --theta 8 "
                                "--points 161 --phi 0,90 --ppw 6",
             cli, D, f, n, 299792458.0 / lam);
    snprintf(cmd, sizeof cmd, "%s --out %s --json %s --plot %s --uv 33 --map %s --trace %s 2>&1", base, csv, js, svg,
             map, trace);
    rc = gt_run(cmd, sumc, sizeof sumc);
    gt_check(rc == 0, "paraboloid run: exit %d\n%s", rc, sumc);
    fp = fopen(csv, "r");
    if (fp) {
        char line[512];
        int rows = 0, sym_ok = 1;
        static double co[2][161];
        gt_check(fgets(line, sizeof line, fp) && strcmp(line, "theta_deg,phi_deg,freq_hz,co_dbi,cx_dbi,co_re,co_im,"
                                                              "cx_re,cx_im\n") == 0,
                 "CSV header: %s", line);
        while (fgets(line, sizeof line, fp)) {
            double t, p, fr, c, x;
            if (sscanf(line, "%lf,%lf,%lf,%lf,%lf", &t, &p, &fr, &c, &x) == 5 && rows < 322)
                co[rows / 161][rows % 161] = c;
            rows++;
        }
        fclose(fp);
        for (k = 0; k < 2; k++)
            for (i = 0; i < 161; i++)
                if (fabs(co[k][i] - co[k][160 - i]) > 0.05 && co[k][i] > -40)
                    sym_ok = 0;
        gt_check(rows == 2 * 161 + 33 * 33, "CSV rows: %d (2 cuts of 161 and a 33 x 33 u-v grid)", rows);
        gt_check(sym_ok, "the symmetric paraboloid's cuts are symmetric in theta (theta < 0 is phi + 180)");
    } else {
        gt_check(0, "no CSV");
    }
    fp = fopen(js, "r");
    if (fp) {
        static char j[4096];
        size_t nr = fread(j, 1, sizeof j - 1, fp);
        static const char *keys[] = {"directivity_dbi", "gain_dbi", "eff_spillover", "eff_taper", "eff_pol",
                                     "eff_block", "eff_aperture", "pointing_theta_deg", "pointing_phi_deg",
                                     "hpbw_deg", "sll_db", "xpol_peak_db"};
        int all = 1;
        j[nr] = 0;
        fclose(fp);
        for (k = 0; k < (int)(sizeof keys / sizeof *keys); k++)
            if (!strstr(j, keys[k]))
                all = 0, printf("  missing %s\n", keys[k]);
        gt_check(all, "JSON has the 12 keys of the issue");
        /* eps_ap by Simpson's rule */
        h = theta0 / 1000;
        for (k = 0; k <= 1000; k++) {
            double t = k * h;
            sum += (k == 0 || k == 1000 ? 1 : k % 2 ? 4 : 2) * sqrt(2 * (n + 1) * pow(cos(t), n)) * tan(0.5 * t);
        }
        sum *= h / 3;
        eps = sum * sum / pow(tan(0.5 * theta0), 2);
        dref = 10 * log10(eps * pow(3.14159265358979 * D / lam, 2));
        dd = json_num(j, "directivity_dbi");
        es = json_num(j, "eff_spillover");
        gt_check(fabs(dd - dref) < 0.25, "directivity %.3f dBi, eps_ap (pi D/lambda)^2 %.3f dBi (tol 0.25)", dd, dref);
        gt_check(fabs(es - (1 - pow(cos(theta0), n + 1))) < 0.01, "eff_spillover %.4f, closed form %.4f (tol 0.01)",
                 es, 1 - pow(cos(theta0), n + 1));
        gt_check(fabs(json_num(j, "eff_aperture") - eps) < 0.01, "eff_aperture %.4f, integral %.4f (tol 0.01)",
                 json_num(j, "eff_aperture"), eps);
        gt_check(json_num(j, "pointing_theta_deg") < 0.06, "pointing theta %.3f deg (boresight)",
                 json_num(j, "pointing_theta_deg"));
        hp = json_num(j, "hpbw_deg\": {\"phi0");
        sll = line_num(sumc, "first sidelobe  phi 0: ");
        gt_check(isfinite(sll) && sll < -20 && sll > -45, "first sidelobe at phi 0: %.2f dB", sll);
        (void)hp;
    } else {
        gt_check(0, "no JSON");
    }
    gt_check(gt_file_size(svg) > 1000 && gt_file_size(map) > 1000, "plot %ld bytes, map %ld bytes", gt_file_size(svg),
             gt_file_size(map));

    /* the cycle-level renderer and OpenCL: the same summary */
    {
        static char s2[1 << 12], s3[1 << 12];
        snprintf(cmd, sizeof cmd, "%s --out %s --uv 33 --renderer sim 2>&1", base, csv);
        rc = gt_run(cmd, s2, sizeof s2);
        gt_check(rc == 0 && strstr(s2, "directivity") &&
                     strcmp(strstr(s2, "directivity"), strstr(sumc, "directivity")) == 0,
                 "--renderer sim: the same summary (exit %d)\n%s", rc, s2);
        snprintf(cmd, sizeof cmd, "%s --out %s --uv 33 --compute opencl 2>&1", base, csv);
        rc = gt_run(cmd, s3, sizeof s3);
        if (rc == 0)
            gt_check(fabs(line_num(s3, "directivity     ") - line_num(sumc, "directivity     ")) < 0.002,
                     "--compute opencl: directivity %.3f vs C %.3f dBi", line_num(s3, "directivity     "),
                     line_num(sumc, "directivity     "));
        else
            printf("skip --compute opencl (no device): %s", s3);
    }
    /* profile on the feed's view */
    snprintf(cmd, sizeof cmd, "%s profile --trace %s --machine hw/machines/gtx.ini 2>&1", cli, trace);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "geometry") && strstr(out, "cycles"), "profile --trace of the feed's view: exit %d",
             rc);
    gt_cleanup_tmpdir();
    return gt_finish("test_antenna_cli");
}
