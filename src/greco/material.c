/*
 * Surface materials (include/grecosim/material.h): the local reflection coefficients of
 * REFERENCES section 2 in the sign convention of docs/conventions.md ("Materials"), the
 * polarimetric PO weight they give a surface element, and the parsing of material specs
 * (--material NAME=KIND[:key=value,...]) and material files.
 */
#include "grecosim/material.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GS_MAT_LINE_MAX 4096 /* longest line of a material file */

void gs_material_reflection(const gs_material *m, double cos_ti, double complex *g_te, double complex *g_tm)
{
    double c = cos_ti < 0 ? 0 : cos_ti > 1 ? 1 : cos_ti;
    switch (m->kind) {
    case GS_MAT_IMPEDANCE:
        *g_te = (m->eta * c - 1) / (m->eta * c + 1);
        /* eta = 0 at grazing incidence is 0/0: the PEC limit */
        *g_tm = m->eta + c == 0 ? -1 : (m->eta - c) / (m->eta + c);
        return;
    case GS_MAT_RESISTIVE:
        *g_te = -1.0 / (2 * m->rs * c + 1);
        *g_tm = 2 * m->rs + c == 0 ? -1 : -c / (2 * m->rs + c);
        return;
    case GS_MAT_PEC:
    default:
        *g_te = -1;
        *g_tm = -1;
        return;
    }
}

void gs_material_reflection_c(const gs_material *m, double complex c, double complex *g_te, double complex *g_tm)
{
    switch (m->kind) {
    case GS_MAT_IMPEDANCE:
        *g_te = m->eta * c + 1 == 0 ? -1 : (m->eta * c - 1) / (m->eta * c + 1);
        *g_tm = m->eta + c == 0 ? -1 : (m->eta - c) / (m->eta + c);
        return;
    case GS_MAT_RESISTIVE:
        *g_te = 2 * m->rs * c + 1 == 0 ? -1 : -1.0 / (2 * m->rs * c + 1);
        *g_tm = 2 * m->rs + c == 0 ? -1 : -c / (2 * m->rs + c);
        return;
    case GS_MAT_PEC:
    default:
        *g_te = -1;
        *g_tm = -1;
        return;
    }
}

int gs_material_is_pec(const gs_material *m) { return m->kind == GS_MAT_PEC; }

/* W from the two coefficients and the in-plane direction (ux, uy) = (s . V, s . H) of the TE
 * vector s = unit(n x r): with s = cos(psi) V + sin(psi) H, p = r x s = cos(psi) H - sin(psi) V. */
static void weight_from(double complex g_te, double complex g_tm, double ux, double uy, double complex W[3])
{
    if (g_te == g_tm || (ux == 0 && uy == 0)) {
        /* PEC, and normal incidence: no preferred plane, W = -Gamma I exactly */
        W[0] = -g_te;
        W[1] = -g_tm;
        W[2] = 0;
        return;
    }
    W[0] = -(g_te * (ux * ux) + g_tm * (uy * uy));
    W[1] = -(g_te * (uy * uy) + g_tm * (ux * ux));
    W[2] = -(g_te - g_tm) * (ux * uy);
}

void gs_material_po_weight(const gs_material *m, const double n[3], double complex W[3])
{
    double complex g_te, g_tm;
    double rho = hypot(n[0], n[1]), ux = 0, uy = 0;
    if (m->kind == GS_MAT_PEC) {
        W[0] = W[1] = 1;
        W[2] = 0;
        return;
    }
    gs_material_reflection(m, n[2], &g_te, &g_tm);
    if (rho > 0) {
        /* s = unit(n x r) in screen axes is (n_y, -n_x)/rho: s . V = -s_y, s . H = s_x */
        ux = n[0] / rho;
        uy = n[1] / rho;
    }
    weight_from(g_te, g_tm, ux, uy, W);
}

void gs_material_po_weight_c(const gs_material *m, double complex c, double ux, double uy, double complex W[3])
{
    double complex g_te, g_tm;
    if (m->kind == GS_MAT_PEC) {
        W[0] = W[1] = 1;
        W[2] = 0;
        return;
    }
    gs_material_reflection_c(m, c, &g_te, &g_tm);
    weight_from(g_te, g_tm, ux, uy, W);
}

