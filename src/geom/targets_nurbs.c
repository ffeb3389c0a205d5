/*
 * The built-in targets as exact NURBS models (the `repr=nurbs` key of a target spec, REFERENCES
 * sections 3 and 4): the same names, keys, defaults, positions and orientations as the analytic
 * generators in src/geom/targets.c (the spec is read by the same parser, targets_spec.h).
 *
 * Every face is an exact rational surface from the constructors of nurbs.h (The NURBS Book,
 * A7.1 circle, A8.1 surface of revolution), or an affine image of one (an affine map of the
 * control points maps a NURBS exactly):
 *  - sphere: gs_nurbs_surface_sphere about z (9 x 5 net, poles on the z axis, seam at +x);
 *  - ellipsoid: the unit sphere's net scaled by diag(a, b, c);
 *  - cylinder: gs_nurbs_surface_cylinder from z = -l/2 to l/2, and two flat caps;
 *  - disc and the cylinder's caps: the line from the rim to the centre revolved about z, a
 *    degree (2, 1) patch whose side v = 1 collapses to the centre (seam at +x, as the side's);
 *  - plate, dihedral, square trihedral faces: bilinear patches;
 *  - triangular trihedral faces: bilinear patches with one side collapsed to the corner at the
 *    origin, S(u, v) = u ((1 - v) P + v Q), exactly the triangle (0, P, Q);
 *  - ogive: the circular arc rho(x) = sqrt(R^2 - x^2) - (R - r), R = (L^2/4 + r^2) / (2 r),
 *    from tip to tip (gs_nurbs_curve_arc), revolved about the x axis; its end points are put
 *    exactly on the axis so that the tips are poles.
 * Round faces are untrimmed patches with a collapsed side rather than trimmed squares: the
 * boundary is then an iso-parameter line of the patch (its tessellation lies on the exact rim,
 * and the cylinder's cap and side have the same rim parametrisation), nothing depends on the
 * point-in-region test, and the collapsed point of a flat face has the face's normal as its
 * limit.  Every outward normal unit(S_u x S_v) is the analytic one (no face is reversed); open
 * faces (plate, disc, dihedral, trihedral) face the same side as the analytic ones.
 */
#include "grecosim/nurbs_model.h"

#include "targets_spec.h"

#include <math.h>
#include <string.h>

static const char *const nurbs_targets[] = {"sphere",    "plate",    "disc",      "cylinder",
                                            "ellipsoid", "dihedral", "trihedral", "ogive"};

int gs_target_has_nurbs(const char *name)
{
    size_t i;
    for (i = 0; name && i < sizeof nurbs_targets / sizeof *nurbs_targets; i++)
        if (strcmp(nurbs_targets[i], name) == 0)
            return 1;
    return 0;
}

/*
 * PURPOSE  Append surface *s to the model as an untrimmed face of material 0.
 * OUTPUT   The model takes over *s (re-init'ed) on success; on failure *s is released.
 */
static gs_status add_surface(gs_nurbs_model *md, gs_nurbs_surface *s, gs_err *err)
{
    gs_nurbs_face f;
    gs_status st;
    int mat;
    if ((st = gs_nurbs_model_material(md, "default", &mat, err))) {
        gs_nurbs_surface_release(s);
        return st;
    }
    gs_nurbs_face_init(&f);
    f.surf = *s;
    gs_nurbs_surface_init(s);
    f.material = mat;
    f.reversed = 0;
    if ((st = gs_nurbs_model_add_face(md, &f, err)))
        gs_nurbs_face_release(&f);
    return st;
}

/* A bilinear patch as a face (normal unit((p10 - p00) x (p01 - p00)) at the corner p00). */
static gs_status add_bilinear(gs_nurbs_model *md, gs_vec3 p00, gs_vec3 p10, gs_vec3 p01, gs_vec3 p11, gs_err *err)
{
    gs_nurbs_surface s;
    gs_status st;
    gs_nurbs_surface_init(&s);
    if ((st = gs_nurbs_surface_bilinear(&s, p00, p10, p01, p11, err)))
        return st;
    return add_surface(md, &s, err);
}

/* The triangle (o, p, q) as a bilinear patch collapsed at o: S(u, v) = o + u ((1-v)(p-o) + v(q-o)),
 * normal unit((p - o) x (q - o)), degenerate along u = 0. */
static gs_status add_triangle(gs_nurbs_model *md, gs_vec3 o, gs_vec3 p, gs_vec3 q, gs_err *err)
{
    return add_bilinear(md, o, p, o, q, err);
}

