/* Vectors and the radar basis (common.h). */
#include "grecosim/common.h"

#include <math.h>

double gs_v3_norm(gs_vec3 a) { return sqrt(gs_v3_dot(a, a)); }

gs_vec3 gs_v3_unit(gs_vec3 a)
{
    double n = gs_v3_norm(a);
    if (n == 0.0)
        return gs_v3(0, 0, 0);
    return gs_v3_scale(a, 1.0 / n);
}

gs_vec3 gs_radar_dir(double t, double p) { return gs_v3(sin(t) * cos(p), sin(t) * sin(p), cos(t)); }
gs_vec3 gs_theta_hat(double t, double p) { return gs_v3(cos(t) * cos(p), cos(t) * sin(p), -sin(t)); }
gs_vec3 gs_phi_hat(double t, double p) { (void)t; return gs_v3(-sin(p), cos(p), 0.0); }
