/*
 * Trimmed faces and multi-face models (gs_nurbs_face_contains, gs_nurbs_model_tessellate):
 *  - point-in-region against the closed form (square minus a disc), including points a hair
 *    inside and outside the hole and rays through the loop's joints;
 *  - a square plate with a circular hole and an elliptic annulus cut from a tilted bilinear
 *    patch: area of the tessellation against the exact area, within the bound the chord implies
 *    (inscribed polygons: each loop of length P changes the area by at most P x chord); every
 *    sample of every triangle in the plane and outside the hole by no more than the chord;
 *    minimum angle of the triangles (printed, with a floor);
 *  - watertightness of closed multi-face models: a cube of 6 bilinear faces, a cylinder with
 *    two disc caps trimmed by circles (starting at the side's seam, and 1 rad off it: closed
 *    curves shared cyclically), a sphere split into 8 patches (gs_nurbs_surface_split):
 *    every edge used by exactly two triangles in opposite directions, no boundary edge;
 *    distance to the analytic surface, normals;
 *  - a cone's tip: one vertex per direction, each with the limit normal along its meridian;
 *  - a bilinear patch with two equal corners (a collapsed side): no NaN normals, no zero-area
 *    triangles, the normal the plane's.
 */
#include "grecosim/nurbs_model.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define SAMPLE_ORDER 8
/* Minimum-angle measure: the smallest interior angle of any triangle, in space.  Curved faces
 * are triangulated on their verified grid and must keep it above CURVED_MIN_ANGLE_DEG; a flat
 * face has no interior grid points (its error is zero), so it is the Delaunay triangulation of
 * its boundary samples and its smallest angle follows their spacing: above FLAT_MIN_ANGLE_DEG
 * (thin triangles on a plane carry exact normals and positions, so they do not matter for the
 * physics; they are printed). */
#define CURVED_MIN_ANGLE_DEG 1.0
#define FLAT_MIN_ANGLE_DEG 0.1

static void die(const char *what, const gs_err *err)
{
    printf("FAIL %s: %s\n", what, err->msg);
    exit(1);
}

static gs_trim_loop *new_loops(int n)
{
    gs_trim_loop *l = calloc((size_t)n, sizeof *l);
    if (!l)
        exit(1);
    return l;
}

