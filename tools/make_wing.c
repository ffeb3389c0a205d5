/*
 * make_wing OUTDIR: the sample models of the README and the install (share/grecosim/models),
 * made with the library's own NURBS, IGES, STL and OBJ code at build time:
 *   OUTDIR/wing.igs   IGES 5.3, exact NURBS, metres
 *   OUTDIR/wing.stl   binary STL of its tessellation (chord WING_CHORD_M)
 *   OUTDIR/wing.obj   OBJ of the same triangles with usemtl skin / radome and the exact normals
 *   OUTDIR/wing.mat   a materials file for the OBJ (rcs --materials)
 *
 * The wing: span 2 WING_SEMISPAN_M along y, leading edge swept back WING_SWEEP_DEG, chord from
 * WING_ROOT_CHORD_M at the root (y = 0) to WING_TIP_CHORD_M at the tips, a parabolic biconvex
 * section of WING_THICKNESS of the chord at the root thinning linearly to a knife edge at each
 * tip (so the upper and lower surfaces close the body without end caps).  Each of the two
 * surfaces is a quadratic (chordwise) by linear (spanwise, three rows: tip, root, tip) B-spline,
 * split chordwise at WING_RADOME_U: the front part is the material "radome", the rest "skin".
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"

#define WING_SEMISPAN_M 0.5
#define WING_ROOT_CHORD_M 0.4
#define WING_TIP_CHORD_M 0.15
#define WING_SWEEP_DEG 30.0
#define WING_THICKNESS 0.10
#define WING_RADOME_U 0.25
#define WING_CHORD_M 2e-4

/* One side (upper = +1, lower = -1) as a quadratic x linear surface. */
static gs_status wing_side(gs_nurbs_surface *s, int side, gs_err *err)
{
    static const double ys[3] = {-WING_SEMISPAN_M, 0.0, WING_SEMISPAN_M};
    gs_status st;
    int i, j;
    if ((st = gs_nurbs_surface_alloc(s, 2, 1, 3, 3, err)))
        return st;
    for (j = 0; j < 3; j++) {
        double y = ys[j], a = fabs(y) / WING_SEMISPAN_M;
        double xle = fabs(y) * tan(WING_SWEEP_DEG * GS_PI / 180.0);
        double c = WING_ROOT_CHORD_M + (WING_TIP_CHORD_M - WING_ROOT_CHORD_M) * a;
        double h = 0.5 * WING_THICKNESS * WING_ROOT_CHORD_M * (1.0 - a); /* half thickness */
        for (i = 0; i < 3; i++) {
            /* upper: leading edge to trailing edge; lower: the other way, so that S_u x S_v points out */
            int k = side > 0 ? i : 2 - i;
            double *p = s->cpw + 4 * (i + j * 3);
            p[0] = xle + 0.5 * c * k;
            p[1] = y;
            p[2] = k == 1 ? 2.0 * h * side : 0.0; /* a parabola's middle control point: twice its height */
            p[3] = 1.0;
        }
    }
    memcpy(s->knots_u, (double[]){0, 0, 0, 1, 1, 1}, 6 * sizeof(double));
    memcpy(s->knots_v, (double[]){0, 0, 0.5, 1, 1}, 5 * sizeof(double));
    return gs_nurbs_surface_check(s, err);
}

static gs_status add_face(gs_nurbs_model *md, gs_nurbs_surface *s, int mat, int reversed, gs_err *err)
{
    gs_nurbs_face f;
    gs_status st;
    gs_nurbs_face_init(&f);
    f.surf = *s;
    gs_nurbs_surface_init(s);
    f.material = mat;
    f.reversed = reversed;
    if ((st = gs_nurbs_model_add_face(md, &f, err)))
        gs_nurbs_face_release(&f);
    return st;
}

int main(int argc, char **argv)
{
    gs_nurbs_model md;
    gs_mesh mesh;
    gs_err err = {{0}};
    gs_status st = GS_OK;
    char path[4096];
    int skin, radome, side;
    FILE *f;

    if (argc != 2) {
        fprintf(stderr, "usage: make_wing OUTDIR\n");
        return 2;
    }
    gs_nurbs_model_init(&md);
    gs_mesh_init(&mesh);
    if ((st = gs_nurbs_model_material(&md, "skin", &skin, &err)) ||
        (st = gs_nurbs_model_material(&md, "radome", &radome, &err)))
        goto fail;
    for (side = 1; side >= -1 && !st; side -= 2) {
        gs_nurbs_surface whole, front, back;
        gs_nurbs_surface_init(&whole);
        gs_nurbs_surface_init(&front);
        gs_nurbs_surface_init(&back);
        /* the upper side runs leading -> trailing edge in u, the lower trailing -> leading */
        if (!(st = wing_side(&whole, side, &err)) &&
            !(st = gs_nurbs_surface_split(&front, &back, &whole, GS_NURBS_U, side > 0 ? WING_RADOME_U : 1 - WING_RADOME_U,
                                          &err))) {
            if (side > 0)
                st = add_face(&md, &front, radome, 0, &err) || add_face(&md, &back, skin, 0, &err) ? GS_ERR_ARG : GS_OK;
            else
                st = add_face(&md, &front, skin, 0, &err) || add_face(&md, &back, radome, 0, &err) ? GS_ERR_ARG : GS_OK;
        }
        gs_nurbs_surface_release(&whole);
        gs_nurbs_surface_release(&front);
        gs_nurbs_surface_release(&back);
    }
    if (st || (st = gs_nurbs_model_check(&md, &err)))
        goto fail;
    snprintf(path, sizeof path, "%s/wing.igs", argv[1]);
    if ((st = gs_iges_write(path, &md, &err)))
        goto fail;
    if ((st = gs_nurbs_model_tessellate(&md, WING_CHORD_M, &mesh, NULL, &err)))
        goto fail;
    snprintf(path, sizeof path, "%s/wing.stl", argv[1]);
    if ((st = gs_stl_write(path, &mesh, &err)))
        goto fail;
    snprintf(path, sizeof path, "%s/wing.obj", argv[1]);
    if ((st = gs_obj_write(path, &mesh, &err)))
        goto fail;
    snprintf(path, sizeof path, "%s/wing.mat", argv[1]);
    if (!(f = fopen(path, "w"))) {
        st = gs_err_set(&err, GS_ERR_IO, "%s: cannot write", path);
        goto fail;
    }
    fprintf(f, "# materials of wing.obj (rcs --materials wing.mat; docs/conventions.md, Materials)\n"
               "skin = impedance:eta=0.3+0.2j   # a lossy coating, Z_s / eta_0\n"
               "radome = resistive:rs=0.5       # a resistive sheet, R_s / eta_0\n");
    if (fclose(f) != 0) {
        st = gs_err_set(&err, GS_ERR_IO, "%s: write failed", path);
        goto fail;
    }
    printf("make_wing: %s/wing.igs, wing.stl, wing.obj (%zu triangles), wing.mat\n", argv[1], mesh.nfaces);
    gs_mesh_release(&mesh);
    gs_nurbs_model_release(&md);
    return 0;
fail:
    fprintf(stderr, "make_wing: %s\n", err.msg);
    gs_mesh_release(&mesh);
    gs_nurbs_model_release(&md);
    return 1;
}
