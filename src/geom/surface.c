/*
 * Parametric surfaces behind one interface (include/grecosim/surface.h): NURBS through nurbs.h
 * (A3.6/A4.4 derivatives), and the analytic ellipsoid (sphere), cylinder, torus and plane with
 * their derivatives in closed form (d^k/du^k cos u = cos(u + k pi/2)).  Principal curvatures from
 * the first and second fundamental forms (do Carmo, Differential Geometry of Curves and
 * Surfaces, 3-3): K = (LN - M^2)/(EG - F^2), H = -(EN - 2FM + GL)/(2(EG - F^2)) in nurbs.h's sign
 * convention, k = H +- sqrt(H^2 - K).  Curvature bounds: sphere and cylinder 1/r, torus
 * max(1/r, 1/(R - r)), ellipsoid a_max / a_min^2, plane 0; NURBS sampled (see surface.h).
 */
#include "grecosim/surface.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define HALF_PI (0.5 * GS_PI)

static gs_status frame_from_axis(gs_vec3 axis, gs_surface *s, const char *what, gs_err *err)
{
    double n = gs_v3_norm(axis);
    gs_vec3 t;
    if (!(n > 0) || !isfinite(n))
        return gs_err_set(err, GS_ERR_ARG, "%s: the axis must be a non-zero vector", what);
    s->ez = gs_v3_scale(axis, 1.0 / n);
    t = fabs(s->ez.x) < 0.9 ? gs_v3(1, 0, 0) : gs_v3(0, 1, 0);
    s->ex = gs_v3_unit(gs_v3_sub(t, gs_v3_scale(s->ez, gs_v3_dot(t, s->ez))));
    s->ey = gs_v3_cross(s->ez, s->ex);
    return GS_OK;
}

static void base_init(gs_surface *s, gs_surface_kind kind)
{
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->ex = gs_v3(1, 0, 0);
    s->ey = gs_v3(0, 1, 0);
    s->ez = gs_v3(0, 0, 1);
}

gs_status gs_surface_ellipsoid(gs_surface *s, gs_vec3 centre, double a, double b, double c, gs_err *err)
{
    double amax, amin;
    if (!(a > 0 && b > 0 && c > 0) || !isfinite(a + b + c))
        return gs_err_set(err, GS_ERR_ARG, "ellipsoid: semi-axes must be positive (a=%g b=%g c=%g)", a, b, c);
    base_init(s, GS_SURF_ELLIPSOID);
    s->centre = centre;
    s->ra = a;
    s->rb = b;
    s->rc = c;
    s->u_min = 0;
    s->u_max = 2 * GS_PI;
    s->v_min = -HALF_PI;
    s->v_max = HALF_PI;
    s->periodic_u = 1;
    amax = fmax(a, fmax(b, c));
    amin = fmin(a, fmin(b, c));
    s->kmax = amax / (amin * amin);
    return GS_OK;
}

gs_status gs_surface_sphere(gs_surface *s, gs_vec3 centre, double r, gs_err *err)
{
    if (!(r > 0) || !isfinite(r))
        return gs_err_set(err, GS_ERR_ARG, "sphere: radius must be positive (r=%g)", r);
    return gs_surface_ellipsoid(s, centre, r, r, r, err);
}

gs_status gs_surface_cylinder(gs_surface *s, gs_vec3 centre, gs_vec3 axis, double r, gs_err *err)
{
    gs_status st;
    if (!(r > 0) || !isfinite(r))
        return gs_err_set(err, GS_ERR_ARG, "cylinder: radius must be positive (r=%g)", r);
    base_init(s, GS_SURF_CYLINDER);
    if ((st = frame_from_axis(axis, s, "cylinder", err)) != GS_OK)
        return st;
    s->centre = centre;
    s->ra = r;
    s->u_min = 0;
    s->u_max = 2 * GS_PI;
    s->v_min = -INFINITY;
    s->v_max = INFINITY;
    s->periodic_u = 1;
    s->kmax = 1.0 / r;
    return GS_OK;
}

