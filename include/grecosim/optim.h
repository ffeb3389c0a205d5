/*
 * Shape optimisation (src/optim/): variables, constraints, the methods and their history.
 * docs/optimisation.md states the methods, the penalty and the stopping rules.
 *
 * The methods see a problem only through a batch evaluation callback (gs_opt_eval_fn): given
 * points (variable values), it returns each one's objective and constraint values.  The RCS
 * problem (targets with variables, sectors, geometric measures) is in the run layer
 * (include/grecosim/optimise.h), which gives such a callback; this layer knows nothing of RCS.
 *
 * Methods work on the variables scaled to t = (x - low) / (high - low) in [0, 1], bounds kept by
 * projection.  The thesis's own (steepest descent, Powell, Fletcher-Reeves) minimise the penalised
 * merit  m(x) = f(x) + mu sum_i (v_i(x) / s_i)^2  (v_i the violation of constraint i, s_i its scale:
 * |target|, or 1 when the target is 0) over a rising sequence of mu (GS_OPT_MU0, x GS_OPT_MU_STEP,
 * up to GS_OPT_MU_MAX) until the best point is feasible.  NLopt's BOBYQA minimises the same merit;
 * COBYLA and SLSQP take the constraints as constraints (an equality with tolerance as two
 * inequalities).
 *
 * Every evaluation requested the first time is one row of the history, in request order, which
 * does not depend on the number of threads; a point requested again is served from the cache
 * (keyed by the exact variable values) and not counted.  A history given back (resume) pre-fills
 * the cache, so a resumed run repeats the same rows and then goes on.
 */
#ifndef GRECOSIM_OPTIM_H
#define GRECOSIM_OPTIM_H

#include "grecosim/common.h"

#define GS_OPT_MAX_VARS 64
#define GS_OPT_MAX_CONS 32
#define GS_OPT_NAME_MAX 32
#define GS_OPT_MU0 1.0
#define GS_OPT_MU_STEP 1e2
#define GS_OPT_MU_MAX 1e10
#define GS_OPT_FD_STEP 1e-2     /* finite-difference step, fraction of the variable's range */
#define GS_OPT_FD_STEP_MAX 0.1  /* the largest it is raised to where the objective does not change */
#define GS_OPT_XTOL 1e-3        /* stop: a step below this fraction of the range */
#define GS_OPT_FTOL 1e-4        /* stop: an iteration improving the merit by less than this */

/* A variable: NAME=LOW:HIGH:START.  Names: a letter or '_', then letters, digits, '_'. */
typedef struct gs_opt_var {
    char name[GS_OPT_NAME_MAX];
    double lo, hi, start;
} gs_opt_var;

/* Parse "NAME=LOW:HIGH:START"; GS_ERR_ARG naming the text and why (LOW > HIGH, START outside). */
gs_status gs_opt_var_parse(const char *text, gs_opt_var *v, gs_err *err);
/* Index of the named variable, -1 if none. */
int gs_opt_var_find(const gs_opt_var *vars, int nvars, const char *name);

/* Substitute every $NAME of tmpl by the variable's value printed with %.17g into out (cap
 * bytes).  GS_ERR_ARG for an unknown $NAME (naming it) or an output that does not fit.  used
 * (may be NULL) gets 1 for every variable that tmpl refers to. */
gs_status gs_opt_subst(const char *tmpl, const gs_opt_var *vars, int nvars, const double *x, char *out, size_t cap,
                       int *used, gs_err *err);

/* A constraint's relation: value >= target, value <= target, |value - target| <= tol. */
typedef enum gs_opt_rel { GS_OPT_GE, GS_OPT_LE, GS_OPT_EQ } gs_opt_rel;

typedef struct gs_opt_con {
    char text[96];      /* as given, e.g. "volume>=0.3" */
    char measure[64];   /* the left-hand side, e.g. "volume", "length:x", "gap:1:2" */
    gs_opt_rel rel;
    double target, tol; /* tol: equalities only */
} gs_opt_con;

