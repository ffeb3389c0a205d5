/*
 * NURBS models: trimmed faces (a NURBS surface and trimming loops in its parameter space), their
 * tessellation with a guaranteed chordal error, IGES import and export, and the exact NURBS
 * versions of the built-in targets.  Curves, surfaces and their evaluation are in nurbs.h.
 *
 * Trimming loops live in the face's parameter space: each loop is a closed chain of NURBS curves
 * whose x and y coordinates are (u, v) (z is ignored, written 0), each curve's end the next one's
 * start (within GS_TRIM_GAP_TOL of the domain's size; the reader closes small gaps), the last
 * ending at the first's start.  Loop 0 of a trimmed face is the outer boundary, the others holes.
 * The region kept is inside the outer loop and outside every hole, whatever the loops'
 * orientation (point-in-region uses the even-odd rule over all loops).  A face with no loops is
 * the surface's whole parameter domain.
 *
 * Orientation: the face's outward normal is unit(S_u x S_v), or its opposite when reversed = 1
 * (IGES files do not guarantee a consistent orientation; the tessellator winds triangles about
 * the outward normal as gs_mesh requires).
 *
 * Ownership: as nurbs.h; *_init gives an empty object, *_release frees everything it holds.
 */
#ifndef GRECOSIM_NURBS_MODEL_H
#define GRECOSIM_NURBS_MODEL_H

#include "grecosim/mesh.h"
#include "grecosim/nurbs.h"

#define GS_TRIM_GAP_TOL 1e-7 /* relative to the parameter domain's larger side */

typedef struct gs_trim_loop {
    int ncurves;
    gs_nurbs_curve *curves; /* ncurves curves in (u, v, 0), head to tail */
} gs_trim_loop;

typedef struct gs_nurbs_face {
    gs_nurbs_surface surf;
    int nloops;            /* 0: untrimmed (the whole domain); else loops[0] outer, rest holes */
    gs_trim_loop *loops;
    int reversed;          /* 1: the outward normal is -(S_u x S_v) */
    int material;          /* index into the model's mat_names (0 = "default") */
    int de;                /* IGES: DE sequence number of the face entity (144, 143, 510 or the
                              128 itself); 0 when not from IGES */
    int surf_de;           /* IGES: DE sequence number of the surface entity (128); 0 if none */
} gs_nurbs_face;

typedef struct gs_nurbs_model {
    int nfaces;
    gs_nurbs_face *faces;
    int nmats;
    char **mat_names;      /* nmats names; mat_names[0] is "default" (nmats >= 1 once a face is added) */
} gs_nurbs_model;

void gs_trim_loop_init(gs_trim_loop *l);
void gs_trim_loop_release(gs_trim_loop *l);
void gs_nurbs_face_init(gs_nurbs_face *f);
void gs_nurbs_face_release(gs_nurbs_face *f);
void gs_nurbs_model_init(gs_nurbs_model *md);
void gs_nurbs_model_release(gs_nurbs_model *md);

/* Append a face: the model takes over f's arrays (f is re-init'ed) on success; on failure f is
 * unchanged.  The face's material must be < nmats. */
gs_status gs_nurbs_model_add_face(gs_nurbs_model *md, gs_nurbs_face *f, gs_err *err);
/* Deep copy of src into dst (init'ed or holding a model, released and replaced on success). */
gs_status gs_nurbs_model_copy(gs_nurbs_model *dst, const gs_nurbs_model *src, gs_err *err);
/* Register a material name; its id in *id (existing id if already present). */
gs_status gs_nurbs_model_material(gs_nurbs_model *md, const char *name, int *id, gs_err *err);
/* Check every face: its surface (gs_nurbs_surface_check), its loops closed (to GS_TRIM_GAP_TOL)
 * and inside the domain (to the same tolerance), curves checked.  GS_ERR_ARG naming the face. */
gs_status gs_nurbs_model_check(const gs_nurbs_model *md, gs_err *err);

/* Point-in-region: 1 if (u, v) is in the face's kept region (always 1 for an untrimmed face
 * inside its domain). */
int gs_nurbs_face_contains(const gs_nurbs_face *f, double u, double v);

/* ---- tessellation ---------------------------------------------------------------------- */

