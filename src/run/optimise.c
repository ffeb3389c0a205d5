/*
 * The RCS shape optimisation problem (include/grecosim/optimise.h): models from variables,
 * objectives over sectors through gs_eval, constraints from the measures; the batch evaluation
 * the methods of src/optim call.
 *
 * A batch of points runs in two phases on a pool of P->threads workers: first the model of each
 * point is built (parts served from the part cache when their spec is unchanged) and measured;
 * then every (point, sector, chunk of aspects) item opens a gs_eval on that point's mesh and
 * evaluates its aspects.  Each value lands in its own slot, so the results do not depend on the
 * number of threads or on the order the items ran in.
 */
#include "grecosim/optimise.h"

#include "grecosim/greco.h"
#include "grecosim/targets.h"

#include <complex.h>
#include <ctype.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CREASE_RAD (30.0 * GS_PI / 180.0) /* as the built-in targets and the tessellator */
#define SIGMA_FLOOR_M2 1e-30

/* ---- the part cache ------------------------------------------------------------------------ */

typedef struct cache_entry {
    int valid;
    char key[GS_OPTP_SPEC_MAX];
    gs_mesh mesh;
    gs_nurbs_model md;   /* repr=nurbs parts and IGES models: the NURBS model */
    int has_md;
    unsigned long stamp;
} cache_entry;

struct gs_optp_part_cache {
    pthread_mutex_t lock;
    unsigned long clock;
    cache_entry e[GS_OPTP_MAX_PARTS][GS_OPTP_PART_CACHE];
    unsigned long hits, misses;
};

static void copy_mesh(gs_mesh *dst, const gs_mesh *src, gs_status *st)
{
    gs_mesh_init(dst);
    if ((*st = gs_mesh_append(dst, src)) == GS_OK)
        dst->chord_m = src->chord_m;
}

/* Look key up for part p: on a hit, copies into mesh (and md when want_md) and returns 1. */
static int cache_get(gs_optp_part_cache *c, int p, const char *key, gs_mesh *mesh, gs_nurbs_model *md, int *has_md,
                     gs_status *st)
{
    int k, hit = 0;
    *st = GS_OK;
    pthread_mutex_lock(&c->lock);
    for (k = 0; k < GS_OPTP_PART_CACHE; k++) {
        cache_entry *e = &c->e[p][k];
        if (e->valid && strcmp(e->key, key) == 0) {
            copy_mesh(mesh, &e->mesh, st);
            *has_md = e->has_md;
            if (!*st && e->has_md && md)
                *st = gs_nurbs_model_copy(md, &e->md, NULL);
            e->stamp = ++c->clock;
            hit = 1;
            c->hits++;
            break;
        }
    }
    if (!hit)
        c->misses++;
    pthread_mutex_unlock(&c->lock);
    return hit;
}

static void cache_put(gs_optp_part_cache *c, int p, const char *key, const gs_mesh *mesh, const gs_nurbs_model *md)
{
    int k, victim = 0;
    gs_status st;
    pthread_mutex_lock(&c->lock);
    for (k = 0; k < GS_OPTP_PART_CACHE; k++) {
        cache_entry *e = &c->e[p][k];
        if (e->valid && strcmp(e->key, key) == 0) {
            pthread_mutex_unlock(&c->lock);
            return;
        }
        if (!e->valid || (c->e[p][victim].valid && e->stamp < c->e[p][victim].stamp))
            victim = k;
    }
    {
        cache_entry *e = &c->e[p][victim];
        if (e->valid) {
            gs_mesh_release(&e->mesh);
            gs_nurbs_model_release(&e->md);
        }
        e->valid = 0;
        copy_mesh(&e->mesh, mesh, &st);
        gs_nurbs_model_init(&e->md);
        e->has_md = 0;
        if (!st && md) {
            st = gs_nurbs_model_copy(&e->md, md, NULL);
            e->has_md = st == GS_OK;
        }
        if (!st) {
            snprintf(e->key, sizeof e->key, "%s", key);
            e->stamp = ++c->clock;
            e->valid = 1;
        } else {
            gs_mesh_release(&e->mesh);
            gs_nurbs_model_release(&e->md);
        }
    }
    pthread_mutex_unlock(&c->lock);
}

/* ---- setup ----------------------------------------------------------------------------------- */

void gs_optp_init(gs_optp *P)
{
    memset(P, 0, sizeof *P);
    gs_opt_problem_init(&P->prob);
    gs_machine_default(&P->machine);
    gs_rcs_job_init(&P->job, NULL, &P->machine);
    gs_nurbs_model_init(&P->model);
    P->agg = GS_OPTP_MEAN;
    P->threads = gs_default_threads();
}

void gs_optp_release(gs_optp *P)
{
    int s, p, k;
    for (s = 0; s < P->nsectors; s++) {
        free(P->sectors[s].theta_deg);
        free(P->sectors[s].phi_deg);
    }
    gs_nurbs_model_release(&P->model);
    if (P->cache) {
        for (p = 0; p < GS_OPTP_MAX_PARTS; p++)
            for (k = 0; k < GS_OPTP_PART_CACHE; k++)
                if (P->cache->e[p][k].valid) {
                    gs_mesh_release(&P->cache->e[p][k].mesh);
                    gs_nurbs_model_release(&P->cache->e[p][k].md);
                }
        pthread_mutex_destroy(&P->cache->lock);
        free(P->cache);
    }
    memset(P, 0, sizeof *P);
}

gs_status gs_optp_add_var(gs_optp *P, const char *text, gs_err *err)
{
    gs_opt_var v;
    gs_status st;
    if (P->prob.nvars >= GS_OPT_MAX_VARS)
        return gs_err_set(err, GS_ERR_ARG, "--var: more than %d variables", GS_OPT_MAX_VARS);
    if ((st = gs_opt_var_parse(text, &v, err)))
        return st;
    if (gs_opt_var_find(P->prob.vars, P->prob.nvars, v.name) >= 0)
        return gs_err_set(err, GS_ERR_ARG, "--var '%s': variable %s given twice", text, v.name);
    P->prob.vars[P->prob.nvars++] = v;
    return GS_OK;
}