/*
 * PURPOSE  A flat disc of radius r in the plane z = z0 with normal (0, 0, nz), nz = +-1.
 * METHOD   Revolve the segment between the rim point (r, 0, z0) and the centre about +z
 *          (u the angle, seam at +x; v along the segment).  S_u is along +angle, so running
 *          rim -> centre (S_v = -x at the seam) gives S_u x S_v = +z, centre -> rim gives -z.
 */
static gs_status add_disc(gs_nurbs_model *md, double r, double z0, double nz, gs_err *err)
{
    gs_nurbs_curve line;
    gs_nurbs_surface s;
    gs_vec3 rim = gs_v3(r, 0, z0), centre = gs_v3(0, 0, z0);
    gs_status st;
    gs_nurbs_curve_init(&line);
    gs_nurbs_surface_init(&s);
    st = nz > 0 ? gs_nurbs_curve_line(&line, rim, centre, err) : gs_nurbs_curve_line(&line, centre, rim, err);
    if (!st)
        st = gs_nurbs_surface_revolve(&s, &line, centre, gs_v3(0, 0, 1), 2 * GS_PI, err);
    gs_nurbs_curve_release(&line);
    if (st)
        return st;
    return add_surface(md, &s, err);
}

static gs_status n_sphere(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    gs_nurbs_surface s;
    gs_status st;
    gs_nurbs_surface_init(&s);
    if ((st = gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), p->val[0], err)))
        return st;
    return add_surface(md, &s, err);
}

/* The unit sphere's net scaled by diag(a, b, c): the homogeneous points (w x, w y, w z, w) map
 * to (w a x, w b y, w c z, w), so S(u, v) is the scaled sphere exactly. */
static gs_status n_ellipsoid(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    gs_nurbs_surface s;
    gs_status st;
    int k, n;
    gs_nurbs_surface_init(&s);
    if ((st = gs_nurbs_surface_sphere(&s, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1.0, err)))
        return st;
    n = s.ncp_u * s.ncp_v;
    for (k = 0; k < n; k++) {
        s.cpw[4 * k + 0] *= p->val[0];
        s.cpw[4 * k + 1] *= p->val[1];
        s.cpw[4 * k + 2] *= p->val[2];
    }
    return add_surface(md, &s, err);
}

static gs_status n_plate(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    double a = 0.5 * p->val[0], b = 0.5 * p->val[1];
    return add_bilinear(md, gs_v3(-a, -b, 0), gs_v3(a, -b, 0), gs_v3(-a, b, 0), gs_v3(a, b, 0), err);
}

static gs_status n_disc(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    return add_disc(md, p->val[0], 0, 1, err);
}

static gs_status n_cylinder(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    double r = p->val[0], h = 0.5 * p->val[1];
    gs_nurbs_surface s;
    gs_status st;
    gs_nurbs_surface_init(&s);
    if ((st = gs_nurbs_surface_cylinder(&s, gs_v3(0, 0, -h), gs_v3(0, 0, 2 * h), r, err)) ||
        (st = add_surface(md, &s, err)))
        return st;
    if ((st = add_disc(md, r, h, 1, err)))
        return st;
    return add_disc(md, r, -h, -1, err);
}

/* Faces in y = 0 (0 <= x <= b, normal +y) and x = 0 (0 <= y <= b, normal +x), |z| <= a/2; the second
 * turned to the opening angle about z. */
static gs_status n_dihedral(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    double b = p->val[1], h = 0.5 * p->val[0], c, sn;
    gs_status st;
    if (!(p->val[2] < 180))
        return gs_err_set(err, GS_ERR_ARG, "target '%s': angle must be below 180 degrees, got %g", p->spec, p->val[2]);
    gs_dihedral_dir(p->val[2], &c, &sn);
    /* u along z, v along x: z x x = +y */
    if ((st = add_bilinear(md, gs_v3(0, 0, -h), gs_v3(0, 0, h), gs_v3(b, 0, -h), gs_v3(b, 0, h), err)))
        return st;
    /* u along d = (cos angle, sin angle, 0), v along z: d x z = (sin, -cos, 0) (+x at 90 degrees) */
    return add_bilinear(md, gs_v3(0, 0, -h), gs_v3(b * c, b * sn, -h), gs_v3(0, 0, h), gs_v3(b * c, b * sn, h), err);
}

