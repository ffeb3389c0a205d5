/*
 * Sweeps and parameter objects as NURBS (the source thesis's sections 2.2.1 and 2.2.2): extrusion,
 * ruled surfaces, skinning (lofting) through cross-sections, general sweep of a profile along a
 * path with a rotation-minimising frame, planar caps, and the box.  Revolution is
 * gs_nurbs_surface_revolve (nurbs.h).  Which of these are exact and how the others are measured:
 * docs/modelling.md.  Outputs follow nurbs.h's ownership rules (replaced only on success).
 */
#ifndef GRECOSIM_NURBS_SWEEP_H
#define GRECOSIM_NURBS_SWEEP_H

#include "grecosim/nurbs_model.h"

/* Extrusion S(u, v) = profile(u) + v dir, v in [0, 1]: degrees (p, 1); exact. */
gs_status gs_nurbs_surface_extrude(gs_nurbs_surface *s, const gs_nurbs_curve *profile, gs_vec3 dir,
                                   gs_err *err);

/* Make n curves compatible: the same degree, the same knot vector on [0, 1] (each curve's domain
 * mapped linearly onto [0, 1], knots clamped at both ends, then every curve gets the union of
 * all knots by knot insertion; exact).  out[k] receives curve k (init'ed or holding a curve).
 * Curves of different degrees are GS_ERR_ARG (degree elevation is not implemented). */
gs_status gs_nurbs_curves_compatible(int n, const gs_nurbs_curve *in, gs_nurbs_curve *out,
                                     gs_err *err);

/* Ruled surface S(u, v) = (1 - v) c0(u) + v c1(u) (on homogeneous points, as The NURBS Book
 * 8.4): the two curves made compatible first; degrees (p, 1); exact. */
gs_status gs_nurbs_surface_ruled(gs_nurbs_surface *s, const gs_nurbs_curve *c0,
                                 const gs_nurbs_curve *c1, gs_err *err);

/* Skinning: a surface through n >= 2 cross-sections (made compatible, u their parameter) that
 * interpolates them in v at parameters from the average chord length between corresponding
 * control points, with averaged knots, degree q = min(degree_v, n - 1) (The NURBS Book 10.3,
 * 9.2.1); v in [0, 1], section k at v_k (returned in v_at if not NULL, n values).  Exact at the
 * sections; between them it is the interpolant.  Homogeneous points are interpolated, so
 * rational sections work as long as the interpolated weights stay positive (else GS_ERR_ARG). */
gs_status gs_nurbs_surface_skin(gs_nurbs_surface *s, int n, const gs_nurbs_curve *sections,
                                int degree_v, double *v_at, gs_err *err);

/* A rotation-minimising frame along a path at parameter t: origin the path point, tangent t,
 * r and s = t x r spanning the normal plane. */
typedef struct gs_sweep_frame {
    gs_vec3 origin, t, r, s;
} gs_sweep_frame;

/* Rotation-minimising frames at nst parameters spread uniformly over the path's domain (the
 * first at its start, the last at its end), by the double reflection method (Wang, Juttler,
 * Zheng and Liu, ACM TOG 27(1), 2008) on `sub` sub-steps between stations.  r0 is the frame's
 * r at the start (projected onto the normal plane; GS_ERR_ARG if along the tangent). */
gs_status gs_sweep_frames(const gs_nurbs_curve *path, gs_vec3 r0, int nst, int sub,
                          gs_sweep_frame *frames, gs_err *err);

/* General sweep: profile (in local coordinates: x along r, y along s, z along t) placed in the
 * rotation-minimising frame at nst >= 2 stations along path, then skinned with degree_v (the
 * stations at v = the path's parameters mapped to [0, 1]).  Exact where the profile moves by a
 * translation (a straight path); otherwise the skinning interpolant between stations, whose
 * deviation falls as the stations' spacing to the power degree_v + 1 (docs/modelling.md). */
gs_status gs_nurbs_surface_sweep(gs_nurbs_surface *s, const gs_nurbs_curve *profile,
                                 const gs_nurbs_curve *path, gs_vec3 r0, int nst, int degree_v,
                                 gs_err *err);

/* Planar cap of a closed planar loop of ncurves curves (head to tail, in space): a bilinear plane
 * patch over the loop's box in its plane, trimmed by the loop mapped into its parameter space
 * (an affine map of the control points: exact).  The face's outward normal is the side of the
 * plane `outward` points to.  GS_ERR_ARG if the loop is not closed or not planar to 1e-9 of its
 * size, or outward lies in the plane.  *f init'ed or holding a face. */
gs_status gs_nurbs_face_cap(gs_nurbs_face *f, int ncurves, const gs_nurbs_curve *loop,
                            gs_vec3 outward, gs_err *err);

/* Append the six faces of the box [-a/2, a/2] x [-b/2, b/2] x [-c/2, c/2] (bilinear patches,
 * outward normals, material mat) to md. */
gs_status gs_nurbs_model_add_box(gs_nurbs_model *md, double a, double b, double c, int mat,
                                 gs_err *err);

/* Append one face per profile curve, each revolved by a full turn about the axis through
 * axis_point along axis_dir (gs_nurbs_surface_revolve), material mat.  A profile chained head to
 * tail and run in one sense gives consistently oriented faces whose shared rims are the same
 * circles (the tessellator closes them watertight); ends on the axis are poles. */
gs_status gs_nurbs_model_add_revolved(gs_nurbs_model *md, int n, const gs_nurbs_curve *profile,
                                      gs_vec3 axis_point, gs_vec3 axis_dir, int mat, gs_err *err);

/* R = Rz(rz) Ry(ry) Rx(rx): rotations in degrees about the fixed x, then y, then z axes,
 * right-handed; multiples of 90 degrees exact (the placement keys of targets and model files). */
void gs_rotation_xyz_deg(double rx_deg, double ry_deg, double rz_deg, double R[3][3]);

/* Apply p' = R p + t to every control point of the model (R a rotation: exact on the
 * homogeneous points). */
void gs_nurbs_model_transform(gs_nurbs_model *md, const double R[3][3], gs_vec3 t);

#endif
