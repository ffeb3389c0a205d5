/*
 * IGES 5.3 export (gs_iges_write): a trimmed NURBS model in metres (Global unit flag 6, "M").
 * Per face: one 128 rational B-spline surface (physically dependent), per trimming curve one 126
 * in the surface's parameter space (z = 0), a 102 composite curve where a loop has several, a
 * 142 curve on surface pointing at it (BPTR, CPTR = 0, PREF = 1) and one 144 trimmed surface
 * (N1 = 0 for an untrimmed face: the outer boundary is the domain's).  A reversed face is written
 * with u and v swapped (net transposed, loops' (u, v) swapped), which turns S_u x S_v over
 * exactly.  Materials other than "default" become 314 colours named by CNAME, pointed to by the
 * faces' 144 and 128.  Reals are written with 17 significant digits (%.17g), so a read-back gives
 * the same doubles.  The file is written atomically (src/io/outfile.c).
 */
#include "grecosim/io.h"
#include "grecosim/nurbs_model.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define IW_PD_COLS 64 /* data columns of a Parameter Data record */
#define IW_GS_COLS 72 /* data columns of a Start or Global record */

typedef struct iw_str {
    char *s;
    size_t n, cap;
    int nomem;
} iw_str;

typedef struct iw_ent {
    int type, form;
    const char *status; /* "BBDDUUHH" */
    long colour;        /* 0, or -(DE of a 314) */
    char *params;       /* free-format text, parameters ended by ',' and the last by ';' */
    size_t plen;
    long pd, pcount;    /* filled when the P section is laid out */
} iw_ent;

typedef struct iw {
    iw_ent *e;
    int n, cap;
    int nomem;
} iw;