gs_status gs_optp_add_part(gs_optp *P, const char *tmpl, gs_err *err)
{
    if (P->have_model)
        return gs_err_set(err, GS_ERR_ARG, "--target: give targets or --model, not both");
    if (P->nparts >= GS_OPTP_MAX_PARTS)
        return gs_err_set(err, GS_ERR_ARG, "--target: more than %d parts", GS_OPTP_MAX_PARTS);
    if (strlen(tmpl) >= GS_OPTP_SPEC_MAX)
        return gs_err_set(err, GS_ERR_ARG, "--target '%.40s...': longer than %d characters", tmpl, GS_OPTP_SPEC_MAX - 1);
    strcpy(P->parts[P->nparts++], tmpl);
    return GS_OK;
}

gs_status gs_optp_load_model(gs_optp *P, const char *path, gs_err *err)
{
    gs_status st;
    if (P->nparts)
        return gs_err_set(err, GS_ERR_ARG, "--model: give targets or --model, not both");
    if (!gs_is_iges_path(path))
        return gs_err_set(err, GS_ERR_ARG, "--model '%s': optimise reads IGES models (.igs, .iges)", path);
    if (strlen(path) >= sizeof P->model_path)
        return gs_err_set(err, GS_ERR_ARG, "--model: path too long");
    if ((st = gs_iges_read(path, &P->model, NULL, NULL, NULL, err)))
        return st;
    strcpy(P->model_path, path);
    P->have_model = 1;
    return GS_OK;
}

gs_status gs_optp_add_binding(gs_optp *P, const char *text, gs_err *err)
{
    char buf[1200], *eq, *hash, *de_s, *ij, *comp, *c2;
    gs_optp_binding b;
    long de, iv, jv;
    int f;
    if (!P->have_model)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': needs --model FILE.igs first", text);
    if (P->nbind >= GS_OPTP_MAX_BINDINGS)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp: more than %d bindings", GS_OPTP_MAX_BINDINGS);
    if (strlen(text) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp: too long");
    strcpy(buf, text);
    eq = strchr(buf, '=');
    hash = eq ? strchr(eq, '#') : NULL;
    if (!eq || !hash)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': expected NAME=FILE.igs#DE:I,J:COMP", text);
    *eq = '\0';
    *hash = '\0';
    memset(&b, 0, sizeof b);
    b.var = gs_opt_var_find(P->prob.vars, P->prob.nvars, buf);
    if (b.var < 0)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': unknown variable %s (give it with --var first)", text, buf);
    if (strcmp(eq + 1, P->model_path) != 0) {
        const char *base = strrchr(P->model_path, '/');
        if (strcmp(eq + 1, base ? base + 1 : P->model_path) != 0)
            return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': file '%s' is not the --model '%s'", text, eq + 1,
                              P->model_path);
    }
    de_s = hash + 1;
    ij = strchr(de_s, ':');
    comp = ij ? strchr(ij + 1, ':') : NULL;
    if (!ij || !comp)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': expected NAME=FILE.igs#DE:I,J:COMP", text);
    *ij++ = '\0';
    *comp++ = '\0';
    c2 = strchr(ij, ',');
    if (!c2)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': expected I,J after the DE number", text);
    *c2++ = '\0';
    if (gs_parse_int(de_s, &de))
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': DE '%s' is not a number", text, de_s);
    for (f = 0; f < P->model.nfaces; f++)
        if (P->model.faces[f].de == de || P->model.faces[f].surf_de == de)
            break;
    if (f == P->model.nfaces)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': no face or surface with DE %ld in %s", text, de,
                          P->model_path);
    b.face = f;
    if (strcmp(ij, "*") == 0)
        iv = -1;
    else if (gs_parse_int(ij, &iv) || iv < 0 || iv >= P->model.faces[f].surf.ncp_u)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': I '%s' outside 0..%d (or *)", text, ij,
                          P->model.faces[f].surf.ncp_u - 1);
    if (strcmp(c2, "*") == 0)
        jv = -1;
    else if (gs_parse_int(c2, &jv) || jv < 0 || jv >= P->model.faces[f].surf.ncp_v)
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': J '%s' outside 0..%d (or *)", text, c2,
                          P->model.faces[f].surf.ncp_v - 1);
    b.i = (int)iv;
    b.j = (int)jv;
    if (strcmp(comp, "x") && strcmp(comp, "y") && strcmp(comp, "z") && strcmp(comp, "w") && strcmp(comp, "ryz") &&
        strcmp(comp, "rxz") && strcmp(comp, "rxy"))
        return gs_err_set(err, GS_ERR_ARG, "--var-cp '%s': COMP '%s' must be x, y, z, w, ryz, rxz or rxy", text, comp);
    strcpy(b.comp, comp);
    P->bind[P->nbind++] = b;
    return GS_OK;
}

static gs_status parse_pol(const char *v, int *pol, const char *text, gs_err *err)
{
    char buf[64], *tok, *save = NULL;
    int p;
    memset(pol, 0, GS_NPOL * sizeof *pol);
    if (strlen(v) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "--sector '%s': pol too long", text);
    strcpy(buf, v);
    for (tok = strtok_r(buf, "+", &save); tok; tok = strtok_r(NULL, "+", &save)) {
        if (strcmp(tok, "all") == 0) {
            for (p = 0; p < GS_NPOL; p++)
                pol[p] = 1;
            continue;
        }
        for (p = 0; p < GS_NPOL; p++)
            if (strcmp(tok, gs_pol_name((gs_pol)p)) == 0)
                break;
        if (p == GS_NPOL)
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': unknown polarisation '%s' (VV, HH, HV, VH, '+'-joined, or all)",
                              text, tok);
        pol[p] = 1;
    }
    for (p = 0; p < GS_NPOL; p++)
        if (pol[p])
            return GS_OK;
    return gs_err_set(err, GS_ERR_ARG, "--sector '%s': no polarisation", text);
}

static gs_vec3 axis_vec(const char *a)
{
    int neg = a[0] == '-';
    char c = a[neg];
    gs_vec3 v = gs_v3(c == 'x', c == 'y', c == 'z');
    return neg ? gs_v3_scale(v, -1) : v;
}

