/* Antenna specs: "name:key=value,..." with vector values (src/antenna/spec.h). */
#include "spec.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

gs_status ant_spec_split(const char *what, const char *spec, ant_spec *s, gs_err *err)
{
    char *p, *colon, *vout;
    memset(s, 0, sizeof *s);
    if (!spec || strlen(spec) >= sizeof s->buf)
        return gs_err_set(err, GS_ERR_ARG, "%s: spec missing or longer than %d characters", what, ANT_SPEC_MAX_LEN - 1);
    strcpy(s->buf, spec);
    colon = strchr(s->buf, ':');
    if (colon)
        *colon = '\0';
    s->name = gs_str_trim(s->buf);
    if (!colon)
        return GS_OK;
    p = colon + 1;
    vout = s->vbuf;
    while (p) {
        char *comma = strchr(p, ',');
        char *tok, *eq;
        if (comma)
            *comma = '\0';
        tok = gs_str_trim(p);
        eq = strchr(tok, '=');
        if (!eq) {
            /* a vector's next component: appended to the previous value */
            if (s->nkeys == 0 || !*tok)
                return gs_err_set(err, GS_ERR_ARG, "%s '%s': '%s' is not key=value", what, spec, tok);
            vout[-1] = ',';
            strcpy(vout, tok);
            vout += strlen(tok) + 1;
        } else {
            int k;
            *eq = '\0';
            if (s->nkeys >= ANT_SPEC_MAX_KEYS)
                return gs_err_set(err, GS_ERR_ARG, "%s '%s': more than %d keys", what, spec, ANT_SPEC_MAX_KEYS);
            s->key[s->nkeys] = gs_str_trim(tok);
            if (!*s->key[s->nkeys])
                return gs_err_set(err, GS_ERR_ARG, "%s '%s': empty key", what, spec);
            for (k = 0; k < s->nkeys; k++)
                if (strcmp(s->key[k], s->key[s->nkeys]) == 0)
                    return gs_err_set(err, GS_ERR_ARG, "%s '%s': key '%s' given twice", what, spec, s->key[k]);
            tok = gs_str_trim(eq + 1);
            s->val[s->nkeys] = vout;
            strcpy(vout, tok);
            vout += strlen(tok) + 1;
            s->nkeys++;
        }
        p = comma ? comma + 1 : NULL;
    }
    return GS_OK;
}

static int find(ant_spec *s, const char *key)
{
    int k;
    for (k = 0; k < s->nkeys; k++)
        if (strcmp(s->key[k], key) == 0) {
            s->used[k] = 1;
            return k;
        }
    return -1;
}

gs_status ant_spec_num(const char *what, const char *spec, ant_spec *s, const char *key, double def, int positive,
                       double *out, gs_err *err)
{
    int k = find(s, key);
    double v;
    if (k < 0) {
        if (isnan(def))
            return gs_err_set(err, GS_ERR_ARG, "%s '%s': needs %s=", what, spec, key);
        *out = def;
        return GS_OK;
    }
    if (gs_parse_double(s->val[k], &v) || (positive == 1 && !(v > 0)) || (positive == 2 && !(v >= 0)))
        return gs_err_set(err, GS_ERR_ARG, "%s '%s': %s='%s' must be a %s number", what, spec, key, s->val[k],
                          positive == 1 ? "positive" : positive == 2 ? "non-negative" : "finite");
    *out = v;
    return GS_OK;
}

gs_status ant_spec_vec(const char *what, const char *spec, ant_spec *s, const char *key, gs_vec3 *out, int *given,
                       gs_err *err)
{
    int k = find(s, key);
    double c[3];
    char tmp[ANT_SPEC_MAX_LEN], *p, *q;
    int i;
    *given = 0;
    if (k < 0)
        return GS_OK;
    snprintf(tmp, sizeof tmp, "%s", s->val[k]);
    p = tmp;
    for (i = 0; i < 3; i++) {
        q = strchr(p, ',');
        if ((i < 2) != (q != NULL))
            return gs_err_set(err, GS_ERR_ARG, "%s '%s': %s='%s' must be three numbers x,y,z", what, spec, key,
                              s->val[k]);
        if (q)
            *q = '\0';
        if (gs_parse_double(gs_str_trim(p), &c[i]))
            return gs_err_set(err, GS_ERR_ARG, "%s '%s': %s='%s' must be three numbers x,y,z", what, spec, key,
                              s->val[k]);
        p = q ? q + 1 : NULL;
    }
    *out = gs_v3(c[0], c[1], c[2]);
    *given = 1;
    return GS_OK;
}

gs_status ant_spec_done(const char *what, const char *spec, const ant_spec *s, gs_err *err)
{
    int k;
    for (k = 0; k < s->nkeys; k++)
        if (!s->used[k])
            return gs_err_set(err, GS_ERR_ARG, "%s '%s': unknown key '%s'", what, spec, s->key[k]);
    return GS_OK;
}