/* ---- parsing ---- */


/* RE, RE+IMj, RE-IMj, IMj, j, -j (no spaces).  0 on success. */
static int parse_complex(const char *text, double complex *z)
{
    char buf[128];
    size_t n = strlen(text), k;
    double re = 0, im = 0;
    if (n == 0 || n >= sizeof buf)
        return -1;
    memcpy(buf, text, n + 1);
    if (buf[n - 1] != 'j') {
        if (gs_parse_double(buf, &re))
            return -1;
        *z = re;
        return 0;
    }
    buf[--n] = 0;
    /* the sign that starts the imaginary part: the last + or - not opening the string and not
     * the sign of an exponent */
    for (k = n; k-- > 1;)
        if ((buf[k] == '+' || buf[k] == '-') && buf[k - 1] != 'e' && buf[k - 1] != 'E')
            break;
    if (k == 0 || n == 0) {
        k = 0; /* pure imaginary */
    } else {
        char save = buf[k];
        buf[k] = 0;
        if (gs_parse_double(buf, &re))
            return -1;
        buf[k] = save;
    }
    if (strcmp(buf + k, "") == 0 || strcmp(buf + k, "+") == 0)
        im = 1;
    else if (strcmp(buf + k, "-") == 0)
        im = -1;
    else if (gs_parse_double(buf + k, &im))
        return -1;
    *z = re + I * im;
    return 0;
}

gs_status gs_material_parse(const char *text, gs_material *m, gs_err *err)
{
    char buf[256], *kind, *params, *tok, *save = NULL;
    int have = 0;
    if (strlen(text) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "material kind too long");
    strcpy(buf, text);
    kind = gs_str_trim(buf);
    params = strchr(kind, ':');
    if (params)
        *params++ = 0;
    kind = gs_str_trim(kind);
    memset(m, 0, sizeof *m);
    if (strcmp(kind, "pec") == 0) {
        if (params && *gs_str_trim(params))
            return gs_err_set(err, GS_ERR_ARG, "pec takes no parameters (got '%s')", gs_str_trim(params));
        m->kind = GS_MAT_PEC;
        return GS_OK;
    }
    if (strcmp(kind, "impedance") == 0)
        m->kind = GS_MAT_IMPEDANCE;
    else if (strcmp(kind, "resistive") == 0)
        m->kind = GS_MAT_RESISTIVE;
    else
        return gs_err_set(err, GS_ERR_ARG, "unknown material kind '%s' (pec, impedance:eta=RE[+IMj] or resistive:rs=R)",
                          kind);
    for (tok = params ? strtok_r(params, ",", &save) : NULL; tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '='), *key, *val;
        if (!eq)
            return gs_err_set(err, GS_ERR_ARG, "%s: expected key=value, got '%s'", kind, gs_str_trim(tok));
        *eq = 0;
        key = gs_str_trim(tok);
        val = gs_str_trim(eq + 1);
        if (m->kind == GS_MAT_IMPEDANCE && strcmp(key, "eta") == 0) {
            if (have)
                return gs_err_set(err, GS_ERR_ARG, "impedance: eta given twice");
            if (parse_complex(val, &m->eta))
                return gs_err_set(err, GS_ERR_ARG, "impedance: eta '%s' is not a number RE, RE+IMj or IMj", val);
            if (!isfinite(creal(m->eta)) || !isfinite(cimag(m->eta)))
                return gs_err_set(err, GS_ERR_ARG, "impedance: eta '%s' is not finite", val);
            if (creal(m->eta) < 0)
                return gs_err_set(err, GS_ERR_ARG,
                                  "impedance: eta '%s' has a negative real part (an active surface; passive needs Re(eta) >= 0)",
                                  val);
            have = 1;
        } else if (m->kind == GS_MAT_RESISTIVE && strcmp(key, "rs") == 0) {
            if (have)
                return gs_err_set(err, GS_ERR_ARG, "resistive: rs given twice");
            if (gs_parse_double(val, &m->rs))
                return gs_err_set(err, GS_ERR_ARG, "resistive: rs '%s' is not a finite number", val);
            if (m->rs < 0)
                return gs_err_set(err, GS_ERR_ARG, "resistive: rs '%s' must be >= 0 (normalised to eta_0)", val);
            have = 1;
        } else {
            return gs_err_set(err, GS_ERR_ARG, "%s: unknown parameter '%s' (%s)", kind, key,
                              m->kind == GS_MAT_IMPEDANCE ? "eta" : "rs");
        }
    }
    if (!have)
        return gs_err_set(err, GS_ERR_ARG, "%s needs %s", kind,
                          m->kind == GS_MAT_IMPEDANCE ? "eta=RE[+IMj] (impedance:eta=0.5+0.1j)" : "rs=R (resistive:rs=0.5)");
    return GS_OK;
}