/* Faces in z = 0 (normal +z), x = 0 (+x), y = 0 (+y) in the octant x, y, z >= 0. */
static gs_status n_trihedral(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    double a = p->val[0];
    gs_vec3 o = gs_v3(0, 0, 0), X = gs_v3(a, 0, 0), Y = gs_v3(0, a, 0), Z = gs_v3(0, 0, a);
    gs_status st;
    if (strcmp(p->txt[1], "square") == 0) {
        if ((st = add_bilinear(md, o, X, Y, gs_v3(a, a, 0), err)) ||
            (st = add_bilinear(md, o, Y, Z, gs_v3(0, a, a), err)))
            return st;
        return add_bilinear(md, o, Z, X, gs_v3(a, 0, a), err);
    }
    if ((st = add_triangle(md, o, X, Y, err)) || (st = add_triangle(md, o, Y, Z, err)))
        return st;
    return add_triangle(md, o, Z, X, err);
}

/*
 * PURPOSE  EMCC ogive: tips at x = +-L/2 on the x axis, rho(x) = sqrt(R^2 - x^2) - (R - r).
 * METHOD   The profile is the arc of the circle of radius R about (0, -(R - r), 0) in the xy
 *          plane, centre + R (cos t Y + sin t X) with X = (1,0,0), Y = (0,1,0), t from -t0 to t0,
 *          sin t0 = L / (2 R); it runs along +x, so the revolution about +x has the outward
 *          normal.  The arc's end points are set to the tips exactly (they differ by rounding),
 *          which makes both tips poles of the revolved surface.
 */
static gs_status n_ogive(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err)
{
    double L = p->val[0], r = p->val[1], R, t0, w;
    gs_nurbs_curve arc;
    gs_nurbs_surface s;
    gs_status st;
    if (!(r < 0.5 * L))
        return gs_err_set(err, GS_ERR_ARG,
                          "target '%s': radius must be less than length/2 (an arc through both tips), got %g m for "
                          "length %g m",
                          p->spec, r, L);
    R = (0.25 * L * L + r * r) / (2 * r);
    t0 = asin(0.5 * L / R);
    gs_nurbs_curve_init(&arc);
    gs_nurbs_surface_init(&s);
    if ((st = gs_nurbs_curve_arc(&arc, gs_v3(0, -(R - r), 0), gs_v3(0, 1, 0), gs_v3(1, 0, 0), R, -t0, t0, err)))
        return st;
    gs_nurbs_curve_get_point(&arc, 0, &w);
    gs_nurbs_curve_set_point(&arc, 0, gs_v3(-0.5 * L, 0, 0), w);
    gs_nurbs_curve_get_point(&arc, arc.ncp - 1, &w);
    gs_nurbs_curve_set_point(&arc, arc.ncp - 1, gs_v3(0.5 * L, 0, 0), w);
    st = gs_nurbs_surface_revolve(&s, &arc, gs_v3(0, 0, 0), gs_v3(1, 0, 0), 2 * GS_PI, err);
    gs_nurbs_curve_release(&arc);
    if (st)
        return st;
    return add_surface(md, &s, err);
}

typedef gs_status (*nurbs_builder)(const gs_target_spec *p, gs_nurbs_model *md, gs_err *err);

static const struct {
    const char *name;
    nurbs_builder build;
} nurbs_builders[] = {{"sphere", n_sphere},       {"plate", n_plate},         {"disc", n_disc},
                      {"cylinder", n_cylinder},   {"ellipsoid", n_ellipsoid}, {"dihedral", n_dihedral},
                      {"trihedral", n_trihedral}, {"ogive", n_ogive}};

gs_status gs_target_build_nurbs(const char *spec, gs_nurbs_model *md, gs_err *err)
{
    gs_target_spec ps;
    gs_nurbs_model out;
    gs_err local;
    gs_status st;
    size_t i;

    if ((st = gs_target_spec_parse(spec, &ps, err)))
        return st;
    for (i = 0; i < sizeof nurbs_builders / sizeof *nurbs_builders; i++)
        if (strcmp(nurbs_builders[i].name, ps.target->name) == 0)
            break;
    if (i == sizeof nurbs_builders / sizeof *nurbs_builders)
        return gs_err_set(err, GS_ERR_ARG, "target '%s': %s has no NURBS form (repr=nurbs: " GS_TARGETS_NURBS_LIST ")",
                          spec, ps.target->name);
    gs_nurbs_model_init(&out);
    local.msg[0] = '\0';
    if ((st = nurbs_builders[i].build(&ps, &out, &local))) {
        gs_nurbs_model_release(&out);
        if (strncmp(local.msg, "target '", 8) == 0)
            return gs_err_set(err, st, "%s", local.msg);
        return gs_err_set(err, st, "target '%s': %s", spec, local.msg[0] ? local.msg : "could not be built");
    }
    gs_nurbs_model_release(md);
    *md = out;
    return GS_OK;
}
