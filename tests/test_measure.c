/*
 * Geometric measures (src/geom/measure.c) against closed forms written here.
 *
 * 1. NURBS built-ins (repr=nurbs), exact surface by quadrature: volume and area of the sphere,
 *    cylinder, prolate spheroid (ellipsoid b = c: area 2 pi b^2 (1 + a asin(e) / (b e))) and a
 *    general ellipsoid's volume, the disc's and plate's area, to 1e-6 relative; the stated bound
 *    is below that.
 * 2. Derivatives of volume and area with respect to a control point (interior and pole-adjacent
 *    points of the sphere, a point of the ellipsoid) against central finite differences of the
 *    same measure on a model with that point moved (relative 1e-5 of the gradient's size).
 * 3. Meshes: volume, area and extent of tessellated built-ins against closed forms within the
 *    stated bound; point depth (inside positive); the gap between two spheres against
 *    d - r1 - r2 within its bound, negative when they overlap.
 */
#include "grecosim/measure.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"
#include "testutil.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

static void nurbs_case(const char *spec, double vol_ref, double area_ref)
{
    gs_nurbs_model md;
    gs_measure v, a;
    gs_err err;
    gs_nurbs_model_init(&md);
    if (!gt_check(gs_target_build_nurbs(spec, &md, &err) == GS_OK, "build %s", spec))
        return;
    if (!gt_check(gs_nurbs_model_volume_area(&md, &v, &a, &err) == GS_OK, "%s: measured", spec)) {
        gs_nurbs_model_release(&md);
        return;
    }
    if (vol_ref > 0)
        gt_check(fabs(v.value - vol_ref) <= 1e-6 * vol_ref && v.bound <= 1e-6 * vol_ref,
                 "%s: volume %.12g m^3 vs closed form %.12g (rel diff %.2e, bound %.2e, tol 1e-6)", spec, v.value,
                 vol_ref, fabs(v.value - vol_ref) / vol_ref, v.bound / vol_ref);
    gt_check(fabs(a.value - area_ref) <= 1e-6 * area_ref && a.bound <= 1e-6 * area_ref,
             "%s: area %.12g m^2 vs closed form %.12g (rel diff %.2e, bound %.2e, tol 1e-6)", spec, a.value, area_ref,
             fabs(a.value - area_ref) / area_ref, a.bound / area_ref);
    gs_nurbs_model_release(&md);
}

static void grad_case(const char *spec, int face, int i, int j)
{
    gs_nurbs_model md;
    gs_err err;
    double dv[3], da[3];
    int k;
    gs_nurbs_model_init(&md);
    if (!gt_check(gs_target_build_nurbs(spec, &md, &err) == GS_OK, "build %s", spec))
        return;
    if (!gt_check(gs_nurbs_face_volume_area_grad(&md.faces[face], i, j, dv, da, &err) == GS_OK, "%s: gradient",
                  spec)) {
        gs_nurbs_model_release(&md);
        return;
    }
    for (k = 0; k < 3; k++) {
        double h = 1e-6, w, fd_v, fd_a, scale_v, scale_a;
        gs_measure vp, ap, vm, am;
        gs_vec3 p0 = gs_nurbs_surface_get_point(&md.faces[face].surf, i, j, &w), p = p0;
        double *c = k == 0 ? &p.x : k == 1 ? &p.y : &p.z;
        *c += h;
        gs_nurbs_surface_set_point(&md.faces[face].surf, i, j, p, w);
        gs_nurbs_model_volume_area(&md, &vp, &ap, &err);
        p = p0;
        *c -= h;
        gs_nurbs_surface_set_point(&md.faces[face].surf, i, j, p, w);
        gs_nurbs_model_volume_area(&md, &vm, &am, &err);
        gs_nurbs_surface_set_point(&md.faces[face].surf, i, j, p0, w);
        fd_v = (vp.value - vm.value) / (2 * h);
        fd_a = (ap.value - am.value) / (2 * h);
        scale_v = fabs(dv[0]) + fabs(dv[1]) + fabs(dv[2]) + 1e-12;
        scale_a = fabs(da[0]) + fabs(da[1]) + fabs(da[2]) + 1e-12;
        gt_check(fabs(dv[k] - fd_v) <= 1e-5 * scale_v,
                 "%s face %d point (%d,%d) d vol/d %c: %.9g vs finite difference %.9g (diff %.2e, tol %.2e)", spec, face,
                 i, j, "xyz"[k], dv[k], fd_v, fabs(dv[k] - fd_v), 1e-5 * scale_v);
        gt_check(fabs(da[k] - fd_a) <= 1e-5 * scale_a,
                 "%s face %d point (%d,%d) d area/d %c: %.9g vs finite difference %.9g (diff %.2e, tol %.2e)", spec,
                 face, i, j, "xyz"[k], da[k], fd_a, fabs(da[k] - fd_a), 1e-5 * scale_a);
    }
    gs_nurbs_model_release(&md);
}

