/* grecosim optimise: RCS shape optimisation (docs/optimisation.md). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "grecosim/io.h"
#include "grecosim/machine.h"
#include "grecosim/optimise.h"
#include "grecosim/sbr.h"
#include "grecosim/targets.h"

#define MAX_REPEAT 256

static cli_opt opt_opts[] = {
    {"target", "SPEC...", "a part: built-in target spec with $NAME variables, optionally @rx=..,ry=..,rz=..,tx=..,ty=..,tz=.. "
                          "(degrees, m) placing it; repeatable (the model is their union)", NULL, NULL},
    {"model", "FILE.igs", "an IGES model whose control points are variables (--var-cp)", NULL, NULL},
    {"var", "NAME=LOW:HIGH:START...", "a variable, repeatable", NULL, NULL},
    {"var-cp", "NAME=FILE.igs#DE:I,J:COMP...", "add variable NAME to coordinate COMP (x, y, z in m, w; or ryz, "
                                               "rxz, rxy: scale the point's distance from that axis by 1 + NAME) of "
                                               "control point I,J (* for all) of the surface of IGES entity DE; "
                                               "repeatable", NULL, NULL},
    {"sector", "KEY=V,...", "aspects x frequencies x polarisations: theta=A:B:S,phi=A:B:S or cone=HALF[,axis=x][,step=S]; "
                            "freq=F (required), pol=VV[+HH..]|all, weight=W, below=X (dBsm specification); repeatable",
     NULL, NULL},
    {"objective", "mean|mean-db|max|pNN", "each sector's term, dB (default mean: 10 log10 of the mean sigma)", NULL, NULL},
    {"constraint", "C...", "MEASURE>=V, MEASURE<=V or MEASURE=V~TOL; measures volume (m^3), area (m^2), length:x|y|z, "
                           "gap:I:J (parts, m), depth:X:Y:Z (m, positive inside); repeatable", NULL, NULL},
    {"method", "M", "steepest, powell (default), fletcher-reeves, nlopt:bobyqa, nlopt:cobyla, nlopt:slsqp", NULL, NULL},
    {"max-evals", "N", "evaluations at most (default 200)", NULL, NULL},
    {"out", "FILE.csv", "the history: one row per evaluation", NULL, NULL},
    {"plot", "FILE.svg", "the objective against the evaluations", NULL, NULL},
    {"rcs-plot", "FILE.svg", "the first sector's RCS (first frequency and polarisation) at the start and at the best point",
     NULL, NULL},
    {"model-out", "FILE", "the best model: .stl (its tessellation) or, with --model, .igs", NULL, NULL},
    {"json", "FILE", "the result: best_objective, best_vars, constraints, feasible, evaluations, method", NULL, NULL},
    {"problem", "FILE", "a problem file: one 'FLAG VALUE' per line (the flags above without --), # comments; the "
                        "command line adds to it and overrides its single values", NULL, NULL},
    {"resume", "FILE.csv", "a history (or its FILE.csv.part of an interrupted run) of the same problem: its points are "
                           "not evaluated again", NULL, NULL},
    {"threads", "N", "evaluations and aspects in parallel (default: the cores; the history is the same for any N)", NULL,
     NULL},
    {"ppw", "P", "pixels per wavelength at the highest frequency (default 16)", NULL, NULL},
    {"res", "N", "pixels across the larger projected extent instead of --ppw", NULL, NULL},
    {"chord", "M", "chordal error of the tessellation, m (default wavelength/300)", NULL, NULL},
    CLI_TERM_OPTS,
    {"bounces", "N", "reflections traced: 1 (default) or 2..16 (as rcs)", NULL, NULL},
    {"ray-density", "R", "with --bounces >= 2: rays per wavelength (default 10)", NULL, NULL},
    {"quiet", NULL, "print nothing but errors and warnings", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_optimise = {
    "optimise",
    "(--target SPEC... | --model FILE.igs --var-cp ...) --var NAME=LOW:HIGH:START... --sector S... [options]",
    "shape optimisation: targets with variables, RCS objectives over sectors, geometric constraints",
    "Minimise an RCS objective over sectors of aspects, frequencies and polarisations by changing\n"
    "variables of the target ($NAME in a target spec, IGES control points), subject to constraints on\n"
    "geometric measures.  Every evaluation is the rcs command's chain (gs_eval).  Methods: steepest\n"
    "descent, Powell's conjugate directions, Fletcher-Reeves conjugate gradients (finite-difference\n"
    "gradients; constraints by a quadratic penalty), NLopt's BOBYQA (penalty), COBYLA and SLSQP\n"
    "(constraints direct).  docs/optimisation.md.",
    opt_opts,
    cmd_optimise};

/* ---- the problem's flags: file and command line ---- */