gs_status gs_optp_add_sector(gs_optp *P, const char *text, gs_err *err)
{
    char buf[256], *item, *save = NULL;
    const char *th = NULL, *ph = NULL, *fr = NULL, *po = NULL, *cone = NULL, *ax = "x", *stp = NULL, *wt = NULL,
               *below = NULL;
    gs_optp_sector *s;
    gs_status st;
    if (P->nsectors >= GS_OPTP_MAX_SECTORS)
        return gs_err_set(err, GS_ERR_ARG, "--sector: more than %d sectors", GS_OPTP_MAX_SECTORS);
    if (strlen(text) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "--sector '%.40s...': too long", text);
    s = &P->sectors[P->nsectors];
    memset(s, 0, sizeof *s);
    strcpy(s->text, text);
    strcpy(buf, text);
    for (item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(item, '=');
        const char **slot;
        if (!eq)
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': expected KEY=VALUE, got '%s'", text, item);
        *eq = '\0';
        slot = strcmp(item, "theta") == 0    ? &th
               : strcmp(item, "phi") == 0    ? &ph
               : strcmp(item, "freq") == 0   ? &fr
               : strcmp(item, "pol") == 0    ? &po
               : strcmp(item, "cone") == 0   ? &cone
               : strcmp(item, "axis") == 0   ? &ax
               : strcmp(item, "step") == 0   ? &stp
               : strcmp(item, "weight") == 0 ? &wt
               : strcmp(item, "below") == 0  ? &below
                                             : NULL;
        if (!slot)
            return gs_err_set(err, GS_ERR_ARG,
                              "--sector '%s': unknown key '%s' (theta, phi, cone, axis, step, freq, pol, weight, below)",
                              text, item);
        *slot = eq + 1;
    }
    if (!fr)
        return gs_err_set(err, GS_ERR_ARG, "--sector '%s': freq=F is required (Hz)", text);
    if ((st = gs_sweep_parse(fr, "--sector freq", &s->freq_hz, err)))
        return st;
    if (!(s->freq_hz.start > 0) || !(gs_sweep_value(&s->freq_hz, s->freq_hz.n - 1) > 0) || s->freq_hz.n > 10000)
        return gs_err_set(err, GS_ERR_ARG, "--sector '%s': frequencies must be positive (at most 10000)", text);
    if ((st = parse_pol(po ? po : "VV", s->pol, text, err)))
        return st;
    s->weight = 1;
    if (wt && (gs_parse_double(wt, &s->weight) || !(s->weight > 0)))
        return gs_err_set(err, GS_ERR_ARG, "--sector '%s': weight must be a positive number", text);
    s->below_dbsm = NAN;
    if (below && gs_parse_double(below, &s->below_dbsm))
        return gs_err_set(err, GS_ERR_ARG, "--sector '%s': below must be a number (dBsm)", text);
    if (cone) {
        double half, step, h;
        gs_vec3 a, e1, e2;
        size_t n = 0, cap;
        int k, kmax;
        if (th || ph)
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': give cone= or theta=/phi=, not both", text);
        if (gs_parse_double(cone, &half) || !(half >= 0 && half <= 180))
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': cone must be a half-angle of 0 to 180 degrees", text);
        step = half / 2;
        if (stp && (gs_parse_double(stp, &step) || !(step > 0)))
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': step must be a positive angle, degrees", text);
        if (!(strcmp(ax, "x") == 0 || strcmp(ax, "y") == 0 || strcmp(ax, "z") == 0 || strcmp(ax, "-x") == 0 ||
              strcmp(ax, "-y") == 0 || strcmp(ax, "-z") == 0))
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': axis must be x, y, z, -x, -y or -z", text);
        if (half == 0)
            step = 1;
        kmax = (int)floor(half / step + 1e-9);
        if (kmax > 1000)
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': more than 1000 rings (raise step)", text);
        a = axis_vec(ax);
        e1 = fabs(a.z) > 0.5 ? gs_v3(1, 0, 0) : gs_v3(0, 0, 1);
        e2 = gs_v3_cross(a, e1);
        h = step * GS_PI / 180;
        cap = 1;
        for (k = 1; k <= kmax; k++) {
            double m = floor(2 * GS_PI * sin(k * h) / h + 0.5);
            cap += (size_t)(m < 1 ? 1 : m);
        }
        if (cap > GS_OPTP_MAX_ASPECTS)
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': %zu aspects (at most %d)", text, cap, GS_OPTP_MAX_ASPECTS);
        s->theta_deg = malloc(cap * sizeof *s->theta_deg);
        s->phi_deg = malloc(cap * sizeof *s->phi_deg);
        if (!s->theta_deg || !s->phi_deg) {
            free(s->theta_deg);
            free(s->phi_deg);
            return gs_err_set(err, GS_ERR_NOMEM, "--sector: out of memory");
        }
        for (k = 0; k <= kmax; k++) {
            double psi = k * h, m = k == 0 ? 1 : floor(2 * GS_PI * sin(psi) / h + 0.5);
            int nm = m < 1 ? 1 : (int)m, j;
            for (j = 0; j < nm; j++) {
                double beta = 2 * GS_PI * j / nm;
                gs_vec3 d = gs_v3_add(gs_v3_scale(a, cos(psi)),
                                      gs_v3_scale(gs_v3_add(gs_v3_scale(e1, cos(beta)), gs_v3_scale(e2, sin(beta))),
                                                  sin(psi)));
                double z = d.z > 1 ? 1 : d.z < -1 ? -1 : d.z;
                s->theta_deg[n] = acos(z) * 180 / GS_PI;
                s->phi_deg[n] = atan2(d.y, d.x) * 180 / GS_PI;
                n++;
            }
        }
        s->naspects = n;
    } else {
        gs_sweep ts, ps;
        size_t i, j, n = 0;
        if ((st = gs_sweep_parse(th ? th : "90", "--sector theta", &ts, err)) ||
            (st = gs_sweep_parse(ph ? ph : "0", "--sector phi", &ps, err)))
            return st;
        if (ts.n * ps.n > GS_OPTP_MAX_ASPECTS)
            return gs_err_set(err, GS_ERR_ARG, "--sector '%s': %zu aspects (at most %d)", text, ts.n * ps.n,
                              GS_OPTP_MAX_ASPECTS);
        s->theta_deg = malloc(ts.n * ps.n * sizeof *s->theta_deg);
        s->phi_deg = malloc(ts.n * ps.n * sizeof *s->phi_deg);
        if (!s->theta_deg || !s->phi_deg) {
            free(s->theta_deg);
            free(s->phi_deg);
            return gs_err_set(err, GS_ERR_NOMEM, "--sector: out of memory");
        }
        for (i = 0; i < ts.n; i++)
            for (j = 0; j < ps.n; j++) {
                s->theta_deg[n] = gs_sweep_value(&ts, i);
                s->phi_deg[n] = gs_sweep_value(&ps, j);
                n++;
            }
        s->naspects = n;
    }
    P->nsectors++;
    return GS_OK;
}

