/*
 * The grecosim model file (.gsm): a line-based text description of curves (the types of
 * nurbs_types.h), surfaces, sweeps, caps, built-in targets, and the parts placed from them, read
 * into a gs_nurbs_model (include/grecosim/nurbs_model.h, gs_gsm_read).  The format is documented
 * in docs/modelling.md ("The model file").
 *
 * METHOD: one pass over the lines.  Named curves and named shapes (lists of faces) are kept in
 * tables; a `part` statement copies a shape's faces into the model, moved and with its material.
 * Every error is "FILE:LINE: what" (GS_ERR_PARSE); nothing is left in the output on failure.
 */
#include "grecosim/file.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/nurbs_sweep.h"
#include "grecosim/nurbs_types.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GSM_MAX_TOKENS 1024     /* tokens on one line */
#define GSM_MAX_LINE 65536      /* characters on one line */
#define GSM_MAX_NAME 63         /* characters of a name */
#define GSM_MAX_POINTS 1000000  /* points of one curve or patch block */
#define GSM_MAX_ITEMS 100000    /* curves, shapes or parts */

typedef struct gsm_curve {
    char name[GSM_MAX_NAME + 1];
    gs_nurbs_curve c;
} gsm_curve;

typedef struct gsm_shape {
    char name[GSM_MAX_NAME + 1];
    int nfaces;
    gs_nurbs_face *faces;
} gsm_shape;

/* a curve or patch block being read */
typedef struct gsm_block {
    int kind;              /* 0 none, 1 curve, 2 patch */
    long line;             /* its first line */
    char name[GSM_MAX_NAME + 1];
    gs_curve_def def[2];   /* curve: def[0]; patch: u and v */
    int ndef_n[2];         /* patch: nu, nv as given */
    double *knots[2];
    int nknots[2];
    gs_vec3 *pts;
    double *w;
    int npts, cap, nweights;
} gsm_block;

typedef struct gsm {
    const char *path;
    long line;
    double unit_m;
    gsm_curve *curves;
    int ncurves, capc;
    gsm_shape *shapes;
    int nshapes, caps;
    char (*parts)[GSM_MAX_NAME + 1];
    int nparts, capp;
    gs_nurbs_model *md;
    gs_err *err;
    gsm_block b;
} gsm;

