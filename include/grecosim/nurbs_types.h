/*
 * The parametric curve and surface types of the source thesis's appendix 2A (Hermite, Bezier,
 * uniform and non-uniform B-splines, NURBS, Catmull-Rom, beta-splines) and their exact conversion
 * to the NURBS of nurbs.h.  All are piecewise polynomial (NURBS: piecewise rational), so every
 * conversion is exact up to rounding: a linear map of the input points onto B-spline control
 * points, with a knot vector that depends only on the type and the number of points.  The
 * formulas, parametrisations and measured errors are in docs/modelling.md.
 *
 * Parametrisation of the result (u is the NURBS parameter):
 *   HERMITE         n >= 2 nodes; input 2n vectors P0, T0, P1, T1, ... (point, tangent dC/du);
 *                   n - 1 cubic segments, segment i on u in [i, i + 1]; C1.
 *   BEZIER          n >= 2 points, degree n - 1, u in [0, 1].
 *   BSPLINE_UNIFORM n >= degree + 1 points, knots t_i = i - degree (i = 0 .. n + degree),
 *                   unclamped; u in [0, n - degree], one polynomial piece per unit.
 *   BSPLINE         n points, the given n + degree + 1 knots (clamped or not), weights 1.
 *   NURBS           as BSPLINE with weights.
 *   CATMULL_ROM     n >= 4 points; n - 3 cubic segments, segment i from P(i+1) to P(i+2) on
 *                   u in [i, i + 1], tangents (P(i+2) - P(i)) / 2 (the uniform spline); C1.
 *   BETA            n >= 4 points; uniform cubic beta-spline (Barsky) with bias beta1 > 0 and
 *                   tension beta2 >= 0; n - 3 segments, segment i uses P(i) .. P(i+3) on
 *                   u in [i, i + 1]; G2 (C2 when beta1 = 1, beta2 = 0: the uniform cubic
 *                   B-spline).
 * Segments of HERMITE, CATMULL_ROM and BETA become Bezier segments (interior knots of
 * multiplicity 3); their joint points are computed once, so the NURBS is exactly continuous.
 * Weights (one per input point) are allowed for BEZIER, BSPLINE_UNIFORM, BSPLINE and NURBS
 * (the rational form of each: the map applies to the homogeneous points).
 *
 * A tensor-product surface takes one definition per direction and an nin_u x nin_v net of input
 * vectors, u fastest; for HERMITE in a direction the input index alternates node value and its
 * derivative in that direction, so a bicubic Hermite net holds P, P_u, P_v, P_uv per node.
 */
#ifndef GRECOSIM_NURBS_TYPES_H
#define GRECOSIM_NURBS_TYPES_H

#include "grecosim/nurbs.h"

typedef enum gs_curve_type {
    GS_CURVE_HERMITE = 0,
    GS_CURVE_BEZIER,
    GS_CURVE_BSPLINE_UNIFORM,
    GS_CURVE_BSPLINE,
    GS_CURVE_NURBS,
    GS_CURVE_CATMULL_ROM,
    GS_CURVE_BETA,
    GS_CURVE_NTYPES
} gs_curve_type;

typedef struct gs_curve_def {
    gs_curve_type type;
    int n;                /* number of nodes (HERMITE) or control points (the others) */
    int degree;           /* BSPLINE_UNIFORM, BSPLINE, NURBS: the degree; ignored otherwise */
    const double *knots;  /* BSPLINE, NURBS: n + degree + 1 knots; ignored otherwise */
    double beta1, beta2;  /* BETA: bias (> 0) and tension (>= 0) */
} gs_curve_def;

/* Name of a type as in model files ("hermite", "bezier", "uniform-bspline", "bspline", "nurbs",
 * "catmull-rom", "beta"); gs_curve_type_parse gives GS_CURVE_NTYPES for an unknown name. */
const char *gs_curve_type_name(gs_curve_type t);
gs_curve_type gs_curve_type_parse(const char *name);

/* Number of input vectors the definition takes (2n for HERMITE, n otherwise). */
int gs_curve_def_inputs(const gs_curve_def *d);

/* Convert to an exact NURBS curve.  in holds gs_curve_def_inputs(d) vectors; weights NULL (all 1)
 * or one per input (types listed above).  GS_ERR_ARG naming the problem (too few points, bad
 * degree, knots, beta1 <= 0, beta2 < 0, weights on a type without them); *out as nurbs.h. */
gs_status gs_curve_def_to_nurbs(const gs_curve_def *d, const gs_vec3 *in, const double *weights,
                                gs_nurbs_curve *out, gs_err *err);

/* Tensor-product surface of du (u) and dv (v): in holds inputs(du) x inputs(dv) vectors, u
 * fastest; weights NULL or one per input (both directions must allow weights). */
gs_status gs_surface_def_to_nurbs(const gs_curve_def *du, const gs_curve_def *dv,
                                  const gs_vec3 *in, const double *weights,
                                  gs_nurbs_surface *out, gs_err *err);

#endif