/* The domain rectangle [0,1]^2 as a loop of 4 lines (counter-clockwise). */
static void rect_loop(gs_trim_loop *l)
{
    static const double c[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
    int k;
    l->ncurves = 4;
    l->curves = calloc(4, sizeof *l->curves);
    for (k = 0; k < 4; k++)
        gs_nurbs_curve_line(&l->curves[k], gs_v3(c[k][0], c[k][1], 0),
                            gs_v3(c[k + 1][0], c[k + 1][1], 0), NULL);
}

/* A full circle in parameter space, starting at angle a0. */
static void circle_loop(gs_trim_loop *l, double cu, double cv, double r, double a0)
{
    gs_err err;
    l->ncurves = 1;
    l->curves = calloc(1, sizeof *l->curves);
    if (gs_nurbs_curve_arc(&l->curves[0], gs_v3(cu, cv, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), r, a0,
                           a0 + 2 * PI, &err) != GS_OK)
        die("arc", &err);
}

static void add_face(gs_nurbs_model *md, gs_nurbs_face *f)
{
    gs_err err;
    if (gs_nurbs_model_add_face(md, f, &err) != GS_OK)
        die("add_face", &err);
}


/* Smallest interior angle over all triangles, degrees. */
static double min_angle_deg(const gs_mesh *m)
{
    double worst = 180.0;
    size_t f;
    int k;
    for (f = 0; f < m->nfaces; f++)
        for (k = 0; k < 3; k++) {
            gs_vec3 a = m->pos[m->tri[f][k]], b = m->pos[m->tri[f][(k + 1) % 3]],
                    c = m->pos[m->tri[f][(k + 2) % 3]];
            gs_vec3 x = gs_v3_sub(b, a), y = gs_v3_sub(c, a);
            double ang = atan2(gs_v3_norm(gs_v3_cross(x, y)), gs_v3_dot(x, y)) * 180.0 / PI;
            if (ang < worst)
                worst = ang;
        }
    return worst;
}

static gs_vec3 bary(const gs_mesh *m, size_t f, double la, double lb)
{
    gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
    return gs_v3_add(gs_v3_add(gs_v3_scale(a, la), gs_v3_scale(b, lb)), gs_v3_scale(c, 1 - la - lb));
}

/* ---- point in region -------------------------------------------------------------------- */

static void build_plate_with_hole(gs_nurbs_model *md, double side, double hole_r)
{
    gs_nurbs_face f;
    gs_err err;
    gs_nurbs_face_init(&f);
    if (gs_nurbs_surface_bilinear(&f.surf, gs_v3(0, 0, 0), gs_v3(side, 0, 0), gs_v3(0, side, 0),
                                  gs_v3(side, side, 0), &err) != GS_OK)
        die("bilinear", &err);
    f.nloops = 2;
    f.loops = new_loops(2);
    rect_loop(&f.loops[0]);
    circle_loop(&f.loops[1], 0.5, 0.5, hole_r / side, 0.0);
    add_face(md, &f);
}

static void test_contains(void)
{
    gs_nurbs_model md;
    const gs_nurbs_face *f;
    struct {
        double u, v;
        int want;
        const char *what;
    } pts[] = {{0.1, 0.1, 1, "plate corner"},
               {0.5, 0.5, 0, "hole centre"},
               {0.7 + 1e-6, 0.5, 1, "1e-6 outside the hole (ray through the circle's joints)"},
               {0.7 - 1e-6, 0.5, 0, "1e-6 inside the hole"},
               {0.5, 0.3 - 1e-6, 1, "1e-6 below the hole"},
               {0.5 + 0.2 * cos(1.0) - 1e-7, 0.5 + 0.2 * sin(1.0), 0, "1e-7 inside at 57 deg"},
               {0.5 + 0.2 * cos(1.0) + 1e-7, 0.5 + 0.2 * sin(1.0), 1, "1e-7 outside at 57 deg"},
               {0.1, 0.5, 1, "left of the hole, ray through both joints"},
               {1.2, 0.5, 0, "outside the domain"},
               {-0.01, 0.5, 0, "outside the domain (left)"}};
    size_t k;
    uint64_t seed = 12345;
    int bad = 0, n = 0;
    gs_nurbs_model_init(&md);
    build_plate_with_hole(&md, 1.0, 0.2);
    f = &md.faces[0];
    for (k = 0; k < sizeof pts / sizeof pts[0]; k++) {
        int got = gs_nurbs_face_contains(f, pts[k].u, pts[k].v);
        gt_check(got == pts[k].want, "contains(%.9g, %.9g) = %d, want %d: %s", pts[k].u, pts[k].v,
                 got, pts[k].want, pts[k].what);
    }
    for (k = 0; k < 3000; k++) {
        double u = gt_urange(&seed, -0.05, 1.05), v = gt_urange(&seed, -0.05, 1.05);
        double d = hypot(u - 0.5, v - 0.5);
        int want = u >= 0 && u <= 1 && v >= 0 && v <= 1 && d > 0.2;
        if (fabs(d - 0.2) < 1e-12)
            continue;
        n++;
        bad += gs_nurbs_face_contains(f, u, v) != want;
    }
    gt_check(bad == 0, "contains on %d random points vs closed form (unit square minus disc r=0.2): "
             "%d disagree", n, bad);
    {
        gs_nurbs_face g;
        gs_nurbs_face_init(&g);
        gs_nurbs_surface_bilinear(&g.surf, gs_v3(0, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0),
                                  gs_v3(1, 1, 0), NULL);
        gt_check(gs_nurbs_face_contains(&g, 0.3, 0.9) == 1 && gs_nurbs_face_contains(&g, 1.5, 0.5) == 0,
                 "untrimmed face: inside its domain 1, outside 0");
        gs_nurbs_face_release(&g);
    }
    gs_nurbs_model_release(&md);
}

/* ---- trimmed plates ----------------------------------------------------------------------- */

static void test_plate_hole(double tol)
{
    gs_nurbs_model md;
    gs_mesh m;
    gs_tess_report rep;
    gs_err err;
    const double side = 2.0, r = 0.4;
    double area, exact = side * side - PI * r * r, bound = 2 * PI * r * tol, worst_in = 0,
                 worst_z = 0, ang;
    size_t f;
    int i, j;
    gs_nurbs_model_init(&md);
    build_plate_with_hole(&md, side, r);
    gs_mesh_init(&m);
    if (!gt_check(gs_nurbs_model_tessellate(&md, tol, &m, &rep, &err) == GS_OK,
                  "plate with hole tol %g: tessellate", tol)) {
        printf("  %s\n", err.msg);
        return;
    }
    area = gt_mesh_area(&m);
    gt_check(area >= exact - 1e-12 && area - exact <= bound,
             "plate %gx%g with hole r=%g, tol %g: %zu triangles, area %.9f vs exact %.9f: excess %.3g "
             "in [0, 2 pi r tol = %.3g]", side, side, r, tol, m.nfaces, area, exact, area - exact,
             bound);
    for (f = 0; f < m.nfaces; f++)
        for (i = 0; i <= SAMPLE_ORDER; i++)
            for (j = 0; i + j <= SAMPLE_ORDER; j++) {
                gs_vec3 p = bary(&m, f, (double)i / SAMPLE_ORDER, (double)j / SAMPLE_ORDER);
                double into = r - hypot(p.x - 1.0, p.y - 1.0);
                worst_in = fmax(worst_in, into);
                worst_z = fmax(worst_z, fabs(p.z));
            }
    gt_check(worst_in <= tol && worst_z <= 1e-12,
             "plate tol %g: samples reach %.3g m into the hole (<= tol) and %.2g off the plane; "
             "reported max_err %.3g", tol, worst_in, worst_z, rep.max_err_m);
    gt_check(gt_open_edges(&m) == gt_count_edges(&m, GS_EDGE_BOUNDARY) &&
                 gt_count_edges(&m, GS_EDGE_BOUNDARY) > 0,
             "plate tol %g: %zu boundary edges (outer square and hole), all used once", tol,
             gt_count_edges(&m, GS_EDGE_BOUNDARY));
    ang = min_angle_deg(&m);
    gt_check(ang >= FLAT_MIN_ANGLE_DEG, "plate tol %g: smallest triangle angle %.2f deg >= %g (flat)",
             tol, ang, FLAT_MIN_ANGLE_DEG);
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
}

/* An elliptic annulus: the tilted plane patch p(u,v) = (2u, 2v, u) trimmed by circles of param
 * radius R and rr about (0.5, 0.5): in space ellipses with semi-axes sqrt(5) R and 2 R. */
static void test_annulus(double tol)
{
    gs_nurbs_model md;
    gs_nurbs_face f;
    gs_mesh m;
    gs_tess_report rep;
    gs_err err;
    const double R = 0.45, rr = 0.15, a = sqrt(5.0), b = 2.0;
    double exact = PI * a * b * (R * R - rr * rr), area, bound, worst_plane = 0, ang;
    /* perimeters of the two ellipses (Ramanujan's approximation, ample for a bound) */
    double h1 = pow(a - b, 2) / pow(a + b, 2);
    double per = PI * (a + b) * (1 + 3 * h1 / (10 + sqrt(4 - 3 * h1))) * (R + rr);
    gs_vec3 n = gs_v3_unit(gs_v3(-1, 0, 2));
    size_t t;
    int i, j;
    gs_nurbs_model_init(&md);
    gs_nurbs_face_init(&f);
    gs_nurbs_surface_bilinear(&f.surf, gs_v3(0, 0, 0), gs_v3(2, 0, 1), gs_v3(0, 2, 0),
                              gs_v3(2, 2, 1), NULL);
    f.nloops = 2;
    f.loops = new_loops(2);
    circle_loop(&f.loops[0], 0.5, 0.5, R, 0.3);
    circle_loop(&f.loops[1], 0.5, 0.5, rr, -1.0);
    add_face(&md, &f);
    gs_mesh_init(&m);
    if (!gt_check(gs_nurbs_model_tessellate(&md, tol, &m, &rep, &err) == GS_OK,
                  "annulus tol %g: tessellate", tol)) {
        printf("  %s\n", err.msg);
        return;
    }
    area = gt_mesh_area(&m);
    bound = per * tol;
    gt_check(fabs(area - exact) <= bound,
             "elliptic annulus tol %g: %zu triangles, area %.9f vs exact pi a b (R^2 - r^2) = %.9f: "
             "|diff| %.3g <= (perimeters) x tol = %.3g", tol, m.nfaces, area, exact,
             fabs(area - exact), bound);
    for (t = 0; t < m.nfaces; t++)
        for (i = 0; i <= SAMPLE_ORDER; i++)
            for (j = 0; i + j <= SAMPLE_ORDER; j++) {
                gs_vec3 p = bary(&m, t, (double)i / SAMPLE_ORDER, (double)j / SAMPLE_ORDER);
                worst_plane = fmax(worst_plane, fabs(gs_v3_dot(p, n)));
            }
    gt_check(worst_plane <= 1e-12, "annulus tol %g: samples %.2g m off the plane; max_err %.3g",
             tol, worst_plane, rep.max_err_m);
    ang = min_angle_deg(&m);
    gt_check(ang >= FLAT_MIN_ANGLE_DEG, "annulus tol %g: smallest triangle angle %.2f deg >= %g "
             "(flat: Delaunay of the rim polygons)", tol, ang, FLAT_MIN_ANGLE_DEG);
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
}

/* ---- closed multi-face models ------------------------------------------------------------- */

static void check_closed(const char *name, const gs_nurbs_model *md, double tol, double (*dist)(gs_vec3),
                         gs_vec3 (*nrm)(gs_vec3), double area_exact, double area_bound,
                         double min_angle_deg_floor, int check_normals)
{
    gs_mesh m;
    gs_tess_report rep;
    gs_err err;
    double worst = 0, nworst = 0, area, ang, amin = HUGE_VAL;
    size_t f, v, open, nan = 0, wrong = 0;
    int i, j;
    gs_mesh_init(&m);
    if (!gt_check(gs_nurbs_model_tessellate(md, tol, &m, &rep, &err) == GS_OK, "%s tol %g: tessellate",
                  name, tol)) {
        printf("  %s\n", err.msg);
        return;
    }
    open = gt_open_edges(&m);
    gt_check(open == 0 && gt_count_edges(&m, GS_EDGE_BOUNDARY) == 0,
             "%s tol %g (%d faces): %zu triangles, %zu edges not shared by exactly two opposite "
             "triangles, %zu boundary edges (watertight)", name, tol, rep.faces, m.nfaces, open,
             gt_count_edges(&m, GS_EDGE_BOUNDARY));
    for (f = 0; f < m.nfaces; f++) {
        gs_vec3 w = gt_face_winding(&m, f), c = bary(&m, f, 1.0 / 3, 1.0 / 3);
        amin = fmin(amin, 0.5 * gs_v3_norm(w));
        if (gs_v3_dot(w, nrm(c)) <= 0)
            wrong++;
        for (i = 0; i <= SAMPLE_ORDER; i++)
            for (j = 0; i + j <= SAMPLE_ORDER; j++)
                worst = fmax(worst, dist(bary(&m, f, (double)i / SAMPLE_ORDER, (double)j / SAMPLE_ORDER)));
    }
    for (v = 0; v < m.nverts; v++) {
        gs_vec3 n = m.nrm[v];
        if (!(isfinite(n.x) && isfinite(n.y) && isfinite(n.z)) || fabs(gs_v3_norm(n) - 1) > 1e-9) {
            nan++;
            continue;
        }
        if (check_normals)
            nworst = fmax(nworst, atan2(gs_v3_norm(gs_v3_cross(n, nrm(m.pos[v]))),
                                        gs_v3_dot(n, nrm(m.pos[v]))));
    }
    if (check_normals)
        gt_check(nworst <= 1e-5, "%s tol %g: vertex normals within %.3g rad of the analytic normal "
                 "(<= 1e-5)", name, tol, nworst);
    gt_check(worst <= tol && rep.max_err_m <= tol,
             "%s tol %g: closed-form max distance %.4g m, reported %.4g m, both <= tol", name, tol,
             worst, rep.max_err_m);
    gt_check(nan == 0 && wrong == 0 && amin > 1e-12 * tol * tol,
             "%s tol %g: %zu NaN/non-unit normals, %zu triangles wound inwards, smallest area %.3g "
             "m^2, %d degenerate points", name, tol, nan, wrong, amin, rep.degenerate_pts);
    area = gt_mesh_area(&m);
    gt_check(fabs(area - area_exact) <= area_bound,
             "%s tol %g: area %.8f vs exact %.8f, |diff| %.3g <= %.3g", name, tol, area, area_exact,
             fabs(area - area_exact), area_bound);
    ang = min_angle_deg(&m);
    gt_check(ang >= min_angle_deg_floor, "%s tol %g: smallest triangle angle %.2f deg >= %g", name,
             tol, ang, min_angle_deg_floor);
    gs_mesh_release(&m);
}

static double cube_dist(gs_vec3 p)
{
    /* distance to the surface of the cube [0,1]^3 from a point on or near it */
    double dx = fmin(fabs(p.x), fabs(p.x - 1)), dy = fmin(fabs(p.y), fabs(p.y - 1)),
           dz = fmin(fabs(p.z), fabs(p.z - 1));
    return fmin(dx, fmin(dy, dz));
}
static gs_vec3 cube_normal(gs_vec3 p)
{
    gs_vec3 d = gs_v3_sub(p, gs_v3(0.5, 0.5, 0.5));
    double ax = fabs(d.x), ay = fabs(d.y), az = fabs(d.z);
    if (ax >= ay && ax >= az)
        return gs_v3(d.x > 0 ? 1 : -1, 0, 0);
    if (ay >= az)
        return gs_v3(0, d.y > 0 ? 1 : -1, 0);
    return gs_v3(0, 0, d.z > 0 ? 1 : -1);
}

static void test_cube(void)
{
    /* each face: p00, p10, p01 with (p10 - p00) x (p01 - p00) outward */
    static const double F[6][3][3] = {
        {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}}, /* z = 0, normal -z */
        {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}}, /* z = 1 */
        {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}}, /* y = 0, normal -y */
        {{0, 1, 0}, {0, 1, 1}, {1, 1, 0}}, /* y = 1 */
        {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}}, /* x = 0, normal -x */
        {{1, 0, 0}, {1, 1, 0}, {1, 0, 1}}, /* x = 1 */
    };
    gs_nurbs_model md;
    int k, mat;
    gs_err err;
    gs_nurbs_model_init(&md);
    if (gs_nurbs_model_material(&md, "metal", &mat, &err) != GS_OK)
        die("material", &err);
    for (k = 0; k < 6; k++) {
        gs_nurbs_face f;
        gs_vec3 p00 = gs_v3(F[k][0][0], F[k][0][1], F[k][0][2]),
                p10 = gs_v3(F[k][1][0], F[k][1][1], F[k][1][2]),
                p01 = gs_v3(F[k][2][0], F[k][2][1], F[k][2][2]);
        gs_nurbs_face_init(&f);
        gs_nurbs_surface_bilinear(&f.surf, p00, p10, p01, gs_v3_sub(gs_v3_add(p10, p01), p00), NULL);
        f.material = k % 2 ? mat : 0;
        add_face(&md, &f);
    }
    check_closed("cube of 6 bilinear faces", &md, 1e-3, cube_dist, cube_normal, 6.0, 1e-12, CURVED_MIN_ANGLE_DEG, 0);
    {
        gs_mesh m;
        size_t t, n1 = 0;
        gs_mesh_init(&m);
        gs_nurbs_model_tessellate(&md, 1e-3, &m, NULL, &err);
        for (t = 0; t < m.nfaces; t++)
            n1 += m.mat[t] == 1;
        gt_check(m.nmats == 2 && strcmp(m.mat_names[1], "metal") == 0 && n1 > 0 && n1 < m.nfaces,
                 "cube: mesh materials %zu (\"%s\"), %zu of %zu triangles on material 1", m.nmats,
                 m.nmats > 1 ? m.mat_names[1] : "", n1, m.nfaces);
        gt_check(gt_count_edges(&m, GS_EDGE_CREASE) > 0,
                 "cube: %zu crease edges found along the 12 cube edges",
                 gt_count_edges(&m, GS_EDGE_CREASE));
        {
            size_t wrongn = 0;
            int k2;
            for (t = 0; t < m.nfaces; t++) {
                gs_vec3 c = bary(&m, t, 1.0 / 3, 1.0 / 3), want = cube_normal(c);
                for (k2 = 0; k2 < 3; k2++)
                    wrongn += gs_v3_norm(gs_v3_sub(m.nrm[m.tri[t][k2]], want)) > 1e-12;
            }
            gt_check(wrongn == 0 && m.nverts == 24,
                     "cube: every triangle's vertex normals are its own face's normal (%zu wrong); "
                     "%zu vertices (8 corners x 3 faces: creases keep one vertex per side)",
                     wrongn, m.nverts);
        }
        gs_mesh_release(&m);
    }
    gs_nurbs_model_release(&md);
}

