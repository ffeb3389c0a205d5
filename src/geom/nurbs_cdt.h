/*
 * Internal to the library (not installed): a constrained Delaunay triangulation in the plane,
 * used by the tessellator (nurbs_tess.c) to triangulate a trimmed face's region in (scaled)
 * parameter space.  Implemented in nurbs_trim.c.
 *
 * Incremental Delaunay (Lawson: insert, then flip edges that fail the in-circle test) inside a
 * large enclosing triangle; constraint segments by Sloan's method (flip the edges crossing the
 * segment until it appears, then restore the Delaunay property away from it); inside/outside
 * by the even-odd rule: a flood fill from the enclosing triangle that toggles at every
 * constraint edge.  Points inserted after classification (refinement) inherit the side of the
 * triangle they split; flips never cross a constraint, so sides stay right.
 *
 * Vertices 0, 1, 2 are the enclosing triangle's; the caller's points get ids from 3 on, in the
 * order inserted (a duplicate of an existing point returns that point's id).
 */
#ifndef GRECOSIM_GEOM_NURBS_CDT_H
#define GRECOSIM_GEOM_NURBS_CDT_H

#include "grecosim/common.h"

typedef struct cdt_tri {
    int v[3];              /* vertex ids, counter-clockwise */
    int nb[3];             /* neighbour across the edge opposite v[i], -1 if none */
    unsigned char con[3];  /* 1: the edge opposite v[i] is a constraint */
    unsigned char inside;  /* 1: in the region (after cdt_classify) */
    unsigned char dirty;   /* 1: written since the caller last cleared it */
} cdt_tri;

typedef struct cdt {
    double (*xy)[2];       /* vertex coordinates */
    int nv, capv;
    cdt_tri *t;
    int nt, capt;
    int *vt;               /* a triangle holding each vertex */
    int last;              /* the triangle a point location starts from */
    double eps;            /* coincidence distance: 1e-12 of the box */
    long long work;        /* point-location steps, scanned triangles and flips so far */
    long long work_max;    /* 0: no bound; else cdt_insert and cdt_constrain give GS_ERR_RANGE
                              once work passes it (a degenerate input made the work quadratic) */
} cdt;

/* An empty triangulation enclosing the box [x0, x1] x [y0, y1]. */
gs_status cdt_init(cdt *c, double x0, double y0, double x1, double y1);
void cdt_free(cdt *c);
/* Insert (x, y) (inside the box); *id its vertex id.  GS_ERR_NOMEM, GS_ERR_INTERNAL, GS_ERR_RANGE
 * (work_max passed). */
gs_status cdt_insert(cdt *c, double x, double y, int *id);
/* Force the segment a-b into the triangulation as a constraint.  A vertex lying on the segment
 * splits it.  GS_ERR_ARG if it crosses another constraint (intersecting loops). */
gs_status cdt_constrain(cdt *c, int a, int b);
/* Mark triangles inside (even-odd over the constraints); triangles with an enclosing vertex are
 * outside. */
gs_status cdt_classify(cdt *c);

/* Flip the edge opposite v[j] of triangle t if it is not a constraint and the quadrilateral
 * is strictly convex (both triangles become dirty).  Returns 1 if flipped. */
int cdt_flip(cdt *c, int t, int j);

/* Twice the signed area of (a, b, p): > 0 when p is left of a -> b. */
double cdt_orient(const double *a, const double *b, const double *p);

#endif
