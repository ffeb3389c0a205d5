/*
 * Occupancy grids (space partitions, the source thesis's 2.2.4, for FDTD and CG-FFT): the voxels
 * of a regular grid whose centres are inside a closed mesh; and surface meshes with a largest edge
 * (for MoM with RWG functions).  src/geom/voxel.c; docs/modelling.md.
 *
 * Inside is decided per row of voxel centres along x by the winding number of the mesh about the
 * row's points: the row is crossed against every triangle whose (y, z) projection holds it, with
 * a symbolic perturbation of the row's (y, z) (Edelsbrunner and Muecke's simulation of simplicity)
 * so that a row through an edge or a vertex is counted once; a centre is inside where the winding
 * number is positive (so overlapping closed parts fill as their union).  The result is exact for
 * the mesh; for a tessellated NURBS model it is exact for the B-rep at every centre farther than
 * the tessellation's chord from the surface.
 */
#ifndef GRECOSIM_VOXEL_H
#define GRECOSIM_VOXEL_H

#include <stdint.h>

#include "grecosim/mesh.h"

#define GS_VOXEL_MAX 1000000000.0 /* voxels of a grid, at most */

typedef struct gs_voxel_grid {
    int nx, ny, nz;     /* voxels along x, y, z */
    double voxel_m;     /* edge of a voxel, m */
    gs_vec3 origin;     /* corner of voxel (0, 0, 0) (its lowest x, y, z), m */
    uint8_t *occ;       /* nx * ny * nz values, 1 inside, 0 outside; x fastest, then y, then z */
    size_t filled;      /* voxels inside */
} gs_voxel_grid;

void gs_voxel_grid_init(gs_voxel_grid *g);
void gs_voxel_grid_release(gs_voxel_grid *g);

/* Fill *g (init'ed or holding a grid; replaced on success) for mesh m with voxels of edge
 * voxel_m: the grid covers the mesh's bounding box with one voxel to spare on every side.
 * GS_ERR_ARG for a non-positive size or an empty mesh, GS_ERR_RANGE over GS_VOXEL_MAX voxels,
 * GS_ERR_NOMEM. */
gs_status gs_voxelize(const gs_mesh *m, double voxel_m, gs_voxel_grid *g, gs_err *err);

/* The winding number of closed mesh m about point p (the same crossing rule along +x as the grid
 * rows): > 0 inside. */
int gs_mesh_winding(const gs_mesh *m, gs_vec3 p);

/* Write the grid: .raw (the occ bytes as stored, no header) or .h5 (HDF5: dataset "occupancy",
 * uint8, dimensions (nz, ny, nx), attributes "voxel_m" and "origin_m"; only where built with
 * HDF5, else GS_ERR_ARG saying so).  Atomic. */
gs_status gs_voxel_write(const char *path, const gs_voxel_grid *g, gs_err *err);

/* Octree of the grid (the thesis's octrees: cells refined only where the surface passes): the
 * cube of 2^levels voxels per side from the grid's origin (levels the smallest that covers the
 * grid; voxels beyond the grid are outside); a cell is a leaf when all its voxels agree (1 inside,
 * 0 outside), else it has eight children, down to single voxels at the surface.  Written as text:
 * a header line "# grecosim octree levels L origin X Y Z size S" (S the root's side, m), then one
 * line "LEVEL I J K INSIDE" per leaf (cell side S / 2^LEVEL, corner origin + (I, J, K) side), in
 * depth-first order.  *leaves and *inside_leaves count them (either may be NULL).  Atomic. */
gs_status gs_voxel_octree_write(const char *path, const gs_voxel_grid *g, size_t *leaves, size_t *inside_leaves,
                                gs_err *err);

/* ---- surface meshes for the integral-equation solvers ---------------------------------- */

/* Refine mesh in (positions only; normals dropped) into *out (init'ed, empty) until no edge is
 * longer than max_edge_m: every edge longer is split at its midpoint, each triangle into 2, 3 or 4
 * according to how many of its edges were split (the longest edge first, so that the pieces stay
 * shaped), again until none is too long.  An edge is split the same way from both its triangles
 * (its midpoint from the two end positions, in a fixed order), so a mesh conforming by position
 * stays conforming.  New points lie on the triangles (the surface's chordal error stays that of
 * the input).  Materials kept.  GS_ERR_ARG for a non-positive length, GS_ERR_RANGE above
 * GS_VOXEL_MAX triangles. */
gs_status gs_mesh_refine_edges(const gs_mesh *in, double max_edge_m, gs_mesh *out, gs_err *err);

/* Write a triangle mesh with its vertices merged by position as Gmsh MSH 2.2 ASCII (.msh: nodes,
 * 3-node triangles, physical and elementary tag = material id + 1) or NASTRAN bulk data (.nas or
 * .bdf: GRID* large-field nodes, CTRIA3 with PID = material id + 1).  Atomic. */
gs_status gs_surface_mesh_write(const char *path, const gs_mesh *m, gs_err *err);

/* 1 if HDF5 output is compiled in. */
int gs_voxel_have_hdf5(void);

#endif