static const double CYL_R = 0.5, CYL_H = 1.2;
static double cyl_dist(gs_vec3 p)
{
    double rho = hypot(p.x, p.y), side = fabs(rho - CYL_R), cap = fmin(fabs(p.z), fabs(p.z - CYL_H));
    if (p.z > 1e-9 && p.z < CYL_H - 1e-9 && rho > CYL_R * 0.5)
        return fmin(side, rho <= CYL_R + 1e-9 ? cap : HUGE_VAL);
    return cap;
}
static gs_vec3 cyl_normal(gs_vec3 p)
{
    if (fabs(p.z) < 1e-9)
        return gs_v3(0, 0, -1);
    if (fabs(p.z - CYL_H) < 1e-9)
        return gs_v3(0, 0, 1);
    return gs_v3_unit(gs_v3(p.x, p.y, 0));
}

static void test_cylinder(double tol, double cap_start_offset_rad)
{
    gs_nurbs_model md;
    gs_nurbs_face side, cap;
    gs_vec3 seam;
    double a0;
    int k;
    gs_nurbs_model_init(&md);
    gs_nurbs_face_init(&side);
    gs_nurbs_surface_cylinder(&side.surf, gs_v3(0, 0, 0), gs_v3(0, 0, CYL_H), CYL_R, NULL);
    seam = gs_nurbs_surface_point(&side.surf, 0, 0);
    a0 = atan2(seam.y, seam.x); /* caps' circles start at the side's seam */
    add_face(&md, &side);
    for (k = 0; k < 2; k++) {
        double z = k ? CYL_H : 0;
        gs_nurbs_face_init(&cap);
        gs_nurbs_surface_bilinear(&cap.surf, gs_v3(-CYL_R, -CYL_R, z), gs_v3(CYL_R, -CYL_R, z),
                                  gs_v3(-CYL_R, CYL_R, z), gs_v3(CYL_R, CYL_R, z), NULL);
        cap.reversed = k == 0; /* bottom cap faces -z */
        cap.nloops = 1;
        cap.loops = new_loops(1);
        circle_loop(&cap.loops[0], 0.5, 0.5, 0.5, a0 + (k ? -1 : 1) * cap_start_offset_rad);
        add_face(&md, &cap);
    }
    check_closed(cap_start_offset_rad == 0 ? "cylinder + 2 trimmed disc caps"
                                           : "cylinder + caps whose circles start off the seam",
                 &md, tol, cyl_dist, cyl_normal,
                 2 * PI * CYL_R * CYL_H + 2 * PI * CYL_R * CYL_R, 2 * (2 * PI * CYL_R) * tol * 2,
                 FLAT_MIN_ANGLE_DEG, 0);
    gs_nurbs_model_release(&md);
}

