/*
 * Surface/surface intersection with a guaranteed tolerance (Olivencia and Quiroz; REFERENCES
 * section 7; docs/intersection.md): seeds from a grid on both surfaces refined by minimum-norm
 * Newton; per connected component a constant-step marching from the global curvature bound
 * K1 = (|k^a| + |k^b|)/c (stage 1, a polygon within eps_c of the curve); then, from that dense
 * polygon, an adaptive linear or an adaptive cubic Bezier interpolant within eps - eps_c of it
 * (stage 2), so within eps of the curve.  Every component's interpolant is then measured
 * against the true curve (samples projected onto the intersection by Newton on both surfaces);
 * a component that measures over eps is rebuilt with both tolerances scaled by
 * 0.7 eps / measured (at least halved), and one that still does after GS_SSI_REFINEMENTS
 * rebuilds is returned with within_eps = 0 (never silently).
 *
 * Tangential points (sine of the normals' angle below GS_SSI_SIN_TANGENT, where K1 is
 * unbounded and no step can be guaranteed) end a branch: the point is located (the sine's
 * minimum along the curve), reported in the result, and the other branches go on.  Open
 * branches also end at the surfaces' boundaries (the domain of an infinite cylinder or plane is
 * first clipped to the other surface's bounding box, or to a box around both when both are
 * infinite).
 *
 * Units: metres; tolerances are distances in metres.  Ownership: gs_ssi fills an init'ed
 * result; gs_ssi_result_release frees it.
 */
#ifndef GRECOSIM_SSI_H
#define GRECOSIM_SSI_H

#include "grecosim/surface.h"

#define GS_SSI_SIN_TANGENT 0.01   /* sine of the normals' angle below which a point is tangential */
#define GS_SSI_MAX_POINTS 3000000 /* stage-1 points allowed per component */
#define GS_SSI_DEFAULT_GRID 48    /* seed grid per parameter direction */
#define GS_SSI_REFINEMENTS 3      /* rebuilds with smaller tolerances when a measurement exceeds eps */

typedef enum gs_ssi_method {
    GS_SSI_LINEAR = 0,      /* the constant-step polygon itself, at tolerance eps */
    GS_SSI_ADAPTIVE_LINEAR, /* chords with steps sqrt(8 (eps - eps_c) / k_i) */
    GS_SSI_CUBIC            /* cubic Bezier with steps ((384/3)(eps - eps_c) / |c''''|_i)^(1/4) */
} gs_ssi_method;

typedef enum gs_ssi_end {
    GS_SSI_END_CLOSED = 0, /* no end: a closed loop */
    GS_SSI_END_BOUNDARY,   /* ran to a boundary of a surface's domain */
    GS_SSI_END_TANGENT,    /* stopped at a tangential point (reported in the result) */
    GS_SSI_END_FAIL        /* Newton-Raphson found no next point even with 1/2^30 of the step */
} gs_ssi_end;

typedef struct gs_ssi_opts {
    double eps_m;   /* tolerance, m (> 0) */
    double eps_c_m; /* stage-1 tolerance, 0 < eps_c < eps; 0: eps / 10 (LINEAR: stage 1 at eps) */
    gs_ssi_method method;
    int seed_grid; /* seed grid samples per direction; 0: GS_SSI_DEFAULT_GRID */
} gs_ssi_opts;

typedef struct gs_ssi_component {
    int closed;            /* 1: a loop (pts[npts-1] == pts[0]) */
    gs_ssi_end end0, end1; /* open: what ended it at its first and at its last point */
    size_t npts;           /* points stored, closed loops repeating the first at the end */
    gs_vec3 *pts;          /* interpolation points, on both surfaces, in order along the curve */
    gs_vec3 *ctrl;         /* CUBIC: 2 (npts - 1) inner control points, segment i's b1, b2 at
                              2i, 2i + 1; NULL otherwise */
    size_t ndense;         /* stage-1 points (closed: counting the first once) */
    double c_min;          /* c: the bound on the sine of the normals' angle used */
    double k1_bound;       /* K1 = (kmax_a + kmax_b) / c, 1/m */
    double step_m;         /* the constant arc step L of stage 1, m */
    double length_m;       /* length of the interpolant, m */
    double max_err_m;      /* measured maximum distance of the interpolant from the curve, m */
    double dense_err_m;    /* measured maximum distance of the stage-1 polygon from the curve, m */
    double min_sin;        /* smallest sine of the normals' angle at the stage-1 points */
    int within_eps;        /* 1 if max_err_m <= eps */
    int refinements;       /* rebuilds with smaller tolerances that the measurement asked for */
} gs_ssi_component;

typedef struct gs_ssi_result {
    size_t ncomp;
    gs_ssi_component *comp;
    size_t ntangent;
    gs_vec3 *tangent;      /* tangential points, distinct (merged within 1e-3 of the size) */
    double *tangent_sin;   /* sine of the normals' angle there (0 at an exact tangency) */
    double eps_m, eps_c_m; /* the tolerances used */
    gs_ssi_method method;
    double kmax_a, kmax_b; /* the surfaces' curvature bounds, 1/m */
    size_t nseeds;         /* seed points found */
} gs_ssi_result;

void gs_ssi_result_init(gs_ssi_result *r);
void gs_ssi_result_release(gs_ssi_result *r);

/* Intersect a and b (copied; unbounded ones clipped as above).  GS_ERR_ARG for a bad tolerance,
 * GS_ERR_RANGE when a component would need more than GS_SSI_MAX_POINTS stage-1 points,
 * GS_ERR_NOMEM.  On failure *res is left empty. */
gs_status gs_ssi(const gs_surface *a, const gs_surface *b, const gs_ssi_opts *opts, gs_ssi_result *res, gs_err *err);

/* Number of distinct interpolation points of a component (closed: npts - 1). */
size_t gs_ssi_component_points(const gs_ssi_component *c);

/* Method names "linear", "adaptive-linear", "cubic": 0 and *m set, or -1. */
int gs_ssi_method_parse(const char *name, gs_ssi_method *m);
const char *gs_ssi_method_name(gs_ssi_method m);
const char *gs_ssi_end_name(gs_ssi_end e);

#endif
