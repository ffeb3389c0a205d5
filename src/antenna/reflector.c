/*
 * Reflector specs and their exact NURBS models (include/grecosim/antenna.h), and the blockers.
 *
 * Every surface is built from the constructors of nurbs.h and tessellated by the model
 * tessellator (gs_nurbs_model_tessellate) to the chordal error asked for, as the built-in
 * targets' NURBS forms are (src/geom/targets_nurbs.c):
 *  - paraboloid (symmetric): the parabola z = x^2/(4f), 0 <= x <= d/2, as the quadratic Bezier
 *    (0,0,0), (d/4,0,0), (d/2,0,d^2/(16f)) revolved about z (a pole at the vertex);
 *  - paraboloid with offset h: z = (x^2 + y^2)/(4f) is exactly the bi-quadratic Bezier patch over
 *    the square |x| <= s, |y - h| <= s (s = 0.55 d) with control points (x_i, y_j, X_i + Y_j),
 *    X = (x0^2, x0 x1, x1^2)/(4f) over [x0, x1] (likewise Y), trimmed by the aperture circle of
 *    radius d/2 about (0, h) (a rational circle in the parameter square);
 *  - sphere cap: the arc of the circle of radius r centred (0,0,r) from the vertex to the rim
 *    (gs_nurbs_curve_arc), revolved about z;
 *  - parabolic cylinder: z = x^2/(4f) as a quadratic Bezier in x, linear in y: a (2,1) patch;
 *  - plane, corner: bilinear patches; disc: a revolved segment (as the disc target).
 */
#include "grecosim/antenna.h"

#include "spec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const refl_names[] = {"plane", "disc", "corner", "parabolic-cylinder", "paraboloid", "sphere-cap"};

gs_status gs_reflector_parse(const char *spec, gs_reflector *r, gs_err *err)
{
    ant_spec s;
    gs_status st;
    int k, kind = -1;
    const char *W = "reflector";
    double angle_deg = 0;

    memset(r, 0, sizeof *r);
    if ((st = ant_spec_split(W, spec, &s, err)))
        return st;
    for (k = 0; k < (int)(sizeof refl_names / sizeof *refl_names); k++)
        if (strcmp(s.name, refl_names[k]) == 0)
            kind = k;
    if (kind < 0)
        return gs_err_set(err, GS_ERR_ARG,
                          "reflector '%s': unknown kind '%s' (plane, disc, corner, parabolic-cylinder, paraboloid, "
                          "sphere-cap)",
                          spec, s.name);
    r->kind = (gs_reflector_kind)kind;
    switch (r->kind) {
    case GS_REFL_PLANE:
        if ((st = ant_spec_num(W, spec, &s, "a", NAN, 1, &r->a_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "b", NAN, 1, &r->b_m, err)))
            return st;
        r->aperture_m2 = r->a_m * r->b_m;
        break;
    case GS_REFL_DISC:
        if ((st = ant_spec_num(W, spec, &s, "d", NAN, 1, &r->d_m, err)))
            return st;
        r->aperture_d_m = r->d_m;
        break;
    case GS_REFL_CORNER:
        if ((st = ant_spec_num(W, spec, &s, "a", NAN, 1, &r->a_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "b", NAN, 1, &r->b_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "angle", 90, 1, &angle_deg, err)))
            return st;
        if (!(angle_deg < 180))
            return gs_err_set(err, GS_ERR_ARG, "reflector '%s': angle=%g must be in (0, 180) degrees", spec, angle_deg);
        r->angle_rad = angle_deg * GS_PI / 180.0;
        r->centre_m = gs_v3(0, 0, 0.5 * r->a_m * cos(0.5 * r->angle_rad));
        break;
    case GS_REFL_PARCYL:
        if ((st = ant_spec_num(W, spec, &s, "w", NAN, 1, &r->w_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "l", NAN, 1, &r->l_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "f", NAN, 1, &r->f_m, err)))
            return st;
        r->has_focus = 1;
        r->focus_m = gs_v3(0, 0, r->f_m);
        r->aperture_m2 = r->w_m * r->l_m;
        break;
    case GS_REFL_PARABOLOID:
        if ((st = ant_spec_num(W, spec, &s, "d", NAN, 1, &r->d_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "f", NAN, 1, &r->f_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "offset", 0, 0, &r->h_m, err)))
            return st;
        r->has_focus = 1;
        r->focus_m = gs_v3(0, 0, r->f_m);
        r->centre_m = gs_v3(0, r->h_m, r->h_m * r->h_m / (4 * r->f_m));
        r->aperture_d_m = r->d_m;
        break;
    case GS_REFL_SPHERECAP:
        if ((st = ant_spec_num(W, spec, &s, "d", NAN, 1, &r->d_m, err)) ||
            (st = ant_spec_num(W, spec, &s, "r", NAN, 1, &r->r_m, err)))
            return st;
        if (!(r->d_m < 2 * r->r_m))
            return gs_err_set(err, GS_ERR_ARG, "reflector '%s': d=%g must be below the sphere's diameter 2r=%g", spec,
                              r->d_m, 2 * r->r_m);
        r->has_focus = 1;
        r->focus_m = gs_v3(0, 0, 0.5 * r->r_m);
        r->aperture_d_m = r->d_m;
        break;
    }
    if (r->aperture_d_m > 0)
        r->aperture_m2 = 0.25 * GS_PI * r->aperture_d_m * r->aperture_d_m;
    return ant_spec_done(W, spec, &s, err);
}

