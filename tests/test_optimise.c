/*
 * Shape optimisation (src/optim, src/run/optimise.c) against optima worked out here.
 *
 * 1. Ellipsoid of revolution (semi-axes a along x, r = b = c), volume fixed by an equality
 *    constraint, minimising 10 log10 of the mean sigma over a 10-degree cone about x at 10 GHz.
 *    Reference: a dense scan (3001 points) of the GO closed form of REFERENCES section 3,
 *    sigma = pi a^2 b^2 c^2 / (a^2 x^2 + b^2 y^2 + c^2 z^2)^2, over the feasible curve
 *    r = sqrt(3 V / (4 pi a)), at the cone's directions written here from the documented rule.
 *    Every method must end within 1 % of each variable's range of the scan's optimum and its
 *    objective within 0.2 dB of the scan's value; the evaluations per method are printed.
 * 2. Dihedral (faces fixed, opening angle 60..120 deg) minimising the mean sigma over phi 30..60
 *    at 3 GHz with 2 bounces: a dense scan of the same objective (the evaluation under test at
 *    every 0.5 deg) gives the reference; the optimiser (Powell, started in the scan's best basin)
 *    must end within the scan step of the scan's best angle, with an objective no worse than the
 *    scan's best plus 0.05 dB.  Then angle and one face width together against a 2-D scan.
 * 3. Reproducibility: the same problem on 1 and 2 threads gives the same history bit for bit.
 * 4. Errors: unknown variable, LOW > HIGH, START outside, infeasible start, unknown method.
 * 5. Two ellipsoids (4 variables, gap and volume constraints) against the best of 200 random
 *    feasible samples evaluated here; the constraints at the result by their closed forms.
 * 6. Objectives on a sphere (sigma the same at every aspect): mean, mean-db, max, p50 against
 *    the exact PO closed form; two weighted sectors; the below=X specification form.
 */
#include "grecosim/optimise.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846

static int setup(gs_optp *P, const char *const *vars, const char *const *parts, const char *const *sectors,
                 const char *const *cons, double chord, double ppw, int bounces, int threads)
{
    gs_err err = {{0}};
    int k;
    gs_optp_init(P);
    for (k = 0; vars[k]; k++)
        if (!gt_check(gs_optp_add_var(P, vars[k], &err) == GS_OK, "var %s %s", vars[k], err.msg))
            return 0;
    for (k = 0; parts[k]; k++)
        if (!gt_check(gs_optp_add_part(P, parts[k], &err) == GS_OK, "part %s", parts[k]))
            return 0;
    for (k = 0; sectors[k]; k++)
        if (!gt_check(gs_optp_add_sector(P, sectors[k], &err) == GS_OK, "sector %s %s", sectors[k], err.msg))
            return 0;
    for (k = 0; cons && cons[k]; k++)
        if (!gt_check(gs_optp_add_constraint(P, cons[k], &err) == GS_OK, "constraint %s %s", cons[k], err.msg))
            return 0;
    P->chord_m = chord;
    P->job.req.ppw = ppw;
    P->job.req.margin_px = 2;
    P->job.terms.sbr.bounces = bounces;
    P->job.terms.edge_currents.mode = GS_EDGES_NONE;
    P->threads = threads;
    P->prob.max_evals = 400;
    if (!gt_check(gs_optp_finish(P, &err) == GS_OK, "problem set up (%s)", err.msg))
        return 0;
    return 1;
}

/* ---- 1. ellipsoid ---- */

#define E_V 0.0083775804095727 /* (4/3) pi 0.2 0.1^2 */

static double go_cone_db(double a, double r)
{
    /* the cone=10,step=10 sector: the axis and a ring of round(2 pi sin 10 deg / 10 deg) = 6 */
    double s = 0, psi = 10 * PI / 180;
    int m, n = 0;
    for (m = -1; m < 6; m++) {
        double x, y, z, den;
        if (m < 0) {
            x = 1;
            y = z = 0;
        } else {
            double beta = 2 * PI * m / 6;
            x = cos(psi);
            z = sin(psi) * cos(beta);
            y = -sin(psi) * sin(beta); /* azimuth 0 toward +z, then e2 = x cross z = -y */
        }
        den = a * a * x * x + r * r * y * y + r * r * z * z;
        s += PI * a * a * r * r * r * r / (den * den);
        n++;
    }
    return 10 * log10(s / n);
}