typedef struct flagval {
    const char *name;
    char value[1200];
    char origin[1100]; /* "FILE:LINE" or "--name" */
} flagval;

typedef struct flagset {
    flagval *v;
    int n, cap;
    char *file_text;
} flagset;

static int fs_add(flagset *fs, const char *name, const char *value, const char *origin)
{
    if (fs->n == fs->cap) {
        int cap = fs->cap ? 2 * fs->cap : 64;
        flagval *nv = realloc(fs->v, (size_t)cap * sizeof *nv);
        if (!nv)
            return cli_usage_error("optimise: out of memory");
        fs->v = nv;
        fs->cap = cap;
    }
    if (strlen(value) >= sizeof fs->v[0].value)
        return cli_usage_error("%s: value too long", origin);
    fs->v[fs->n].name = name;
    snprintf(fs->v[fs->n].value, sizeof fs->v[fs->n].value, "%s", value);
    snprintf(fs->v[fs->n].origin, sizeof fs->v[fs->n].origin, "%s", origin);
    fs->n++;
    return 0;
}

static const cli_opt *find_opt(const char *name)
{
    const cli_opt *o;
    for (o = opt_opts; o->name; o++)
        if (strcmp(o->name, name) == 0)
            return o;
    return NULL;
}

static int load_problem(flagset *fs, const char *path)
{
    gs_err err = {{0}};
    gs_status st;
    size_t size;
    char *line, *save = NULL;
    int ln = 0;
    if ((st = gs_read_file(path, &fs->file_text, &size, &err)))
        return cli_fail(st, &err);
    if (strlen(fs->file_text) != size)
        return cli_usage_error("%s: not a text file (NUL byte)", path);
    for (line = fs->file_text; line; line = save) {
        char *nl = strchr(line, '\n'), *key, *val, origin[1100];
        const cli_opt *o;
        save = nl ? nl + 1 : NULL;
        if (nl)
            *nl = '\0';
        ln++;
        if (strchr(line, '#'))
            *strchr(line, '#') = '\0';
        key = gs_str_trim(line);
        if (!*key)
            continue;
        val = key + strcspn(key, " \t");
        if (*val)
            *val++ = '\0';
        val = gs_str_trim(val);
        snprintf(origin, sizeof origin, "%s:%d", path, ln);
        o = find_opt(key);
        if (!o || strcmp(key, "problem") == 0 || strcmp(key, "resume") == 0)
            return cli_usage_error("%s: unknown key '%s' (the optimise flags without --; not problem or resume)",
                                   origin, key);
        if (o->arg && !*val)
            return cli_usage_error("%s: %s needs a value", origin, key);
        if (!o->arg && *val)
            return cli_usage_error("%s: %s takes no value", origin, key);
        if (fs_add(fs, o->name, o->arg ? val : "1", origin))
            return CLI_EXIT_USAGE;
    }
    return 0;
}

/* The last value of a single-valued flag: the command line's, else the file's. */
static const char *fs_get(const flagset *fs, const char *name, const char **origin)
{
    int k;
    for (k = fs->n - 1; k >= 0; k--)
        if (strcmp(fs->v[k].name, name) == 0) {
            if (origin)
                *origin = fs->v[k].origin;
            return fs->v[k].value;
        }
    return NULL;
}

static int collect(const cli_cmd *cmd, flagset *fs)
{
    const cli_opt *o;
    const char *prob = cli_get(cmd, "problem");
    int rc;
    if (prob && (rc = load_problem(fs, prob)))
        return rc;
    for (o = cmd->opts; o->name; o++) {
        const char *vals[MAX_REPEAT];
        char origin[64];
        int n, k;
        if (strcmp(o->name, "problem") == 0)
            continue;
        if (o->arg && strstr(o->arg, "...")) {
            n = cli_get_all(cmd, o->name, vals, MAX_REPEAT);
        } else {
            vals[0] = cli_get(cmd, o->name);
            n = vals[0] != NULL;
        }
        if (n > MAX_REPEAT)
            return cli_usage_error("--%s: given %d times (at most %d)", o->name, n, MAX_REPEAT);
        snprintf(origin, sizeof origin, "--%s", o->name);
        for (k = 0; k < n; k++)
            if (fs_add(fs, o->name, vals[k], origin))
                return CLI_EXIT_USAGE;
    }
    return 0;
}

