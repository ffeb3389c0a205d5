/*
 * Built-in targets (REFERENCES sections 3 and 4), generated analytically with exact vertex
 * normals and tessellated to a chordal (sagitta) error bound.
 *
 * Spec syntax: NAME[:key=value,...], sizes in metres, e.g. "sphere:r=1", "plate:a=1,b=0.5",
 * "trihedral:a=1.5,shape=square", "almond".  Unknown names or keys, non-positive or non-finite
 * sizes are GS_ERR_ARG with a message naming the spec and the key.  Every target but almond also
 * takes repr=mesh|nurbs: nurbs builds its exact NURBS model (gs_target_build_nurbs,
 * nurbs_model.h) and tessellates it to the same chordal error (default mesh).
 */
#ifndef GRECOSIM_TARGETS_H
#define GRECOSIM_TARGETS_H

#include "grecosim/mesh.h"

/* Default chordal error, in wavelengths of the highest frequency.  lambda/100 leaves a two-way
 * phase error of up to 4 pi/100 = 0.13 rad on the flat facets' depth, which measured up to
 * 0.25 dB on spheres at ka 40..105, lambda/200 up to 0.12 dB, lambda/300 under 0.03 dB
 * (docs/validation.md). */
#define GS_DEFAULT_CHORD_WAVELENGTHS (1.0 / 300.0)

typedef struct gs_target_param {
    const char *key;      /* e.g. "r" */
    const char *def;      /* default value as text, e.g. "1" or "triangular" */
    const char *help;     /* e.g. "radius, m" */
} gs_target_param;

typedef struct gs_target_info {
    const char *name;              /* e.g. "sphere" */
    const char *help;              /* one line: what it is, its orientation */
    const gs_target_param *params; /* terminated by a {NULL} entry */
} gs_target_info;

/* Table of built-in targets, terminated by a {NULL} entry. */
const gs_target_info *gs_targets_list(void);

/* Build the target described by spec into an initialised, empty mesh, with chordal error at
 * most chord_m (> 0).  Fills m->chord_m and marks edges (gs_mesh_find_edges). */
gs_status gs_target_build(const char *spec, double chord_m, gs_mesh *m, gs_err *err);

/* Load a model file (.stl ASCII/binary, .obj) chosen by its extension into an empty mesh.
 * Parse errors: GS_ERR_PARSE, message "FILE:LINE: why" (binary STL: "FILE: why"). */
gs_status gs_model_load(const char *path, gs_mesh *m, gs_err *err);
gs_status gs_stl_load(const char *path, gs_mesh *m, gs_err *err);
gs_status gs_obj_load(const char *path, gs_mesh *m, gs_err *err);
/* Write a binary STL (used by tests and later by `convert`). */
gs_status gs_stl_write(const char *path, const gs_mesh *m, gs_err *err);
/* Write a Wavefront OBJ (atomically, file.h): v, vn when the mesh has normals, usemtl per
 * material run, f; coordinates to 9 significant digits. */
gs_status gs_obj_write(const char *path, const gs_mesh *m, gs_err *err);

#endif