void gs_material_format(const gs_material *m, char *buf, size_t n)
{
    switch (m->kind) {
    case GS_MAT_IMPEDANCE:
        snprintf(buf, n, "impedance:eta=%.6g%+.6gj", creal(m->eta), cimag(m->eta));
        return;
    case GS_MAT_RESISTIVE:
        snprintf(buf, n, "resistive:rs=%.6g", m->rs);
        return;
    case GS_MAT_PEC:
    default:
        snprintf(buf, n, "pec");
        return;
    }
}

void gs_mat_specs_init(gs_mat_specs *t) { memset(t, 0, sizeof *t); }

void gs_mat_specs_release(gs_mat_specs *t)
{
    size_t i;
    for (i = 0; i < t->n; i++) {
        free(t->v[i].name);
        free(t->v[i].origin);
    }
    free(t->v);
    gs_mat_specs_init(t);
}

long gs_mat_specs_find(const gs_mat_specs *t, const char *name)
{
    size_t i;
    for (i = 0; i < t->n; i++)
        if (strcmp(t->v[i].name, name) == 0)
            return (long)i;
    return -1;
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

/* Put (name, mat, origin) into t: a new entry, or replacing entry `at`. */
static gs_status put(gs_mat_specs *t, long at, const char *name, const gs_material *mat, const char *origin)
{
    gs_mat_spec e;
    e.name = dup_str(name);
    e.origin = origin ? dup_str(origin) : NULL;
    e.mat = *mat;
    e.used = 0;
    if (!e.name || (origin && !e.origin)) {
        free(e.name);
        free(e.origin);
        return GS_ERR_NOMEM;
    }
    if (at >= 0) {
        free(t->v[at].name);
        free(t->v[at].origin);
        t->v[at] = e;
        return GS_OK;
    }
    if (t->n == t->cap) {
        size_t nc = t->cap ? 2 * t->cap : 8;
        gs_mat_spec *v = realloc(t->v, nc * sizeof *v);
        if (!v) {
            free(e.name);
            free(e.origin);
            return GS_ERR_NOMEM;
        }
        t->v = v;
        t->cap = nc;
    }
    t->v[t->n++] = e;
    return GS_OK;
}

/* Split "NAME=KIND..." (in place) into name and kind text; 0 on success. */
static int split_spec(char *s, char **name, char **kind)
{
    char *eq = strchr(s, '=');
    if (!eq)
        return -1;
    *eq = 0;
    *name = gs_str_trim(s);
    *kind = gs_str_trim(eq + 1);
    return 0;
}

gs_status gs_mat_specs_add(gs_mat_specs *t, const char *spec, gs_err *err)
{
    char buf[512], *name, *kind;
    gs_material mat;
    gs_err e2;
    long at;
    if (strlen(spec) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "--material: spec too long");
    strcpy(buf, spec);
    if (split_spec(buf, &name, &kind))
        return gs_err_set(err, GS_ERR_ARG, "--material '%s': expected NAME=KIND[:key=value,...]", spec);
    if (!*name)
        return gs_err_set(err, GS_ERR_ARG, "--material '%s': empty material name", spec);
    if (gs_material_parse(kind, &mat, &e2))
        return gs_err_set(err, GS_ERR_ARG, "--material '%s': %s", spec, e2.msg);
    at = gs_mat_specs_find(t, name);
    if (at >= 0 && !t->v[at].origin)
        return gs_err_set(err, GS_ERR_ARG, "--material '%s': material '%s' given twice", spec, name);
    if (put(t, at, name, &mat, NULL))
        return gs_err_set(err, GS_ERR_NOMEM, "--material: out of memory");
    return GS_OK;
}

gs_status gs_mat_specs_load(gs_mat_specs *t, const char *path, gs_err *err)
{
    FILE *f = fopen(path, "r");
    char line[GS_MAT_LINE_MAX + 2], origin[GS_ERR_MSG_MAX];
    long lineno = 0;
    size_t first = t->n; /* entries from this file start here */
    gs_status st = GS_OK;
    if (!f)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno));
    while (fgets(line, sizeof line, f)) {
        char *s, *hash, *name, *kind;
        gs_material mat;
        gs_err e2;
        long at;
        size_t len = strlen(line);
        lineno++;
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: line longer than %d characters", path, lineno, GS_MAT_LINE_MAX);
            break;
        }
        if (memchr(line, 0, len) != NULL && strlen(line) != len) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: NUL byte in a text file", path, lineno);
            break;
        }
        hash = strchr(line, '#');
        if (hash)
            *hash = 0;
        s = gs_str_trim(line);
        if (!*s)
            continue;
        if (split_spec(s, &name, &kind)) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: expected NAME = KIND[:key=value,...]", path, lineno);
            break;
        }
        if (!*name) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: empty material name", path, lineno);
            break;
        }
        if (gs_material_parse(kind, &mat, &e2)) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s", path, lineno, e2.msg);
            break;
        }
        at = gs_mat_specs_find(t, name);
        if (at < 0 && t->n >= GS_MESH_MAX_MATS) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: more than %d materials (limit: a mesh has at most that many; "
                            "docs/limits.md)", path, lineno, GS_MESH_MAX_MATS);
            break;
        }
        if (at >= (long)first) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: material '%s' given twice (first at %s)", path, lineno, name,
                            t->v[at].origin);
            break;
        }
        if (at >= 0 && !t->v[at].origin)
            continue; /* a flag given before the file wins */
        snprintf(origin, sizeof origin, "%s:%ld", path, lineno);
        if (put(t, at, name, &mat, origin)) {
            st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
            break;
        }
    }
    if (!st && ferror(f))
        st = gs_err_set(err, GS_ERR_IO, "%s: read error", path);
    fclose(f);
    return st;
}

