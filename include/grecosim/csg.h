/*
 * Constructive solid geometry of closed NURBS solids (the source thesis's 2.2.5), with trimming
 * curves from the surface/surface intersection (ssi.h) at a stated tolerance: src/geom/csg.c,
 * docs/modelling.md.
 *
 * What is supported: solids whose faces are untrimmed, and whose faces meet along closed
 * intersection loops that lie inside both faces' parameter domains (crossing no seam, pole or side)
 * and do not nest; every face piece is classified inside or outside the other solid by the
 * winding number of that solid's tessellation at a point of the piece.  Anything else is refused
 * with GS_ERR_ARG naming the reason (an open shell, a trimmed face, an intersection curve that
 * runs to a face's boundary or through a seam, a tangency, coincident surfaces, nested loops).
 */
#ifndef GRECOSIM_CSG_H
#define GRECOSIM_CSG_H

#include "grecosim/nurbs_model.h"

typedef enum gs_csg_op { GS_CSG_UNION = 0, GS_CSG_DIFFERENCE, GS_CSG_INTERSECTION } gs_csg_op;

typedef struct gs_csg_report {
    int loops;           /* intersection loops found */
    size_t loop_points;  /* their interpolation points, all loops */
    double eps_m;        /* the SSI tolerance used */
    double max_err_m;    /* the largest measured distance of a loop from the true intersection */
    int faces_in, faces_out; /* face pieces before classification, and kept */
} gs_csg_report;

/* out = a op b (out init'ed or holding a model; replaced on success).  eps_m: the intersection
 * tolerance (> 0).  rep may be NULL.  GS_ERR_ARG for the unsupported cases above, GS_ERR_NOMEM. */
gs_status gs_csg(const gs_nurbs_model *a, const gs_nurbs_model *b, gs_csg_op op, double eps_m, gs_nurbs_model *out,
                 gs_csg_report *rep, gs_err *err);

/* "union", "difference", "intersection": 0 and *op, or -1. */
int gs_csg_op_parse(const char *name, gs_csg_op *op);

#endif