gs_status gs_surface_torus(gs_surface *s, gs_vec3 centre, gs_vec3 axis, double major_r, double minor_r, gs_err *err)
{
    gs_status st;
    if (!(minor_r > 0) || !(major_r > minor_r) || !isfinite(major_r))
        return gs_err_set(err, GS_ERR_ARG, "torus: need 0 < r < R (R=%g r=%g)", major_r, minor_r);
    base_init(s, GS_SURF_TORUS);
    if ((st = frame_from_axis(axis, s, "torus", err)) != GS_OK)
        return st;
    s->centre = centre;
    s->ra = major_r;
    s->rb = minor_r;
    s->u_min = 0;
    s->u_max = 2 * GS_PI;
    s->v_min = 0;
    s->v_max = 2 * GS_PI;
    s->periodic_u = 1;
    s->periodic_v = 1;
    s->kmax = fmax(1.0 / minor_r, 1.0 / (major_r - minor_r));
    return GS_OK;
}

gs_status gs_surface_plane(gs_surface *s, gs_vec3 n, double d, gs_err *err)
{
    gs_status st;
    double len = gs_v3_norm(n);
    if (!(len > 0) || !isfinite(len) || !isfinite(d))
        return gs_err_set(err, GS_ERR_ARG, "plane: the normal must be a non-zero vector");
    base_init(s, GS_SURF_PLANE);
    if ((st = frame_from_axis(n, s, "plane", err)) != GS_OK)
        return st;
    s->centre = gs_v3_scale(s->ez, d / len);
    s->u_min = -INFINITY;
    s->u_max = INFINITY;
    s->v_min = -INFINITY;
    s->v_max = INFINITY;
    s->kmax = 0;
    return GS_OK;
}

gs_status gs_surface_nurbs(gs_surface *s, const gs_nurbs_surface *ns, gs_err *err)
{
    gs_status st;
    int i, j, ii, jj;
    const int n = 64, m = 8;
    double du, dv, kmax = 0;
    if ((st = gs_nurbs_surface_check(ns, err)) != GS_OK)
        return st;
    base_init(s, GS_SURF_NURBS);
    s->nurbs = ns;
    gs_nurbs_surface_domain(ns, &s->u_min, &s->u_max, &s->v_min, &s->v_max);
    du = (s->u_max - s->u_min) / n;
    dv = (s->v_max - s->v_min) / n;
    for (i = 0; i <= n; i++)
        for (j = 0; j <= n; j++) {
            gs_nurbs_surface_geom g;
            double k;
            if (gs_nurbs_surface_geometry(ns, s->u_min + i * du, s->v_min + j * dv, &g, NULL) != GS_OK)
                continue;
            k = fmax(fabs(g.k1), fabs(g.k2));
            if (k >= kmax) {
                /* refine around this grid maximum */
                kmax = k;
                for (ii = -m; ii <= m; ii++)
                    for (jj = -m; jj <= m; jj++) {
                        double u = s->u_min + (i + ii / (double)m) * du, v = s->v_min + (j + jj / (double)m) * dv;
                        if (u < s->u_min || u > s->u_max || v < s->v_min || v > s->v_max)
                            continue;
                        if (gs_nurbs_surface_geometry(ns, u, v, &g, NULL) == GS_OK)
                            kmax = fmax(kmax, fmax(fabs(g.k1), fabs(g.k2)));
                    }
            }
        }
    s->kmax = kmax * GS_SURFACE_KMAX_MARGIN;
    return GS_OK;
}

/* ---- spec parsing ---------------------------------------------------------------------- */

typedef struct spec_key {
    const char *key;
    double value;
    int given;
} spec_key;

