/*
 * Optimisation problems (include/grecosim/optim.h): variables, $NAME substitution, constraints,
 * method names.
 */
#include "grecosim/optim.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int name_char(int c, int first) { return c == '_' || isalpha(c) || (!first && isdigit(c)); }

gs_status gs_opt_var_parse(const char *text, gs_opt_var *v, gs_err *err)
{
    char buf[256], *eq, *p[3], *save = NULL;
    int i;
    size_t n;
    if (!text || strlen(text) >= sizeof buf)
        return gs_err_set(err, GS_ERR_ARG, "--var: '%.60s': expected NAME=LOW:HIGH:START", text ? text : "");
    strcpy(buf, text);
    eq = strchr(buf, '=');
    if (!eq)
        return gs_err_set(err, GS_ERR_ARG, "--var '%s': expected NAME=LOW:HIGH:START", text);
    *eq = '\0';
    n = strlen(buf);
    if (n == 0 || n >= GS_OPT_NAME_MAX)
        return gs_err_set(err, GS_ERR_ARG, "--var '%s': the name must have 1 to %d characters", text,
                          GS_OPT_NAME_MAX - 1);
    for (i = 0; buf[i]; i++)
        if (!name_char((unsigned char)buf[i], i == 0))
            return gs_err_set(err, GS_ERR_ARG,
                              "--var '%s': bad name '%s' (a letter or '_', then letters, digits or '_')", text, buf);
    strcpy(v->name, buf);
    p[0] = strtok_r(eq + 1, ":", &save);
    p[1] = strtok_r(NULL, ":", &save);
    p[2] = strtok_r(NULL, ":", &save);
    if (!p[0] || !p[1] || !p[2] || strtok_r(NULL, ":", &save))
        return gs_err_set(err, GS_ERR_ARG, "--var '%s': expected NAME=LOW:HIGH:START", text);
    if (gs_parse_double(p[0], &v->lo) || gs_parse_double(p[1], &v->hi) || gs_parse_double(p[2], &v->start))
        return gs_err_set(err, GS_ERR_ARG, "--var '%s': LOW, HIGH and START must be finite numbers", text);
    if (!(v->lo < v->hi))
        return gs_err_set(err, GS_ERR_ARG, "--var '%s': LOW %g must be below HIGH %g", text, v->lo, v->hi);
    if (!(v->start >= v->lo && v->start <= v->hi))
        return gs_err_set(err, GS_ERR_ARG, "--var '%s': START %g is outside [%g, %g]", text, v->start, v->lo, v->hi);
    return GS_OK;
}

int gs_opt_var_find(const gs_opt_var *vars, int nvars, const char *name)
{
    int i;
    for (i = 0; i < nvars; i++)
        if (strcmp(vars[i].name, name) == 0)
            return i;
    return -1;
}

gs_status gs_opt_subst(const char *tmpl, const gs_opt_var *vars, int nvars, const double *x, char *out, size_t cap,
                       int *used, gs_err *err)
{
    size_t n = 0;
    const char *s = tmpl;
    while (*s) {
        if (*s == '$') {
            char name[GS_OPT_NAME_MAX];
            size_t k = 0;
            int i, w;
            s++;
            while (name_char((unsigned char)*s, k == 0) && k + 1 < sizeof name)
                name[k++] = *s++;
            name[k] = '\0';
            if (k == 0)
                return gs_err_set(err, GS_ERR_ARG, "'%s': '$' without a variable name", tmpl);
            i = gs_opt_var_find(vars, nvars, name);
            if (i < 0)
                return gs_err_set(err, GS_ERR_ARG, "'%s': unknown variable $%s (give it with --var %s=LOW:HIGH:START)",
                                  tmpl, name, name);
            if (used)
                used[i] = 1;
            w = snprintf(out + n, cap - n, "%.17g", x[i]);
            if (w < 0 || (size_t)w >= cap - n)
                return gs_err_set(err, GS_ERR_ARG, "'%s': too long once the variables are written", tmpl);
            n += (size_t)w;
            continue;
        }
        if (n + 1 >= cap)
            return gs_err_set(err, GS_ERR_ARG, "'%s': too long once the variables are written", tmpl);
        out[n++] = *s++;
    }
    out[n] = '\0';
    return GS_OK;
}