/* Every value of a repeatable flag, added by fn; errors prefixed with their origin. */
static int add_all(const flagset *fs, const char *name, gs_optp *P,
                   gs_status (*fn)(gs_optp *, const char *, gs_err *))
{
    int k;
    for (k = 0; k < fs->n; k++)
        if (strcmp(fs->v[k].name, name) == 0) {
            gs_err err = {{0}};
            gs_status st = fn(P, fs->v[k].value, &err);
            if (st) {
                if (fs->v[k].origin[0] != '-')
                    return cli_usage_error("%s: %s", fs->v[k].origin, err.msg);
                return cli_fail(st, &err);
            }
        }
    return 0;
}

static int get_double(const flagset *fs, const char *name, double def, double *out)
{
    const char *o, *v = fs_get(fs, name, &o);
    *out = def;
    if (v && (gs_parse_double(v, out) || !(*out > 0)))
        return cli_usage_error("%s: %s '%s' must be a positive number", o, name, v);
    return 0;
}

static int get_long(const flagset *fs, const char *name, long def, long lo, long hi, long *out)
{
    const char *o, *v = fs_get(fs, name, &o);
    *out = def;
    if (v && (gs_parse_int(v, out) || *out < lo || *out > hi))
        return cli_usage_error("%s: %s '%s' must be an integer from %ld to %ld", o, name, v, lo, hi);
    return 0;
}

/* ---- the history file ---- */

static void write_header(FILE *f, const gs_optp *P)
{
    int i;
    fprintf(f, "eval,iter,step,mu");
    for (i = 0; i < P->prob.nvars; i++)
        fprintf(f, ",%s", P->prob.vars[i].name);
    fprintf(f, ",objective_db,merit");
    for (i = 0; i < P->prob.ncons; i++)
        fprintf(f, ",%s,%s_bound", P->prob.cons[i].measure, P->prob.cons[i].measure);
    fprintf(f, ",feasible\n");
}

static void write_row(FILE *f, const gs_optp *P, const gs_opt_row *r, int idx)
{
    int i;
    fprintf(f, "%d,%d,%s,%.17g", idx, r->iter, r->step, r->mu);
    for (i = 0; i < P->prob.nvars; i++)
        fprintf(f, ",%.17g", r->p.x[i]);
    fprintf(f, ",%.17g,%.17g", r->p.obj, r->merit);
    for (i = 0; i < P->prob.ncons; i++)
        fprintf(f, ",%.17g,%.17g", r->p.cons[i], r->p.bound[i]);
    fprintf(f, ",%d\n", r->feasible);
}