/* The measure named by a constraint: kind and arguments. */
typedef struct measure_ref {
    enum { M_VOLUME, M_AREA, M_LENGTH, M_GAP, M_DEPTH } kind;
    int axis, a, b;
    gs_vec3 p;
} measure_ref;

static gs_status measure_parse(const gs_optp *P, const char *m, measure_ref *r, gs_err *err)
{
    memset(r, 0, sizeof *r);
    if (strcmp(m, "volume") == 0) {
        r->kind = M_VOLUME;
        return GS_OK;
    }
    if (strcmp(m, "area") == 0) {
        r->kind = M_AREA;
        return GS_OK;
    }
    if (strncmp(m, "length:", 7) == 0 && strlen(m) == 8 && (m[7] == 'x' || m[7] == 'y' || m[7] == 'z')) {
        r->kind = M_LENGTH;
        r->axis = m[7] - 'x';
        return GS_OK;
    }
    if (strncmp(m, "gap:", 4) == 0) {
        if (sscanf(m + 4, "%d:%d", &r->a, &r->b) != 2 || r->a < 1 || r->b < 1 || r->a > P->nparts ||
            r->b > P->nparts || r->a == r->b)
            return gs_err_set(err, GS_ERR_ARG, "--constraint: '%s': gap:I:J needs two different parts of 1..%d", m,
                              P->nparts);
        r->kind = M_GAP;
        return GS_OK;
    }
    if (strncmp(m, "depth:", 6) == 0) {
        char buf[64], *a, *b, *c, *save = NULL;
        snprintf(buf, sizeof buf, "%s", m + 6);
        a = strtok_r(buf, ":", &save);
        b = strtok_r(NULL, ":", &save);
        c = strtok_r(NULL, ":", &save);
        if (!a || !b || !c || strtok_r(NULL, ":", &save) || gs_parse_double(a, &r->p.x) || gs_parse_double(b, &r->p.y) ||
            gs_parse_double(c, &r->p.z))
            return gs_err_set(err, GS_ERR_ARG, "--constraint: '%s': expected depth:X:Y:Z (m)", m);
        r->kind = M_DEPTH;
        return GS_OK;
    }
    return gs_err_set(err, GS_ERR_ARG,
                      "--constraint: unknown measure '%s' (volume, area, length:x|y|z, gap:I:J, depth:X:Y:Z)", m);
}

gs_status gs_optp_add_constraint(gs_optp *P, const char *text, gs_err *err)
{
    gs_opt_con c;
    measure_ref r;
    gs_status st;
    if (P->prob.ncons >= GS_OPT_MAX_CONS)
        return gs_err_set(err, GS_ERR_ARG, "--constraint: more than %d constraints", GS_OPT_MAX_CONS);
    if ((st = gs_opt_con_parse(text, &c, err)) || (st = measure_parse(P, c.measure, &r, err)))
        return st;
    P->prob.cons[P->prob.ncons++] = c;
    return GS_OK;
}

gs_status gs_optp_set_objective(gs_optp *P, const char *text, gs_err *err)
{
    if (strcmp(text, "mean") == 0)
        P->agg = GS_OPTP_MEAN;
    else if (strcmp(text, "mean-db") == 0)
        P->agg = GS_OPTP_MEAN_DB;
    else if (strcmp(text, "max") == 0)
        P->agg = GS_OPTP_MAX;
    else if (text[0] == 'p' && gs_parse_double(text + 1, &P->pct) == 0 && P->pct >= 0 && P->pct <= 100)
        P->agg = GS_OPTP_PCT;
    else
        return gs_err_set(err, GS_ERR_ARG, "--objective: '%s' must be mean, mean-db, max or pNN (0 <= NN <= 100)", text);
    return GS_OK;
}

static double fmax_hz(const gs_optp *P)
{
    double f = 0;
    int s;
    for (s = 0; s < P->nsectors; s++) {
        double m = gs_sweep_max(&P->sectors[s].freq_hz);
        f = m > f ? m : f;
    }
    return f;
}

static double chord_of(const gs_optp *P)
{
    double f = fmax_hz(P);
    if (P->chord_m > 0)
        return P->chord_m;
    return f > 0 ? GS_C0 / f * GS_DEFAULT_CHORD_WAVELENGTHS : 1e-3;
}

/* ---- building the model ---------------------------------------------------------------------- */