/* Parse "MEASURE>=V", "MEASURE<=V" or "MEASURE=V~TOL" (the measure's name is checked by the
 * caller).  GS_ERR_ARG. */
gs_status gs_opt_con_parse(const char *text, gs_opt_con *c, gs_err *err);
/* The violation (>= 0; 0 when met) of c at the value. */
double gs_opt_con_violation(const gs_opt_con *c, double value);

/* One evaluation. */
typedef struct gs_opt_point {
    double x[GS_OPT_MAX_VARS];
    double obj;                   /* the objective (dB for the RCS problem) */
    double cons[GS_OPT_MAX_CONS]; /* the constraints' measured values */
    double bound[GS_OPT_MAX_CONS];/* their stated error bounds */
    int failed;                   /* 1: the evaluation failed (the model could not be built): treated as
                                     infinitely bad; the callback keeps the reason (fail_msg) */
} gs_opt_point;

/* Evaluate n points (x filled; fill obj, cons, bound).  Points are independent: the callback may
 * run them in parallel.  A non-GS_OK status stops the method with err's message. */
typedef gs_status (*gs_opt_eval_fn)(void *ud, int n, gs_opt_point *pts, gs_err *err);

typedef enum gs_opt_method {
    GS_OPT_STEEPEST,
    GS_OPT_POWELL,
    GS_OPT_FLETCHER_REEVES,
    GS_OPT_NLOPT_BOBYQA,
    GS_OPT_NLOPT_COBYLA,
    GS_OPT_NLOPT_SLSQP
} gs_opt_method;

/* "steepest", "powell", "fletcher-reeves", "nlopt:bobyqa|cobyla|slsqp" (NLopt ones GS_ERR_ARG in a
 * build without NLopt). */
gs_status gs_opt_method_parse(const char *text, gs_opt_method *m, gs_err *err);
const char *gs_opt_method_name(gs_opt_method m);
int gs_opt_have_nlopt(void);

/* A row of the history. */
typedef struct gs_opt_row {
    gs_opt_point p;
    double merit;        /* the merit at the penalty weight of the step */
    double mu;           /* the penalty weight (0 for COBYLA and SLSQP) */
    int feasible;
    char step[16];       /* what asked for it: start, grad, line, powell, nlopt */
    int iter;            /* the method's iteration */
} gs_opt_row;

typedef struct gs_opt_problem {
    int nvars;
    gs_opt_var vars[GS_OPT_MAX_VARS];
    int ncons;
    gs_opt_con cons[GS_OPT_MAX_CONS];
    gs_opt_method method;
    int max_evals;       /* evaluations (history rows) at most */
    gs_opt_eval_fn eval;
    void *eval_ud;
    /* Called after each new history row (may be NULL). */
    void (*on_row)(const gs_opt_row *row, int nrows, void *ud);
    void *on_row_ud;
    /* Rows of an earlier run (resume): their points are served from the cache. */
    const gs_opt_row *resume;
    int nresume;
    /* Why the last failed evaluation failed (may be NULL), for the start point's message. */
    const char *fail_msg;
} gs_opt_problem;

void gs_opt_problem_init(gs_opt_problem *p);

typedef struct gs_opt_result {
    gs_opt_row best;     /* the best feasible row (the least violation if none is) */
    int feasible;
    int evaluations;     /* history rows */
    gs_opt_row *rows;    /* malloc'd history (caller frees), evaluations rows */
    const char *stop;    /* why it stopped: "converged", "max-evals" */
} gs_opt_result;

/* Run the method from the start values.  GS_ERR_ARG for an infeasible start (naming the first
 * violated constraint) or an evaluation error; the rows so far are in res->rows either way. */
gs_status gs_opt_run(const gs_opt_problem *p, gs_opt_result *res, gs_err *err);

#endif
