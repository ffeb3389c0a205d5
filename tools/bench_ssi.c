/*
 * Surface/surface intersection timing (src/geom/ssi.c): the validation cases of
 * docs/intersection.md at eps = 1e-4 with the three methods, the median of 5 runs each, with the
 * points returned and the stage-1 points marched (seeds, marching, stage 2 and the measurement
 * against the true curve are all inside one gs_ssi call).
 */
#include <stdio.h>
#include <string.h>

#include "benchutil.h"
#include "grecosim/ssi.h"

int main(void)
{
    static const char *cases[][3] = {
        {"two spheres", "sphere:r=1.4142135623730951,cz=1", "sphere:r=1.4142135623730951,cz=-1"},
        {"torus z=0.3", "torus:R=2,r=0.5", "plane:nz=1,d=0.3"},
        {"sphere x cylinder", "sphere:r=1,cx=0.1,cy=-0.2,cz=0.3", "cylinder:r=0.3,cx=0.3,cy=0.1,ax=0.2,ay=0.1,az=1"},
        {"Viviani", "sphere:r=2", "cylinder:r=1,cx=1"},
        {"perpendicular cylinders", "cylinder:r=1", "cylinder:r=1,ax=1,ay=0,az=0"}};
    size_t c;
    int m, rep;
    printf("%-24s %-16s %8s %8s %10s\n", "case (eps 1e-4)", "method", "points", "stage-1", "median ms");
    for (c = 0; c < sizeof cases / sizeof *cases; c++) {
        gs_surface a, b;
        gs_err err;
        if (gs_surface_parse(cases[c][1], &a, &err) || gs_surface_parse(cases[c][2], &b, &err)) {
            fprintf(stderr, "bench_ssi: %s\n", err.msg);
            return 1;
        }
        for (m = 0; m < 3; m++) {
            double t[5];
            size_t pts = 0, dense = 0, k;
            for (rep = 0; rep < 5; rep++) {
                gs_ssi_opts o;
                gs_ssi_result r;
                double t0;
                memset(&o, 0, sizeof o);
                o.eps_m = 1e-4;
                o.method = (gs_ssi_method)m;
                t0 = now_s();
                if (gs_ssi(&a, &b, &o, &r, &err) != GS_OK) {
                    fprintf(stderr, "bench_ssi: %s\n", err.msg);
                    return 1;
                }
                t[rep] = now_s() - t0;
                pts = dense = 0;
                for (k = 0; k < r.ncomp; k++) {
                    pts += gs_ssi_component_points(&r.comp[k]);
                    dense += r.comp[k].ndense;
                }
                gs_ssi_result_release(&r);
            }
            printf("%-24s %-16s %8zu %8zu %10.1f\n", cases[c][0], gs_ssi_method_name((gs_ssi_method)m), pts, dense,
                   1e3 * median(t, 5));
        }
    }
    return 0;
}