/* The placement after '@': rotations rx, ry, rz (degrees) then translations. */
static gs_status apply_placement(const char *spec, const char *pl, gs_mesh *m, gs_err *err)
{
    char buf[GS_OPTP_SPEC_MAX], *item, *save = NULL;
    double r[3] = {0, 0, 0}, t[3] = {0, 0, 0}, R[3][3], c[3], s[3];
    size_t i;
    int k;
    snprintf(buf, sizeof buf, "%s", pl);
    for (item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(item, '=');
        double v;
        const char *keys[] = {"rx", "ry", "rz", "tx", "ty", "tz"};
        if (!eq)
            return gs_err_set(err, GS_ERR_ARG, "target '%s': placement '%s' needs KEY=VALUE (rx, ry, rz, tx, ty, tz)",
                              spec, item);
        *eq = '\0';
        if (gs_parse_double(eq + 1, &v))
            return gs_err_set(err, GS_ERR_ARG, "target '%s': placement %s must be a number", spec, item);
        for (k = 0; k < 6; k++)
            if (strcmp(item, keys[k]) == 0)
                break;
        if (k == 6)
            return gs_err_set(err, GS_ERR_ARG, "target '%s': unknown placement key '%s' (rx, ry, rz, tx, ty, tz)", spec,
                              item);
        if (k < 3)
            r[k] = v * GS_PI / 180;
        else
            t[k - 3] = v;
    }
    for (k = 0; k < 3; k++) {
        c[k] = cos(r[k]);
        s[k] = sin(r[k]);
    }
    /* R = Rz Ry Rx */
    R[0][0] = c[2] * c[1];
    R[0][1] = c[2] * s[1] * s[0] - s[2] * c[0];
    R[0][2] = c[2] * s[1] * c[0] + s[2] * s[0];
    R[1][0] = s[2] * c[1];
    R[1][1] = s[2] * s[1] * s[0] + c[2] * c[0];
    R[1][2] = s[2] * s[1] * c[0] - c[2] * s[0];
    R[2][0] = -s[1];
    R[2][1] = c[1] * s[0];
    R[2][2] = c[1] * c[0];
    for (i = 0; i < m->nverts; i++) {
        gs_vec3 p = m->pos[i];
        m->pos[i] = gs_v3(R[0][0] * p.x + R[0][1] * p.y + R[0][2] * p.z + t[0],
                          R[1][0] * p.x + R[1][1] * p.y + R[1][2] * p.z + t[1],
                          R[2][0] * p.x + R[2][1] * p.y + R[2][2] * p.z + t[2]);
        if (m->nrm) {
            gs_vec3 n = m->nrm[i];
            m->nrm[i] = gs_v3(R[0][0] * n.x + R[0][1] * n.y + R[0][2] * n.z, R[1][0] * n.x + R[1][1] * n.y + R[1][2] * n.z,
                              R[2][0] * n.x + R[2][1] * n.y + R[2][2] * n.z);
        }
    }
    return GS_OK;
}

/* Part p at x: its mesh (placed) and, for repr=nurbs, its NURBS model (not placed: only its
 * volume and area are used, which a rigid placement keeps). */
static gs_status build_part(gs_optp *P, int p, const double *x, gs_mesh *m, gs_nurbs_model *md, int *has_md,
                            gs_err *err)
{
    char spec[GS_OPTP_SPEC_MAX], *at;
    gs_status st;
    if ((st = gs_opt_subst(P->parts[p], P->prob.vars, P->prob.nvars, x, spec, sizeof spec, NULL, err)))
        return st;
    at = strchr(spec, '@');
    if (at)
        *at++ = '\0';
    gs_mesh_init(m);
    *has_md = 0;
    if (!cache_get(P->cache, p, spec, m, md, has_md, &st)) {
        if ((st = gs_target_build(spec, chord_of(P), m, err)))
            return st;
        if (strstr(spec, "repr=nurbs")) {
            if ((st = gs_target_build_nurbs(spec, md, err))) {
                gs_mesh_release(m);
                return st;
            }
            *has_md = 1;
        }
        cache_put(P->cache, p, spec, m, *has_md ? md : NULL);
    } else if (st) {
        return gs_err_set(err, st, "optimise: out of memory");
    }
    if (at && (st = apply_placement(spec, at, m, err))) {
        gs_mesh_release(m);
        return st;
    }
    return GS_OK;
}

static double *comp_ptr(gs_vec3 *p, char c) { return c == 'x' ? &p->x : c == 'y' ? &p->y : &p->z; }

/* The IGES model with the bindings applied at x. */
static gs_status edit_model(const gs_optp *P, const double *x, gs_nurbs_model *md, gs_err *err)
{
    gs_status st;
    int b;
    if ((st = gs_nurbs_model_copy(md, &P->model, err)))
        return st;
    for (b = 0; b < P->nbind; b++) {
        const gs_optp_binding *bd = &P->bind[b];
        gs_nurbs_surface *s = &md->faces[bd->face].surf;
        int i0 = bd->i < 0 ? 0 : bd->i, i1 = bd->i < 0 ? s->ncp_u - 1 : bd->i;
        int j0 = bd->j < 0 ? 0 : bd->j, j1 = bd->j < 0 ? s->ncp_v - 1 : bd->j, i, j;
        double v = x[bd->var];
        for (j = j0; j <= j1; j++)
            for (i = i0; i <= i1; i++) {
                double w;
                gs_vec3 pt = gs_nurbs_surface_get_point(s, i, j, &w);
                switch (bd->comp[0]) {
                case 'x':
                    pt.x += v;
                    break;
                case 'y':
                    pt.y += v;
                    break;
                case 'z':
                    pt.z += v;
                    break;
                case 'w':
                    w += v;
                    break;
                default: { /* radial in the plane named by comp[1], comp[2]: scaled by 1 + v, so that
                            * a ring of a surface of revolution stays a circle */
                    double *a = comp_ptr(&pt, bd->comp[1]), *c = comp_ptr(&pt, bd->comp[2]);
                    *a *= 1 + v;
                    *c *= 1 + v;
                    break;
                }
                }
                if (!(w > 0))
                    return gs_err_set(err, GS_ERR_ARG, "--var-cp: weight %g of point (%d, %d) is not positive", w, i, j);
                gs_nurbs_surface_set_point(s, i, j, pt, w);
            }
    }
    return gs_nurbs_model_check(md, err);
}

/* The cache key of the IGES model at x: the bound variables' values. */
static void model_key(const gs_optp *P, const double *x, char *key, size_t cap)
{
    size_t n = 0;
    int v;
    key[0] = '\0';
    for (v = 0; v < P->prob.nvars && n + 32 < cap; v++) {
        int w = snprintf(key + n, cap - n, "%.17g,", x[v]);
        if (w > 0)
            n += (size_t)w;
    }
}

/* The model at x: merged mesh; parts' meshes in pm (nparts, init'ed) when not NULL; the NURBS
 * model for measures in md when every part has one (*has_md). */
