/* The target of a run, loaded as the commands load --target and --model (src/run/load.c). */
#ifndef GRECOSIM_LOAD_H
#define GRECOSIM_LOAD_H

#include "grecosim/common.h"
#include "grecosim/mesh.h"
#include "grecosim/nurbs_model.h"

/* A length unit's factor to metres, metres = x * mul / div: "m", "cm", "mm" divide (x / 1000 is
 * the double nearest the metre value whenever x is exact), "in", "ft" multiply by their exact
 * definitions.  0, or -1 for another name. */
int gs_load_unit(const char *name, double *mul, double *div);

/* The chord of a NURBS model: chord_m if > 0, else lambda/300 at fmax_hz (GS_DEFAULT_CHORD_WAVELENGTHS),
 * else 1/2000 of the model's size. */
double gs_load_nurbs_chord(const gs_nurbs_model *md, double chord_m, double fmax_hz);

/* Read an IGES file and tessellate it at gs_load_nurbs_chord; the model kept in *keep (init'ed
 * by the call) when keep is not NULL, the report in *rep when not NULL; the reader's warnings to
 * warn (may be NULL). */
gs_status gs_load_iges(const char *path, double chord_m, double fmax_hz, gs_mesh *m, gs_nurbs_model *keep,
                       gs_tess_report *rep, gs_warn_fn warn, void *ud, gs_err *err);

/* Exactly one of spec (a built-in target, gs_target_build) or model (a file: .stl, .obj, or
 * .igs/.iges) into the empty mesh m, as `grecosim rcs` does: built-in targets and IGES models
 * tessellated to chord_m if > 0, else lambda/300 at fmax_hz, else 1/2000 of the size; STL and
 * OBJ coordinates made metres as x * mul / div (mul = div = 1: metres; an IGES file carries its
 * unit, and mul, div other than 1 are refused for it). */
gs_status gs_load_target(const char *spec, const char *model, double fmax_hz, double chord_m, double mul, double div,
                         gs_warn_fn warn, void *ud, gs_mesh *m, gs_err *err);

#endif
