/*
 * The Embree 3 back end of the tracer (src/greco/bvh_embree.c), internal to src/greco/bvh.c.
 * In a build without Embree (no GS_HAVE_EMBREE) gs_embree_available is 0 and gs_embree_open
 * fails with a message; the other functions are never called.
 */
#ifndef GRECOSIM_BVH_EMBREE_H
#define GRECOSIM_BVH_EMBREE_H

#include "grecosim/common.h"
#include "grecosim/mesh.h"

int gs_embree_available(void);
/* A device and a committed scene of the mesh's triangles (primitive id = face index). */
gs_status gs_embree_open(void **ctx, const gs_mesh *m, gs_err *err);
void gs_embree_close(void *ctx);
/* Nearest hit with 0 < t < tmax: 1 and the face, Embree's t and barycentric weights, or 0. */
int gs_embree_intersect(const void *ctx, gs_vec3 org, gs_vec3 dir, double tmax, uint32_t *face, double *t,
                        double *b1, double *b2);
int gs_embree_occluded(const void *ctx, gs_vec3 org, gs_vec3 dir, double tmax);

#endif
