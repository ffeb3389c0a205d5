/*
 * Internal to the library (not installed): a parsed built-in target spec, shared by the
 * analytic generators (src/geom/targets.c) and their exact NURBS versions
 * (src/geom/targets_nurbs.c), so that both read the same names, keys and defaults.
 */
#ifndef GRECOSIM_GEOM_TARGETS_SPEC_H
#define GRECOSIM_GEOM_TARGETS_SPEC_H

#include "grecosim/targets.h"

#define TGT_MAX_PARAMS 4
#define TGT_SPEC_MAX 256

typedef struct gs_target_spec {
    const char *spec;                /* the spec as given (for messages) */
    char buf[TGT_SPEC_MAX];          /* the spec's text, cut up; txt[] point into it (do not copy) */
    const gs_target_info *target;    /* its entry in gs_targets_list() */
    int index;                       /* that entry's index */
    const char *txt[TGT_MAX_PARAMS]; /* each parameter's text, the default where not given */
    double val[TGT_MAX_PARAMS];      /* numeric parameters' values (0 for choice parameters) */
    int repr_nurbs;                  /* the key repr: 0 mesh (default), 1 nurbs */
} gs_target_spec;

/* Parse spec into *p: name, keys (the target's own and repr=mesh|nurbs; repr=nurbs on a target
 * with no NURBS form is an error), values checked as gs_target_build documents.  GS_ERR_ARG with
 * a one-line message naming the spec. */
gs_status gs_target_spec_parse(const char *spec, gs_target_spec *p, gs_err *err);

/* The dihedral's second face direction (cos, sin of the opening angle; exactly (0, 1) at 90). */
void gs_dihedral_dir(double angle_deg, double *c, double *s);

/* 1 if the named target has an exact NURBS form (gs_target_build_nurbs). */
int gs_target_has_nurbs(const char *name);
/* The names of the targets with a NURBS form, ", "-separated. */
#define GS_TARGETS_NURBS_LIST "sphere, plate, disc, cylinder, ellipsoid, dihedral, trihedral, ogive"

#endif