/* A history back into rows: the header must name the same variables and constraints. */
static int read_history(const char *path, const gs_optp *P, gs_opt_row **rows, int *nrows)
{
    gs_err err = {{0}};
    gs_status st;
    char *text, *line, *save = NULL, want[8192];
    size_t size;
    int ln = 0, cap = 0;
    FILE *mf;
    *rows = NULL;
    *nrows = 0;
    if ((st = gs_read_file(path, &text, &size, &err)))
        return cli_fail(st, &err);
    mf = fmemopen(want, sizeof want, "w");
    if (!mf) {
        free(text);
        return cli_usage_error("--resume: out of memory");
    }
    write_header(mf, P);
    fputc('\0', mf);
    fclose(mf);
    want[strcspn(want, "\n")] = '\0';
    for (line = text; line; line = save) {
        char *nl = strchr(line, '\n'), *tok, *s2 = NULL;
        gs_opt_row r;
        int i, ncol = 0;
        save = nl ? nl + 1 : NULL;
        if (nl)
            *nl = '\0';
        ln++;
        if (ln == 1) {
            if (strcmp(line, want) != 0) {
                free(text);
                return cli_usage_error("%s:1: the header does not match this problem (want '%s')", path, want);
            }
            continue;
        }
        if (!*line)
            continue;
        memset(&r, 0, sizeof r);
        for (tok = strtok_r(line, ",", &s2); tok; tok = strtok_r(NULL, ",", &s2), ncol++) {
            double v;
            int c = ncol;
            if (c == 2) {
                snprintf(r.step, sizeof r.step, "%s", tok);
                continue;
            }
            if (gs_parse_double(tok, &v)) {
                free(text);
                free(*rows);
                return cli_usage_error("%s:%d: column %d: '%s' is not a number", path, ln, c + 1, tok);
            }
            if (c == 1)
                r.iter = (int)v;
            else if (c == 3)
                r.mu = v;
            else if (c >= 4 && c < 4 + P->prob.nvars)
                r.p.x[c - 4] = v;
            else if (c == 4 + P->prob.nvars)
                r.p.obj = v;
            else if (c == 5 + P->prob.nvars)
                r.merit = v;
            else if (c >= 6 + P->prob.nvars && c < 6 + P->prob.nvars + 2 * P->prob.ncons) {
                i = (c - 6 - P->prob.nvars) / 2;
                if ((c - 6 - P->prob.nvars) % 2 == 0)
                    r.p.cons[i] = v;
                else
                    r.p.bound[i] = v;
            } else
                r.feasible = (int)v;
        }
        if (ncol != 7 + P->prob.nvars + 2 * P->prob.ncons) {
            free(text);
            free(*rows);
            return cli_usage_error("%s:%d: %d columns, want %d", path, ln, ncol, 7 + P->prob.nvars + 2 * P->prob.ncons);
        }
        if (*nrows == cap) {
            gs_opt_row *nr;
            cap = cap ? 2 * cap : 64;
            nr = realloc(*rows, (size_t)cap * sizeof *nr);
            if (!nr) {
                free(text);
                free(*rows);
                return cli_usage_error("--resume: out of memory");
            }
            *rows = nr;
        }
        (*rows)[(*nrows)++] = r;
    }
    free(text);
    return 0;
}

/* ---- progress and the partial history ---- */

typedef struct run_ctx {
    const gs_optp *P;
    FILE *part;        /* OUT.part, or NULL */
    int tty, shown;
    double t0, last, best;
    int max_evals;
} run_ctx;

static void on_row(const gs_opt_row *row, int nrows, void *ud)
{
    run_ctx *c = ud;
    double t = cli_now(), el = t - c->t0;
    if (c->part) {
        write_row(c->part, c->P, row, nrows);
        fflush(c->part);
    }
    if (row->feasible && row->p.obj < c->best)
        c->best = row->p.obj;
    if (!c->tty || el < 1.0 || t - c->last < 0.2)
        return;
    c->last = t;
    fprintf(stderr, "\roptimise: %d/%d evaluations, best %.4f dB, at most %.0f s left   ", nrows, c->max_evals,
            c->best, (c->max_evals - nrows) * el / nrows);
    c->shown = 1;
}

/* ---- outputs ---- */

static gs_status write_history_plot(const char *path, const gs_opt_result *res, gs_err *err)
{
    double *x = malloc((size_t)res->evaluations * sizeof *x), *y = malloc((size_t)res->evaluations * sizeof *y),
           *yb = malloc((size_t)res->evaluations * sizeof *yb), best = INFINITY;
    gs_plot_series s[2];
    gs_status st;
    int k;
    if (!x || !y || !yb) {
        free(x);
        free(y);
        free(yb);
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
    }
    for (k = 0; k < res->evaluations; k++) {
        x[k] = k + 1;
        y[k] = res->rows[k].p.obj;
        if (res->rows[k].feasible && y[k] < best)
            best = y[k];
        yb[k] = isfinite(best) ? best : y[k];
    }
    s[0].label = "objective";
    s[0].n = (size_t)res->evaluations;
    s[0].x = x;
    s[0].y = y;
    s[1].label = "best feasible so far";
    s[1].n = (size_t)res->evaluations;
    s[1].x = x;
    s[1].y = yb;
    st = gs_plot_svg(path, "optimisation history", "evaluation", "objective, dB", s, 2, err);
    free(x);
    free(y);
    free(yb);
    return st;
}