static double sph_dist(gs_vec3 p)
{
    return fabs(gs_v3_norm(p) - 1.0);
}
static gs_vec3 sph_normal(gs_vec3 p)
{
    return gs_v3_unit(p);
}

static void test_sphere8(double tol)
{
    gs_nurbs_model md;
    gs_nurbs_surface s, rest, piece, lo, hi;
    gs_err err;
    double cuts[3] = {0.25, 0.5, 0.75};
    int k;
    gs_nurbs_model_init(&md);
    gs_nurbs_surface_init(&s);
    gs_nurbs_surface_init(&rest);
    gs_nurbs_surface_init(&piece);
    gs_nurbs_surface_init(&lo);
    gs_nurbs_surface_init(&hi);
    gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, NULL);
    gs_nurbs_surface_copy(&rest, &s, NULL);
    for (k = 0; k <= 3; k++) {
        int h;
        if (k < 3) {
            if (gs_nurbs_surface_split(&piece, &rest, &rest, GS_NURBS_U, cuts[k], &err) != GS_OK)
                die("split u", &err);
        } else {
            gs_nurbs_surface_copy(&piece, &rest, NULL);
        }
        if (gs_nurbs_surface_split(&lo, &hi, &piece, GS_NURBS_V, 0.5, &err) != GS_OK)
            die("split v", &err);
        for (h = 0; h < 2; h++) {
            gs_nurbs_face f;
            gs_nurbs_face_init(&f);
            gs_nurbs_surface_copy(&f.surf, h ? &hi : &lo, NULL);
            add_face(&md, &f);
        }
    }
    check_closed("sphere in 8 patches", &md, tol, sph_dist, sph_normal, 4 * PI, 4 * PI * 2 * tol,
                 CURVED_MIN_ANGLE_DEG, 1);
    gs_nurbs_surface_release(&s);
    gs_nurbs_surface_release(&rest);
    gs_nurbs_surface_release(&piece);
    gs_nurbs_surface_release(&lo);
    gs_nurbs_surface_release(&hi);
    gs_nurbs_model_release(&md);
}