static gs_status build_all(gs_optp *P, const double *x, gs_mesh *mesh, gs_mesh *pm, gs_nurbs_model *md, int *has_md,
                           gs_err *err)
{
    gs_status st = GS_OK;
    int p;
    gs_mesh_init(mesh);
    *has_md = 0;
    if (P->have_model) {
        char key[GS_OPTP_SPEC_MAX];
        model_key(P, x, key, sizeof key);
        if (cache_get(P->cache, 0, key, mesh, md, has_md, &st)) {
            /* the copy has no edge list: mark it as the tessellator did */
            if (!st && (st = gs_mesh_find_edges(mesh, CREASE_RAD)))
                gs_err_set(err, st, "optimise: out of memory");
            return st;
        }
        if ((st = edit_model(P, x, md, err)) ||
            (st = gs_nurbs_model_tessellate(md, chord_of(P), mesh, NULL, err)))
            return st;
        *has_md = 1;
        cache_put(P->cache, 0, key, mesh, md);
        return GS_OK;
    }
    {
        int all_md = 1;
        for (p = 0; p < P->nparts && !st; p++) {
            gs_mesh m;
            gs_nurbs_model pmd;
            int hm = 0;
            gs_nurbs_model_init(&pmd);
            st = build_part(P, p, x, &m, &pmd, &hm, err);
            if (!st) {
                all_md &= hm;
                if (hm) { /* gather the faces into md */
                    int f;
                    for (f = 0; f < pmd.nfaces && !st; f++) {
                        gs_nurbs_face fc;
                        gs_nurbs_face_init(&fc);
                        if (!(st = gs_nurbs_surface_copy(&fc.surf, &pmd.faces[f].surf, err))) {
                            fc.reversed = pmd.faces[f].reversed;
                            fc.nloops = 0;
                            if (pmd.faces[f].nloops)
                                all_md = 0;
                            st = gs_nurbs_model_add_face(md, &fc, err);
                        }
                        gs_nurbs_face_release(&fc);
                    }
                }
                if (!st && (st = gs_mesh_append(mesh, &m)))
                    gs_err_set(err, st, "optimise: out of memory");
                if (pm)
                    pm[p] = m;
                else
                    gs_mesh_release(&m);
            }
            gs_nurbs_model_release(&pmd);
        }
        *has_md = all_md && P->nparts > 0;
    }
    if (!st) {
        mesh->chord_m = chord_of(P);
        if ((st = gs_mesh_find_edges(mesh, CREASE_RAD)))
            gs_err_set(err, st, "optimise: out of memory");
    }
    return st;
}

gs_status gs_optp_build(gs_optp *P, const double *x, gs_mesh *mesh, gs_nurbs_model *md, gs_err *err)
{
    gs_nurbs_model tmp;
    int has_md;
    gs_status st;
    gs_nurbs_model_init(&tmp);
    st = build_all(P, x, mesh, NULL, &tmp, &has_md, err);
    if (!st && md && P->have_model) {
        gs_nurbs_model_release(md);
        *md = tmp;
        gs_nurbs_model_init(&tmp);
    }
    gs_nurbs_model_release(&tmp);
    if (st)
        gs_mesh_release(mesh);
    return st;
}

/* The constraints' measures of a built model. */
static gs_status measure_model(const gs_optp *P, const gs_mesh *mesh, const gs_mesh *pm, const gs_nurbs_model *md,
                               int has_md, double *vals, double *bounds, gs_err *err)
{
    gs_measure nv = {0, 0}, na = {0, 0};
    int c, nurbs_ok = 0;
    gs_status st;
    if (has_md) {
        gs_err e2;
        nurbs_ok = gs_nurbs_model_volume_area(md, &nv, &na, &e2) == GS_OK;
    }
    for (c = 0; c < P->prob.ncons; c++) {
        measure_ref r;
        gs_measure m;
        if ((st = measure_parse(P, P->prob.cons[c].measure, &r, err)))
            return st;
        switch (r.kind) {
        case M_VOLUME:
            m = nurbs_ok ? nv : gs_mesh_volume(mesh);
            break;
        case M_AREA:
            m = nurbs_ok ? na : gs_mesh_area(mesh);
            break;
        case M_LENGTH:
            m = gs_mesh_extent(mesh, r.axis);
            break;
        case M_GAP:
            m = gs_mesh_gap(&pm[r.a - 1], &pm[r.b - 1]);
            break;
        default:
            m = gs_mesh_point_depth(mesh, r.p);
            break;
        }
        vals[c] = m.value;
        bounds[c] = m.bound;
    }
    return GS_OK;
}

/* ---- evaluation -------------------------------------------------------------------------------- */

typedef struct pt_work {
    gs_mesh mesh;
    gs_mesh pm[GS_OPTP_MAX_PARTS];
    int built;
    double *sig;            /* per sector: naspects x nfreq x npol sigma, m^2 */
    size_t sig_off[GS_OPTP_MAX_SECTORS];
    gs_status st;
    gs_err err;
} pt_work;

typedef struct item {
    int pt, sec;
    size_t a0, a1;          /* aspects [a0, a1) */
} item;

typedef struct pool {
    gs_optp *P;
    gs_opt_point *pts;
    pt_work *w;
    int npts;
    item *items;
    int nitems;
    int phase;              /* 0 build and measure, 1 RCS */
    int next;
    pthread_mutex_t lock;
} pool;

static int npol_of(const gs_optp_sector *s)
{
    int p, n = 0;
    for (p = 0; p < GS_NPOL; p++)
        n += s->pol[p];
    return n;
}

static void do_build(pool *pl, int k)
{
    gs_optp *P = pl->P;
    pt_work *w = &pl->w[k];
    gs_nurbs_model md;
    int has_md = 0;
    gs_nurbs_model_init(&md);
    w->st = build_all(P, pl->pts[k].x, &w->mesh, P->have_model ? NULL : w->pm, &md, &has_md, &w->err);
    if (!w->st) {
        w->built = 1;
        w->st = measure_model(P, &w->mesh, w->pm, &md, has_md, pl->pts[k].cons, pl->pts[k].bound, &w->err);
    }
    gs_nurbs_model_release(&md);
}

