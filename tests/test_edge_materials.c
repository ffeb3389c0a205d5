/*
 * Edge currents follow the faces' materials: the equivalent edge currents (MEC) are a PEC
 * wedge's, so an edge with a non-PEC face is dropped and the rows carry the edge_material
 * warning.  A cylinder (r 0.1 m, l 0.2 m, 10 GHz, theta 60) made of a resistive sheet of R = 1e9
 * (normalised to eta_0: all but transparent) must read no more than PEC's sigma times the largest
 * power reflection of such a sheet, |Gamma|^2 = 1 / (1 + 2 R cos(theta_i))^2 with cos(theta_i) >=
 * 0.01 (a bound independent of the code: before, its edges alone gave -45 dBsm); the PEC cylinder
 * carries no such warning.
 */
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static char out[1 << 14];

static double sigma_of(const char *csv, char *warn, size_t n)
{
    const char *row = strchr(csv, '\n');
    double th, ph, f, s = NAN;
    char pol[8];
    warn[0] = 0;
    if (row && sscanf(row + 1, "%lf,%lf,%lf,%7[^,],%lf,", &th, &ph, &f, pol, &s) == 5) {
        const char *w = strrchr(row + 1, ',');
        if (w)
            snprintf(warn, n, "%.*s", (int)strcspn(w + 1, "\n"), w + 1);
    }
    return s;
}

int main(void)
{
    const char *cli = gt_build_path("grecosim");
    char cmd[8192], wr[128], wp[128], err[4096];
    double s_res, s_pec, R = 1e9, bound;
    int rc1, rc2;
    snprintf(cmd, sizeof cmd,
             "%s rcs --target cylinder:r=0.1,l=0.2 --freq 1e10 --theta 60 --pol VV --material default=resistive:rs=1e9", cli);
    rc1 = gt_run2(cmd, out, sizeof out, err, sizeof err);
    s_res = sigma_of(out, wr, sizeof wr);
    snprintf(cmd, sizeof cmd, "%s rcs --target cylinder:r=0.1,l=0.2 --freq 1e10 --theta 60 --pol VV", cli);
    rc2 = gt_run2(cmd, out, sizeof out, NULL, 0);
    s_pec = sigma_of(out, wp, sizeof wp);
    bound = s_pec / pow(1 + 2 * R * 0.01, 2);
    gt_check(rc1 == 0 && rc2 == 0 && s_res <= bound && strstr(wr, "edge_material") && strstr(err, "edge currents: dropped"),
             "transparent resistive cylinder: sigma %.3g m^2 (%.1f dBsm) <= PEC %.3g m^2 x |Gamma|^2 max = %.3g; warnings "
             "'%s', stderr names the drop",
             s_res, 10 * log10(s_res), s_pec, bound, wr);
    gt_check(!strstr(wp, "edge_material"), "PEC cylinder: no edge_material warning ('%s')", wp);
    return gt_finish("test_edge_materials");
}
