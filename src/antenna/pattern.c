/*
 * Pattern figures from a cut (include/grecosim/antenna.h): half-power beamwidth and first
 * sidelobe level.
 */
#include "grecosim/antenna.h"

#include <math.h>

/* theta where g crosses level between samples i and i+1 (linear in dB). */
static double cross(const double *t, const double *g, size_t i, double level)
{
    double d = g[i + 1] - g[i];
    if (d == 0)
        return t[i];
    return t[i] + (level - g[i]) / d * (t[i + 1] - t[i]);
}

void gs_ant_cut_figures(const double *theta_deg, const double *g_db, size_t n, double *hpbw_deg, double *sll_db)
{
    size_t pk = 0, i, lo, hi;
    double half, best = -INFINITY;
    int side;
    *hpbw_deg = NAN;
    *sll_db = NAN;
    if (n < 3)
        return;
    for (i = 1; i < n; i++)
        if (g_db[i] > g_db[pk])
            pk = i;
    half = g_db[pk] - 3.0103;
    for (hi = pk; hi + 1 < n && g_db[hi + 1] > half; hi++)
        ;
    for (lo = pk; lo > 0 && g_db[lo - 1] > half; lo--)
        ;
    if (hi + 1 < n && lo > 0)
        *hpbw_deg = cross(theta_deg, g_db, hi, half) - cross(theta_deg, g_db, lo - 1, half);
    /* first sidelobe: past the first local minimum on each side, the first local maximum */
    for (side = -1; side <= 1; side += 2) {
        long j = (long)pk;
        while (j + side > 0 && j + side < (long)n - 1 && !(g_db[j + side] <= g_db[j] && g_db[j + side] <= g_db[j + 2 * side]))
            j += side;
        j += side;
        while (j + side >= 0 && j + side <= (long)n - 1 && g_db[j + side] >= g_db[j])
            j += side;
        if (j > 0 && j < (long)n - 1 && g_db[j] > best && j != (long)pk)
            best = g_db[j];
    }
    if (isfinite(best))
        *sll_db = best - g_db[pk];
}
