/* Booleans of closed NURBS solids (include/grecosim/csg.h) against closed forms computed here:
 *  - two unit spheres 1 m apart: the union, the lens (intersection) and the difference; the lens
 *    volume pi (4R + d)(2R - d)^2 / 12, its area 2 (2 pi R h), h = R - d/2;
 *  - a 2 m box minus a sphere of radius 0.6 centred 0.3 m above its top face: 8 - pi h^2 (3r - h)/3
 *    and 24 - pi rho^2 + 2 pi r h (h = 0.3, rho^2 = r^2 - 0.3^2).
 * Each result is tessellated at chords 4e-4 and 2e-4 m: no open edge (watertight), and the
 * volume and area, Richardson-extrapolated from the two inscribed meshes (their error is
 * first order in the chord), within 1e-4 relative of the closed forms; the lens also through IGES
 * (144/142) and back, the same volume.  Cases outside what is supported (coaxial cylinders whose
 * loops run round the seams, the T-junction, an open shell) are refused, exit 2 from
 * `grecosim model csg`. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "grecosim/csg.h"
#include "testutil.h"

#define REL_TOL 1e-4

static void measure(const gs_nurbs_model *md, double chord, double *vol, double *area, size_t *open, size_t *tris)
{
    gs_mesh m;
    gs_err e;
    gs_mesh_init(&m);
    if (gs_nurbs_model_tessellate(md, chord, &m, NULL, &e)) {
        printf("tessellate: %s\n", e.msg);
        *vol = *area = NAN;
        *open = 1;
    } else {
        *vol = gs_mesh_volume(&m);
        *area = gs_mesh_area(&m);
        *open = gs_mesh_open_edges(&m);
        *tris = m.nfaces;
    }
    gs_mesh_release(&m);
}

static void check_case(const char *what, const char *sa, const char *sb, gs_csg_op op, double vref, double aref,
                       gs_nurbs_model *keep)
{
    gs_nurbs_model a, b, r;
    gs_csg_report rep;
    gs_err e;
    double v1, a1, v2, a2, ve, ae;
    size_t o1, o2, t1 = 0, t2 = 0;
    gs_nurbs_model_init(&a);
    gs_nurbs_model_init(&b);
    gs_nurbs_model_init(&r);
    if (gs_target_build_nurbs(sa, &a, &e) || gs_target_build_nurbs(sb, &b, &e) ||
        gs_csg(&a, &b, op, 1e-7, &r, &rep, &e)) {
        gt_check(0, "%s: %s", what, e.msg);
        goto done;
    }
    measure(&r, 4e-4, &v1, &a1, &o1, &t1);
    measure(&r, 2e-4, &v2, &a2, &o2, &t2);
    ve = 2 * v2 - v1;
    ae = 2 * a2 - a1;
    printf("%s: %d loops (%zu points, measured within %.2g m of the intersection, eps 1e-7), %d of %d pieces kept, "
           "%d faces; chord 4e-4: %zu triangles, volume %.7f, area %.7f; chord 2e-4: %zu triangles, volume %.7f, area "
           "%.7f\n",
           what, rep.loops, rep.loop_points, rep.max_err_m, rep.faces_out, rep.faces_in, r.nfaces, t1, v1, a1, t2, v2,
           a2);
    gt_check(o1 == 0 && o2 == 0, "%s: watertight (%zu and %zu open edges)", what, o1, o2);
    gt_check(fabs(ve - vref) <= REL_TOL * vref, "%s: volume %.7f m^3 (extrapolated), closed form %.7f, rel diff %.2g (tol %g)",
             what, ve, vref, (ve - vref) / vref, REL_TOL);
    gt_check(fabs(ae - aref) <= REL_TOL * aref, "%s: area %.7f m^2 (extrapolated), closed form %.7f, rel diff %.2g (tol %g)",
             what, ae, aref, (ae - aref) / aref, REL_TOL);
    if (keep) {
        *keep = r;
        gs_nurbs_model_init(&r);
    }
done:
    gs_nurbs_model_release(&a);
    gs_nurbs_model_release(&b);
    gs_nurbs_model_release(&r);
}

int main(void)
{
    double R = 1, d = 1, h = R - d / 2, lens_v = GS_PI * (4 * R + d) * (2 * R - d) * (2 * R - d) / 12;
    double sph_v = 4.0 / 3.0 * GS_PI * R * R * R, sph_a = 4 * GS_PI * R * R, cap_a = 2 * GS_PI * R * h;
    double r = 0.6, hb = 0.3, rho2 = r * r - 0.3 * 0.3;
    gs_nurbs_model lens;
    char cmd[1024], out[2048];
    int rc;
    gs_nurbs_model_init(&lens);
    check_case("sphere U sphere", "sphere:r=1", "sphere:r=1,cy=1", GS_CSG_UNION, 2 * sph_v - lens_v,
               2 * sph_a - 2 * cap_a, NULL);
    check_case("sphere ^ sphere (lens)", "sphere:r=1", "sphere:r=1,cy=1", GS_CSG_INTERSECTION, lens_v, 2 * cap_a, &lens);
    check_case("sphere - sphere", "sphere:r=1", "sphere:r=1,cy=1", GS_CSG_DIFFERENCE, sph_v - lens_v, sph_a, NULL);
    check_case("box - sphere", "box:a=2,b=2,c=2", "sphere:r=0.6,cz=1.3,rx=90", GS_CSG_DIFFERENCE,
               8 - GS_PI * hb * hb * (3 * r - hb) / 3, 24 - GS_PI * rho2 + 2 * GS_PI * r * hb, NULL);
    /* the lens through IGES and back */
    if (lens.nfaces) {
        char path[512];
        gs_nurbs_model back;
        gs_err e;
        double v0, a0, v1, a1;
        size_t o0, o1, t0, t1;
        snprintf(path, sizeof path, "%s/lens.igs", gt_tmpdir());
        gs_nurbs_model_init(&back);
        if (gs_iges_write(path, &lens, &e) || gs_iges_read(path, &back, NULL, NULL, NULL, &e)) {
            gt_check(0, "lens IGES: %s", e.msg);
        } else {
            measure(&lens, 4e-4, &v0, &a0, &o0, &t0);
            measure(&back, 4e-4, &v1, &a1, &o1, &t1);
            gt_check(back.nfaces == 2 && back.faces[0].nloops == 1 && o1 == 0 && fabs(v1 - v0) <= 1e-9 * v0,
                     "lens written as IGES 144/142 and read back: %d faces, %d loop(s) on face 1, %zu open edges, volume "
                     "%.9f against %.9f",
                     back.nfaces, back.faces[0].nloops, o1, v1, v0);
        }
        gs_nurbs_model_release(&back);
    }
    gs_nurbs_model_release(&lens);
    /* refused cases, through the command line */
    {
        static const char *const refused[][3] = {
            {"cylinder:r=0.5,l=1", "cylinder:r=0.25,l=1.5", "difference"},           /* tube: loops round the seams */
            {"cylinder:r=0.5,l=3", "cylinder:r=0.3,l=3,ry=90,cz=0.5", "union"},       /* T-junction */
            {"plate", "sphere", "union"},                                             /* an open shell */
        };
        size_t k;
        for (k = 0; k < sizeof refused / sizeof *refused; k++) {
            snprintf(cmd, sizeof cmd, "%s model csg --a %s --b %s --op %s --out %s/x.igs 2>&1", gt_build_path("grecosim"),
                     refused[k][0], refused[k][1], refused[k][2], gt_tmpdir());
            rc = gt_run(cmd, out, sizeof out);
            gt_check(rc == 2 && gt_count_lines(out) == 1 && strstr(out, "csg: "),
                     "model csg %s %s %s: refused, exit %d (want 2): %s", refused[k][0], refused[k][2], refused[k][1],
                     rc, out);
        }
        snprintf(cmd, sizeof cmd, "%s model csg --a sphere:r=1 --b sphere:r=1,cy=1 --op union --out %s/u.igs 2>&1",
                 gt_build_path("grecosim"), gt_tmpdir());
        rc = gt_run(cmd, out, sizeof out);
        gt_check(rc == 0 && strstr(out, "1 intersection loops"), "model csg union: exit %d: %s", rc, out);
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_csg");
}