static gs_status write_rcs_plot(const char *path, gs_optp *P, const double *x0, const double *x1, gs_err *err)
{
    const gs_optp_sector *s = &P->sectors[0];
    size_t n = s->naspects, a;
    double *ax = malloc(n * sizeof *ax), *y0 = malloc(n * sizeof *y0), *y1 = malloc(n * sizeof *y1);
    gs_plot_series ser[2];
    gs_status st;
    int same_t = 1, same_p = 1;
    const char *xl;
    if (!ax || !y0 || !y1) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    if ((st = gs_optp_sector_sigma(P, x0, 0, y0, err)) || (st = gs_optp_sector_sigma(P, x1, 0, y1, err)))
        goto done;
    for (a = 1; a < n; a++) {
        same_t &= s->theta_deg[a] == s->theta_deg[0];
        same_p &= s->phi_deg[a] == s->phi_deg[0];
    }
    xl = same_t && n > 1 ? "phi, deg" : same_p && n > 1 ? "theta, deg" : "aspect of the sector";
    for (a = 0; a < n; a++) {
        ax[a] = same_t && n > 1 ? s->phi_deg[a] : same_p && n > 1 ? s->theta_deg[a] : (double)a;
        y0[a] = gs_dbsm(y0[a]);
        y1[a] = gs_dbsm(y1[a]);
    }
    ser[0].label = "start";
    ser[0].n = n;
    ser[0].x = ax;
    ser[0].y = y0;
    ser[1].label = "best";
    ser[1].n = n;
    ser[1].x = ax;
    ser[1].y = y1;
    st = gs_plot_svg(path, s->text, xl, "RCS, dBsm", ser, 2, err);
done:
    free(ax);
    free(y0);
    free(y1);
    return st;
}