/* Append surface *s as a face trimmed by the closed curve *loop (untrimmed faces go through
 * gs_nurbs_model_add_surface); the model takes over both on success, both are released on failure. */
static gs_status add_trimmed(gs_nurbs_model *md, gs_nurbs_surface *s, gs_nurbs_curve *loop, gs_err *err)
{
    gs_nurbs_face f;
    gs_status st;
    int mat;
    if ((st = gs_nurbs_model_material(md, "default", &mat, err))) {
        gs_nurbs_surface_release(s);
        gs_nurbs_curve_release(loop);
        return st;
    }
    gs_nurbs_face_init(&f);
    f.surf = *s;
    gs_nurbs_surface_init(s);
    f.material = mat;
    f.loops = calloc(1, sizeof *f.loops);
    if (f.loops) {
        f.nloops = 1;
        gs_trim_loop_init(&f.loops[0]);
        f.loops[0].curves = malloc(sizeof *f.loops[0].curves);
    }
    if (!f.loops || !f.loops[0].curves) {
        gs_nurbs_face_release(&f);
        gs_nurbs_curve_release(loop);
        return gs_err_set(err, GS_ERR_NOMEM, "reflector: out of memory");
    }
    f.loops[0].ncurves = 1;
    f.loops[0].curves[0] = *loop;
    gs_nurbs_curve_init(loop);
    if ((st = gs_nurbs_model_add_face(md, &f, err)))
        gs_nurbs_face_release(&f);
    return st;
}

/* profile revolved about the axis through c along dir, a full turn. */
static gs_status add_revolved(gs_nurbs_model *md, gs_nurbs_curve *profile, gs_vec3 c, gs_vec3 dir, gs_err *err)
{
    gs_nurbs_surface s;
    gs_status st;
    gs_nurbs_surface_init(&s);
    st = gs_nurbs_surface_revolve(&s, profile, c, dir, 2 * GS_PI, err);
    gs_nurbs_curve_release(profile);
    if (st)
        return st;
    return gs_nurbs_model_add_surface(md, &s, err);
}

static gs_status add_disc(gs_nurbs_model *md, gs_vec3 centre, double radius, gs_err *err)
{
    gs_nurbs_curve line;
    gs_status st;
    gs_nurbs_curve_init(&line);
    if ((st = gs_nurbs_curve_line(&line, gs_v3_add(centre, gs_v3(radius, 0, 0)), centre, err)))
        return st;
    return add_revolved(md, &line, centre, gs_v3(0, 0, 1), err);
}

