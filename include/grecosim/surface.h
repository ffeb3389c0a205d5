/*
 * Parametric surfaces behind one interface: NURBS (a view of a gs_nurbs_surface, evaluated by
 * nurbs.h) and the analytic surfaces of the built-in shapes (sphere, ellipsoid, cylinder, torus,
 * plane), with derivatives up to third order, unit normal, principal curvatures, domain,
 * periodicity and a global bound on the principal curvatures.  Used by the surface/surface
 * intersection (ssi.h).
 *
 * Parametrisations (frame ex, ey, ez orthonormal, right-handed; lengths in metres, parameters
 * in radians for the angles):
 *   ellipsoid  S = c + a cos v cos u ex + b cos v sin u ey + c sin v ez, u in [0, 2 pi) periodic,
 *              v in [-pi/2, pi/2] (poles, degenerate, at v = +-pi/2); the sphere is a = b = c = r.
 *   cylinder   S = c + r cos u ex + r sin u ey + v ez, u periodic, v in [v_min, v_max] (infinite
 *              until a domain is set with gs_surface_set_domain).
 *   torus      S = c + (R + r cos v)(cos u ex + sin u ey) + r sin v ez, u and v periodic.
 *   plane      S = d n + u ex + v ey (ez = n unit), u, v in a rectangle (infinite until set).
 * The normal is unit(S_u x S_v) (outward for the closed shapes).  Principal curvatures use the
 * sign convention of nurbs.h (k = -II/I, +1/r on an outward sphere).
 *
 * Ownership: a gs_surface is a plain value (copy it freely); a NURBS surface is referenced, not
 * copied, and must outlive every gs_surface made from it.
 */
#ifndef GRECOSIM_SURFACE_H
#define GRECOSIM_SURFACE_H

#include "grecosim/common.h"
#include "grecosim/nurbs.h"

typedef enum gs_surface_kind {
    GS_SURF_NURBS = 0,
    GS_SURF_ELLIPSOID, /* the sphere too */
    GS_SURF_CYLINDER,
    GS_SURF_TORUS,
    GS_SURF_PLANE
} gs_surface_kind;

typedef struct gs_surface {
    gs_surface_kind kind;
    const gs_nurbs_surface *nurbs;     /* GS_SURF_NURBS: the surface (checked), not owned */
    gs_vec3 centre;                    /* analytic: centre (plane: the point d n), m */
    gs_vec3 ex, ey, ez;                /* analytic: orthonormal frame; ez the axis / pole / normal */
    double ra, rb, rc;                 /* ellipsoid semi-axes along ex, ey, ez (m); cylinder: ra = r;
                                          torus: ra = R (major), rb = r (minor) */
    double u_min, u_max, v_min, v_max; /* parameter domain (may be infinite: cylinder v, plane) */
    int periodic_u, periodic_v;        /* 1: the parameter wraps with period u_max - u_min */
    double kmax;                       /* bound on |k1|, |k2| over the domain, 1/m (NURBS: sampled,
                                          see gs_surface_nurbs) */
} gs_surface;

/* Constructors.  GS_ERR_ARG for a non-positive size, a zero axis or normal, torus r >= R. */
gs_status gs_surface_ellipsoid(gs_surface *s, gs_vec3 centre, double a, double b, double c, gs_err *err);
gs_status gs_surface_sphere(gs_surface *s, gs_vec3 centre, double r, gs_err *err);
gs_status gs_surface_cylinder(gs_surface *s, gs_vec3 centre, gs_vec3 axis, double r, gs_err *err);
gs_status gs_surface_torus(gs_surface *s, gs_vec3 centre, gs_vec3 axis, double major_r, double minor_r, gs_err *err);
/* The plane n . x = d (n need not be unit; the equation is scaled with it). */
gs_status gs_surface_plane(gs_surface *s, gs_vec3 n, double d, gs_err *err);
/* A view of ns (checked with gs_nurbs_surface_check).  kmax is the largest |k1|, |k2| found on a
 * 65 x 65 grid of the domain, each grid maximum refined on a 9 x 9 grid of its cells, times
 * GS_SURFACE_KMAX_MARGIN: an estimate, not a proof (the intersection verifies its result). */
#define GS_SURFACE_KMAX_MARGIN 1.05
gs_status gs_surface_nurbs(gs_surface *s, const gs_nurbs_surface *ns, gs_err *err);

/* Parse a built-in spec (keys in metres, centres default to the origin):
 *   sphere:r=,cx=,cy=,cz=            cylinder:r=,cx=,cy=,cz=,ax=,ay=,az= (axis default z)
 *   torus:R=,r=,cx=,cy=,cz=,ax=,ay=,az=   plane:nx=,ny=,nz=,d=   ellipsoid:a=,b=,c=,cx=,cy=,cz=
 * r (R, a, b, c; plane: the normal) required.  GS_ERR_ARG naming the spec and the problem. */
gs_status gs_surface_parse(const char *spec, gs_surface *s, gs_err *err);

/* Restrict the domain to [u0, u1] x [v0, v1] (the periodic directions keep their period). */
void gs_surface_set_domain(gs_surface *s, double u0, double u1, double v0, double v1);
/* 1 if the domain is finite in both directions. */
int gs_surface_bounded(const gs_surface *s);
/* Axis-aligned bounding box of the surface over its domain (exact for the analytic shapes, of
 * the control points for NURBS); +-INFINITY in the unbounded directions. */
void gs_surface_bbox(const gs_surface *s, gs_vec3 *lo, gs_vec3 *hi);
/* Ellipsoid: re-parametrise with the pole axis along its semi-axis nearest to dir (0, 1 or 2 =
 * ex, ey, ez of the original frame are cycled); a no-op for the other kinds. */
void gs_surface_set_pole_axis(gs_surface *s, gs_vec3 dir);

/* skl[k][l] = d^(k+l) S / du^k dv^l at (u, v) for k + l <= nder (0..3), others zero. */
void gs_surface_derivs(const gs_surface *s, double u, double v, int nder, gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM]);
gs_vec3 gs_surface_point(const gs_surface *s, double u, double v);
/* Unit normal unit(S_u x S_v).  GS_ERR_RANGE at a degenerate point (normal (0,0,0)). */
gs_status gs_surface_normal(const gs_surface *s, double u, double v, gs_vec3 *normal, gs_err *err);
/* Principal curvatures k1 >= k2 (1/m).  GS_ERR_RANGE at a degenerate point. */
gs_status gs_surface_curvatures(const gs_surface *s, double u, double v, double *k1, double *k2, gs_err *err);
/* Wrap the periodic parameters into [min, max). */
void gs_surface_wrap(const gs_surface *s, double *u, double *v);

#endif