static gs_status parse_keys(const char *spec, const char *body, spec_key *keys, gs_err *err)
{
    const char *p = body;
    while (*p) {
        char key[32], val[64];
        const char *eq = strchr(p, '='), *end = strchr(p, ',');
        size_t kl, vl;
        spec_key *k;
        if (!end)
            end = p + strlen(p);
        if (!eq || eq > end)
            return gs_err_set(err, GS_ERR_ARG, "surface '%s': expected key=value, got '%.*s'", spec, (int)(end - p), p);
        kl = (size_t)(eq - p);
        vl = (size_t)(end - eq - 1);
        if (kl == 0 || kl >= sizeof key || vl >= sizeof val)
            return gs_err_set(err, GS_ERR_ARG, "surface '%s': bad key '%.*s'", spec, (int)(end - p), p);
        memcpy(key, p, kl);
        key[kl] = 0;
        memcpy(val, eq + 1, vl);
        val[vl] = 0;
        for (k = keys; k->key; k++)
            if (strcmp(k->key, key) == 0)
                break;
        if (!k->key) {
            char list[256] = "";
            spec_key *q;
            for (q = keys; q->key; q++) {
                strncat(list, q->key, sizeof list - strlen(list) - 2);
                if (q[1].key)
                    strncat(list, ",", sizeof list - strlen(list) - 1);
            }
            return gs_err_set(err, GS_ERR_ARG, "surface '%s': unknown key '%s' (keys: %s)", spec, key, list);
        }
        if (gs_parse_double(val, &k->value) != 0)
            return gs_err_set(err, GS_ERR_ARG, "surface '%s': %s='%s' is not a number", spec, key, val);
        k->given = 1;
        p = *end ? end + 1 : end;
    }
    return GS_OK;
}

static double key_val(const spec_key *keys, const char *name)
{
    for (; keys->key; keys++)
        if (strcmp(keys->key, name) == 0)
            return keys->value;
    return 0;
}

static int key_given(const spec_key *keys, const char *name)
{
    for (; keys->key; keys++)
        if (strcmp(keys->key, name) == 0)
            return keys->given;
    return 0;
}

gs_status gs_surface_parse(const char *spec, gs_surface *s, gs_err *err)
{
    char name[32];
    const char *colon = strchr(spec, ':');
    size_t nl = colon ? (size_t)(colon - spec) : strlen(spec);
    const char *body = colon ? colon + 1 : "";
    gs_status st;
    gs_vec3 c;
    if (nl == 0 || nl >= sizeof name)
        return gs_err_set(err, GS_ERR_ARG, "surface '%s': expected NAME:key=value,...", spec);
    memcpy(name, spec, nl);
    name[nl] = 0;
    if (strcmp(name, "sphere") == 0) {
        spec_key k[] = {{"r", 0, 0}, {"cx", 0, 0}, {"cy", 0, 0}, {"cz", 0, 0}, {NULL, 0, 0}};
        if ((st = parse_keys(spec, body, k, err)) != GS_OK)
            return st;
        if (!key_given(k, "r"))
            return gs_err_set(err, GS_ERR_ARG, "surface '%s': sphere needs r=", spec);
        c = gs_v3(key_val(k, "cx"), key_val(k, "cy"), key_val(k, "cz"));
        st = gs_surface_sphere(s, c, key_val(k, "r"), err);
    } else if (strcmp(name, "ellipsoid") == 0) {
        spec_key k[] = {{"a", 0, 0}, {"b", 0, 0}, {"c", 0, 0}, {"cx", 0, 0}, {"cy", 0, 0}, {"cz", 0, 0}, {NULL, 0, 0}};
        if ((st = parse_keys(spec, body, k, err)) != GS_OK)
            return st;
        if (!key_given(k, "a") || !key_given(k, "b") || !key_given(k, "c"))
            return gs_err_set(err, GS_ERR_ARG, "surface '%s': ellipsoid needs a=, b= and c=", spec);
        c = gs_v3(key_val(k, "cx"), key_val(k, "cy"), key_val(k, "cz"));
        st = gs_surface_ellipsoid(s, c, key_val(k, "a"), key_val(k, "b"), key_val(k, "c"), err);
    } else if (strcmp(name, "cylinder") == 0 || strcmp(name, "torus") == 0) {
        int torus = name[0] == 't';
        spec_key k[] = {{"r", 0, 0},  {"cx", 0, 0}, {"cy", 0, 0}, {"cz", 0, 0},
                        {"ax", 0, 0}, {"ay", 0, 0}, {"az", 0, 0}, {torus ? "R" : NULL, 0, 0},
                        {NULL, 0, 0}};
        gs_vec3 ax;
        if ((st = parse_keys(spec, body, k, err)) != GS_OK)
            return st;
        if (!key_given(k, "r") || (torus && !key_given(k, "R")))
            return gs_err_set(err, GS_ERR_ARG, "surface '%s': %s needs %s", spec, name, torus ? "R= and r=" : "r=");
        c = gs_v3(key_val(k, "cx"), key_val(k, "cy"), key_val(k, "cz"));
        ax = gs_v3(key_val(k, "ax"), key_val(k, "ay"), key_val(k, "az"));
        if (!key_given(k, "ax") && !key_given(k, "ay") && !key_given(k, "az"))
            ax = gs_v3(0, 0, 1);
        st = torus ? gs_surface_torus(s, c, ax, key_val(k, "R"), key_val(k, "r"), err)
                   : gs_surface_cylinder(s, c, ax, key_val(k, "r"), err);
    } else if (strcmp(name, "plane") == 0) {
        spec_key k[] = {{"nx", 0, 0}, {"ny", 0, 0}, {"nz", 0, 0}, {"d", 0, 0}, {NULL, 0, 0}};
        if ((st = parse_keys(spec, body, k, err)) != GS_OK)
            return st;
        st = gs_surface_plane(s, gs_v3(key_val(k, "nx"), key_val(k, "ny"), key_val(k, "nz")), key_val(k, "d"), err);
    } else {
        return gs_err_set(
            err, GS_ERR_ARG,
            "surface '%s': unknown surface '%s' (sphere, cylinder, torus, plane, ellipsoid, or FILE.igs#N)", spec,
            name);
    }
    if (st != GS_OK && err) {
        gs_err e2 = *err;
        return gs_err_set(err, st, "surface '%s': %s", spec, e2.msg);
    }
    if (st != GS_OK)
        return st;
    return GS_OK;
}

