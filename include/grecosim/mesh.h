/*
 * Triangle mesh: the one geometric representation every renderer consumes.
 *
 * Ownership: gs_mesh_init() gives an empty mesh; all arrays are malloc'd by the mesh functions
 * and freed by gs_mesh_release().  Positions in metres.  Faces are wound counter-clockwise seen
 * from the side their normal points to (the outside of a closed body); loaders and generators
 * guarantee it (a loader reorders a face whose winding disagrees with its facet/vertex normals).
 * The arrays' capacity is implicit (see src/geom/mesh.c): grow them only through
 * gs_mesh_reserve / gs_mesh_add_*, never by allocating them yourself.
 */
#ifndef GRECOSIM_MESH_H
#define GRECOSIM_MESH_H

#include "grecosim/common.h"

typedef enum gs_edge_kind {
    GS_EDGE_BOUNDARY = 1, /* used by exactly one face (plate rim, open end) */
    GS_EDGE_CREASE = 2    /* two faces whose normals differ by more than the crease angle,
                             or across which the vertex normals are discontinuous */
} gs_edge_kind;

typedef struct gs_edge {
    uint32_t v[2];      /* vertex indices (after welding by position, the lower index of each) */
    int32_t face[2];    /* adjacent faces; face[1] = -1 on a boundary */
    gs_edge_kind kind;
} gs_edge;

typedef struct gs_mesh {
    size_t nverts;
    gs_vec3 *pos;          /* nverts positions, metres */
    gs_vec3 *nrm;          /* nverts unit normals, or NULL: the model is rendered flat */
    size_t nfaces;
    uint32_t (*tri)[3];    /* nfaces vertex-index triples, CCW about the outward normal */
    uint16_t *mat;         /* nfaces material ids, index into mat_names (0 = "default") */
    size_t nmats;
    char **mat_names;      /* nmats names; mat_names[0] is "default" */
    size_t nedges;
    gs_edge *edges;        /* crease/boundary edges, filled by gs_mesh_find_edges() */
    double chord_m;        /* chordal error the mesh was tessellated to (0 if unknown, e.g. files) */
} gs_mesh;

void gs_mesh_init(gs_mesh *m);
void gs_mesh_release(gs_mesh *m);

/* Coordinates a model may have: |x|, |y|, |z| at most this, m (docs/limits.md: beyond it the
 * image and edge sample counts leave the integers they are kept in, and no radar target is that
 * large). */
#define GS_MESH_MAX_COORD_M 1e5
/* Material names of a mesh, and entries of a material file, at most (docs/limits.md): a lookup
 * scans the names, so reading stays linear in the file with the count bounded; real models have
 * tens. */
#define GS_MESH_MAX_MATS 4096
/* GS_OK, or GS_ERR_RANGE "WHAT: vertex N at (x, y, z) m is beyond +-1e5 m" for a coordinate
 * beyond GS_MESH_MAX_COORD_M or not finite; what names the model (its file). */
gs_status gs_mesh_check_coords(const gs_mesh *m, const char *what, gs_err *err);

/* Reserve capacity / append.  Return GS_OK or GS_ERR_NOMEM. */
gs_status gs_mesh_reserve(gs_mesh *m, size_t nverts, size_t nfaces, int with_normals);
/* Append a vertex (nrm ignored if the mesh has no normal array); returns its index through idx. */
gs_status gs_mesh_add_vertex(gs_mesh *m, gs_vec3 p, gs_vec3 n, uint32_t *idx);
gs_status gs_mesh_add_face(gs_mesh *m, uint32_t a, uint32_t b, uint32_t c, uint16_t mat);
/* Register a material name; returns its id (existing id if already present). */
gs_status gs_mesh_material(gs_mesh *m, const char *name, uint16_t *id);

/* Axis-aligned bounds of the vertices, metres. */
void gs_mesh_bounds(const gs_mesh *m, gs_vec3 *lo, gs_vec3 *hi);
/* Unit normal of face f from its vertex positions (CCW), (0,0,0) if degenerate. */
gs_vec3 gs_mesh_face_normal(const gs_mesh *m, size_t f);
/* Append another mesh (vertices, faces, materials remapped by name). */
gs_status gs_mesh_append(gs_mesh *dst, const gs_mesh *src);

/* Find boundary and crease edges (vertices welded by exact position); crease_rad is the face
 * normal angle above which an interior edge counts as a crease.  Replaces m->edges. */
gs_status gs_mesh_find_edges(gs_mesh *m, double crease_rad);
/* Enclosed volume, m^3, by the divergence theorem (sum of the signed tetrahedra (0, a, b, c)):
 * the volume of a closed mesh wound about its outward normals, independent of the origin. */
double gs_mesh_volume(const gs_mesh *m);
/* Sum of the triangles' areas, m^2. */
double gs_mesh_area(const gs_mesh *m);
/* Edges, taken by vertex position (exact), not used by exactly two triangles in opposite
 * directions: 0 for a closed, consistently oriented (watertight) mesh.  (size_t)-1 if out of
 * memory. */
size_t gs_mesh_open_edges(const gs_mesh *m);

#endif