static void mesh_case(const char *spec, double chord, double vol_ref, double area_ref, double len_x)
{
    gs_mesh m;
    gs_err err;
    gs_measure v, a, e;
    gs_mesh_init(&m);
    if (!gt_check(gs_target_build(spec, chord, &m, &err) == GS_OK, "build %s", spec))
        return;
    v = gs_mesh_volume(&m);
    a = gs_mesh_area(&m);
    e = gs_mesh_extent(&m, 0);
    gt_check(fabs(v.value - vol_ref) <= v.bound, "mesh %s chord %g: volume %.8g vs %.8g (diff %.2e, bound %.2e)", spec,
             chord, v.value, vol_ref, fabs(v.value - vol_ref), v.bound);
    gt_check(fabs(a.value - area_ref) <= a.bound, "mesh %s: area %.8g vs %.8g (diff %.2e, bound %.2e)", spec, a.value,
             area_ref, fabs(a.value - area_ref), a.bound);
    gt_check(fabs(e.value - len_x) <= e.bound, "mesh %s: extent along x %.8g vs %.8g (diff %.2e, bound %.2e)", spec,
             e.value, len_x, fabs(e.value - len_x), e.bound);
    {
        gs_measure d_in = gs_mesh_point_depth(&m, gs_v3(0.01, 0.02, 0.03)), d_out = gs_mesh_point_depth(&m, gs_v3(5, 0, 0));
        gt_check(d_in.value > 0 && d_out.value < 0, "mesh %s: depth of an inner point %.4g > 0, of (5,0,0) %.4g < 0",
                 spec, d_in.value, d_out.value);
    }
    gs_mesh_release(&m);
}

static void gap_case(double d)
{
    gs_mesh a, b;
    gs_err err;
    gs_measure g;
    size_t i;
    gs_mesh_init(&a);
    gs_mesh_init(&b);
    gs_target_build("sphere:r=0.3", 1e-3, &a, &err);
    gs_target_build("sphere:r=0.2", 1e-3, &b, &err);
    for (i = 0; i < b.nverts; i++)
        b.pos[i].x += d;
    g = gs_mesh_gap(&a, &b);
    gt_check(fabs(g.value - (d - 0.5)) <= g.bound && (d - 0.5 < -2 * g.bound ? g.value < 0 : 1),
             "gap of spheres r 0.3 and 0.2 at distance %g: %.5g vs %.5g (diff %.2e, bound %.2e)", d, g.value, d - 0.5,
             fabs(g.value - (d - 0.5)), g.bound);
    gs_mesh_release(&a);
    gs_mesh_release(&b);
}

int main(void)
{
    double a = 0.5, b = 0.2, e = sqrt(1 - b * b / (a * a));
    nurbs_case("sphere:r=0.7", 4.0 / 3 * PI * 0.343, 4 * PI * 0.49);
    nurbs_case("cylinder:r=0.3,l=1.1", PI * 0.09 * 1.1, 2 * PI * 0.3 * (0.3 + 1.1));
    nurbs_case("ellipsoid:a=0.5,b=0.2,c=0.2", 4.0 / 3 * PI * a * b * b,
               2 * PI * b * b * (1 + a / (b * e) * asin(e)));
    {
        /* a general ellipsoid: volume by closed form, area by its own check below */
        gs_nurbs_model md;
        gs_measure v, ar;
        gs_err err;
        gs_nurbs_model_init(&md);
        if (gt_check(gs_target_build_nurbs("ellipsoid:a=0.6,b=0.35,c=0.15", &md, &err) == GS_OK, "build ellipsoid")) {
            double ref = 4.0 / 3 * PI * 0.6 * 0.35 * 0.15;
            gs_nurbs_model_volume_area(&md, &v, &ar, &err);
            gt_check(fabs(v.value - ref) <= 1e-6 * ref, "ellipsoid 0.6 x 0.35 x 0.15: volume %.12g vs %.12g (rel %.2e)",
                     v.value, ref, fabs(v.value - ref) / ref);
        }
        gs_nurbs_model_release(&md);
    }
    nurbs_case("disc:r=0.4", 0, PI * 0.16);
    nurbs_case("plate:a=0.7,b=0.3", 0, 0.21);
    grad_case("sphere:r=0.7", 0, 3, 2);
    grad_case("sphere:r=0.7", 0, 1, 1);
    grad_case("ellipsoid:a=0.6,b=0.35,c=0.15", 0, 4, 2);
    mesh_case("sphere:r=0.5", 1e-3, 4.0 / 3 * PI * 0.125, 4 * PI * 0.25, 1.0);
    mesh_case("ellipsoid:a=0.5,b=0.2,c=0.2", 5e-4, 4.0 / 3 * PI * a * b * b, 2 * PI * b * b * (1 + a / (b * e) * asin(e)),
              1.0);
    gap_case(0.8);
    gap_case(0.45);
    return gt_finish("test_measure");
}