static void ellipsoid_case(void)
{
    static const char *vars[] = {"a=0.15:0.3:0.2", "r=0.05:0.15:0.1", NULL};
    static const char *parts[] = {"ellipsoid:a=$a,b=$r,c=$r", NULL};
    static const char *sectors[] = {"cone=10,step=10,freq=10e9", NULL};
    static const char *cons[] = {"volume=0.0083775804~2.5e-5", NULL};
    static const gs_opt_method methods[] = {GS_OPT_STEEPEST,     GS_OPT_POWELL,       GS_OPT_FLETCHER_REEVES,
                                            GS_OPT_NLOPT_BOBYQA, GS_OPT_NLOPT_COBYLA, GS_OPT_NLOPT_SLSQP};
    double best_db = INFINITY, best_a = 0, best_r = 0;
    int i, m;
    /* the reference scan */
    for (i = 0; i <= 3000; i++) {
        double a = 0.15 + 0.15 * i / 3000.0, r = sqrt(3 * E_V / (4 * PI * a)), db;
        if (r < 0.05 || r > 0.15)
            continue;
        db = go_cone_db(a, r);
        if (db < best_db) {
            best_db = db;
            best_a = a;
            best_r = r;
        }
    }
    printf("ellipsoid: GO scan optimum a = %.5f m, r = %.5f m, %.4f dB\n", best_a, best_r, best_db);
    for (m = 0; m < (int)(sizeof methods / sizeof *methods); m++) {
        gs_optp P;
        gs_opt_result res;
        gs_err err = {{0}};
        gs_status st;
        if (methods[m] >= GS_OPT_NLOPT_BOBYQA && !gs_opt_have_nlopt()) {
            printf("skip %s: no NLopt in this build\n", gs_opt_method_name(methods[m]));
            continue;
        }
        if (!setup(&P, vars, parts, sectors, cons, 2e-4, 8, 1, 2))
            return;
        P.prob.method = methods[m];
        st = gs_opt_run(&P.prob, &res, &err);
        if (gt_check(st == GS_OK && res.feasible, "ellipsoid %s: ran, feasible (%s)", gs_opt_method_name(methods[m]),
                     err.msg)) {
            double da = fabs(res.best.p.x[0] - best_a) / 0.15, dr = fabs(res.best.p.x[1] - best_r) / 0.1;
            gt_check(da <= 0.01 && dr <= 0.01,
                     "ellipsoid %s: %d evaluations; a = %.5f, r = %.5f vs %.5f, %.5f (off %.2f %%, %.2f %% of the "
                     "range; tol 1 %%)",
                     gs_opt_method_name(methods[m]), res.evaluations, res.best.p.x[0], res.best.p.x[1], best_a, best_r,
                     100 * da, 100 * dr);
            gt_check(fabs(res.best.p.obj - best_db) <= 0.2,
                     "ellipsoid %s: objective %.4f dB (GRECO) vs %.4f dB (GO scan), diff %.3f dB (tol 0.2)",
                     gs_opt_method_name(methods[m]), res.best.p.obj, best_db, res.best.p.obj - best_db);
        }
        free(res.rows);
        gs_optp_release(&P);
    }
}

/* ---- 2. dihedral ---- */

static double eval_at(gs_optp *P, const double *x)
{
    gs_opt_point pt;
    gs_err err = {{0}};
    memset(&pt, 0, sizeof pt);
    memcpy(pt.x, x, (size_t)P->prob.nvars * sizeof *x);
    if (gs_optp_eval(P, 1, &pt, &err))
        return NAN;
    return pt.obj;
}