/* Quadratic Bezier control values of q(x) = x^2 / (4 f) over [x0, x1]. */
static void parabola_ctrl(double x0, double x1, double f, double X[3])
{
    X[0] = x0 * x0 / (4 * f);
    X[1] = x0 * x1 / (4 * f);
    X[2] = x1 * x1 / (4 * f);
}

static gs_status offset_paraboloid(const gs_reflector *r, gs_nurbs_model *md, gs_err *err)
{
    const double a = 0.5 * r->d_m, s = 1.1 * a, h = r->h_m;
    gs_nurbs_surface srf;
    gs_nurbs_curve circ;
    double X[3], Y[3];
    gs_status st;
    int i, j;
    parabola_ctrl(-s, s, r->f_m, X);
    parabola_ctrl(h - s, h + s, r->f_m, Y);
    gs_nurbs_surface_init(&srf);
    gs_nurbs_curve_init(&circ);
    if ((st = gs_nurbs_surface_alloc(&srf, 2, 2, 3, 3, err)))
        return st;
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            gs_nurbs_surface_set_point(&srf, i, j, gs_v3(-s + s * i, h - s + s * j, X[i] + Y[j]), 1.0);
    /* the aperture circle in the parameter square [0,1]^2: centre (1/2, 1/2), radius a / (2 s) */
    if ((st = gs_nurbs_curve_arc(&circ, gs_v3(0.5, 0.5, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), a / (2 * s), 0, 2 * GS_PI,
                                 err))) {
        gs_nurbs_surface_release(&srf);
        return st;
    }
    return add_trimmed(md, &srf, &circ, err);
}

gs_status gs_reflector_nurbs(const gs_reflector *r, gs_nurbs_model *md, gs_err *err)
{
    gs_nurbs_curve c;
    gs_nurbs_surface srf;
    gs_status st;
    gs_nurbs_curve_init(&c);
    switch (r->kind) {
    case GS_REFL_PLANE: {
        double a = 0.5 * r->a_m, b = 0.5 * r->b_m;
        return gs_nurbs_model_add_bilinear(md, gs_v3(-a, -b, 0), gs_v3(a, -b, 0), gs_v3(-a, b, 0), gs_v3(a, b, 0), err);
    }
    case GS_REFL_DISC:
        return add_disc(md, gs_v3(0, 0, 0), 0.5 * r->d_m, err);
    case GS_REFL_CORNER: {
        /* plates from the fold (the y axis) out to +-a at half the opening angle from +z */
        double sx = r->a_m * sin(0.5 * r->angle_rad), sz = r->a_m * cos(0.5 * r->angle_rad), b = 0.5 * r->b_m;
        if ((st = gs_nurbs_model_add_bilinear(md, gs_v3(0, -b, 0), gs_v3(sx, -b, sz), gs_v3(0, b, 0), gs_v3(sx, b, sz), err)))
            return st;
        return gs_nurbs_model_add_bilinear(md, gs_v3(0, -b, 0), gs_v3(0, b, 0), gs_v3(-sx, -b, sz), gs_v3(-sx, b, sz), err);
    }
    case GS_REFL_PARCYL: {
        double X[3], w = 0.5 * r->w_m, l = 0.5 * r->l_m;
        int i;
        parabola_ctrl(-w, w, r->f_m, X);
        gs_nurbs_surface_init(&srf);
        if ((st = gs_nurbs_surface_alloc(&srf, 2, 1, 3, 2, err)))
            return st;
        for (i = 0; i < 3; i++) {
            gs_nurbs_surface_set_point(&srf, i, 0, gs_v3(-w + w * i, -l, X[i]), 1.0);
            gs_nurbs_surface_set_point(&srf, i, 1, gs_v3(-w + w * i, l, X[i]), 1.0);
        }
        return gs_nurbs_model_add_surface(md, &srf, err);
    }
    case GS_REFL_PARABOLOID: {
        double a = 0.5 * r->d_m;
        if (r->h_m != 0)
            return offset_paraboloid(r, md, err);
        if ((st = gs_nurbs_curve_alloc(&c, 2, 3, err)))
            return st;
        gs_nurbs_curve_set_point(&c, 0, gs_v3(0, 0, 0), 1.0);
        gs_nurbs_curve_set_point(&c, 1, gs_v3(0.5 * a, 0, 0), 1.0);
        gs_nurbs_curve_set_point(&c, 2, gs_v3(a, 0, a * a / (4 * r->f_m)), 1.0);
        return add_revolved(md, &c, gs_v3(0, 0, 0), gs_v3(0, 0, 1), err);
    }
    case GS_REFL_SPHERECAP: {
        double alpha = asin(0.5 * r->d_m / r->r_m);
        if ((st = gs_nurbs_curve_arc(&c, gs_v3(0, 0, r->r_m), gs_v3(0, 0, -1), gs_v3(1, 0, 0), r->r_m, 0, alpha, err)))
            return st;
        return add_revolved(md, &c, gs_v3(0, 0, 0), gs_v3(0, 0, 1), err);
    }
    }
    return gs_err_set(err, GS_ERR_ARG, "reflector: unknown kind %d", (int)r->kind);
}