static gs_status write_model(const char *path, gs_optp *P, const double *x, gs_err *err)
{
    gs_mesh m;
    gs_nurbs_model md;
    gs_status st;
    gs_mesh_init(&m);
    gs_nurbs_model_init(&md);
    if ((st = gs_optp_build(P, x, &m, &md, err)))
        return st;
    if (gs_is_iges_path(path)) {
        st = gs_iges_write(path, &md, err);
    } else {
        gs_outfile o;
        if (!(st = gs_outfile_open(&o, path, err))) {
            if ((st = gs_stl_write(o.tmp, &m, err))) {
                gs_outfile_abort(&o);
                st = gs_err_set(err, st, "%s: could not write the STL", path);
            } else if ((st = gs_outfile_commit(&o, err))) {
                gs_outfile_abort(&o);
            }
        }
    }
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
    return st;
}

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"' || *s == '\\')
            fputc('\\', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void json_num(FILE *f, double v)
{
    if (isfinite(v))
        fprintf(f, "%.17g", v);
    else
        fprintf(f, "null");
}

static gs_status write_json(const char *path, const gs_optp *P, const gs_opt_result *res, double start_obj, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    int i;
    if ((st = gs_outfile_open(&o, path, err)))
        return st;
    fprintf(o.f, "{\n  \"method\": \"%s\",\n  \"evaluations\": %d,\n  \"stop\": \"%s\",\n  \"feasible\": %s,\n",
            gs_opt_method_name(P->prob.method), res->evaluations, res->stop, res->feasible ? "true" : "false");
    fprintf(o.f, "  \"start_objective\": ");
    json_num(o.f, start_obj);
    fprintf(o.f, ",\n  \"best_objective\": ");
    json_num(o.f, res->best.p.obj);
    fprintf(o.f, ",\n  \"best_vars\": {");
    for (i = 0; i < P->prob.nvars; i++) {
        fprintf(o.f, "%s", i ? ", " : "");
        json_str(o.f, P->prob.vars[i].name);
        fprintf(o.f, ": ");
        json_num(o.f, res->best.p.x[i]);
    }
    fprintf(o.f, "},\n  \"constraints\": {");
    for (i = 0; i < P->prob.ncons; i++) {
        fprintf(o.f, "%s", i ? ", " : "");
        json_str(o.f, P->prob.cons[i].text);
        fprintf(o.f, ": {\"value\": ");
        json_num(o.f, res->best.p.cons[i]);
        fprintf(o.f, ", \"bound\": ");
        json_num(o.f, res->best.p.bound[i]);
        fprintf(o.f, ", \"met\": %s}", gs_opt_con_violation(&P->prob.cons[i], res->best.p.cons[i]) > 0 ? "false" : "true");
    }
    fprintf(o.f, "}\n}\n");
    if ((st = gs_outfile_commit(&o, err)))
        gs_outfile_abort(&o);
    return st;
}

static gs_status add_model(gs_optp *P, const char *path, gs_err *err) { return gs_optp_load_model(P, path, err); }

int cmd_optimise(cli_cmd *cmd)
{
    flagset fs;
    gs_optp P;
    gs_err err = {{0}};
    gs_status st;
    gs_opt_result res;
    gs_opt_row *resume = NULL;
    int nresume = 0, rc = 0, has_outfile = 0;
    long maxev, thr, res_px, bounces;
    double ppw, rd, chord;
    const char *v, *origin, *out, *plot, *rplot, *mout, *json, *resume_path;
    run_ctx ctx;
    char part_path[4200];
    gs_outfile of;

    memset(&fs, 0, sizeof fs);
    memset(&res, 0, sizeof res);
    gs_optp_init(&P);
    if ((rc = collect(cmd, &fs)))
        goto done;
    out = fs_get(&fs, "out", NULL);
    plot = fs_get(&fs, "plot", NULL);
    rplot = fs_get(&fs, "rcs-plot", NULL);
    mout = fs_get(&fs, "model-out", NULL);
    json = fs_get(&fs, "json", NULL);
    resume_path = fs_get(&fs, "resume", NULL);
    if ((out && !gs_path_has_ext(out, ".csv")) || (plot && !gs_path_has_ext(plot, ".svg")) ||
        (rplot && !gs_path_has_ext(rplot, ".svg"))) {
        rc = cli_usage_error("optimise: --out must end in .csv, --plot and --rcs-plot in .svg");
        goto done;
    }
    if (mout && !gs_path_has_ext(mout, ".stl") && !gs_is_iges_path(mout)) {
        rc = cli_usage_error("--model-out: '%s' must end in .stl or .igs", mout);
        goto done;
    }
    /* the problem */
    if ((rc = add_all(&fs, "var", &P, gs_optp_add_var)) || (rc = add_all(&fs, "model", &P, add_model)) ||
        (rc = add_all(&fs, "target", &P, gs_optp_add_part)) || (rc = add_all(&fs, "var-cp", &P, gs_optp_add_binding)) ||
        (rc = add_all(&fs, "sector", &P, gs_optp_add_sector)) ||
        (rc = add_all(&fs, "constraint", &P, gs_optp_add_constraint)))
        goto done;
    if (mout && gs_is_iges_path(mout) && !P.have_model) {
        rc = cli_usage_error("--model-out: IGES output needs --model FILE.igs (write .stl for targets)");
        goto done;
    }
    if ((v = fs_get(&fs, "objective", &origin)) && (st = gs_optp_set_objective(&P, v, &err))) {
        rc = origin[0] == '-' ? cli_fail(st, &err) : cli_usage_error("%s: %s", origin, err.msg);
        goto done;
    }
    if ((v = fs_get(&fs, "method", &origin)) && (st = gs_opt_method_parse(v, &P.prob.method, &err))) {
        rc = origin[0] == '-' ? cli_fail(st, &err) : cli_usage_error("%s: %s", origin, err.msg);
        goto done;
    }
    if ((rc = get_long(&fs, "max-evals", 200, 1, 1000000, &maxev)) ||
        (rc = get_long(&fs, "threads", gs_default_threads(), 1, GS_MAX_THREADS, &thr)) ||
        (rc = get_double(&fs, "ppw", 16, &ppw)) || (rc = get_long(&fs, "res", 0, 1, 65536, &res_px)) ||
        (rc = get_double(&fs, "chord", 0, &chord)) || (rc = get_long(&fs, "bounces", 1, 1, GS_SBR_MAX_BOUNCES, &bounces)) ||
        (rc = get_double(&fs, "ray-density", GS_SBR_RAYS_PER_WAVELENGTH, &rd)))
        goto done;
    {
        /* the chain flags, through the shared helper on a command view of the merged values */
        static const char *term_flags[] = {"quad", "silhouette", "subpixel-edges", "edges"};
        cli_opt *o;
        size_t k;
        for (k = 0; k < sizeof term_flags / sizeof *term_flags; k++)
            for (o = cmd->opts; o->name; o++)
                if (strcmp(o->name, term_flags[k]) == 0)
                    o->value = fs_get(&fs, term_flags[k], NULL);
        if ((rc = cli_terms(cmd, &P.job.terms)))
            goto done;
    }
    P.prob.max_evals = (int)maxev;
    P.threads = (int)thr;
    P.chord_m = chord;
    P.job.req.ppw = ppw;
    P.job.req.res = (int)res_px;
    P.job.req.margin_px = 2;
    P.job.terms.sbr.bounces = (int)bounces;
    P.job.terms.sbr.rays_per_wavelength = rd;
    if ((st = gs_optp_finish(&P, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    if (resume_path && (rc = read_history(resume_path, &P, &resume, &nresume)))
        goto done;
    P.prob.resume = resume;
    P.prob.nresume = nresume;
    memset(&ctx, 0, sizeof ctx);
    ctx.P = &P;
    ctx.tty = isatty(2);
    ctx.t0 = cli_now();
    ctx.best = INFINITY;
    ctx.max_evals = (int)maxev;
    if (out) {
        snprintf(part_path, sizeof part_path, "%s.part", out);
        if (resume_path && strcmp(resume_path, part_path) == 0) {
            rc = cli_usage_error("--resume: give a copy of %s, not the file this run writes", part_path);
            goto done;
        }
        ctx.part = fopen(part_path, "w");
        if (!ctx.part) {
            rc = cli_usage_error("%s: cannot write", part_path);
            goto done;
        }
        write_header(ctx.part, &P);
        fflush(ctx.part);
    }
    P.prob.on_row = on_row;
    P.prob.on_row_ud = &ctx;
    st = gs_opt_run(&P.prob, &res, &err);
    if (ctx.shown)
        fputc('\n', stderr);
    if (ctx.part)
        fclose(ctx.part);
    if (st) {
        if (out)
            remove(part_path);
        rc = cli_fail(st, &err);
        goto done;
    }
    /* outputs, each atomic */
    if (out) {
        int k;
        if ((st = gs_outfile_open(&of, out, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
        has_outfile = 1;
        write_header(of.f, &P);
        for (k = 0; k < res.evaluations; k++)
            write_row(of.f, &P, &res.rows[k], k + 1);
        if ((st = gs_outfile_commit(&of, &err))) {
            rc = cli_fail(st, &err);
            goto done;
        }
        remove(part_path);
    }
    if (plot && (st = write_history_plot(plot, &res, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    if (rplot && (st = write_rcs_plot(rplot, &P, res.rows[0].p.x, res.best.p.x, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    if (mout && (st = write_model(mout, &P, res.best.p.x, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    if (json && (st = write_json(json, &P, &res, res.rows[0].p.obj, &err))) {
        rc = cli_fail(st, &err);
        goto done;
    }
    if (!fs_get(&fs, "quiet", NULL)) {
        int i;
        printf("method %s: %d evaluations (%s), %s\n", gs_opt_method_name(P.prob.method), res.evaluations, res.stop,
               res.feasible ? "feasible" : "NOT feasible");
        printf("objective: start %.4f dB, best %.4f dB (%+.4f dB)\n", res.rows[0].p.obj, res.best.p.obj,
               res.best.p.obj - res.rows[0].p.obj);
        for (i = 0; i < P.prob.nvars; i++)
            printf("  %s = %.10g (start %.10g)\n", P.prob.vars[i].name, res.best.p.x[i], P.prob.vars[i].start);
        for (i = 0; i < P.prob.ncons; i++)
            printf("  %s: %.10g (bound %.3g) %s\n", P.prob.cons[i].text, res.best.p.cons[i], res.best.p.bound[i],
                   gs_opt_con_violation(&P.prob.cons[i], res.best.p.cons[i]) > 0 ? "VIOLATED" : "met");
    }
    (void)has_outfile;
    rc = res.feasible ? CLI_EXIT_OK : CLI_EXIT_FAIL;
    if (!res.feasible)
        cli_warn("optimise: no feasible point found in %d evaluations", res.evaluations);
done:
    free(res.rows);
    free(resume);
    free(fs.v);
    free(fs.file_text);
    gs_optp_release(&P);
    return rc;
}