/* A curved trimmed face: the unit sphere with a hole, a circle of radius 0.15 about (0.4, 0.6)
 * in its parameter space. */
static void test_sphere_hole(double tol)
{
    gs_nurbs_model md;
    gs_nurbs_face f;
    gs_mesh m;
    gs_tess_report rep;
    gs_err err;
    double worst = 0, nworst = 0, ang;
    size_t t, v;
    int i, j;
    gs_nurbs_model_init(&md);
    gs_nurbs_face_init(&f);
    gs_nurbs_surface_sphere(&f.surf, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, NULL);
    f.nloops = 2;
    f.loops = new_loops(2);
    rect_loop(&f.loops[0]);
    circle_loop(&f.loops[1], 0.4, 0.6, 0.15, 0.0);
    add_face(&md, &f);
    gs_mesh_init(&m);
    if (!gt_check(gs_nurbs_model_tessellate(&md, tol, &m, &rep, &err) == GS_OK,
                  "sphere with a hole tol %g: tessellate", tol)) {
        printf("  %s\n", err.msg);
        return;
    }
    for (t = 0; t < m.nfaces; t++)
        for (i = 0; i <= SAMPLE_ORDER; i++)
            for (j = 0; i + j <= SAMPLE_ORDER; j++)
                worst = fmax(worst, sph_dist(bary(&m, t, (double)i / SAMPLE_ORDER, (double)j / SAMPLE_ORDER)));
    for (v = 0; v < m.nverts; v++)
        nworst = fmax(nworst, atan2(gs_v3_norm(gs_v3_cross(m.nrm[v], gs_v3_unit(m.pos[v]))),
                                    gs_v3_dot(m.nrm[v], gs_v3_unit(m.pos[v]))));
    ang = min_angle_deg(&m);
    gt_check(worst <= tol && rep.max_err_m <= tol && nworst <= 1e-5,
             "sphere with a hole tol %g: %zu triangles, closed-form max distance %.4g, reported %.4g "
             "(<= tol), normals within %.2g rad", tol, m.nfaces, worst, rep.max_err_m, nworst);
    gt_check(gt_count_edges(&m, GS_EDGE_BOUNDARY) > 0 && gt_open_edges(&m) == gt_count_edges(&m, GS_EDGE_BOUNDARY),
             "sphere with a hole tol %g: %zu boundary edges, all on the hole (the seam is closed)",
             tol, gt_count_edges(&m, GS_EDGE_BOUNDARY));
    gt_check(ang >= CURVED_MIN_ANGLE_DEG, "sphere with a hole tol %g: smallest angle %.2f deg >= %g",
             tol, ang, CURVED_MIN_ANGLE_DEG);
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
}