typedef struct gs_tess_report {
    size_t ntris;          /* triangles produced */
    size_t nverts;
    double chord_m;        /* the tolerance asked for */
    double max_err_m;      /* measured maximum chordal error: largest distance from a sample of
                              a triangle to the surface, over all triangles (sampled as below) */
    int faces;             /* faces tessellated */
    int degenerate_pts;    /* vertices at degenerate points (poles, collapsed edges) whose normal
                              came from the limit of nearby normals */
} gs_tess_report;

/* Tessellate every face into out (init'ed, empty), chordal error at most chord_m (> 0): every
 * point of every triangle within chord_m of the surface.  Vertex normals from the surfaces'
 * derivatives (at degenerate points the limit along the surface), never from triangles; adjacent
 * faces whose boundaries coincide in space share their boundary samples (watertight where the
 * model is): one vertex where they join smoothly (normals within 30 deg; the normal is the
 * normalised sum), one vertex per side at exactly the same position along a crease, each with its
 * own face's normal (as gs_mesh_find_edges expects).  Method and measured figures:
 * docs/geometry.md.  Faces' materials go to mesh materials of the same names; out->chord_m = chord_m;
 * edges marked with gs_mesh_find_edges (crease angle as built-in targets).  rep may be NULL.
 * GS_ERR_ARG for a bad model or tolerance, GS_ERR_RANGE if a face would need more than
 * GS_TESS_MAX_TRIS triangles at this tolerance (message gives the count), GS_ERR_NOMEM. */
#define GS_TESS_MAX_TRIS 50000000
gs_status gs_nurbs_model_tessellate(const gs_nurbs_model *md, double chord_m, gs_mesh *out,
                                    gs_tess_report *rep, gs_err *err);

/* Largest dimension of the model's bounding box (of control points), m; 0 for an empty model. */
double gs_nurbs_model_size(const gs_nurbs_model *md);

/* ---- IGES (5.3 subset: docs/iges.md) --------------------------------------------------- */

/* Called once per warning (a tolerated variant of the format), message "FILE:LINE: why". */
typedef void (*gs_warn_fn)(const char *msg, void *ud);

typedef struct gs_iges_info {
    double unit_m;         /* one model-space unit of the file in metres (Global unit flag, divided
                              by the model space scale) */
    int entities;          /* directory entries read */
    int skipped;           /* entities of unsupported types ignored (each type warned once) */
    int blanked;           /* not rendered because of their status: blanked (BB = 01) faces,
                              shells and solids, and blanked or physically dependent 128s that no
                              face uses (the bases of trimmed faces are not counted) */
} gs_iges_info;

/* Read path into md (init'ed, empty): faces from 144 (trimmed surface), 143 (bounded surface),
 * the B-rep set 186/514/510/508/504/502 and independent, visible 128s not already a face's base;
 * 124 transforms applied, units converted to metres, 314 colours as materials named by the
 * colour's CNAME or "iges_color_<DE>".  Parse errors: GS_ERR_PARSE "FILE:LINE: why" (LINE the
 * line number in the file; in a file without line breaks, the 80-column record's number); no
 * surface to render is GS_ERR_PARSE too.  info and warn may be NULL.  On failure md is left
 * empty. */
gs_status gs_iges_read(const char *path, gs_nurbs_model *md, gs_iges_info *info, gs_warn_fn warn,
                       void *warn_ud, gs_err *err);
/* Write md as IGES 5.3 in metres: 128 per surface (physically dependent), 126 per trimming curve
 * (parameter space), a 102 for a loop of several curves, 142 curves on surface (BPTR, PREF 1),
 * 144 trimmed surfaces (an untrimmed face: N1 = 0, the outer boundary is the domain's); a
 * reversed face is written with u and v swapped (exactly S_v x S_u); materials as 314 colours.
 * Reals to 17 digits: a read-back gives the same knots, weights and points.  GS_ERR_ARG for an
 * empty or invalid model.  Atomic (src/io/outfile.c). */
gs_status gs_iges_write(const char *path, const gs_nurbs_model *md, gs_err *err);

/* 1 if path ends in .igs or .iges (any case). */
int gs_is_iges_path(const char *path);

/* ---- built-in targets as exact NURBS (the `repr=nurbs` key of a target spec) ----------- */

/* Build the exact NURBS model of a built-in target spec (the same names, keys and defaults as
 * gs_target_build; the key repr is ignored here).  GS_ERR_ARG for a target with no NURBS form
 * (its message lists the ones that have one) or a bad spec. */
gs_status gs_target_build_nurbs(const char *spec, gs_nurbs_model *md, gs_err *err);

#endif