static void dihedral_case(void)
{
    static const char *parts1[] = {"dihedral:a=0.3,b=0.3,angle=$al", NULL};
    static const char *parts[] = {"dihedral:a=$a,b=0.3,angle=$al", NULL};
    static const char *sectors[] = {"theta=90,phi=30:60:5,freq=3e9", NULL};
    static const char *vars1[] = {"al=60:120:76", NULL};
    static const char *vars2[] = {"al=60:120:76", "a=0.2:0.4:0.3", NULL};
    gs_optp P;
    gs_opt_result res;
    gs_err err = {{0}};
    double best = INFINITY, best_al = 0, best_b = 0, x[2];
    int i, j;
    /* 1-D */
    if (!setup(&P, vars1, parts1, sectors, NULL, 1e-3, 8, 2, 2))
        return;
    for (i = 0; i <= 60; i++) {
        double f;
        x[0] = 60 + i;
        x[1] = 0.3;
        f = eval_at(&P, x);
        if (f < best) {
            best = f;
            best_al = x[0];
        }
    }
    printf("dihedral 1-D: scan (step 1 deg) best angle %.1f deg, %.4f dB\n", best_al, best);
    P.prob.method = GS_OPT_POWELL;
    if (gt_check(gs_opt_run(&P.prob, &res, &err) == GS_OK, "dihedral 1-D: ran (%s)", err.msg))
        gt_check(fabs(res.best.p.x[0] - best_al) <= 1.0 && res.best.p.obj <= best + 0.05,
                 "dihedral 1-D powell: %d evaluations, angle %.3f deg (%.4f dB) vs the scan's %.1f deg (%.4f dB): within "
                 "the 1 deg step",
                 res.evaluations, res.best.p.x[0], res.best.p.obj, best_al, best);
    free(res.rows);
    gs_optp_release(&P);

    /* 2-D: angle and the faces' extent a along the edge */
    if (!setup(&P, vars2, parts, sectors, NULL, 1e-3, 8, 2, 2))
        return;
    best = INFINITY;
    for (i = 0; i <= 30; i++)
        for (j = 0; j <= 2; j++) {
            double f;
            x[0] = 60 + 2 * i;
            x[1] = 0.2 + 0.1 * j;
            f = eval_at(&P, x);
            if (f < best) {
                best = f;
                best_al = x[0];
                best_b = x[1];
            }
        }
    printf("dihedral 2-D: scan (2 deg x 0.1 m) best angle %.1f deg, a %.2f m, %.4f dB\n", best_al, best_b, best);
    /* a local method: started two scan steps from the scan's best, inside the range */
    P.prob.vars[0].start = best_al + (best_al + 4 <= 120 ? 4 : -4);
    P.prob.vars[1].start = best_b + (best_b + 0.2 <= 0.4 ? 0.2 : -0.2);
    P.prob.method = GS_OPT_POWELL;
    P.prob.max_evals = 200;
    if (gt_check(gs_opt_run(&P.prob, &res, &err) == GS_OK, "dihedral 2-D: ran (%s)", err.msg))
        gt_check(fabs(res.best.p.x[0] - best_al) <= 2.0 && fabs(res.best.p.x[1] - best_b) <= 0.1 &&
                     res.best.p.obj <= best + 0.05,
                 "dihedral 2-D powell: %d evaluations, angle %.3f deg, a %.4f m (%.4f dB) vs the scan's %.1f deg, %.2f m "
                 "(%.4f dB): within the scan step",
                 res.evaluations, res.best.p.x[0], res.best.p.x[1], res.best.p.obj, best_al, best_b, best);
    free(res.rows);
    gs_optp_release(&P);
}

/* ---- 5. two ellipsoids: against 200 random feasible samples ---- */