/* ---- domain, box, pole ----------------------------------------------------------------- */

void gs_surface_set_domain(gs_surface *s, double u0, double u1, double v0, double v1)
{
    if (!s->periodic_u) {
        s->u_min = u0;
        s->u_max = u1;
    }
    if (!s->periodic_v) {
        s->v_min = v0;
        s->v_max = v1;
    }
}

int gs_surface_bounded(const gs_surface *s)
{
    return isfinite(s->u_min) && isfinite(s->u_max) && isfinite(s->v_min) && isfinite(s->v_max);
}

static void box_add(gs_vec3 *lo, gs_vec3 *hi, gs_vec3 p)
{
    lo->x = fmin(lo->x, p.x);
    lo->y = fmin(lo->y, p.y);
    lo->z = fmin(lo->z, p.z);
    hi->x = fmax(hi->x, p.x);
    hi->y = fmax(hi->y, p.y);
    hi->z = fmax(hi->z, p.z);
}

/* Half-extents along x, y, z of the ellipse or ellipsoid with semi-axes r_i along e_i. */
static gs_vec3 half_extent(const gs_vec3 *e, const double *r, int n)
{
    double x = 0, y = 0, z = 0;
    int i;
    for (i = 0; i < n; i++) {
        x += r[i] * r[i] * e[i].x * e[i].x;
        y += r[i] * r[i] * e[i].y * e[i].y;
        z += r[i] * r[i] * e[i].z * e[i].z;
    }
    return gs_v3(sqrt(x), sqrt(y), sqrt(z));
}