static void do_item(pool *pl, const item *it)
{
    gs_optp *P = pl->P;
    pt_work *w = &pl->w[it->pt];
    const gs_optp_sector *s = &P->sectors[it->sec];
    gs_rcs_job job = P->job;
    gs_eval *e = NULL;
    gs_rcs_row *rows;
    gs_err err;
    gs_status st;
    size_t a, f;
    int p, np = npol_of(s);
    if (w->st)
        return;
    job.mesh = &w->mesh;
    job.freq_hz = s->freq_hz;
    job.threads = 1;
    job.progress = NULL;
    rows = malloc(s->freq_hz.n * sizeof *rows);
    if (!rows) {
        st = gs_err_set(&err, GS_ERR_NOMEM, "optimise: out of memory");
        goto fail;
    }
    if ((st = gs_eval_open(&e, &job, &err)))
        goto fail;
    for (a = it->a0; a < it->a1; a++) {
        double *out;
        int q = 0;
        if ((st = gs_eval_aspect(e, s->theta_deg[a], s->phi_deg[a], NULL, rows, NULL, &err)))
            goto fail;
        out = w->sig + w->sig_off[it->sec] + a * s->freq_hz.n * (size_t)np;
        for (f = 0; f < s->freq_hz.n; f++)
            for (p = 0, q = 0; p < GS_NPOL; p++)
                if (s->pol[p]) {
                    double complex v = rows[f].S.s[p];
                    out[f * (size_t)np + (size_t)q++] = creal(v) * creal(v) + cimag(v) * cimag(v);
                }
    }
    gs_eval_close(e);
    free(rows);
    return;
fail:
    gs_eval_close(e);
    free(rows);
    pthread_mutex_lock(&pl->lock);
    if (!w->st) {
        w->st = st;
        w->err = err;
    }
    pthread_mutex_unlock(&pl->lock);
}

static void *worker(void *arg)
{
    pool *pl = *(pool **)arg;
    for (;;) {
        int k;
        pthread_mutex_lock(&pl->lock);
        k = pl->next++;
        pthread_mutex_unlock(&pl->lock);
        if (pl->phase == 0) {
            if (k >= pl->npts)
                break;
            do_build(pl, k);
        } else {
            if (k >= pl->nitems)
                break;
            do_item(pl, &pl->items[k]);
        }
    }
    return NULL;
}

static void run_pool(pool *pl, int nwork)
{
    pool *ptrs[GS_PAR_MAX];
    int k, n = nwork < pl->P->threads ? nwork : pl->P->threads;
    if (n < 1)
        n = 1;
    if (n > GS_PAR_MAX)
        n = GS_PAR_MAX;
    for (k = 0; k < n; k++)
        ptrs[k] = pl;
    pl->next = 0;
    gs_run_parallel(n, worker, ptrs, sizeof ptrs[0]);
}

/* The sector's term (dB) from its sigma values. */
static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double sector_term(const gs_optp *P, const gs_optp_sector *s, double *v, size_t n)
{
    size_t i;
    double acc = 0;
    if (!isnan(s->below_dbsm)) {
        for (i = 0; i < n; i++) {
            double d = 10 * log10(v[i] > SIGMA_FLOOR_M2 ? v[i] : SIGMA_FLOOR_M2) - s->below_dbsm;
            acc += d > 0 ? d : 0;
        }
        return acc / (double)n;
    }
    switch (P->agg) {
    case GS_OPTP_MEAN:
        for (i = 0; i < n; i++)
            acc += v[i];
        acc /= (double)n;
        break;
    case GS_OPTP_MEAN_DB:
        for (i = 0; i < n; i++)
            acc += 10 * log10(v[i] > SIGMA_FLOOR_M2 ? v[i] : SIGMA_FLOOR_M2);
        return acc / (double)n;
    case GS_OPTP_MAX:
        for (i = 0; i < n; i++)
            acc = v[i] > acc ? v[i] : acc;
        break;
    default: {
        size_t r;
        qsort(v, n, sizeof *v, cmp_double);
        r = (size_t)ceil(P->pct / 100.0 * (double)n);
        acc = v[r == 0 ? 0 : r - 1];
        break;
    }
    }
    return 10 * log10(acc > SIGMA_FLOOR_M2 ? acc : SIGMA_FLOOR_M2);
}

gs_status gs_optp_eval(void *ud, int n, gs_opt_point *pts, gs_err *err)
{
    gs_optp *P = ud;
    pool pl;
    pt_work *w;
    size_t per_pt = 0;
    int k, s, nitems = 0, chunks;
    gs_status st = GS_OK;
    memset(&pl, 0, sizeof pl);
    w = calloc((size_t)n, sizeof *w);
    if (!w)
        return gs_err_set(err, GS_ERR_NOMEM, "optimise: out of memory");
    pthread_mutex_init(&pl.lock, NULL);
    pl.P = P;
    pl.pts = pts;
    pl.w = w;
    pl.npts = n;
    for (s = 0; s < P->nsectors; s++)
        per_pt += P->sectors[s].naspects * P->sectors[s].freq_hz.n * (size_t)npol_of(&P->sectors[s]);
    for (k = 0; k < n; k++) {
        size_t off = 0;
        int p;
        gs_mesh_init(&w[k].mesh);
        for (p = 0; p < GS_OPTP_MAX_PARTS; p++)
            gs_mesh_init(&w[k].pm[p]);
        w[k].sig = malloc(per_pt * sizeof *w[k].sig);
        if (!w[k].sig)
            st = gs_err_set(err, GS_ERR_NOMEM, "optimise: out of memory");
        for (s = 0; s < P->nsectors; s++) {
            w[k].sig_off[s] = off;
            off += P->sectors[s].naspects * P->sectors[s].freq_hz.n * (size_t)npol_of(&P->sectors[s]);
        }
        pts[k].failed = 0;
    }
    if (!st) {
        pl.phase = 0;
        run_pool(&pl, n);
        /* chunks of aspects: enough items for every thread */
        chunks = (P->threads + n * P->nsectors - 1) / (n * P->nsectors);
        if (chunks < 1)
            chunks = 1;
        pl.items = malloc((size_t)n * (size_t)P->nsectors * (size_t)chunks * sizeof *pl.items);
        if (!pl.items)
            st = gs_err_set(err, GS_ERR_NOMEM, "optimise: out of memory");
    }
    if (!st) {
        for (k = 0; k < n; k++)
            for (s = 0; s < P->nsectors; s++) {
                size_t na = P->sectors[s].naspects, c, nc = (size_t)chunks < na ? (size_t)chunks : na;
                for (c = 0; c < nc; c++) {
                    pl.items[nitems].pt = k;
                    pl.items[nitems].sec = s;
                    pl.items[nitems].a0 = na * c / nc;
                    pl.items[nitems].a1 = na * (c + 1) / nc;
                    nitems++;
                }
            }
        pl.nitems = nitems;
        pl.phase = 1;
        run_pool(&pl, nitems);
        for (k = 0; k < n && !st; k++) {
            if (w[k].st == GS_ERR_NOMEM) {
                st = gs_err_set(err, w[k].st, "%s", w[k].err.msg);
                break;
            }
            if (w[k].st) {
                /* a model that cannot be built or evaluated at these values: a failed point, which
                 * the methods treat as infinitely bad; its message is kept for the caller */
                pts[k].failed = 1;
                pts[k].obj = INFINITY;
                snprintf(P->last_failure, sizeof P->last_failure, "%s", w[k].err.msg);
                continue;
            }
            pts[k].obj = 0;
            for (s = 0; s < P->nsectors; s++) {
                const gs_optp_sector *sc = &P->sectors[s];
                size_t cnt = sc->naspects * sc->freq_hz.n * (size_t)npol_of(sc);
                pts[k].obj += sc->weight * sector_term(P, sc, w[k].sig + w[k].sig_off[s], cnt);
            }
        }
    }
    for (k = 0; k < n; k++) {
        int p;
        gs_mesh_release(&w[k].mesh);
        for (p = 0; p < GS_OPTP_MAX_PARTS; p++)
            gs_mesh_release(&w[k].pm[p]);
        free(w[k].sig);
    }
    free(w);
    free(pl.items);
    pthread_mutex_destroy(&pl.lock);
    return st;
}