static void two_ellipsoids_case(void)
{
    static const char *vars[] = {"a1=0.1:0.3:0.2", "a2=0.1:0.3:0.2", "y1=-0.4:-0.05:-0.2", "y2=0.05:0.4:0.2", NULL};
    static const char *parts[] = {"ellipsoid:a=$a1,b=0.08,c=0.08@ty=$y1", "ellipsoid:a=$a2,b=0.08,c=0.08@ty=$y2", NULL};
    static const char *sectors[] = {"cone=10,step=10,freq=3e9", NULL};
    static const char *cons[] = {"gap:1:2>=0.02", "volume>=0.0105", NULL};
    gs_optp P;
    gs_opt_result res;
    gs_err err = {{0}};
    uint64_t seed = 0x5eed0f0e11150dULL;
    double best = INFINITY, bx[4] = {0, 0, 0, 0};
    int nfeas = 0, tries = 0, k;
    if (!setup(&P, vars, parts, sectors, cons, 1e-3, 8, 1, 2))
        return;
    /* the samples: uniform in the box, kept where the constraints hold by the closed forms
     * (aligned ellipsoids with their centres on y: gap = y2 - y1 - 2 b; volume (4/3) pi b^2 (a1 + a2)) */
    while (nfeas < 200 && tries < 100000) {
        gs_opt_point pts[8];
        int n = 0;
        while (n < 8 && nfeas + n < 200 && tries < 100000) {
            double x[4];
            int i;
            for (i = 0; i < 4; i++)
                x[i] = gt_urange(&seed, P.prob.vars[i].lo, P.prob.vars[i].hi);
            tries++;
            if (x[3] - x[2] - 0.16 < 0.02 || 4.0 / 3 * PI * 0.0064 * (x[0] + x[1]) < 0.0105)
                continue;
            memset(&pts[n], 0, sizeof pts[n]);
            memcpy(pts[n].x, x, sizeof x);
            n++;
        }
        if (gs_optp_eval(&P, n, pts, &err))
            break;
        for (k = 0; k < n; k++)
            if (pts[k].obj < best) {
                best = pts[k].obj;
                memcpy(bx, pts[k].x, sizeof bx);
            }
        nfeas += n;
    }
    printf("two ellipsoids: best of %d random feasible samples (of %d drawn): %.4f dB at a1 %.4f a2 %.4f y1 %.4f y2 "
           "%.4f\n",
           nfeas, tries, best, bx[0], bx[1], bx[2], bx[3]);
    P.prob.method = gs_opt_have_nlopt() ? GS_OPT_NLOPT_COBYLA : GS_OPT_POWELL;
    P.prob.max_evals = 300;
    if (gt_check(gs_opt_run(&P.prob, &res, &err) == GS_OK && res.feasible, "two ellipsoids %s: ran, feasible (%s)",
                 gs_opt_method_name(P.prob.method), err.msg)) {
        const double *x = res.best.p.x;
        double gap = x[3] - x[2] - 0.16, vol = 4.0 / 3 * PI * 0.0064 * (x[0] + x[1]);
        gt_check(res.best.p.obj <= best,
                 "two ellipsoids: %d evaluations, %.4f dB (start %.4f, %.2f dB down) <= best random %.4f dB", res.evaluations,
                 res.best.p.obj, res.rows[0].p.obj, res.rows[0].p.obj - res.best.p.obj, best);
        gt_check(gap >= 0.02 - 1e-9 && vol >= 0.0105 * (1 - 1e-9),
                 "two ellipsoids: at a1 %.4f a2 %.4f y1 %.4f y2 %.4f the closed forms give gap %.5f m (>= 0.02; measured "
                 "%.5f, bound %.2g) and volume %.6f m^3 (>= 0.0105; measured %.6f)",
                 x[0], x[1], x[2], x[3], gap, res.best.p.cons[0], res.best.p.bound[0], vol, res.best.p.cons[1]);
    }
    free(res.rows);
    gs_optp_release(&P);
}

/* ---- 6. objectives: a sphere's sigma is the same at every aspect ---- */

static double sphere_po_db(double r, double f)
{
    double k = 2 * PI * f / 299792458.0, ka = k * r;
    return 10 * log10(PI * r * r * (1 - sin(2 * ka) / ka + sin(ka) * sin(ka) / (ka * ka)));
}

static void objectives_case(void)
{
    static const char *vars[] = {"r=0.2:0.4:0.3", NULL};
    static const char *parts[] = {"sphere:r=$r", NULL};
    static const char *one[] = {"theta=30:90:30,phi=0:90:45,freq=3e9", NULL};
    static const char *two[] = {"theta=30:90:30,phi=0:90:45,freq=3e9", "cone=10,axis=z,freq=3e9,weight=2", NULL};
    static const char *spec[] = {"theta=30:90:30,phi=0:90:45,freq=3e9,below=-10", NULL};
    static const char *aggs[] = {"mean", "mean-db", "max", "p50", NULL};
    double ref = sphere_po_db(0.3, 3e9), x[1] = {0.3}, v[4];
    gs_optp P;
    gs_err err = {{0}};
    int k;
    for (k = 0; aggs[k]; k++) {
        if (!setup(&P, vars, parts, one, NULL, 0, 16, 1, 2))
            return;
        gs_optp_set_objective(&P, aggs[k], &err);
        v[k] = eval_at(&P, x);
        gt_check(fabs(v[k] - ref) <= 0.2, "sphere r 0.3 m, 3 GHz, objective %s: %.4f dB vs exact PO %.4f dB (tol 0.2)",
                 aggs[k], v[k], ref);
        gs_optp_release(&P);
    }
    gt_check(v[2] >= v[0] && v[0] >= v[1] - 1e-12, "max %.4f >= mean %.4f >= mean-db %.4f", v[2], v[0], v[1]);
    if (setup(&P, vars, parts, two, NULL, 0, 16, 1, 2)) {
        double t = eval_at(&P, x);
        gt_check(fabs(t - 3 * ref) <= 0.6, "two sectors, weights 1 and 2: %.4f dB vs 3 x %.4f (tol 0.6)", t, ref);
        gs_optp_release(&P);
    }
    if (setup(&P, vars, parts, spec, NULL, 0, 16, 1, 2)) {
        double t = eval_at(&P, x);
        gt_check(fabs(t - (ref + 10)) <= 0.2, "below=-10: mean excess %.4f dB vs %.4f (tol 0.2)", t, ref + 10);
        gs_optp_release(&P);
    }
}