void gs_surface_bbox(const gs_surface *s, gs_vec3 *lo, gs_vec3 *hi)
{
    gs_vec3 e[3] = {s->ex, s->ey, s->ez}, h;
    double r[3];
    int i, j;
    *lo = gs_v3(INFINITY, INFINITY, INFINITY);
    *hi = gs_v3(-INFINITY, -INFINITY, -INFINITY);
    switch (s->kind) {
    case GS_SURF_NURBS:
        for (j = 0; j < s->nurbs->ncp_v; j++)
            for (i = 0; i < s->nurbs->ncp_u; i++)
                box_add(lo, hi, gs_nurbs_surface_get_point(s->nurbs, i, j, NULL));
        return;
    case GS_SURF_ELLIPSOID:
        r[0] = s->ra;
        r[1] = s->rb;
        r[2] = s->rc;
        h = half_extent(e, r, 3);
        box_add(lo, hi, gs_v3_sub(s->centre, h));
        box_add(lo, hi, gs_v3_add(s->centre, h));
        return;
    case GS_SURF_TORUS:
        r[0] = r[1] = s->ra + s->rb;
        r[2] = s->rb;
        h = half_extent(e, r, 3);
        box_add(lo, hi, gs_v3_sub(s->centre, h));
        box_add(lo, hi, gs_v3_add(s->centre, h));
        return;
    case GS_SURF_CYLINDER:
        if (!gs_surface_bounded(s)) {
            *lo = gs_v3(-INFINITY, -INFINITY, -INFINITY);
            *hi = gs_v3(INFINITY, INFINITY, INFINITY);
            return;
        }
        r[0] = r[1] = s->ra;
        h = half_extent(e, r, 2);
        for (i = 0; i < 2; i++) {
            gs_vec3 c = gs_v3_add(s->centre, gs_v3_scale(s->ez, i ? s->v_max : s->v_min));
            box_add(lo, hi, gs_v3_sub(c, h));
            box_add(lo, hi, gs_v3_add(c, h));
        }
        return;
    case GS_SURF_PLANE:
        if (!gs_surface_bounded(s)) {
            *lo = gs_v3(-INFINITY, -INFINITY, -INFINITY);
            *hi = gs_v3(INFINITY, INFINITY, INFINITY);
            return;
        }
        for (i = 0; i < 4; i++)
            box_add(lo, hi, gs_surface_point(s, i & 1 ? s->u_max : s->u_min, i & 2 ? s->v_max : s->v_min));
        return;
    }
}

void gs_surface_set_pole_axis(gs_surface *s, gs_vec3 dir)
{
    double d0, d1, d2, t;
    gs_vec3 e;
    if (s->kind != GS_SURF_ELLIPSOID)
        return;
    d0 = fabs(gs_v3_dot(dir, s->ex));
    d1 = fabs(gs_v3_dot(dir, s->ey));
    d2 = fabs(gs_v3_dot(dir, s->ez));
    if (d2 >= d0 && d2 >= d1)
        return;
    /* cycle (ex, ey, ez) -> (ey, ez, ex) once (pole to ex) or twice (pole to ey): right-handed */
    if (d0 >= d1) {
        e = s->ex;
        s->ex = s->ey;
        s->ey = s->ez;
        s->ez = e;
        t = s->ra;
        s->ra = s->rb;
        s->rb = s->rc;
        s->rc = t;
    } else {
        e = s->ez;
        s->ez = s->ey;
        s->ey = s->ex;
        s->ex = e;
        t = s->rc;
        s->rc = s->rb;
        s->rb = s->ra;
        s->ra = t;
    }
}

/* ---- evaluation ------------------------------------------------------------------------ */

/* cs[k] = k-th derivative of cos at x, sn[k] of sin, k = 0..3 (cos(x + k pi/2), sin(x + k pi/2)). */
static void trig_derivs(double x, double cs[4], double sn[4])
{
    double c = cos(x), s = sin(x);
    cs[0] = c;
    cs[1] = -s;
    cs[2] = -c;
    cs[3] = s;
    sn[0] = s;
    sn[1] = c;
    sn[2] = -s;
    sn[3] = -c;
}

static gs_vec3 comb(gs_vec3 a, double ka, gs_vec3 b, double kb, gs_vec3 c, double kc)
{
    return gs_v3(a.x * ka + b.x * kb + c.x * kc, a.y * ka + b.y * kb + c.y * kc, a.z * ka + b.z * kb + c.z * kc);
}

