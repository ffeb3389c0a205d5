/*
 * --edges bitmap (edges found in the image, src/greco/edges_bitmap.c) against --edges mec (the
 * model's edges): the same equivalent currents, so on a plate and on a square bar the edge terms
 * they add to PO must agree up to the image's quantisation of the edges' position and direction.
 * Printed per aspect: the edge term E = S(edges) - S(PO) of each, co-polar and cross-polar, and
 * the root-mean-square of |E_bitmap - E_mec| relative to that of |E_mec|; compared: the
 * magnitudes of the co-polar edge terms in the plate's principal plane, theta <= 60 degrees.  Also: a smooth body (sphere) has no edge in the
 * image (its silhouette is not one), so the bitmap adds nothing there.
 */
#include "grecosim/run.h"
#include "physics.h"
#include "testutil.h"

#include <complex.h>

static int run(const gs_mesh *m, const gs_machine *mach, const char *th, const char *ph, int mode, int silhouette,
               gs_rcs_row **rows, size_t *n)
{
    gs_rcs_job job;
    if (ph_job(&job, m, mach, 2, th, ph, "6e9"))
        return -1;
    job.terms.silhouette.on = silhouette;
    job.terms.edge_currents.mode = mode;
    job.terms.edge_currents.first_order = 1; /* bitmap against model edges: both first order (double diffraction: test_mec2) */
    return ph_run(&job, rows, n, NULL);
}

static double a2(double complex z) { return creal(z) * creal(z) + cimag(z) * cimag(z); }

/* limit < 0: print only */
static void compare(const char *name, const gs_mesh *m, const gs_machine *mach, int silhouette, const char *phis,
                    double limit)
{
    gs_rcs_row *po = NULL, *mec = NULL, *bm = NULL;
    size_t n0 = 0, n1 = 0, n2 = 0, i;
    double num = 0, den = 0, xnum = 0, xden = 0, mag = 0;
    if (run(m, mach, "15:75:15", phis, GS_EDGES_NONE, silhouette, &po, &n0) ||
        run(m, mach, "15:75:15", phis, GS_EDGES_MEC, silhouette, &mec, &n1) ||
        run(m, mach, "15:75:15", phis, GS_EDGES_BITMAP, silhouette, &bm, &n2) || n0 != n1 || n1 != n2) {
        gt_check(0, "%s: sweeps ran", name);
        goto done;
    }
    printf("  %s, 6 GHz: theta phi | edge term |E| (dB re 1 m^2) VV mec, bitmap | HH mec, bitmap | HV mec, bitmap\n", name);
    for (i = 0; i < n0; i++) {
        int p;
        double complex e[2][4];
        for (p = 0; p < 4; p++) {
            e[0][p] = mec[i].S.s[p] - po[i].S.s[p];
            e[1][p] = bm[i].S.s[p] - po[i].S.s[p];
        }
        for (p = 0; p < 2; p++) {
            num += a2(e[1][p] - e[0][p]);
            den += a2(e[0][p]);
            if (mec[i].theta_deg <= 60 + 1e-9 && fabs(gt_db(a2(e[1][p])) - gt_db(a2(e[0][p]))) > mag)
                mag = fabs(gt_db(a2(e[1][p])) - gt_db(a2(e[0][p])));
        }
        xnum += a2(e[1][2] - e[0][2]);
        xden += a2(e[0][2]);
        printf("  %5.1f %5.1f | %7.2f %7.2f | %7.2f %7.2f | %7.2f %7.2f\n", mec[i].theta_deg, mec[i].phi_deg, gt_db(a2(e[0][0])),
               gt_db(a2(e[1][0])), gt_db(a2(e[0][1])), gt_db(a2(e[1][1])), gt_db(a2(e[0][2])), gt_db(a2(e[1][2])));
    }
    if (limit < 0) {
        printf("  %s: rms |E_bitmap - E_mec| / rms |E_mec| = %.3f co-polar, %.3f cross-polar (relative to the co-polar "
               "where the model has none; not compared)\n",
               name, sqrt(num / den), xden > 1e-6 * den ? sqrt(xnum / xden) : sqrt(xnum / den));
        goto done;
    }
    /* the image places an edge only to within half a pixel across it: at a face slope tan(theta)
     * that is a two-way phase error up to k D tan(theta) on each edge, so the complex edge terms
     * differ by tens of per cent while their magnitudes agree */
    gt_check(mag < limit,
             "%s: bitmap edge term against the model's, co-polar, theta <= 60: magnitudes within %.2f dB (<= %.1f); "
             "rms |E_bitmap - E_mec| / rms |E_mec| = %.3f (the phase of the half-pixel placement; printed), cross-polar %.3f (relative to the "
             "co-polar where the model has none)",
             name, mag, limit, sqrt(num / den), xden > 1e-6 * den ? sqrt(xnum / xden) : sqrt(xnum / den));
done:
    free(po);
    free(mec);
    free(bm);
}

int main(void)
{
    gs_machine mach;
    gs_mesh m;
    gs_machine_default(&mach);
    if (ph_target("plate:a=0.4,b=0.3", 6e9, &m) == 0) {
        /* principal plane: the edges are what matters there (PO's nulls) */
        compare("plate 8 x 6 lambda, principal plane", &m, &mach, 1, "0", 1.5);
        /* off it the edge terms of the four edges nearly cancel, 25..40 dB below: printed */
        compare("plate 8 x 6 lambda, phi 20..60", &m, &mach, 1, "20:60:20", -1);
        gs_mesh_release(&m);
    }
    /* a closed body: where the rim's second face is hidden the image sees a half-plane where the
     * model has a 90-degree wedge, so the two differ by design; printed */
    if (ph_target("cylinder:r=0.1,l=0.3", 6e9, &m) == 0) {
        compare("cylinder r 2 lambda, l 6 lambda (cap rims)", &m, &mach, 1, "0", -1);
        gs_mesh_release(&m);
    }
    if (ph_target("sphere:r=0.15", 6e9, &m) == 0) {
        gs_rcs_row *po = NULL, *bm = NULL;
        size_t n0 = 0, n1 = 0, i;
        double worst = 0;
        if (run(&m, &mach, "30:90:30", "0", GS_EDGES_NONE, 1, &po, &n0) == 0 &&
            run(&m, &mach, "30:90:30", "0", GS_EDGES_BITMAP, 1, &bm, &n1) == 0 && n0 == n1) {
            for (i = 0; i < n0; i++) {
                double d = sqrt(a2(bm[i].S.s[GS_POL_VV] - po[i].S.s[GS_POL_VV]) / a2(po[i].S.s[GS_POL_VV]));
                if (d > worst)
                    worst = d;
            }
            gt_check(worst < 1e-3, "sphere: the bitmap finds no edge on a smooth body (|S_bitmap - S_PO| / |S_PO| = %.1e)",
                     worst);
        }
        free(po);
        free(bm);
        gs_mesh_release(&m);
    }
    return gt_finish("test_mec_bitmap");
}
