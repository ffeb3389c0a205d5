/*
 * The guarantee of src/geom/ssi.c does not rest on the a-priori bounds alone: with the surfaces'
 * curvature bounds made too small on purpose (gs_surface.kmax scaled down), the stage-1 step is
 * too long and the polygon violates its tolerance; the measurement against the true curve must
 * notice, rebuild the component with smaller tolerances, and either return it within eps
 * (checked here against the exact unit circle of two spheres) or flag it (within_eps = 0 with a
 * measured error over eps), never return a curve over eps as if it were within.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/ssi.h"
#include "testutil.h"

static double circle_dist(gs_vec3 q)
{
    return hypot(hypot(q.x, q.y) - 1, q.z);
}

/* Largest distance of the component's interpolant from the unit circle (48 samples a segment). */
static double comp_dist(const gs_ssi_component *c)
{
    size_t i;
    int j;
    double worst = 0;
    for (i = 0; i + 1 < c->npts; i++) {
        gs_vec3 b0 = c->pts[i], b3 = c->pts[i + 1], b1, b2;
        b1 = c->ctrl ? c->ctrl[2 * i] : gs_v3_add(b0, gs_v3_scale(gs_v3_sub(b3, b0), 1.0 / 3));
        b2 = c->ctrl ? c->ctrl[2 * i + 1] : gs_v3_add(b0, gs_v3_scale(gs_v3_sub(b3, b0), 2.0 / 3));
        for (j = 0; j <= 48; j++) {
            double t = j / 48.0, s = 1 - t;
            gs_vec3 q = gs_v3_add(gs_v3_add(gs_v3_scale(b0, s * s * s), gs_v3_scale(b1, 3 * s * s * t)),
                                  gs_v3_add(gs_v3_scale(b2, 3 * s * t * t), gs_v3_scale(b3, t * t * t)));
            worst = fmax(worst, circle_dist(q));
        }
    }
    return worst;
}

int main(void)
{
    static const double scale[] = {1, 0.1, 0.01, 1e-4};
    gs_surface a0, b0;
    gs_err err;
    size_t i;
    int m, rebuilt = 0, flagged = 0;
    gs_surface_sphere(&a0, gs_v3(0, 0, 1), sqrt(2.0), &err);
    gs_surface_sphere(&b0, gs_v3(0, 0, -1), sqrt(2.0), &err);
    for (i = 0; i < sizeof scale / sizeof *scale; i++)
        for (m = 0; m < 3; m++) {
            gs_surface a = a0, b = b0;
            gs_ssi_opts o;
            gs_ssi_result r;
            double eps = 1e-3;
            memset(&o, 0, sizeof o);
            o.eps_m = eps;
            o.method = (gs_ssi_method)m;
            a.kmax *= scale[i];
            b.kmax *= scale[i];
            if (!gt_check(gs_ssi(&a, &b, &o, &r, &err) == GS_OK && r.ncomp == 1, "kmax x %g %s: one component",
                          scale[i], gs_ssi_method_name(o.method)))
                continue;
            {
                const gs_ssi_component *c = &r.comp[0];
                double d = comp_dist(c);
                rebuilt += c->refinements > 0;
                flagged += !c->within_eps;
                gt_check((c->within_eps && d <= eps) || (!c->within_eps && c->max_err_m > eps && d > eps * 0.9),
                         "kmax x %g %s: %zu points, rebuilds %d, within_eps %d, library measured %.3g, exact "
                         "distance %.3g (eps %g)",
                         scale[i], gs_ssi_method_name(o.method), gs_ssi_component_points(c), c->refinements,
                         c->within_eps, c->max_err_m, d, eps);
                gt_check(fabs(c->max_err_m - d) <= 0.02 * d + 1e-9,
                         "kmax x %g %s: the library's measurement %.6g agrees with the exact distance %.6g", scale[i],
                         gs_ssi_method_name(o.method), c->max_err_m, d);
            }
            gs_ssi_result_release(&r);
        }
    gt_check(rebuilt > 0, "too small curvature bounds made the measurement rebuild components (%d runs)", rebuilt);
    printf("runs flagged within_eps = 0 after %d rebuilds: %d\n", GS_SSI_REFINEMENTS, flagged);
    return gt_finish("test_ssi_guard");
}