static gs_status fail(gsm *g, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static gs_status fail(gsm *g, const char *fmt, ...)
{
    char msg[GS_ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return gs_err_set(g->err, GS_ERR_PARSE, "%s:%ld: %s", g->path, g->line, msg);
}

/* A constructor's error (its message) as FILE:LINE: keyword: message. */
static gs_status fail_from(gsm *g, const char *what, const gs_err *e)
{
    return fail(g, "%s: %s", what, e->msg);
}

int gs_is_gsm_path(const char *path) { return path && gs_path_has_ext(path, ".gsm"); }

/* ------------------------------------------------------------------ numbers ---- */

static gs_status num(gsm *g, const char *tok, const char *what, double *out)
{
    if (gs_parse_double(tok, out) || !isfinite(*out))
        return fail(g, "%s: '%s' is not a finite number", what, tok);
    return GS_OK;
}

static gs_status length(gsm *g, const char *tok, const char *what, double *out)
{
    gs_status st = num(g, tok, what, out);
    if (!st)
        *out *= g->unit_m;
    return st;
}

static gs_status vec(gsm *g, char **t, const char *what, int scale, gs_vec3 *v)
{
    double x, y, z;
    gs_status st;
    if ((st = num(g, t[0], what, &x)) || (st = num(g, t[1], what, &y)) || (st = num(g, t[2], what, &z)))
        return st;
    *v = scale ? gs_v3(x * g->unit_m, y * g->unit_m, z * g->unit_m) : gs_v3(x, y, z);
    return GS_OK;
}

static gs_status count(gsm *g, const char *tok, const char *what, long lo, long hi, int *out)
{
    long v;
    if (gs_parse_int(tok, &v) || v < lo || v > hi)
        return fail(g, "%s: '%s' must be a whole number %ld..%ld", what, tok, lo, hi);
    *out = (int)v;
    return GS_OK;
}

/* ------------------------------------------------------------------- tables ---- */

static gs_status name_ok(gsm *g, const char *name)
{
    size_t i, n = strlen(name);
    if (n == 0 || n > GSM_MAX_NAME)
        return fail(g, "name '%.40s' must have 1..%d characters", name, GSM_MAX_NAME);
    for (i = 0; i < n; i++)
        if (!isalnum((unsigned char)name[i]) && name[i] != '_' && name[i] != '-' && name[i] != '.')
            return fail(g, "name '%s': only letters, digits, '_', '-' and '.'", name);
    return GS_OK;
}

static gsm_curve *find_curve(gsm *g, const char *name)
{
    int i;
    for (i = 0; i < g->ncurves; i++)
        if (strcmp(g->curves[i].name, name) == 0)
            return &g->curves[i];
    return NULL;
}

static gsm_shape *find_shape(gsm *g, const char *name)
{
    int i;
    for (i = 0; i < g->nshapes; i++)
        if (strcmp(g->shapes[i].name, name) == 0)
            return &g->shapes[i];
    return NULL;
}

static gs_status new_name(gsm *g, const char *name)
{
    gs_status st = name_ok(g, name);
    if (st)
        return st;
    if (find_curve(g, name) || find_shape(g, name))
        return fail(g, "'%s' is already defined", name);
    return GS_OK;
}

static gs_status need_curve(gsm *g, const char *name, const gs_nurbs_curve **c)
{
    gsm_curve *k = find_curve(g, name);
    if (!k)
        return fail(g, find_shape(g, name) ? "'%s' is a shape, not a curve" : "no curve named '%s'", name);
    *c = &k->c;
    return GS_OK;
}

static gs_status add_curve(gsm *g, const char *name, gs_nurbs_curve *c)
{
    if (g->ncurves >= GSM_MAX_ITEMS)
        return fail(g, "more than %d curves", GSM_MAX_ITEMS);
    if (g->ncurves == g->capc) {
        int cap = g->capc ? 2 * g->capc : 16;
        gsm_curve *n = realloc(g->curves, (size_t)cap * sizeof *n);
        if (!n)
            return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
        g->curves = n;
        g->capc = cap;
    }
    snprintf(g->curves[g->ncurves].name, sizeof g->curves[0].name, "%s", name);
    g->curves[g->ncurves++].c = *c;
    gs_nurbs_curve_init(c);
    return GS_OK;
}

/* A new, empty shape named name (checked by the caller). */
static gs_status add_shape(gsm *g, const char *name, gsm_shape **out)
{
    if (g->nshapes >= GSM_MAX_ITEMS)
        return fail(g, "more than %d shapes", GSM_MAX_ITEMS);
    if (g->nshapes == g->caps) {
        int cap = g->caps ? 2 * g->caps : 16;
        gsm_shape *n = realloc(g->shapes, (size_t)cap * sizeof *n);
        if (!n)
            return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
        g->shapes = n;
        g->caps = cap;
    }
    *out = &g->shapes[g->nshapes++];
    snprintf((*out)->name, sizeof (*out)->name, "%s", name);
    (*out)->nfaces = 0;
    (*out)->faces = NULL;
    return GS_OK;
}

/* Append face f to shape s (taking over its arrays). */
static gs_status shape_face(gsm *g, gsm_shape *s, gs_nurbs_face *f)
{
    gs_nurbs_face *n = realloc(s->faces, (size_t)(s->nfaces + 1) * sizeof *n);
    if (!n)
        return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
    s->faces = n;
    s->faces[s->nfaces++] = *f;
    gs_nurbs_face_init(f);
    return GS_OK;
}

static gs_status shape_surface(gsm *g, gsm_shape *s, gs_nurbs_surface *surf)
{
    gs_nurbs_face f;
    gs_status st;
    gs_nurbs_face_init(&f);
    f.surf = *surf;
    gs_nurbs_surface_init(surf);
    if ((st = shape_face(g, s, &f)))
        gs_nurbs_face_release(&f);
    return st;
}

/* A deep copy of face src into *dst (init'ed). */
static gs_status face_copy(gs_nurbs_face *dst, const gs_nurbs_face *src, gs_err *err)
{
    gs_status st;
    int l, k;
    gs_nurbs_face_init(dst);
    if ((st = gs_nurbs_surface_copy(&dst->surf, &src->surf, err)))
        return st;
    dst->reversed = src->reversed;
    dst->material = src->material;
    if (src->nloops) {
        dst->loops = calloc((size_t)src->nloops, sizeof *dst->loops);
        if (!dst->loops)
            return gs_err_set(err, GS_ERR_NOMEM, "out of memory");
        dst->nloops = src->nloops;
        for (l = 0; l < src->nloops; l++) {
            gs_trim_loop_init(&dst->loops[l]);
            dst->loops[l].curves = calloc((size_t)src->loops[l].ncurves, sizeof(gs_nurbs_curve));
            if (!dst->loops[l].curves)
                return gs_err_set(err, GS_ERR_NOMEM, "out of memory");
            dst->loops[l].ncurves = src->loops[l].ncurves;
            for (k = 0; k < src->loops[l].ncurves; k++) {
                gs_nurbs_curve_init(&dst->loops[l].curves[k]);
                if ((st = gs_nurbs_curve_copy(&dst->loops[l].curves[k], &src->loops[l].curves[k], err)))
                    return st;
            }
        }
    }
    return GS_OK;
}

/* ------------------------------------------------------------------- blocks ---- */

static void block_clear(gsm_block *b)
{
    free(b->pts);
    free(b->w);
    free(b->knots[0]);
    free(b->knots[1]);
    memset(b, 0, sizeof *b);
}

/* "[degree P] [beta B1 B2]" options of a type, from t[0..n). */
static gs_status type_opts(gsm *g, char **t, int n, gs_curve_def *d)
{
    int i;
    gs_status st;
    d->beta1 = 1;
    d->beta2 = 0;
    d->degree = 3;
    for (i = 0; i < n;) {
        if (strcmp(t[i], "degree") == 0 && i + 1 < n) {
            if ((st = count(g, t[i + 1], "degree", 1, GS_NURBS_MAX_DEGREE, &d->degree)))
                return st;
            i += 2;
        } else if (strcmp(t[i], "beta") == 0 && i + 2 < n) {
            if ((st = num(g, t[i + 1], "beta1", &d->beta1)) || (st = num(g, t[i + 2], "beta2", &d->beta2)))
                return st;
            i += 3;
        } else {
            return fail(g, "unexpected '%s' (options: degree P, beta B1 B2)", t[i]);
        }
    }
    return GS_OK;
}

static gs_status parse_type(gsm *g, const char *tok, gs_curve_def *d)
{
    d->type = gs_curve_type_parse(tok);
    if (d->type == GS_CURVE_NTYPES)
        return fail(g, "unknown curve type '%s' (hermite, bezier, uniform-bspline, bspline, nurbs, catmull-rom, "
                       "beta)",
                    tok);
    return GS_OK;
}

static gs_status block_point(gsm *g, char **t, int n, int tangent)
{
    gsm_block *b = &g->b;
    gs_status st;
    double w = 1;
    if (n != 3 && !(n == 4 && !tangent))
        return fail(g, tangent ? "t: expected X Y Z" : "p: expected X Y Z [W]");
    if (b->npts >= GSM_MAX_POINTS)
        return fail(g, "more than %d points in one block", GSM_MAX_POINTS);
    if (b->npts == b->cap) {
        int cap = b->cap ? 2 * b->cap : 64;
        gs_vec3 *p = realloc(b->pts, (size_t)cap * sizeof *p);
        double *nw;
        if (!p)
            return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
        b->pts = p;
        nw = realloc(b->w, (size_t)cap * sizeof *nw);
        if (!nw)
            return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
        b->w = nw;
        b->cap = cap;
    }
    if ((st = vec(g, t, tangent ? "t" : "p", 1, &b->pts[b->npts])))
        return st;
    if (n == 4) {
        if ((st = num(g, t[3], "weight", &w)))
            return st;
        if (!(w > 0))
            return fail(g, "weight %g must be positive", w);
        b->nweights++;
    }
    b->w[b->npts++] = w;
    return GS_OK;
}

static gs_status block_knots(gsm *g, char **t, int n, int dir)
{
    gsm_block *b = &g->b;
    gs_status st;
    int i;
    if (b->knots[dir])
        return fail(g, "knots given twice");
    if (n < 2 || n > GSM_MAX_POINTS)
        return fail(g, "knots: expected the knot values");
    b->knots[dir] = malloc((size_t)n * sizeof(double));
    if (!b->knots[dir])
        return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
    for (i = 0; i < n; i++)
        if ((st = num(g, t[i], "knot", &b->knots[dir][i])))
            return st;
    b->nknots[dir] = n;
    return GS_OK;
}

/* The definition's knots as given, checked against its point count. */
static gs_status def_knots(gsm *g, gs_curve_def *d, int dir)
{
    gsm_block *b = &g->b;
    int want = d->n + d->degree + 1;
    if (d->type != GS_CURVE_BSPLINE && d->type != GS_CURVE_NURBS) {
        if (b->knots[dir])
            return fail(g, "%s: takes no knots", gs_curve_type_name(d->type));
        return GS_OK;
    }
    if (!b->knots[dir])
        return fail(g, "%s: needs %d knots (knots ...)", gs_curve_type_name(d->type), want);
    if (b->nknots[dir] != want)
        return fail(g, "%s: %d points of degree %d need %d knots, got %d", gs_curve_type_name(d->type), d->n,
                    d->degree, want, b->nknots[dir]);
    d->knots = b->knots[dir];
    return GS_OK;
}

static gs_status block_end(gsm *g)
{
    gsm_block *b = &g->b;
    gs_err e;
    gs_status st;
    long line = g->line;
    g->line = b->line;
    if (b->kind == 1) {
        gs_curve_def *d = &b->def[0];
        gs_nurbs_curve c;
        /* Hermite points alternate p, t: n nodes */
        d->n = d->type == GS_CURVE_HERMITE ? b->npts / 2 : b->npts;
        if (d->type == GS_CURVE_HERMITE && b->npts % 2)
            return fail(g, "curve '%s': hermite needs a tangent line (t X Y Z) after each point", b->name);
        if ((st = def_knots(g, d, 0)))
            return st;
        gs_nurbs_curve_init(&c);
        if (gs_curve_def_to_nurbs(d, b->pts, b->nweights ? b->w : NULL, &c, &e))
            return fail(g, "curve '%s': %s", b->name, e.msg);
        g->line = line;
        if ((st = add_curve(g, b->name, &c)))
            gs_nurbs_curve_release(&c);
    } else {
        gsm_shape *s;
        gs_nurbs_surface surf;
        int nin;
        b->def[0].n = b->ndef_n[0];
        b->def[1].n = b->ndef_n[1];
        nin = gs_curve_def_inputs(&b->def[0]) * gs_curve_def_inputs(&b->def[1]);
        if (b->npts != nin)
            return fail(g, "patch '%s': %d x %d inputs need %d points (p/t lines), got %d", b->name,
                        gs_curve_def_inputs(&b->def[0]), gs_curve_def_inputs(&b->def[1]), nin, b->npts);
        if ((st = def_knots(g, &b->def[0], 0)) || (st = def_knots(g, &b->def[1], 1)))
            return st;
        gs_nurbs_surface_init(&surf);
        if (gs_surface_def_to_nurbs(&b->def[0], &b->def[1], b->pts, b->nweights ? b->w : NULL, &surf, &e))
            return fail(g, "patch '%s': %s", b->name, e.msg);
        g->line = line;
        if ((st = add_shape(g, b->name, &s)) || (st = shape_surface(g, s, &surf)))
            gs_nurbs_surface_release(&surf);
    }
    block_clear(b);
    return st;
}

/* ------------------------------------------------------------ the statements ---- */

static gs_status argc_is(gsm *g, int n, int lo, int hi, const char *usage)
{
    if (n < lo || (hi >= 0 && n > hi))
        return fail(g, "expected: %s", usage);
    return GS_OK;
}

static gs_status st_line_arc(gsm *g, char **t, int n)
{
    gs_nurbs_curve c;
    gs_err e;
    gs_status st;
    gs_vec3 a, b, x, y;
    double r, s0, s1;
    gs_nurbs_curve_init(&c);
    if (strcmp(t[0], "line") == 0) {
        if ((st = argc_is(g, n, 8, 8, "line NAME X0 Y0 Z0 X1 Y1 Z1")) || (st = new_name(g, t[1])) ||
            (st = vec(g, t + 2, "line", 1, &a)) || (st = vec(g, t + 5, "line", 1, &b)))
            return st;
        if (gs_nurbs_curve_line(&c, a, b, &e))
            return fail_from(g, "line", &e);
    } else if (strcmp(t[0], "arc") == 0) {
        if ((st = argc_is(g, n, 14, 14, "arc NAME CX CY CZ XX XY XZ YX YY YZ R START_DEG END_DEG")) ||
            (st = new_name(g, t[1])) || (st = vec(g, t + 2, "arc centre", 1, &a)) ||
            (st = vec(g, t + 5, "arc x axis", 0, &x)) || (st = vec(g, t + 8, "arc y axis", 0, &y)) ||
            (st = length(g, t[11], "arc radius", &r)) || (st = num(g, t[12], "arc start", &s0)) ||
            (st = num(g, t[13], "arc end", &s1)))
            return st;
        x = gs_v3_unit(x);
        y = gs_v3_unit(y);
        if (gs_nurbs_curve_arc(&c, a, x, y, r, s0 * GS_PI / 180, s1 * GS_PI / 180, &e))
            return fail_from(g, "arc", &e);
    } else { /* circle NAME CX CY CZ NX NY NZ R */
        gs_vec3 nrm, ref;
        if ((st = argc_is(g, n, 9, 9, "circle NAME CX CY CZ NX NY NZ R")) || (st = new_name(g, t[1])) ||
            (st = vec(g, t + 2, "circle centre", 1, &a)) || (st = vec(g, t + 5, "circle normal", 0, &nrm)) ||
            (st = length(g, t[8], "circle radius", &r)))
            return st;
        if (!(gs_v3_norm(nrm) > 0))
            return fail(g, "circle: the normal is zero");
        nrm = gs_v3_unit(nrm);
        ref = fabs(nrm.x) < 0.9 ? gs_v3(1, 0, 0) : gs_v3(0, 1, 0);
        x = gs_v3_unit(gs_v3_sub(ref, gs_v3_scale(nrm, gs_v3_dot(ref, nrm))));
        y = gs_v3_cross(nrm, x);
        if (gs_nurbs_curve_arc(&c, a, x, y, r, 0, 2 * GS_PI, &e))
            return fail_from(g, "circle", &e);
    }
    if ((st = add_curve(g, t[1], &c)))
        gs_nurbs_curve_release(&c);
    return st;
}

/* The caps of a swept closed profile: its first and last rows (v = 0, 1) are the profile placed
 * at the path's ends exactly (the skinning interpolates them); each capped facing away along the
 * path's tangent there. */
static gs_status sweep_caps(gsm *g, gsm_shape *s, const gs_nurbs_surface *surf, const gs_nurbs_curve *path)
{
    int end;
    for (end = 0; end < 2; end++) {
        gs_nurbs_curve row;
        gs_nurbs_face f;
        gs_vec3 d[2];
        gs_err e;
        double a, b;
        gs_status st;
        int j = end ? surf->ncp_v - 1 : 0;
        gs_nurbs_curve_init(&row);
        gs_nurbs_face_init(&f);
        if (gs_nurbs_curve_alloc(&row, surf->degree_u, surf->ncp_u, &e))
            return fail_from(g, "sweep", &e);
        memcpy(row.knots, surf->knots_u, (size_t)surf->nknots_u * sizeof(double));
        memcpy(row.cpw, surf->cpw + 4 * (size_t)j * surf->ncp_u, (size_t)surf->ncp_u * 4 * sizeof(double));
        gs_nurbs_curve_domain(path, &a, &b);
        gs_nurbs_curve_derivs(path, end ? b : a, 1, d, &e);
        if (gs_nurbs_face_cap(&f, 1, &row, gs_v3_scale(d[1], end ? 1 : -1), &e)) {
            gs_nurbs_curve_release(&row);
            return fail(g, "sweep: capped: %s (the profile must be a closed planar curve)", e.msg);
        }
        gs_nurbs_curve_release(&row);
        if ((st = shape_face(g, s, &f))) {
            gs_nurbs_face_release(&f);
            return st;
        }
    }
    return GS_OK;
}

/* Curves named t[0..n) into a fresh array (pointers into the table, copied structs). */
static gs_status curve_list(gsm *g, char **t, int n, gs_nurbs_curve **out)
{
    gs_status st;
    int k;
    *out = malloc((size_t)(n > 0 ? n : 1) * sizeof **out);
    if (!*out)
        return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
    for (k = 0; k < n; k++) {
        const gs_nurbs_curve *c = NULL;
        if ((st = need_curve(g, t[k], &c))) {
            free(*out);
            *out = NULL;
            return st;
        }
        (*out)[k] = *c; /* shallow: read only */
    }
    return GS_OK;
}

static gs_status st_shape(gsm *g, char **t, int n)
{
    const char *kw = t[0];
    gsm_shape *s = NULL;
    gs_nurbs_surface surf;
    gs_nurbs_curve *list = NULL;
    gs_err e;
    gs_status st = GS_OK;
    gs_nurbs_surface_init(&surf);
    if (n < 2)
        return fail(g, "%s: expected a name", kw);
    if ((st = new_name(g, t[1])))
        return st;
    if (strcmp(kw, "revolve") == 0) {
        gs_vec3 p, d;
        int k;
        if ((st = argc_is(g, n, 9, -1, "revolve NAME PX PY PZ DX DY DZ CURVE...")) || (st = vec(g, t + 2, "axis point", 1, &p)) ||
            (st = vec(g, t + 5, "axis direction", 0, &d)) || (st = curve_list(g, t + 8, n - 8, &list)) ||
            (st = add_shape(g, t[1], &s)))
            goto done;
        for (k = 0; k < n - 8 && !st; k++) {
            if (gs_nurbs_surface_revolve(&surf, &list[k], p, d, 2 * GS_PI, &e)) {
                st = fail_from(g, "revolve", &e);
                break;
            }
            st = shape_surface(g, s, &surf);
        }
    } else if (strcmp(kw, "extrude") == 0) {
        gs_vec3 d;
        if ((st = argc_is(g, n, 6, 6, "extrude NAME DX DY DZ CURVE")) || (st = vec(g, t + 2, "extrude", 1, &d)) ||
            (st = curve_list(g, t + 5, 1, &list)))
            goto done;
        if (gs_nurbs_surface_extrude(&surf, &list[0], d, &e)) {
            st = fail_from(g, "extrude", &e);
            goto done;
        }
        if (!(st = add_shape(g, t[1], &s)))
            st = shape_surface(g, s, &surf);
    } else if (strcmp(kw, "ruled") == 0) {
        if ((st = argc_is(g, n, 4, 4, "ruled NAME CURVE0 CURVE1")) || (st = curve_list(g, t + 2, 2, &list)))
            goto done;
        if (gs_nurbs_surface_ruled(&surf, &list[0], &list[1], &e)) {
            st = fail_from(g, "ruled", &e);
            goto done;
        }
        if (!(st = add_shape(g, t[1], &s)))
            st = shape_surface(g, s, &surf);
    } else if (strcmp(kw, "skin") == 0) {
        int q = 0;
        if ((st = argc_is(g, n, 5, -1, "skin NAME DEGREE CURVE CURVE...")) ||
            (st = count(g, t[2], "skin degree", 1, GS_NURBS_MAX_DEGREE, &q)) || (st = curve_list(g, t + 3, n - 3, &list)))
            goto done;
        if (gs_nurbs_surface_skin(&surf, n - 3, list, q, NULL, &e)) {
            st = fail_from(g, "skin", &e);
            goto done;
        }
        if (!(st = add_shape(g, t[1], &s)))
            st = shape_surface(g, s, &surf);
    } else if (strcmp(kw, "sweep") == 0) {
        gs_vec3 r0;
        int nst = 0, q = 3, capped = n > 8 && strcmp(t[n - 1], "capped") == 0, m = n - capped;
        if ((st = argc_is(g, m, 8, 9, "sweep NAME PROFILE PATH RX RY RZ STATIONS [DEGREE] [capped]")) ||
            (st = curve_list(g, t + 2, 2, &list)) || (st = vec(g, t + 4, "sweep start frame r", 0, &r0)) ||
            (st = count(g, t[7], "sweep stations", 2, 4096, &nst)) ||
            (m == 9 && (st = count(g, t[8], "sweep degree", 1, GS_NURBS_MAX_DEGREE, &q))))
            goto done;
        if (gs_nurbs_surface_sweep(&surf, &list[0], &list[1], r0, nst, q, &e)) {
            st = fail_from(g, "sweep", &e);
            goto done;
        }
        /* the swept face first, then its caps: the tessellator samples a shared rim on the
         * first face that has it, and a flat cap's own samples are too sparse for the curved
         * face (docs/modelling.md) */
        if ((st = add_shape(g, t[1], &s)))
            goto done;
        if (capped && (st = sweep_caps(g, s, &surf, &list[1])))
            goto done;
        st = shape_surface(g, s, &surf);
        if (!st && capped) { /* move the swept face (appended last) to the front */
            gs_nurbs_face sw = s->faces[s->nfaces - 1];
            memmove(s->faces + 1, s->faces, (size_t)(s->nfaces - 1) * sizeof *s->faces);
            s->faces[0] = sw;
        }
    } else if (strcmp(kw, "cap") == 0) {
        gs_vec3 o;
        gs_nurbs_face f;
        if ((st = argc_is(g, n, 6, -1, "cap NAME OX OY OZ CURVE...")) || (st = vec(g, t + 2, "cap outward", 0, &o)) ||
            (st = curve_list(g, t + 5, n - 5, &list)))
            goto done;
        gs_nurbs_face_init(&f);
        if (gs_nurbs_face_cap(&f, n - 5, list, o, &e)) {
            st = fail_from(g, "cap", &e);
            goto done;
        }
        if ((st = add_shape(g, t[1], &s)) || (st = shape_face(g, s, &f)))
            gs_nurbs_face_release(&f);
    } else if (strcmp(kw, "box") == 0 || strcmp(kw, "target") == 0) {
        gs_nurbs_model tmp;
        int k;
        gs_nurbs_model_init(&tmp);
        if (strcmp(kw, "box") == 0) {
            double a, b, c;
            if ((st = argc_is(g, n, 5, 5, "box NAME A B C")) || (st = length(g, t[2], "box a", &a)) ||
                (st = length(g, t[3], "box b", &b)) || (st = length(g, t[4], "box c", &c)))
                goto done;
            if (gs_nurbs_model_add_box(&tmp, a, b, c, 0, &e))
                st = fail_from(g, "box", &e);
        } else {
            if ((st = argc_is(g, n, 3, 3, "target NAME SPEC")))
                goto done;
            if (gs_target_build_nurbs(t[2], &tmp, &e))
                st = fail_from(g, "target", &e);
            else if (g->unit_m != 1) {
                double I[3][3] = {{0}};
                int i;
                for (i = 0; i < 3; i++)
                    I[i][i] = g->unit_m;
                gs_nurbs_model_transform(&tmp, (const double(*)[3])I, gs_v3(0, 0, 0));
            }
        }
        if (!st && !(st = add_shape(g, t[1], &s)))
            for (k = 0; k < tmp.nfaces && !st; k++) {
                tmp.faces[k].material = 0;
                st = shape_face(g, s, &tmp.faces[k]);
            }
        gs_nurbs_model_release(&tmp);
    } else if (strcmp(kw, "group") == 0 || strcmp(kw, "flip") == 0) {
        /* group NAME SHAPE...: the faces of several shapes; flip NAME SHAPE: its faces reversed */
        int k, f;
        if ((st = argc_is(g, n, 3, strcmp(kw, "flip") == 0 ? 3 : -1,
                          strcmp(kw, "flip") == 0 ? "flip NAME SHAPE" : "group NAME SHAPE...")))
            goto done;
        for (k = 2; k < n; k++)
            if (!find_shape(g, t[k])) {
                st = fail(g, find_curve(g, t[k]) ? "'%s' is a curve, not a shape" : "no shape named '%s'", t[k]);
                goto done;
            }
        if ((st = add_shape(g, t[1], &s)))
            goto done;
        for (k = 2; k < n && !st; k++) {
            const gsm_shape *src = find_shape(g, t[k]);
            for (f = 0; f < src->nfaces && !st; f++) {
                gs_nurbs_face c;
                if (face_copy(&c, &src->faces[f], &e)) {
                    gs_nurbs_face_release(&c);
                    st = gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
                    break;
                }
                if (strcmp(kw, "flip") == 0)
                    c.reversed = !c.reversed;
                if ((st = shape_face(g, s, &c)))
                    gs_nurbs_face_release(&c);
            }
        }
    } else {
        st = fail(g, "unknown keyword '%s'", kw);
    }
done:
    free(list);
    gs_nurbs_surface_release(&surf);
    return st;
}

/* part NAME SHAPE [material MAT] [move X Y Z] [rotate RX RY RZ] */
static gs_status st_part(gsm *g, char **t, int n)
{
    const gsm_shape *s;
    double R[3][3], rot[3] = {0, 0, 0};
    gs_vec3 mv = gs_v3(0, 0, 0);
    const char *mat = "default";
    gs_nurbs_model one;
    gs_err e;
    gs_status st;
    int i, k, id;
    if ((st = argc_is(g, n, 3, -1, "part NAME SHAPE [material MAT] [move X Y Z] [rotate RX RY RZ]")) ||
        (st = name_ok(g, t[1])))
        return st;
    for (k = 0; k < g->nparts; k++)
        if (strcmp(g->parts[k], t[1]) == 0)
            return fail(g, "part '%s' is already defined", t[1]);
    if (!(s = find_shape(g, t[2])))
        return fail(g, find_curve(g, t[2]) ? "'%s' is a curve, not a shape" : "no shape named '%s'", t[2]);
    for (i = 3; i < n;) {
        if (strcmp(t[i], "material") == 0 && i + 1 < n) {
            if ((st = name_ok(g, t[i + 1])))
                return st;
            mat = t[i + 1];
            i += 2;
        } else if (strcmp(t[i], "move") == 0 && i + 3 < n) {
            if ((st = vec(g, t + i + 1, "move", 1, &mv)))
                return st;
            i += 4;
        } else if (strcmp(t[i], "rotate") == 0 && i + 3 < n) {
            if ((st = num(g, t[i + 1], "rotate", &rot[0])) || (st = num(g, t[i + 2], "rotate", &rot[1])) ||
                (st = num(g, t[i + 3], "rotate", &rot[2])))
                return st;
            i += 4;
        } else {
            return fail(g, "part: unexpected '%s' (options: material MAT, move X Y Z, rotate RX RY RZ)", t[i]);
        }
    }
    if (g->nparts == g->capp) {
        int cap = g->capp ? 2 * g->capp : 16;
        char (*np)[GSM_MAX_NAME + 1] = realloc(g->parts, (size_t)cap * sizeof *np);
        if (!np)
            return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
        g->parts = np;
        g->capp = cap;
    }
    snprintf(g->parts[g->nparts++], GSM_MAX_NAME + 1, "%s", t[1]);
    if (gs_nurbs_model_material(g->md, mat, &id, &e))
        return fail_from(g, "part", &e);
    /* the instance: the shape's faces copied, moved, then appended */
    gs_nurbs_model_init(&one);
    for (k = 0; k < s->nfaces; k++) {
        gs_nurbs_face c;
        if (face_copy(&c, &s->faces[k], &e) || gs_nurbs_model_add_face(&one, &c, &e)) {
            gs_nurbs_face_release(&c);
            gs_nurbs_model_release(&one);
            return gs_err_set(g->err, GS_ERR_NOMEM, "%s: out of memory", g->path);
        }
    }
    gs_rotation_xyz_deg(rot[0], rot[1], rot[2], R);
    gs_nurbs_model_transform(&one, (const double(*)[3])R, mv);
    for (k = 0; k < one.nfaces; k++) {
        one.faces[k].material = id;
        if (gs_nurbs_model_add_face(g->md, &one.faces[k], &e)) {
            gs_nurbs_model_release(&one);
            return fail_from(g, "part", &e);
        }
    }
    gs_nurbs_model_release(&one);
    return GS_OK;
}

static gs_status statement(gsm *g, char **t, int n)
{
    gsm_block *b = &g->b;
    gs_status st;
    if (b->kind) {
        if (strcmp(t[0], "end") == 0)
            return n == 1 ? block_end(g) : fail(g, "end takes nothing after it");
        if (strcmp(t[0], "p") == 0 || strcmp(t[0], "t") == 0) {
            if (strcmp(t[0], "t") == 0 && !(b->kind == 1 ? b->def[0].type == GS_CURVE_HERMITE
                                                         : (b->def[0].type == GS_CURVE_HERMITE ||
                                                            b->def[1].type == GS_CURVE_HERMITE)))
                return fail(g, "t: tangents are for hermite only");
            return block_point(g, t + 1, n - 1, strcmp(t[0], "t") == 0);
        }
        if (strcmp(t[0], "knots") == 0 && b->kind == 1)
            return block_knots(g, t + 1, n - 1, 0);
        if ((strcmp(t[0], "knots-u") == 0 || strcmp(t[0], "knots-v") == 0) && b->kind == 2)
            return block_knots(g, t + 1, n - 1, t[0][6] == 'v');
        return fail(g, "'%s' inside the %s block '%s' (expected p, %s or end)", t[0], b->kind == 1 ? "curve" : "patch",
                    b->name, b->kind == 1 ? "t, knots" : "t, knots-u, knots-v");
    }
    if (strcmp(t[0], "unit") == 0) {
        static const struct {
            const char *name;
            double m;
        } units[] = {{"m", 1}, {"mm", 1e-3}, {"cm", 1e-2}, {"in", 0.0254}, {"ft", 0.3048}};
        size_t i;
        if ((st = argc_is(g, n, 2, 2, "unit m|mm|cm|in|ft")))
            return st;
        for (i = 0; i < sizeof units / sizeof *units; i++)
            if (strcmp(t[1], units[i].name) == 0) {
                g->unit_m = units[i].m;
                return GS_OK;
            }
        return fail(g, "unknown unit '%s' (m, mm, cm, in, ft)", t[1]);
    }
    if (strcmp(t[0], "curve") == 0) {
        if ((st = argc_is(g, n, 3, -1, "curve NAME TYPE [degree P] [beta B1 B2]")) || (st = new_name(g, t[1])) ||
            (st = parse_type(g, t[2], &b->def[0])) || (st = type_opts(g, t + 3, n - 3, &b->def[0])))
            return st;
        b->kind = 1;
        b->line = g->line;
        snprintf(b->name, sizeof b->name, "%s", t[1]);
        return GS_OK;
    }
    if (strcmp(t[0], "patch") == 0) {
        /* patch NAME UTYPE NU VTYPE NV [degree P Q] [beta B1 B2] */
        int i;
        if ((st = argc_is(g, n, 6, -1, "patch NAME UTYPE NU VTYPE NV [degree P Q] [beta B1 B2]")) ||
            (st = new_name(g, t[1])) || (st = parse_type(g, t[2], &b->def[0])) ||
            (st = count(g, t[3], "patch nu", 1, GSM_MAX_POINTS, &b->ndef_n[0])) ||
            (st = parse_type(g, t[4], &b->def[1])) || (st = count(g, t[5], "patch nv", 1, GSM_MAX_POINTS, &b->ndef_n[1])))
            return st;
        b->def[0].degree = b->def[1].degree = 3;
        b->def[0].beta1 = b->def[1].beta1 = 1;
        b->def[0].beta2 = b->def[1].beta2 = 0;
        for (i = 6; i < n;) {
            if (strcmp(t[i], "degree") == 0 && i + 2 < n) {
                if ((st = count(g, t[i + 1], "degree", 1, GS_NURBS_MAX_DEGREE, &b->def[0].degree)) ||
                    (st = count(g, t[i + 2], "degree", 1, GS_NURBS_MAX_DEGREE, &b->def[1].degree)))
                    return st;
                i += 3;
            } else if (strcmp(t[i], "beta") == 0 && i + 2 < n) {
                if ((st = num(g, t[i + 1], "beta1", &b->def[0].beta1)) || (st = num(g, t[i + 2], "beta2", &b->def[0].beta2)))
                    return st;
                b->def[1].beta1 = b->def[0].beta1;
                b->def[1].beta2 = b->def[0].beta2;
                i += 3;
            } else {
                return fail(g, "patch: unexpected '%s' (options: degree P Q, beta B1 B2)", t[i]);
            }
        }
        b->kind = 2;
        b->line = g->line;
        snprintf(b->name, sizeof b->name, "%s", t[1]);
        return GS_OK;
    }
    if (strcmp(t[0], "end") == 0 || strcmp(t[0], "p") == 0 || strcmp(t[0], "t") == 0 || strncmp(t[0], "knots", 5) == 0)
        return fail(g, "'%s' outside a curve or patch block", t[0]);
    if (strcmp(t[0], "line") == 0 || strcmp(t[0], "arc") == 0 || strcmp(t[0], "circle") == 0)
        return st_line_arc(g, t, n);
    if (strcmp(t[0], "part") == 0)
        return st_part(g, t, n);
    return st_shape(g, t, n);
}

gs_status gs_gsm_read(const char *path, gs_nurbs_model *md, gs_err *err)
{
    gsm g;
    char *text = NULL, *line, *tok[GSM_MAX_TOKENS];
    size_t size;
    gs_nurbs_model out;
    gs_status st;
    int k;
    memset(&g, 0, sizeof g);
    g.path = path;
    g.unit_m = 1;
    g.err = err;
    gs_nurbs_model_init(&out);
    g.md = &out;
    if ((st = gs_read_file(path, &text, &size, err)))
        return st;
    if (strlen(text) != size) {
        free(text);
        return gs_err_set(err, GS_ERR_PARSE, "%s:1: not a text file (NUL byte)", path);
    }
    line = text;
    while (line && !st) {
        char *next = strchr(line, '\n'), *c;
        int n = 0;
        if (!next && !*line)
            break; /* the empty rest after the last line break is no line */
        g.line++;
        if (next)
            *next++ = '\0';
        if (strlen(line) > GSM_MAX_LINE) {
            st = fail(&g, "line longer than %d characters", GSM_MAX_LINE);
            break;
        }
        if ((c = strchr(line, '#')))
            *c = '\0';
        for (c = strtok(line, " \t\r\f\v"); c; c = strtok(NULL, " \t\r\f\v")) {
            if (n == GSM_MAX_TOKENS) {
                st = fail(&g, "more than %d words on one line", GSM_MAX_TOKENS);
                break;
            }
            tok[n++] = c;
        }
        if (!st && n)
            st = statement(&g, tok, n);
        line = next;
    }
    if (!st && g.b.kind) {
        g.line = g.b.line;
        st = fail(&g, "%s '%s' has no end (the file is truncated)", g.b.kind == 1 ? "curve" : "patch", g.b.name);
    }
    if (!st && out.nfaces == 0) {
        g.line = g.line ? g.line : 1;
        st = fail(&g, "no part: nothing to render (add 'part NAME SHAPE')");
    }
    if (!st) {
        gs_err e;
        if (gs_nurbs_model_check(&out, &e))
            st = gs_err_set(err, GS_ERR_PARSE, "%s: %s", path, e.msg);
    }
    block_clear(&g.b);
    for (k = 0; k < g.ncurves; k++)
        gs_nurbs_curve_release(&g.curves[k].c);
    free(g.curves);
    for (k = 0; k < g.nshapes; k++) {
        int f;
        for (f = 0; f < g.shapes[k].nfaces; f++)
            gs_nurbs_face_release(&g.shapes[k].faces[f]);
        free(g.shapes[k].faces);
    }
    free(g.shapes);
    free(g.parts);
    free(text);
    if (st) {
        gs_nurbs_model_release(&out);
        return st;
    }
    gs_nurbs_model_release(md);
    *md = out;
    return GS_OK;
}
