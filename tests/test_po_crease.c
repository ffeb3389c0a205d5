/*
 * PO of a flat-faceted body with creases: the silhouette window must leave flat faces beside a
 * crease alone.  A square bar w x w x L (x, z in [-w/2, w/2], y in [-L/2, L/2]), flat-shaded, seen
 * in the xz-plane at theta from +z: the lit faces are the top (normal +z) and the right side
 * (normal +x), and exact PO is the coherent sum of the two rectangles' integrals, computed here:
 *   I_top   = cos t  w L e^{j 2 k (w/2) cos t} sinc(k w sin t)
 *   I_right = sin t  w L e^{j 2 k (w/2) sin t} sinc(k w cos t)
 *   sigma   = 4 pi / lambda^2 |I_top + I_right|^2
 * (the end faces are edge-on).  Run with the default chain (sinc quadrature, silhouette window and
 * term, sub-pixel edges) at 16 and 64 px/lambda, and with the window off for comparison.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/greco.h"
#include "physics.h"
#include "testutil.h"


static double bar_po(double w, double L, double lambda, double t)
{
    double k = 2 * GS_PI / lambda, c = cos(t), s = sin(t);
    double complex i_top = c * w * L * cexp(I * 2 * k * (w / 2) * c) * ph_sinc(k * w * s);
    double complex i_right = s * w * L * cexp(I * 2 * k * (w / 2) * s) * ph_sinc(k * w * c);
    return 4 * GS_PI / (lambda * lambda) * pow(cabs(i_top + i_right), 2);
}

int main(void)
{
    const double f = 3e9, lambda = GS_C0 / f, w = 2 * lambda, L = 20 * lambda;
    const double ppws[2] = {16, 64};
    gs_machine mach;
    gs_mesh m;
    int ip;
    gs_machine_default(&mach);
    if (gt_box_mesh(&m, w, L)) {
        gt_check(0, "bar mesh built");
        return gt_finish("test_po_crease");
    }
    gt_check(m.nrm == NULL && m.nedges == 12, "bar: flat-shaded, %zu crease edges (want 12)", m.nedges);
    for (ip = 0; ip < 2; ip++) {
        double worst = 0, worst_off = 0, tworst = 0, td;
        for (td = 12; td <= 78.01; td += 6) {
            double ref = bar_po(w, L, lambda, td * GS_PI / 180);
            double on = ph_rcs_with(&m, td, 0, f, ppws[ip], GS_QUAD_SINC, &mach, 1);
            double e = fabs(ph_db(on) - ph_db(ref));
            printf("  ppw %2.0f theta %4.1f: exact PO %8.4f dBsm, chain %8.4f dBsm, err %.4f dB\n", ppws[ip], td,
                   ph_db(ref), ph_db(on), e);
            if (e > worst) {
                worst = e;
                tworst = td;
            }
            if (td == 18) {
                double off = ph_rcs_with(&m, td, 0, f, ppws[ip], GS_QUAD_SINC, &mach, 0);
                worst_off = fabs(ph_db(off) - ph_db(ref));
                printf("  ppw %2.0f theta 18.0 without the model terms: %8.4f dBsm, err %.4f dB\n", ppws[ip], ph_db(off),
                       worst_off);
            }
        }
        /* without the fix the window took 0.49 dB (16 px/lambda) and 0.86 dB (64) off at theta 18 */
        gt_check(worst <= 0.1, "bar %g x %g lambda, %g px/lambda, theta 12..78: worst |err| against exact PO %.4f dB at "
                               "theta %.0f (<= 0.1)",
                 w / lambda, L / lambda, ppws[ip], worst, tworst);
    }
    gs_mesh_release(&m);
    return gt_finish("test_po_crease");
}