gs_status gs_mat_specs_resolve(gs_mat_specs *t, const gs_mesh *mesh, gs_material **mats_out, gs_err *err)
{
    size_t n = mesh->nmats ? mesh->nmats : 1, i;
    gs_material *mats = calloc(n, sizeof *mats);
    *mats_out = NULL;
    if (!mats)
        return gs_err_set(err, GS_ERR_NOMEM, "materials: out of memory");
    for (i = 0; i < n; i++)
        mats[i].kind = GS_MAT_PEC;
    for (i = 0; i < t->n; i++) {
        size_t k;
        t->v[i].used = 0;
        for (k = 0; k < mesh->nmats; k++)
            if (strcmp(mesh->mat_names[k], t->v[i].name) == 0) {
                mats[k] = t->v[i].mat;
                t->v[i].used = 1;
            }
        if (!t->v[i].used && strcmp(t->v[i].name, "default") == 0) {
            /* a mesh without a material table: every face is "default" (id 0) */
            mats[0] = t->v[i].mat;
            t->v[i].used = 1;
        }
        if (!t->v[i].used && !t->v[i].origin) {
            char list[256];
            size_t len = 0;
            list[0] = 0;
            for (k = 0; k < mesh->nmats && len + 4 < sizeof list; k++) {
                int w = snprintf(list + len, sizeof list - len, "%s%s", k ? ", " : "", mesh->mat_names[k]);
                if (w < 0 || (size_t)w >= sizeof list - len) {
                    snprintf(list + (sizeof list - 5), 5, "...");
                    break;
                }
                len += (size_t)w;
            }
            free(mats);
            return gs_err_set(err, GS_ERR_ARG, "--material '%s': the model has no material of that name (it has: %s)",
                              t->v[i].name, mesh->nmats ? list : "default");
        }
    }
    *mats_out = mats;
    return GS_OK;
}

int gs_materials_active(const gs_mesh *mesh, const gs_material *mats)
{
    size_t f;
    if (!mats)
        return 0;
    for (f = 0; f < mesh->nfaces; f++)
        if (mats[mesh->mat ? mesh->mat[f] : 0].kind != GS_MAT_PEC)
            return 1;
    return 0;
}