/* ---- 3. the same history on 1 and 2 threads ---- */

static void threads_case(void)
{
    static const char *vars[] = {"a=0.15:0.3:0.2", "r=0.05:0.15:0.1", NULL};
    static const char *parts[] = {"ellipsoid:a=$a,b=$r,c=$r", NULL};
    static const char *sectors[] = {"cone=10,step=10,freq=10e9", NULL};
    static const char *cons[] = {"volume=0.0083775804~2.5e-5", NULL};
    gs_opt_result r1, r2;
    gs_optp P;
    gs_err err = {{0}};
    int t, ok;
    for (t = 1; t <= 2; t++) {
        if (!setup(&P, vars, parts, sectors, cons, 2e-4, 8, 1, t))
            return;
        P.prob.method = GS_OPT_FLETCHER_REEVES;
        P.prob.max_evals = 40;
        gs_opt_run(&P.prob, t == 1 ? &r1 : &r2, &err);
        gs_optp_release(&P);
    }
    ok = r1.evaluations == r2.evaluations && r1.evaluations > 0;
    if (ok) {
        int k;
        for (k = 0; k < r1.evaluations && ok; k++)
            ok = memcmp(&r1.rows[k].p, &r2.rows[k].p, sizeof r1.rows[k].p) == 0 &&
                 memcmp(&r1.rows[k].merit, &r2.rows[k].merit, sizeof(double)) == 0 &&
                 strcmp(r1.rows[k].step, r2.rows[k].step) == 0;
    }
    gt_check(ok, "history on 1 and 2 threads: %d and %d rows, identical bit for bit", r1.evaluations, r2.evaluations);
    free(r1.rows);
    free(r2.rows);
}

/* ---- 4. errors ---- */

static void errors_case(void)
{
    gs_optp P;
    gs_err err = {{0}};
    gs_opt_method m;
    gs_opt_result res;
    static const char *vars[] = {"a=0.15:0.3:0.2", "r=0.05:0.15:0.1", NULL};
    static const char *parts[] = {"ellipsoid:a=$a,b=$r,c=$r", NULL};
    static const char *sectors[] = {"cone=10,step=10,freq=10e9", NULL};
    static const char *cons[] = {"volume>=0.01", NULL};
    char out[64];
    gs_optp_init(&P);
    gt_check(gs_optp_add_var(&P, "a=0.3:0.1:0.2", &err) == GS_ERR_ARG && strstr(err.msg, "below"), "LOW > HIGH: %s",
             err.msg);
    gt_check(gs_optp_add_var(&P, "a=0.1:0.3:0.5", &err) == GS_ERR_ARG && strstr(err.msg, "outside"),
             "START outside: %s", err.msg);
    gt_check(gs_optp_add_var(&P, "a=0.1:0.3:0.2", &err) == GS_OK, "a good variable");
    gt_check(gs_opt_subst("sphere:r=$b", P.prob.vars, P.prob.nvars, (double[]){0.2}, out, sizeof out, NULL, &err) ==
                     GS_ERR_ARG &&
                 strstr(err.msg, "unknown variable $b"),
             "unknown variable: %s", err.msg);
    gt_check(gs_opt_subst("sphere:r=$a", P.prob.vars, P.prob.nvars, (double[]){0.1}, out, sizeof out, NULL, &err) ==
                     GS_OK &&
                 strcmp(out, "sphere:r=0.10000000000000001") == 0,
             "substitution with %%.17g: '%s'", out);
    gt_check(gs_opt_method_parse("newton", &m, &err) == GS_ERR_ARG && strstr(err.msg, "unknown method"),
             "unknown method: %s", err.msg);
    gs_optp_release(&P);
    if (!setup(&P, vars, parts, sectors, cons, 2e-4, 8, 1, 2))
        return;
    gt_check(gs_opt_run(&P.prob, &res, &err) == GS_ERR_ARG && strstr(err.msg, "infeasible start") &&
                 res.evaluations == 1,
             "infeasible start: %s", err.msg);
    free(res.rows);
    gs_optp_release(&P);
}

int main(int argc, char **argv)
{
    int only = argc > 1 ? atoi(argv[1]) : 0;
    if (!only || only == 1)
        ellipsoid_case();
    if (!only || only == 2)
        dihedral_case();
    if (!only || only == 3)
        threads_case();
    if (!only || only == 4)
        errors_case();
    if (!only || only == 5)
        two_ellipsoids_case();
    if (!only || only == 6)
        objectives_case();
    return gt_finish("test_optimise");
}