gs_status gs_opt_con_parse(const char *text, gs_opt_con *c, gs_err *err)
{
    const char *op;
    size_t lhs;
    char rhs[64], *tl;
    memset(c, 0, sizeof *c);
    if (!text || strlen(text) >= sizeof c->text)
        return gs_err_set(err, GS_ERR_ARG, "--constraint: '%.60s' is too long", text ? text : "");
    strcpy(c->text, text);
    if ((op = strstr(text, ">=")) != NULL)
        c->rel = GS_OPT_GE;
    else if ((op = strstr(text, "<=")) != NULL)
        c->rel = GS_OPT_LE;
    else if ((op = strchr(text, '=')) != NULL)
        c->rel = GS_OPT_EQ;
    else
        return gs_err_set(err, GS_ERR_ARG, "--constraint '%s': expected MEASURE>=V, MEASURE<=V or MEASURE=V~TOL", text);
    lhs = (size_t)(op - text);
    if (lhs == 0 || lhs >= sizeof c->measure)
        return gs_err_set(err, GS_ERR_ARG, "--constraint '%s': no measure before the relation", text);
    memcpy(c->measure, text, lhs);
    c->measure[lhs] = '\0';
    op += c->rel == GS_OPT_EQ ? 1 : 2;
    if (strlen(op) >= sizeof rhs)
        return gs_err_set(err, GS_ERR_ARG, "--constraint '%s': the value is too long", text);
    strcpy(rhs, op);
    tl = strchr(rhs, '~');
    if (c->rel == GS_OPT_EQ) {
        if (!tl)
            return gs_err_set(err, GS_ERR_ARG, "--constraint '%s': an equality needs its tolerance, MEASURE=V~TOL", text);
        *tl++ = '\0';
        if (gs_parse_double(tl, &c->tol) || !(c->tol > 0))
            return gs_err_set(err, GS_ERR_ARG, "--constraint '%s': the tolerance must be a positive number", text);
    } else if (tl) {
        return gs_err_set(err, GS_ERR_ARG, "--constraint '%s': '~TOL' is for equalities (MEASURE=V~TOL)", text);
    }
    if (gs_parse_double(rhs, &c->target))
        return gs_err_set(err, GS_ERR_ARG, "--constraint '%s': '%s' is not a number", text, rhs);
    return GS_OK;
}

double gs_opt_con_violation(const gs_opt_con *c, double value)
{
    double v;
    if (!isfinite(value))
        return INFINITY;
    switch (c->rel) {
    case GS_OPT_GE:
        v = c->target - value;
        break;
    case GS_OPT_LE:
        v = value - c->target;
        break;
    default:
        v = fabs(value - c->target) - c->tol;
        break;
    }
    return v > 0 ? v : 0;
}

static const char *const method_names[] = {"steepest",      "powell",        "fletcher-reeves",
                                           "nlopt:bobyqa", "nlopt:cobyla", "nlopt:slsqp"};

const char *gs_opt_method_name(gs_opt_method m) { return method_names[m]; }

int gs_opt_have_nlopt(void)
{
#ifdef GS_HAVE_NLOPT
    return 1;
#else
    return 0;
#endif
}

gs_status gs_opt_method_parse(const char *text, gs_opt_method *m, gs_err *err)
{
    int i;
    for (i = 0; i < (int)(sizeof method_names / sizeof *method_names); i++)
        if (text && strcmp(text, method_names[i]) == 0) {
            if (i >= GS_OPT_NLOPT_BOBYQA && !gs_opt_have_nlopt())
                return gs_err_set(err, GS_ERR_ARG, "--method: %s needs NLopt, which this build lacks (install "
                                  "libnlopt-dev and rebuild)", text);
            *m = (gs_opt_method)i;
            return GS_OK;
        }
    return gs_err_set(err, GS_ERR_ARG,
                      "--method: unknown method '%s' (steepest, powell, fletcher-reeves, nlopt:bobyqa, nlopt:cobyla, "
                      "nlopt:slsqp)",
                      text ? text : "");
}

void gs_opt_problem_init(gs_opt_problem *p)
{
    memset(p, 0, sizeof *p);
    p->method = GS_OPT_POWELL;
    p->max_evals = 200;
}
