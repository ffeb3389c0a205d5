/* Internal to src/antenna: "name:key=value,..." specs whose values may be vectors "x,y,z". */
#ifndef GRECOSIM_ANTENNA_SPEC_H
#define GRECOSIM_ANTENNA_SPEC_H

#include "grecosim/common.h"

#define ANT_SPEC_MAX_KEYS 8
#define ANT_SPEC_MAX_LEN 512

typedef struct ant_spec {
    char buf[ANT_SPEC_MAX_LEN];
    char vbuf[2 * ANT_SPEC_MAX_LEN]; /* the values, vectors joined */
    const char *name;                   /* before ':' */
    int nkeys;
    const char *key[ANT_SPEC_MAX_KEYS];
    const char *val[ANT_SPEC_MAX_KEYS]; /* "1.5" or "0,0,1" */
    int used[ANT_SPEC_MAX_KEYS];
} ant_spec;

/* Split spec; what names the kind of spec in messages ("reflector").  A token without '=' after
 * a comma continues the previous value (vectors).  GS_ERR_ARG on a too long spec, too many keys,
 * an empty key or a repeated key. */
gs_status ant_spec_split(const char *what, const char *spec, ant_spec *s, gs_err *err);
/* The value of key as a positive (positive = 1), non-negative (2) or any finite (0) number; def
 * when absent (required: def NAN gives an error). */
gs_status ant_spec_num(const char *what, const char *spec, ant_spec *s, const char *key, double def, int positive,
                       double *out, gs_err *err);
/* The value of key as a vector x,y,z; *given 0 when absent (no error). */
gs_status ant_spec_vec(const char *what, const char *spec, ant_spec *s, const char *key, gs_vec3 *out, int *given,
                       gs_err *err);
/* GS_ERR_ARG naming the first key that was not used. */
gs_status ant_spec_done(const char *what, const char *spec, const ant_spec *s, gs_err *err);

#endif
