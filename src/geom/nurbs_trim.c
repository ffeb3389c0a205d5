/*
 * Trimmed faces (see include/grecosim/nurbs_model.h): point-in-region classification against
 * the trimming loops, exact to the curves (not to a sampled polygon).  The loops' sampling to a
 * chordal tolerance and the triangulation of the trimmed region are in nurbs_tess.c, which uses
 * its own sampled polygons so that classification and triangulation agree.
 *
 * Method: even-odd rule over all loops with the ray from (u, v) towards +u.  Each curve is
 * handled by recursive subdivision (gs_nurbs_curve_split, The NURBS Book A5.1 knot insertion)
 * using the convex hull property of a NURBS curve with positive weights: a piece whose control
 * points' box misses the ray contributes no crossing; a piece whose box lies wholly on the ray's
 * side (u' > u) crosses the horizontal line v an odd number of times iff its end points lie on
 * opposite sides of it; a piece smaller than CONTAINS_FLAT of the domain is taken as its chord.
 * Sides use the half-open rule (a point is "above" when its v > v), so a ray through a curve's
 * end point, shared by two curves, counts once.
 */
#include "grecosim/nurbs_model.h"

#include <math.h>
#include <stdlib.h>

#define CONTAINS_FLAT 1e-13 /* box size, relative to the domain, below which a piece is a chord */
#define CONTAINS_DEPTH 60   /* subdivision depth limit */

/* 1 if the segment a -> b crosses the ray from (u, v) towards +u (half-open in v). */
static int segment_crosses(double ax, double ay, double bx, double by, double u, double v)
{
    double x;
    if ((ay > v) == (by > v))
        return 0;
    x = ax + (v - ay) * (bx - ax) / (by - ay);
    return x > u;
}

/*
 * PURPOSE: parity of the crossings of the ray from (u, v) towards +u with curve c.
 * INPUT:   c (checked), (u, v), flat (absolute size below which a piece is its chord), depth.
 * OUTPUT:  0 or 1; -1 when memory ran out while splitting.
 */
static int curve_parity(const gs_nurbs_curve *c, double u, double v, double flat, int depth)
{
    double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL, t0, t1;
    gs_vec3 a, b;
    int k, pl, pr;
    for (k = 0; k < c->ncp; k++) {
        gs_vec3 p = gs_nurbs_curve_get_point(c, k, NULL);
        xmin = fmin(xmin, p.x);
        xmax = fmax(xmax, p.x);
        ymin = fmin(ymin, p.y);
        ymax = fmax(ymax, p.y);
    }
    gs_nurbs_curve_domain(c, &t0, &t1);
    if (ymax <= v || ymin > v || xmax <= u)
        return 0; /* wholly on one side of the line v, or wholly left of u: no crossing */
    a = gs_nurbs_curve_point(c, t0);
    b = gs_nurbs_curve_point(c, t1);
    if (xmin > u)
        return (a.y > v) != (b.y > v);
    if ((xmax - xmin < flat && ymax - ymin < flat) || depth >= CONTAINS_DEPTH)
        return segment_crosses(a.x, a.y, b.x, b.y, u, v);
    {
        gs_nurbs_curve left, right;
        int result;
        gs_nurbs_curve_init(&left);
        gs_nurbs_curve_init(&right);
        if (gs_nurbs_curve_split(&left, &right, c, 0.5 * (t0 + t1), NULL) != GS_OK) {
            gs_nurbs_curve_release(&left);
            gs_nurbs_curve_release(&right);
            return -1;
        }
        pl = curve_parity(&left, u, v, flat, depth + 1);
        pr = pl < 0 ? -1 : curve_parity(&right, u, v, flat, depth + 1);
        result = (pl < 0 || pr < 0) ? -1 : pl ^ pr;
        gs_nurbs_curve_release(&left);
        gs_nurbs_curve_release(&right);
        return result;
    }
}

int gs_nurbs_face_contains(const gs_nurbs_face *f, double u, double v)
{
    double u0, u1, v0, v1, flat;
    int li, ci, parity = 0, p;
    if (!f || !f->surf.knots_u || !f->surf.knots_v)
        return 0;
    gs_nurbs_surface_domain(&f->surf, &u0, &u1, &v0, &v1);
    if (!(u >= u0 && u <= u1 && v >= v0 && v <= v1))
        return 0;
    if (f->nloops <= 0)
        return 1;
    flat = CONTAINS_FLAT * fmax(u1 - u0, v1 - v0);
    for (li = 0; li < f->nloops; li++)
        for (ci = 0; ci < f->loops[li].ncurves; ci++) {
            p = curve_parity(&f->loops[li].curves[ci], u, v, flat, 0);
            if (p < 0)
                return 0;
            parity ^= p;
        }
    return parity;
}
