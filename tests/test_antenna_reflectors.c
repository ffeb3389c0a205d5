/*
 * Every reflector spec, tessellated and seen from a feed (src/antenna): the feed's-view pixel area
 * sum r^2 dOmega / |n . r_hat| against the exact area of the surface, computed here:
 *   plane a b; disc pi d^2/4; corner 2 a b; parabolic cylinder l times the parabola's arc length
 *   (closed form); sphere cap 2 pi r (r - sqrt(r^2 - d^2/4)); offset paraboloid by Gauss quadrature
 *   of sqrt(1 + rho^2/(4 f^2)) over its aperture disc.
 * And the projected aperture, the pixels' sum of |n_z| dA, against the exact one (and the spec's
 * own figure, which the aperture efficiency uses, where it has one).
 */
#include "grecosim/antenna.h"
#include "antenna_ref.h"
#include "testutil.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static double offset_area(double d, double f, double h)
{
    enum { NR = 64, NA = 256 };
    double x[NR], w[NR], a = 0.5 * d, s = 0;
    int i, j;
    ref_gauss(NR, x, w);
    for (i = 0; i < NR; i++)
        for (j = 0; j < NA; j++) {
            double r = a * x[i], t = 2 * GS_PI * j / NA, X = r * cos(t), Y = h + r * sin(t);
            s += w[i] * a * r * (2 * GS_PI / NA) * sqrt(1 + (X * X + Y * Y) / (4 * f * f));
        }
    return s;
}

int main(void)
{
    const double lam = 1;
    const double w = 20, l = 15, fc = 6; /* parabolic cylinder */
    const double u = w / (4 * fc);       /* arc length of z = x^2/(4f) over |x| <= w/2: 2f (u sqrt(1+u^2) + asinh u) */
    struct {
        const char *spec;
        gs_vec3 at, aim;
        double area, aperture;
    } cases[] = {
        {"plane:a=12,b=8", {0, 0, 6}, {0, 0, -1}, 96, 96},
        {"disc:d=12", {0, 0, 5}, {0, 0, -1}, GS_PI * 36, GS_PI * 36},
        {"corner:a=8,b=10,angle=90", {0, 0, 9}, {0, 0, -1}, 160, 2 * 8 * 10 * sin(GS_PI / 4)},
        {"parabolic-cylinder:w=20,l=15,f=6", {0, 0, 6}, {0, 0, -1}, l * 2 * fc * (u * sqrt(1 + u * u) + asinh(u)), w * l},
        {"sphere-cap:d=20,r=30", {0, 0, 15}, {0, 0, -1}, 2 * GS_PI * 30 * (30 - sqrt(900 - 100)), GS_PI * 100},
        {"paraboloid:d=20,f=14,offset=14", {0, 0, 14}, {0, 14, 196.0 / 56 - 14}, 0, GS_PI * 100},
    };
    gs_machine m;
    size_t i;
    gs_machine_default(&m);
    cases[5].area = offset_area(20, 14, 14);
    for (i = 0; i < sizeof cases / sizeof *cases; i++) {
        gs_reflector r;
        gs_mesh mesh;
        gs_feed feed;
        gs_antenna ant;
        gs_ant_setup set;
        gs_err err;
        gs_mesh_init(&mesh);
        memset(&set, 0, sizeof set);
        set.m = &m;
        set.render = gs_render_fast;
        set.freq_hz = GS_C0 / lam;
        set.ppw = 6;
        if (gs_reflector_parse(cases[i].spec, &r, &err) || gs_reflector_build(&r, lam / 100, &mesh, &err) ||
            gs_feed_parse("cos:n=2", &feed, &err) || gs_feed_place(&feed, cases[i].at, cases[i].aim, set.freq_hz, &err) ||
            gs_antenna_prepare(&ant, &set, &mesh, NULL, &feed, &err)) {
            gt_check(0, "%s: %s", cases[i].spec, err.msg);
            gs_mesh_release(&mesh);
            continue;
        }
        gt_check(fabs(ant.area_m2 / cases[i].area - 1) < 0.005,
                 "%s: pixel area sum %.3f m^2, exact %.3f m^2: %+.3f%% (tol 0.5%%; %zu triangles, %zu pixels)",
                 cases[i].spec, ant.area_m2, cases[i].area, 100 * (ant.area_m2 / cases[i].area - 1), mesh.nfaces,
                 ant.px.n);
        gt_check(fabs(ant.aperture_m2 / cases[i].aperture - 1) < 0.005 &&
                     (r.aperture_m2 == 0 || fabs(r.aperture_m2 / cases[i].aperture - 1) < 1e-12),
                 "%s: projected aperture from the pixels %.3f m^2, exact %.3f m^2 (spec's %.3f)", cases[i].spec,
                 ant.aperture_m2, cases[i].aperture, r.aperture_m2);
        gs_antenna_release(&ant);
        gs_feed_release(&feed);
        gs_mesh_release(&mesh);
    }
    return gt_finish("test_antenna_reflectors");
}
