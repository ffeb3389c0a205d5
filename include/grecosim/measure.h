/*
 * Geometric measures of a target (src/geom/measure.c), each with a stated error bound, for the
 * optimiser's constraints (docs/optimisation.md, "Constraints").
 *
 * On a mesh (a tessellation whose every point lies within chord_m of the true surface, as the
 * built-in targets and the NURBS tessellator guarantee; chord_m = mesh->chord_m):
 *   volume  = (1/3) sum over triangles of p0 . ((p1 - p0) x (p2 - p0)) / 2 (divergence theorem;
 *             closed, outward-wound mesh); bound: area * chord_m (the true surface lies within
 *             the shell of thickness chord_m about the triangles);
 *   area    = sum of the triangle areas; bound: 2 chord_m kmax area, kmax the largest curvature
 *             estimated from the vertex normals (angle between the normals of an edge's ends over
 *             its length) -- an estimate, exact to first order for an inscribed tessellation;
 *   extent  = max - min of the vertices along an axis; bound: 2 chord_m (a true extreme point is
 *             within chord_m of a triangle);
 *   depth   = signed distance of a point to the surface, positive inside (even-odd rule along a
 *             ray); bound chord_m;
 *   gap     = distance between two meshes (vertex-to-triangle, both ways), negative (minus the
 *             deepest vertex's distance) where one's vertices lie inside the other; bound
 *             chord_a + chord_b + the longest edge of either.
 * On a NURBS model of untrimmed faces (the exact surface), volume and area by Gauss-Legendre
 * quadrature on every non-empty knot span, at GS_MEASURE_GAUSS and twice as many points; the
 * bound is the difference of the two (the error of the coarser, an over-estimate of the finer's).
 */
#ifndef GRECOSIM_MEASURE_H
#define GRECOSIM_MEASURE_H

#include "grecosim/mesh.h"
#include "grecosim/nurbs_model.h"

#define GS_MEASURE_GAUSS 8 /* Gauss points per knot span and direction (the coarse rule) */

typedef struct gs_measure {
    double value; /* m^3, m^2 or m */
    double bound; /* stated absolute error bound, same unit */
} gs_measure;

gs_measure gs_mesh_volume(const gs_mesh *m);
gs_measure gs_mesh_area(const gs_mesh *m);
/* axis 0, 1, 2 = x, y, z. */
gs_measure gs_mesh_extent(const gs_mesh *m, int axis);
gs_measure gs_mesh_point_depth(const gs_mesh *m, gs_vec3 p);
gs_measure gs_mesh_gap(const gs_mesh *a, const gs_mesh *b);

/* Volume (signed by the faces' outward orientation) and area of a NURBS model whose faces are
 * all untrimmed.  GS_ERR_ARG naming the face for a trimmed one (measure its tessellation). */
gs_status gs_nurbs_model_volume_area(const gs_nurbs_model *md, gs_measure *vol, gs_measure *area, gs_err *err);
/* Their derivatives with respect to the Euclidean control point (i, j) of face f (weight held),
 * by the same quadrature: dvol[k], darea[k] = d/dP_k, k = x, y, z.  GS_ERR_ARG for a bad index or a
 * trimmed face. */
gs_status gs_nurbs_face_volume_area_grad(const gs_nurbs_face *f, int i, int j, double dvol[3], double darea[3],
                                         gs_err *err);

#endif
