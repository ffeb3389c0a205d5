/*
 * Ray tracing against a triangle mesh: the project's own bounding volume hierarchy (binned
 * surface-area-heuristic build, watertight ray/triangle test, double precision), and a tracer
 * front end that uses it or Intel Embree 3 (where the build found libembree3) for the multiple
 * reflections of src/greco/sbr.c.
 *
 * Ownership: gs_bvh_init gives an empty hierarchy; gs_bvh_build allocates; gs_bvh_release frees.
 * gs_tracer_open allocates the tracer (and the hierarchy or Embree scene inside it);
 * gs_tracer_close frees it.  A built hierarchy or an open tracer is read-only: any number of
 * threads may trace through it at once.
 */
#ifndef GRECOSIM_BVH_H
#define GRECOSIM_BVH_H

#include "grecosim/mesh.h"

/* Leaves hold at most this many triangles (fewer where the SAH says so). */
#define GS_BVH_LEAF_MAX 4
/* Deepest node; a longer path is cut into a leaf (the traversal stack holds this many). */
#define GS_BVH_MAX_DEPTH 60
/* Bins per axis of the SAH build. */
#define GS_BVH_BINS 16

typedef struct gs_bvh_node {
    double lo[3], hi[3]; /* bounds, m */
    uint32_t first;      /* leaf: first entry of gs_bvh.order / tri; inner: index of the left child
                            (the right child is first + 1) */
    uint32_t count;      /* leaf: triangles (>= 1); inner: 0 */
    uint32_t axis;       /* inner: the split axis (0 x, 1 y, 2 z), to visit the nearer child first */
} gs_bvh_node;

typedef struct gs_bvh {
    size_t nnodes;       /* nodes[0] is the root (absent when ntris is 0) */
    gs_bvh_node *nodes;
    size_t ntris;        /* triangles kept (degenerate ones, of zero area, are left out) */
    double (*tri)[9];    /* ntris vertex triples (x0 y0 z0 x1 ... z2), m, in leaf order */
    uint32_t *order;     /* ntris mesh face indices of tri[] */
    int depth;           /* deepest leaf */
} gs_bvh;

/* A hit: distance t along the ray (in units of |dir|), the barycentric weights b1, b2 of the
 * face's second and third vertices (the first gets 1 - b1 - b2), the mesh face index. */
typedef struct gs_ray_hit {
    double t;
    double b1, b2;
    uint32_t face;
} gs_ray_hit;

void gs_bvh_init(gs_bvh *b);
void gs_bvh_release(gs_bvh *b);
/* Build over the mesh's faces.  GS_ERR_NOMEM; GS_ERR_ARG for a face with a vertex index out of
 * range or a mesh of more than 2^32 - 1 faces. */
gs_status gs_bvh_build(gs_bvh *b, const gs_mesh *m, gs_err *err);
/* Nearest hit with tmin < t < tmax: 1 and *hit, or 0. */
int gs_bvh_intersect(const gs_bvh *b, gs_vec3 org, gs_vec3 dir, double tmin, double tmax, gs_ray_hit *hit);
/* 1 if any triangle is hit with tmin < t < tmax. */
int gs_bvh_occluded(const gs_bvh *b, gs_vec3 org, gs_vec3 dir, double tmin, double tmax);

/* The watertight ray/triangle test (Woop, Benthin and Wald, JCGT 2(1), 2013) in double
 * precision: 1 and t, b1, b2 if the ray org + t dir meets triangle v (9 values as in gs_bvh.tri)
 * with tmin < t < tmax.  A ray through a shared edge or vertex hits at least one of the
 * triangles that share it. */
int gs_ray_triangle(const double v[9], gs_vec3 org, gs_vec3 dir, double tmin, double tmax, double *t,
                    double *b1, double *b2);

/* ---- the tracer used by the multiple reflections ---- */

typedef enum gs_tracer_kind {
    GS_TRACER_AUTO = 0,  /* Embree where the build has it, else the own BVH */
    GS_TRACER_BVH = 1,   /* the own BVH above */
    GS_TRACER_EMBREE = 2 /* Intel Embree 3 (GS_HAVE_EMBREE builds only) */
} gs_tracer_kind;

typedef struct gs_tracer gs_tracer;

/* 1 if this build has Embree. */
int gs_tracer_have_embree(void);
/* "bvh" or "embree" ("auto" for GS_TRACER_AUTO). */
const char *gs_tracer_kind_name(gs_tracer_kind kind);
/* Build the tracer for the mesh (which must outlive it).  GS_TRACER_EMBREE in a build without
 * Embree, or an Embree failure, is GS_ERR_ARG / GS_ERR_INTERNAL with the reason. */
gs_status gs_tracer_open(gs_tracer **tr, const gs_mesh *m, gs_tracer_kind kind, gs_err *err);
void gs_tracer_close(gs_tracer *tr);
/* The kind actually used (never GS_TRACER_AUTO). */
gs_tracer_kind gs_tracer_kind_of(const gs_tracer *tr);
/* Nearest hit with 0 < t < tmax (dir of unit length).  With Embree the face comes from Embree's
 * single-precision traversal and t, b1, b2 are recomputed in double on that face, so both
 * tracers give the same hit wherever they agree on the face. */
int gs_tracer_intersect(const gs_tracer *tr, gs_vec3 org, gs_vec3 dir, double tmax, gs_ray_hit *hit);
/* 1 if anything is hit with 0 < t < tmax. */
int gs_tracer_occluded(const gs_tracer *tr, gs_vec3 org, gs_vec3 dir, double tmax);

#endif