gs_status gs_optp_measure(gs_optp *P, const double *x, double *vals, double *bounds, gs_err *err)
{
    gs_mesh mesh, pm[GS_OPTP_MAX_PARTS];
    gs_nurbs_model md;
    int has_md, p;
    gs_status st;
    gs_nurbs_model_init(&md);
    for (p = 0; p < GS_OPTP_MAX_PARTS; p++)
        gs_mesh_init(&pm[p]);
    st = build_all(P, x, &mesh, P->have_model ? NULL : pm, &md, &has_md, err);
    if (!st)
        st = measure_model(P, &mesh, pm, &md, has_md, vals, bounds, err);
    gs_mesh_release(&mesh);
    for (p = 0; p < GS_OPTP_MAX_PARTS; p++)
        gs_mesh_release(&pm[p]);
    gs_nurbs_model_release(&md);
    return st;
}

gs_status gs_optp_sector_sigma(gs_optp *P, const double *x, int s, double *sig, gs_err *err)
{
    gs_mesh mesh;
    gs_rcs_job job = P->job;
    const gs_optp_sector *sc = &P->sectors[s];
    gs_eval *e = NULL;
    gs_rcs_row *rows;
    gs_status st;
    size_t a;
    int p0 = 0;
    gs_mesh_init(&mesh);
    if ((st = gs_optp_build(P, x, &mesh, NULL, err)))
        return st;
    while (!sc->pol[p0])
        p0++;
    rows = malloc(sc->freq_hz.n * sizeof *rows);
    job.mesh = &mesh;
    job.freq_hz = sc->freq_hz;
    job.progress = NULL;
    if (!rows)
        st = gs_err_set(err, GS_ERR_NOMEM, "optimise: out of memory");
    else
        st = gs_eval_open(&e, &job, err);
    for (a = 0; !st && a < sc->naspects; a++) {
        double complex v;
        if ((st = gs_eval_aspect(e, sc->theta_deg[a], sc->phi_deg[a], NULL, rows, NULL, err)))
            break;
        v = rows[0].S.s[p0];
        sig[a] = creal(v) * creal(v) + cimag(v) * cimag(v);
    }
    gs_eval_close(e);
    free(rows);
    gs_mesh_release(&mesh);
    return st;
}

gs_status gs_optp_finish(gs_optp *P, gs_err *err)
{
    int used[GS_OPT_MAX_VARS], v, p, b;
    char buf[GS_OPTP_SPEC_MAX];
    double x[GS_OPT_MAX_VARS];
    gs_mesh mesh;
    gs_status st;
    if (!P->nparts && !P->have_model)
        return gs_err_set(err, GS_ERR_ARG, "optimise: give --target SPEC (repeatable) or --model FILE.igs");
    if (!P->nsectors)
        return gs_err_set(err, GS_ERR_ARG, "optimise: give at least one --sector");
    if (P->prob.nvars == 0)
        return gs_err_set(err, GS_ERR_ARG, "optimise: give at least one --var NAME=LOW:HIGH:START");
    if (!P->cache) {
        P->cache = calloc(1, sizeof *P->cache);
        if (!P->cache)
            return gs_err_set(err, GS_ERR_NOMEM, "optimise: out of memory");
        pthread_mutex_init(&P->cache->lock, NULL);
    }
    memset(used, 0, sizeof used);
    for (v = 0; v < P->prob.nvars; v++)
        x[v] = P->prob.vars[v].start;
    for (p = 0; p < P->nparts; p++)
        if ((st = gs_opt_subst(P->parts[p], P->prob.vars, P->prob.nvars, x, buf, sizeof buf, used, err)))
            return st;
    for (b = 0; b < P->nbind; b++)
        used[P->bind[b].var] = 1;
    for (v = 0; v < P->prob.nvars; v++)
        if (!used[v])
            return gs_err_set(err, GS_ERR_ARG, "--var %s: no target or --var-cp refers to $%s", P->prob.vars[v].name,
                              P->prob.vars[v].name);
    gs_mesh_init(&mesh);
    if ((st = gs_optp_build(P, x, &mesh, NULL, err)))
        return st;
    gs_mesh_release(&mesh);
    P->prob.eval = gs_optp_eval;
    P->prob.eval_ud = P;
    P->prob.fail_msg = P->last_failure;
    return GS_OK;
}