/* A cone (the revolution of a line that ends on the axis): its tip is a singular point whose
 * limit normal depends on the direction of approach.  Every tip vertex must carry the cone's
 * normal along its own meridian (z component r / sqrt(r^2 + h^2)) and lie, in azimuth, within
 * the triangles it belongs to; no NaN, no zero-area triangle. */
static void test_cone(double tol)
{
    const double r = 0.6, h = 1.0, nz = r / hypot(r, h);
    gs_nurbs_model md;
    gs_nurbs_face f;
    gs_nurbs_curve prof;
    gs_mesh m;
    gs_tess_report rep;
    gs_err err;
    gs_vec3 n;
    size_t t, v, tips = 0, bad_tip = 0, bad_az = 0;
    double amin = HUGE_VAL, worst = 0;
    int k, i, j;
    gs_nurbs_model_init(&md);
    gs_nurbs_face_init(&f);
    gs_nurbs_curve_init(&prof);
    gs_nurbs_curve_line(&prof, gs_v3(r, 0, 0), gs_v3(0, 0, h), NULL);
    if (gs_nurbs_surface_revolve(&f.surf, &prof, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 2 * PI, &err) != GS_OK)
        die("revolve", &err);
    gs_nurbs_surface_normal(&f.surf, 0.3, 0.5, &n, NULL);
    f.reversed = n.z < 0; /* outward: up and away from the axis */
    add_face(&md, &f);
    gs_mesh_init(&m);
    if (!gt_check(gs_nurbs_model_tessellate(&md, tol, &m, &rep, &err) == GS_OK, "cone tol %g: tessellate", tol)) {
        printf("  %s\n", err.msg);
        return;
    }
    for (t = 0; t < m.nfaces; t++) {
        amin = fmin(amin, 0.5 * gs_v3_norm(gt_face_winding(&m, t)));
        for (i = 0; i <= SAMPLE_ORDER; i++)
            for (j = 0; i + j <= SAMPLE_ORDER; j++) {
                gs_vec3 p = bary(&m, t, (double)i / SAMPLE_ORDER, (double)j / SAMPLE_ORDER);
                /* distance to the generator in the (rho, z) half-plane */
                double rho = hypot(p.x, p.y), ex = -r, ez = h, s2 = ((rho - r) * ex + p.z * ez) / (ex * ex + ez * ez);
                s2 = s2 < 0 ? 0 : (s2 > 1 ? 1 : s2);
                worst = fmax(worst, hypot(rho - r - s2 * ex, p.z - s2 * ez));
            }
        for (k = 0; k < 3; k++) {
            gs_vec3 q = m.pos[m.tri[t][k]], nn = m.nrm[m.tri[t][k]];
            if (fabs(q.z - h) < 1e-12 && hypot(q.x, q.y) < 1e-12) {
                gs_vec3 a = m.pos[m.tri[t][(k + 1) % 3]], b = m.pos[m.tri[t][(k + 2) % 3]];
                double az = atan2(nn.y, nn.x), aa = atan2(a.y, a.x), ab = atan2(b.y, b.x);
                double lo = fmin(aa, ab), hi = fmax(aa, ab), slack = 1e-6;
                if (hi - lo > PI) { /* across the -x axis */
                    double x = lo;
                    lo = hi;
                    hi = x + 2 * PI;
                    if (az < lo)
                        az += 2 * PI;
                }
                bad_az += az < lo - slack || az > hi + slack;
            }
        }
    }
    for (v = 0; v < m.nverts; v++) {
        gs_vec3 q = m.pos[v], nn = m.nrm[v];
        if (!(isfinite(nn.x) && isfinite(nn.y) && isfinite(nn.z))) {
            bad_tip++;
            continue;
        }
        if (fabs(q.z - h) < 1e-12 && hypot(q.x, q.y) < 1e-12) {
            tips++;
            bad_tip += fabs(nn.z - nz) > 1e-5;
        }
    }
    gt_check(worst <= tol && rep.max_err_m <= tol && amin > 1e-12 * tol * tol,
             "cone r=%g h=%g tol %g: %zu triangles, closed-form max distance %.3g, reported %.3g, "
             "smallest area %.3g", r, h, tol, m.nfaces, worst, rep.max_err_m, amin);
    gt_check(tips > 4 && bad_tip == 0 && bad_az == 0,
             "cone tip: %zu vertices at the tip (one per direction), %zu with a normal off the "
             "cone's (z = %.4f) or NaN, %zu outside their triangles' azimuth range", tips, bad_tip,
             nz, bad_az);
    gs_mesh_release(&m);
    gs_nurbs_curve_release(&prof);
    gs_nurbs_model_release(&md);
}