void gs_surface_derivs(const gs_surface *s, double u, double v, int nder, gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM])
{
    int k, l;
    double cu[4], su[4], cv[4], sv[4];
    if (nder < 0)
        nder = 0;
    if (nder > GS_NURBS_MAX_SURFACE_DERIV)
        nder = GS_NURBS_MAX_SURFACE_DERIV;
    if (s->kind == GS_SURF_NURBS) {
        (void)gs_nurbs_surface_derivs(s->nurbs, u, v, nder, skl, NULL);
        return;
    }
    for (k = 0; k < GS_NURBS_SDIM; k++)
        for (l = 0; l < GS_NURBS_SDIM; l++)
            skl[k][l] = gs_v3(0, 0, 0);
    trig_derivs(u, cu, su);
    trig_derivs(v, cv, sv);
    for (k = 0; k <= nder; k++)
        for (l = 0; k + l <= nder; l++) {
            gs_vec3 d = gs_v3(0, 0, 0);
            switch (s->kind) {
            case GS_SURF_ELLIPSOID:
                d = comb(s->ex, s->ra * cv[l] * cu[k], s->ey, s->rb * cv[l] * su[k], s->ez,
                         k == 0 ? s->rc * sv[l] : 0.0);
                break;
            case GS_SURF_CYLINDER:
                if (l == 0)
                    d = comb(s->ex, s->ra * cu[k], s->ey, s->ra * su[k], s->ez, k == 0 ? v : 0.0);
                else if (l == 1 && k == 0)
                    d = s->ez;
                break;
            case GS_SURF_TORUS: {
                double rad = l == 0 ? s->ra + s->rb * cv[0] : s->rb * cv[l];
                d = comb(s->ex, rad * cu[k], s->ey, rad * su[k], s->ez, k == 0 ? s->rb * sv[l] : 0.0);
                break;
            }
            case GS_SURF_PLANE:
                if (k == 0 && l == 0)
                    d = comb(s->ex, u, s->ey, v, s->ez, 0.0);
                else if (k == 1 && l == 0)
                    d = s->ex;
                else if (k == 0 && l == 1)
                    d = s->ey;
                break;
            case GS_SURF_NURBS:
                break;
            }
            if (k == 0 && l == 0)
                d = gs_v3_add(d, s->centre);
            skl[k][l] = d;
        }
}

gs_vec3 gs_surface_point(const gs_surface *s, double u, double v)
{
    gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM];
    gs_surface_derivs(s, u, v, 0, skl);
    return skl[0][0];
}

gs_status gs_surface_normal(const gs_surface *s, double u, double v, gs_vec3 *normal, gs_err *err)
{
    gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM], n;
    double a, b;
    gs_surface_derivs(s, u, v, 1, skl);
    n = gs_v3_cross(skl[1][0], skl[0][1]);
    a = gs_v3_norm(skl[1][0]);
    b = gs_v3_norm(skl[0][1]);
    if (!(gs_v3_norm(n) > GS_NURBS_DEGENERATE_TOL * fmax(a, b) * fmax(a, b))) {
        *normal = gs_v3(0, 0, 0);
        return gs_err_set(err, GS_ERR_RANGE, "surface normal at (%g, %g): degenerate point", u, v);
    }
    *normal = gs_v3_unit(n);
    return GS_OK;
}

gs_status gs_surface_curvatures(const gs_surface *s, double u, double v, double *k1, double *k2, gs_err *err)
{
    gs_vec3 skl[GS_NURBS_SDIM][GS_NURBS_SDIM], n;
    double E, F, G, L, M, N, det, K, H, disc;
    gs_status st;
    if ((st = gs_surface_normal(s, u, v, &n, err)) != GS_OK)
        return st;
    gs_surface_derivs(s, u, v, 2, skl);
    E = gs_v3_dot(skl[1][0], skl[1][0]);
    F = gs_v3_dot(skl[1][0], skl[0][1]);
    G = gs_v3_dot(skl[0][1], skl[0][1]);
    L = gs_v3_dot(skl[2][0], n);
    M = gs_v3_dot(skl[1][1], n);
    N = gs_v3_dot(skl[0][2], n);
    det = E * G - F * F;
    K = (L * N - M * M) / det;
    H = -(E * N - 2 * F * M + G * L) / (2 * det);
    disc = sqrt(fmax(0.0, H * H - K));
    *k1 = H + disc;
    *k2 = H - disc;
    return GS_OK;
}

void gs_surface_wrap(const gs_surface *s, double *u, double *v)
{
    if (s->periodic_u) {
        double p = s->u_max - s->u_min;
        *u = s->u_min + fmod(*u - s->u_min, p);
        if (*u < s->u_min)
            *u += p;
        if (*u >= s->u_max)
            *u -= p;
    }
    if (s->periodic_v) {
        double p = s->v_max - s->v_min;
        *v = s->v_min + fmod(*v - s->v_min, p);
        if (*v < s->v_min)
            *v += p;
        if (*v >= s->v_max)
            *v -= p;
    }
}
