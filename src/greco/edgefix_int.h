/*
 * Internal to src/greco: the polygon pieces of the sub-pixel edge correction (edgefix.c), shared
 * with the material boundaries of po_mat.c, which correct pixels the same way.
 */
#ifndef GRECOSIM_EDGEFIX_INT_H
#define GRECOSIM_EDGEFIX_INT_H

#include "grecosim/greco.h"

/* Screen plane of face f, h = h0 + gx x + gy y (screen metres); 0 if the face is edge-on. */
int gs_edgefix_face_plane(const gs_mesh *m, size_t f, const gs_view *v, double *h0, double *gx, double *gy);
/* Side of point (x, y) relative to the directed line a -> b: > 0 left. */
double gs_edgefix_side(const double a[2], const double b[2], double x, double y);
/* gs_edgefix_side of face f's vertex farthest from the line a -> b (screen metres): the face lies
 * on that side (0 if all three lie on the line). */
double gs_edgefix_face_side(const gs_mesh *m, size_t f, const gs_view *v, const double a[2], const double b[2]);
/* Clip polygon poly (n vertices, xy pairs, room for GS_EDGEFIX_MAXV) by a x + b y + c >= 0; returns
 * the new count (0 if it would exceed GS_EDGEFIX_MAXV). */
int gs_edgefix_clip_half(double *poly, int n, double a, double b, double c);
/* Append polygon poly (nv vertices) with the plane h = h0 + gx x + gy y, sign and face to ef
 * (*cap its allocated length, grown by doubling); a polygon of no area is skipped. */
gs_status gs_edgefix_push(gs_edgefix *ef, size_t *cap, const double *poly, int nv, double h0, double gx, double gy,
                          double sign, int32_t face, gs_err *err);

/* Remove the polygons whose face f has drop[f] set (the facet term integrates those faces exactly). */
void gs_edgefix_drop_faces(gs_edgefix *ef, const unsigned char *drop);

#endif