static void str_add(iw_str *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void str_add(iw_str *b, const char *fmt, ...)
{
    char tmp[128];
    va_list ap;
    int k;
    va_start(ap, fmt);
    k = vsnprintf(tmp, sizeof tmp, fmt, ap);
    va_end(ap);
    if (k < 0 || (size_t)k >= sizeof tmp) {
        b->nomem = 1;
        return;
    }
    if (b->n + (size_t)k + 1 > b->cap) {
        size_t nc = b->cap ? 2 * b->cap : 256;
        char *ns;
        while (nc < b->n + (size_t)k + 1)
            nc *= 2;
        ns = realloc(b->s, nc);
        if (!ns) {
            b->nomem = 1;
            return;
        }
        b->s = ns;
        b->cap = nc;
    }
    memcpy(b->s + b->n, tmp, (size_t)k + 1);
    b->n += (size_t)k;
}

static void p_int(iw_str *b, long v) { str_add(b, "%ld,", v); }
static void p_real(iw_str *b, double v) { str_add(b, "%.17g,", v == 0 ? 0.0 : v); }
static void p_hol(iw_str *b, const char *s)
{
    size_t n = strlen(s);
    if (n > 48)
        n = 48;
    str_add(b, "%zuH%.*s,", n, (int)n, s);
}
/* The last parameter: its ',' becomes the record delimiter. */
static void p_end(iw_str *b)
{
    if (b->n && b->s[b->n - 1] == ',')
        b->s[b->n - 1] = ';';
}

/* Add an entity with the parameter text in b (taken over); its DE sequence number in *de. */
static long add_entity(iw *w, int type, int form, const char *status, long colour, iw_str *b)
{
    iw_ent *e;
    if (b->nomem || !b->s) {
        free(b->s);
        memset(b, 0, sizeof *b);
        w->nomem = 1;
        return 0;
    }
    if (w->n == w->cap) {
        int nc = w->cap ? 2 * w->cap : 64;
        iw_ent *ne = realloc(w->e, (size_t)nc * sizeof *ne);
        if (!ne) {
            free(b->s);
            memset(b, 0, sizeof *b);
            w->nomem = 1;
            return 0;
        }
        w->e = ne;
        w->cap = nc;
    }
    e = &w->e[w->n++];
    memset(e, 0, sizeof *e);
    e->type = type;
    e->form = form;
    e->status = status;
    e->colour = colour;
    e->params = b->s;
    e->plen = b->n;
    memset(b, 0, sizeof *b);
    return 2L * (w->n - 1) + 1;
}

static int all_unit_weights(const double *cpw, int n)
{
    int k;
    for (k = 0; k < n; k++)
        if (cpw[4 * k + 3] != 1.0)
            return 0;
    return 1;
}

/* 126 in parameter space (swap: write (v, u)). */
static long write_126(iw *w, const gs_nurbs_curve *c, int swap)
{
    iw_str b = {0};
    int k;
    double a, z;
    str_add(&b, "126,");
    p_int(&b, c->ncp - 1);
    p_int(&b, c->degree);
    p_int(&b, 1); /* planar */
    p_int(&b, 0); /* open */
    p_int(&b, all_unit_weights(c->cpw, c->ncp));
    p_int(&b, 0); /* not periodic */
    for (k = 0; k < c->nknots; k++)
        p_real(&b, c->knots[k]);
    for (k = 0; k < c->ncp; k++)
        p_real(&b, c->cpw[4 * k + 3]);
    for (k = 0; k < c->ncp; k++) {
        double wt = c->cpw[4 * k + 3], x = c->cpw[4 * k] / wt, y = c->cpw[4 * k + 1] / wt;
        p_real(&b, swap ? y : x);
        p_real(&b, swap ? x : y);
        p_real(&b, 0);
    }
    gs_nurbs_curve_domain(c, &a, &z);
    p_real(&b, a);
    p_real(&b, z);
    p_real(&b, 0);
    p_real(&b, 0);
    p_real(&b, 1);
    p_end(&b);
    return add_entity(w, 126, 0, "00010500", 0, &b);
}

/* 128 (swap: transposed, u and v exchanged). */
static long write_128(iw *w, const gs_nurbs_surface *s, int swap, long colour)
{
    iw_str b = {0};
    int nu = swap ? s->ncp_v : s->ncp_u, nv = swap ? s->ncp_u : s->ncp_v;
    int pu = swap ? s->degree_v : s->degree_u, pv = swap ? s->degree_u : s->degree_v;
    int nku = swap ? s->nknots_v : s->nknots_u, nkv = swap ? s->nknots_u : s->nknots_v;
    const double *ku = swap ? s->knots_v : s->knots_u, *kv = swap ? s->knots_u : s->knots_v;
    int i, j, k;
    str_add(&b, "128,");
    p_int(&b, nu - 1);
    p_int(&b, nv - 1);
    p_int(&b, pu);
    p_int(&b, pv);
    p_int(&b, 0);
    p_int(&b, 0);
    p_int(&b, all_unit_weights(s->cpw, s->ncp_u * s->ncp_v));
    p_int(&b, 0);
    p_int(&b, 0);
    for (k = 0; k < nku; k++)
        p_real(&b, ku[k]);
    for (k = 0; k < nkv; k++)
        p_real(&b, kv[k]);
    for (j = 0; j < nv; j++)
        for (i = 0; i < nu; i++) {
            int idx = swap ? j + i * s->ncp_u : i + j * s->ncp_u;
            p_real(&b, s->cpw[4 * idx + 3]);
        }
    for (j = 0; j < nv; j++)
        for (i = 0; i < nu; i++) {
            int idx = swap ? j + i * s->ncp_u : i + j * s->ncp_u;
            const double *p = s->cpw + 4 * idx;
            p_real(&b, p[0] / p[3]);
            p_real(&b, p[1] / p[3]);
            p_real(&b, p[2] / p[3]);
        }
    p_real(&b, ku[pu]);
    p_real(&b, ku[nu]);
    p_real(&b, kv[pv]);
    p_real(&b, kv[nv]);
    p_end(&b);
    return add_entity(w, 128, 0, "00010000", colour, &b);
}

/* A loop: its 126s (and a 102 when several), then the 142 on surface sde. */
static long write_loop(iw *w, const gs_trim_loop *l, int swap, long sde)
{
    iw_str b = {0};
    long cde, *des;
    int k;
    if (l->ncurves == 1) {
        cde = write_126(w, &l->curves[0], swap);
    } else {
        des = malloc((size_t)l->ncurves * sizeof *des);
        if (!des) {
            w->nomem = 1;
            return 0;
        }
        for (k = 0; k < l->ncurves; k++)
            des[k] = write_126(w, &l->curves[k], swap);
        str_add(&b, "102,");
        p_int(&b, l->ncurves);
        for (k = 0; k < l->ncurves; k++)
            p_int(&b, des[k]);
        p_end(&b);
        free(des);
        cde = add_entity(w, 102, 0, "00010500", 0, &b);
    }
    str_add(&b, "142,");
    p_int(&b, 0);   /* CRTN: unspecified */
    p_int(&b, sde); /* SPTR */
    p_int(&b, cde); /* BPTR */
    p_int(&b, 0);   /* CPTR: none */
    p_int(&b, 1);   /* PREF: the parameter-space curve */
    p_end(&b);
    return add_entity(w, 142, 0, "00010000", 0, &b);
}

/* Pack text into records of cols data columns: breaks only after a delimiter (every parameter
 * written here is shorter than a record).  Each record: the data, then tail(col 65..72), the
 * section letter and the sequence number. */
static void put_records(FILE *f, const char *t, size_t n, int cols, long backptr, char letter, long *seq)
{
    size_t pos = 0;
    while (pos < n) {
        size_t end = pos, last = pos;
        while (end < n && end - pos < (size_t)cols) {
            end++;
            if (t[end - 1] == ',' || t[end - 1] == ';')
                last = end;
        }
        if (end < n && last > pos)
            end = last;
        if (cols == IW_PD_COLS)
            fprintf(f, "%-64.*s %7ld%c%7ld\n", (int)(end - pos), t + pos, backptr, letter, ++*seq);
        else
            fprintf(f, "%-72.*s%c%7ld\n", (int)(end - pos), t + pos, letter, ++*seq);
        pos = end;
    }
}

/* Records the P text of an entity needs (the same packing as put_records). */
static long count_records(const char *t, size_t n)
{
    size_t pos = 0;
    long c = 0;
    while (pos < n) {
        size_t end = pos, last = pos;
        while (end < n && end - pos < IW_PD_COLS) {
            end++;
            if (t[end - 1] == ',' || t[end - 1] == ';')
                last = end;
        }
        if (end < n && last > pos)
            end = last;
        c++;
        pos = end;
    }
    return c;
}

static const char *base_name(const char *path)
{
    const char *s = strrchr(path, '/');
    return s ? s + 1 : path;
}

gs_status gs_iges_write(const char *path, const gs_nurbs_model *md, gs_err *err)
{
    iw w = {0};
    iw_str g = {0};
    gs_outfile o;
    long *mat_de = NULL, seq, pd;
    double maxc = 0;
    int fi, k, m;
    char date[32];
    time_t now = time(NULL);
    struct tm tmv;
    gs_status st;
    gs_err e;
    if (!md || md->nfaces < 1)
        return gs_err_set(err, GS_ERR_ARG, "%s: the model has no faces to write", path ? path : "IGES");
    if ((st = gs_nurbs_model_check(md, &e)))
        return gs_err_set(err, st, "%s: %s", path, e.msg);
    mat_de = calloc((size_t)(md->nmats > 0 ? md->nmats : 1), sizeof *mat_de);
    if (!mat_de)
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
    /* colours for the materials used */
    for (m = 1; m < md->nmats; m++) {
        iw_str b = {0};
        unsigned h = 2166136261u;
        const char *s;
        for (fi = 0; fi < md->nfaces; fi++)
            if (md->faces[fi].material == m)
                break;
        if (fi == md->nfaces)
            continue;
        for (s = md->mat_names[m]; *s; s++)
            h = (h ^ (unsigned char)*s) * 16777619u;
        str_add(&b, "314,");
        p_real(&b, (double)(h % 101));
        p_real(&b, (double)((h / 101) % 101));
        p_real(&b, (double)((h / 10201) % 101));
        p_hol(&b, md->mat_names[m]);
        p_end(&b);
        mat_de[m] = add_entity(&w, 314, 0, "00000200", 0, &b);
    }
    for (fi = 0; fi < md->nfaces; fi++) {
        const gs_nurbs_face *f = &md->faces[fi];
        int swap = f->reversed != 0, nl = f->nloops;
        long colour = f->material > 0 && f->material < md->nmats ? -mat_de[f->material] : 0, sde, *lde;
        iw_str b = {0};
        for (k = 0; k < f->surf.ncp_u * f->surf.ncp_v; k++) {
            const double *p = f->surf.cpw + 4 * k;
            maxc = fmax(maxc, fmax(fabs(p[0] / p[3]), fmax(fabs(p[1] / p[3]), fabs(p[2] / p[3]))));
        }
        sde = write_128(&w, &f->surf, swap, colour);
        lde = malloc((size_t)(nl > 0 ? nl : 1) * sizeof *lde);
        if (!lde) {
            w.nomem = 1;
            break;
        }
        for (k = 0; k < nl; k++)
            lde[k] = write_loop(&w, &f->loops[k], swap, sde);
        str_add(&b, "144,");
        p_int(&b, sde);
        p_int(&b, nl > 0 ? 1 : 0);
        p_int(&b, nl > 0 ? nl - 1 : 0);
        p_int(&b, nl > 0 ? lde[0] : 0);
        for (k = 1; k < nl; k++)
            p_int(&b, lde[k]);
        p_end(&b);
        free(lde);
        add_entity(&w, 144, 0, "00000000", colour, &b);
    }
    free(mat_de);
    /* Global section */
    gmtime_r(&now, &tmv);
    strftime(date, sizeof date, "%Y%m%d.%H%M%S", &tmv);
    str_add(&g, "1H,,1H;,");
    p_hol(&g, "grecosim");
    p_hol(&g, base_name(path));
    p_hol(&g, "grecosim");
    p_hol(&g, "grecosim IGES 5.3 writer");
    p_int(&g, 32);
    p_int(&g, 38);
    p_int(&g, 6);
    p_int(&g, 308);
    p_int(&g, 15);
    p_hol(&g, "grecosim");
    p_real(&g, 1.0);
    p_int(&g, 6);
    p_hol(&g, "M");
    p_int(&g, 1);
    p_real(&g, 0.001);
    p_hol(&g, date);
    p_real(&g, 1e-9);
    p_real(&g, maxc);
    str_add(&g, ",");
    str_add(&g, ",");
    p_int(&g, 11);
    p_int(&g, 0);
    p_hol(&g, date);
    p_end(&g);
    if (w.nomem || g.nomem) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto out;
    }
    if ((st = gs_outfile_open(&o, path, err)))
        goto out;
    {
        static const char start[] = "grecosim: trimmed NURBS model, IGES 5.3, metres";
        long ns = 0, ng = 0, nd = 0, np = 0;
        fprintf(o.f, "%-72s%c%7ld\n", start, 'S', ++ns);
        put_records(o.f, g.s, g.n, IW_GS_COLS, 0, 'G', &ng);
        pd = 1;
        for (k = 0; k < w.n; k++) {
            iw_ent *en = &w.e[k];
            en->pd = pd;
            en->pcount = count_records(en->params, en->plen);
            pd += en->pcount;
            fprintf(o.f, "%8d%8ld%8d%8d%8d%8d%8d%8d%8s%c%7ld\n", en->type, en->pd, 0, 0, 0, 0, 0, 0, en->status, 'D',
                    ++nd);
            fprintf(o.f, "%8d%8d%8ld%8ld%8d%8s%8s%8s%8d%c%7ld\n", en->type, 0, en->colour, en->pcount, en->form, "", "",
                    "", 0, 'D', ++nd);
        }
        for (k = 0; k < w.n; k++)
            put_records(o.f, w.e[k].params, w.e[k].plen, IW_PD_COLS, 2L * k + 1, 'P', &np);
        seq = 0;
        fprintf(o.f, "S%7ldG%7ldD%7ldP%7ld%40s%c%7ld\n", ns, ng, nd, np, "", 'T', ++seq);
    }
    st = gs_outfile_commit(&o, err);
    if (st)
        gs_outfile_abort(&o);
out:
    for (k = 0; k < w.n; k++)
        free(w.e[k].params);
    free(w.e);
    free(g.s);
    return st;
}
