/*
 * Edge currents follow the faces' materials: the equivalent edge currents (MEC) are a PEC
 * wedge's, so an edge with a non-PEC face is dropped and the rows carry the edge_material
 * warning.  A cylinder (r 0.1 m, l 0.2 m, 10 GHz, theta 60) made of a resistive sheet of R = 1e9
 * (normalised to eta_0: all but transparent) must read no more than PEC's sigma times the largest
 * power reflection of such a sheet, |Gamma|^2 = 1 / (1 + 2 R cos(theta_i))^2 with cos(theta_i) >=
 * 0.01 (a bound independent of the code: before, its edges alone gave -45 dBsm); the PEC cylinder
 * carries no such warning.
 *
 * And the silhouette term has no size-independent floor: a 1 um sphere at 1 GHz (k a = 2.1e-5;
 * it read 0.0018 m^2) must read PO's small-sphere value pi a^2 (k a)^2 (1 - 2/9 (k a)^2) (the
 * expansion of (1 - sin 2ka / ka + sin^2 ka / ka^2) pi a^2) within 5 %, flagged po_size (the
 * physical answer, Rayleigh's 9 pi a^2 (k a)^4, is printed: PO does not hold there).
 */
#include "testutil.h"

#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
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
    {
        const double a = 1e-6, k = 2 * M_PI * 1e9 / 299792458.0, ka = k * a;
        double po = M_PI * a * a * ka * ka * (1 - 2.0 / 9.0 * ka * ka), ray = 9 * M_PI * a * a * pow(ka, 4), s;
        char w[128];
        snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=1e-6 --freq 1e9 --pol VV", cli);
        rc1 = gt_run2(cmd, out, sizeof out, NULL, 0);
        s = sigma_of(out, w, sizeof w);
        gt_check(rc1 == 0 && fabs(s / po - 1) <= 0.05 && strstr(w, "po_size"),
                 "1 um sphere at 1 GHz: sigma %.4g m^2 vs PO pi a^2 (ka)^2 (1 - 2/9 (ka)^2) = %.4g (ratio %.4f, within 5 %%; "
                 "Rayleigh %.3g; warnings '%s')",
                 s, po, s / po, ray, w);
    }
    return gt_finish("test_edge_materials");
}