gs_status gs_blocker_add(const char *spec, gs_nurbs_model *md, gs_err *err)
{
    const char *W = "blocker";
    ant_spec s;
    gs_status st;
    gs_vec3 at = gs_v3(0, 0, 0);
    double d;
    int given;
    if ((st = ant_spec_split(W, spec, &s, err)))
        return st;
    if (strcmp(s.name, "disc") != 0)
        return gs_err_set(err, GS_ERR_ARG, "blocker '%s': unknown kind '%s' (disc:d=,at=x,y,z)", spec, s.name);
    if ((st = ant_spec_num(W, spec, &s, "d", NAN, 1, &d, err)) || (st = ant_spec_vec(W, spec, &s, "at", &at, &given, err)))
        return st;
    if (!given)
        return gs_err_set(err, GS_ERR_ARG, "blocker '%s': needs at=x,y,z", spec);
    if ((st = ant_spec_done(W, spec, &s, err)))
        return st;
    return add_disc(md, at, 0.5 * d, err);
}

gs_status gs_strut_add(const char *spec, gs_nurbs_model *md, gs_err *err)
{
    const char *W = "strut";
    ant_spec s;
    gs_status st;
    gs_vec3 a, b;
    gs_nurbs_surface srf;
    double w;
    int ga, gb;
    char full[ANT_SPEC_MAX_LEN + 8];
    /* "from=..,to=..,w=.." has no kind name: parse it as "strut:..." */
    if (strlen(spec) > ANT_SPEC_MAX_LEN - 8)
        return gs_err_set(err, GS_ERR_ARG, "strut: spec too long");
    strcpy(full, "strut:");
    strcat(full, spec);
    if ((st = ant_spec_split(W, full, &s, err)) || (st = ant_spec_vec(W, spec, &s, "from", &a, &ga, err)) ||
        (st = ant_spec_vec(W, spec, &s, "to", &b, &gb, err)) || (st = ant_spec_num(W, spec, &s, "w", NAN, 1, &w, err)))
        return st;
    if (!ga || !gb)
        return gs_err_set(err, GS_ERR_ARG, "strut '%s': needs from=x,y,z and to=x,y,z", spec);
    if (!(gs_v3_norm(gs_v3_sub(b, a)) > w))
        return gs_err_set(err, GS_ERR_ARG, "strut '%s': shorter than its width", spec);
    if ((st = ant_spec_done(W, spec, &s, err)))
        return st;
    gs_nurbs_surface_init(&srf);
    if ((st = gs_nurbs_surface_cylinder(&srf, a, gs_v3_sub(b, a), 0.5 * w, err)))
        return st;
    return gs_nurbs_model_add_surface(md, &srf, err);
}

gs_status gs_reflector_build(const gs_reflector *r, double chord_m, gs_mesh *out, gs_err *err)
{
    gs_nurbs_model md;
    gs_status st;
    gs_nurbs_model_init(&md);
    if (!(st = gs_reflector_nurbs(r, &md, err)))
        st = gs_nurbs_model_tessellate(&md, chord_m, out, NULL, err);
    gs_nurbs_model_release(&md);
    return st;
}