/* A bilinear patch with p00 = p10: a triangle in the plane z = 0 with a collapsed side. */
static void test_collapsed(void)
{
    gs_nurbs_model md;
    gs_nurbs_face f;
    gs_mesh m;
    gs_tess_report rep;
    gs_err err;
    double worst_n = 0, amin = HUGE_VAL, area;
    size_t v, t, nan = 0;
    gs_nurbs_model_init(&md);
    gs_nurbs_face_init(&f);
    gs_nurbs_surface_bilinear(&f.surf, gs_v3(0, 0, 0), gs_v3(0, 0, 0), gs_v3(0, 1, 0),
                              gs_v3(1, 1, 0), NULL);
    add_face(&md, &f);
    gs_mesh_init(&m);
    if (!gt_check(gs_nurbs_model_tessellate(&md, 1e-3, &m, &rep, &err) == GS_OK,
                  "collapsed bilinear patch: tessellate")) {
        printf("  %s\n", err.msg);
        return;
    }
    for (v = 0; v < m.nverts; v++) {
        gs_vec3 n = m.nrm[v];
        if (!(isfinite(n.x) && isfinite(n.y) && isfinite(n.z))) {
            nan++;
            continue;
        }
        worst_n = fmax(worst_n, atan2(hypot(n.x, n.y), n.z));
    }
    for (t = 0; t < m.nfaces; t++)
        amin = fmin(amin, 0.5 * gs_v3_norm(gt_face_winding(&m, t)));
    area = gt_mesh_area(&m);
    gt_check(nan == 0 && worst_n < 1e-9 && rep.degenerate_pts >= 1,
             "collapsed patch: %zu NaN normals, worst normal %.2g rad from +z, %d degenerate "
             "points", nan, worst_n, rep.degenerate_pts);
    gt_check(amin > 1e-6 && fabs(area - 0.5) < 1e-12,
             "collapsed patch: %zu triangles, smallest area %.3g m^2 (> 0), area %.15f (want 0.5)",
             m.nfaces, amin, area);
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
}

int main(void)
{
    test_contains();
    test_plate_hole(1e-2);
    test_plate_hole(1e-4);
    test_annulus(1e-3);
    test_cube();
    test_cylinder(1e-3, 0.0);
    test_cylinder(1e-3, 1.0);
    test_sphere8(1e-2);
    test_sphere8(1e-3);
    test_sphere_hole(1e-3);
    test_cone(1e-3);
    test_collapsed();
    return gt_finish("test_tess_trim");
}
