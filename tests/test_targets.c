/*
 * Built-in targets: chordal error sampled inside every triangle against the true surface,
 * vertex normals against analytic normals (REFERENCES sections 3 and 4, computed here
 * independently of src/geom/targets.c), orientation, closure, flat-target geometry, and
 * rejected specs.
 */
#include "grecosim/targets.h"
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
/* smallest triangle angle allowed: the almond's sharp rim (curvature radius 5 mm across, flat along)
 * is meshed with long thin triangles, about 1 deg at their tips */
#define MIN_ANGLE_DEG 0.5

/* ------------------------------------------------------------- geometry helpers */

static gs_vec3 tri_point(const gs_mesh *m, size_t f, double u, double v)
{
    gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
    double w = 1 - u - v;
    return gs_v3(w * a.x + u * b.x + v * c.x, w * a.y + u * b.y + v * c.y, w * a.z + u * b.z + v * c.z);
}

static double mesh_volume(const gs_mesh *m)
{
    double s = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++) {
        gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
        s += gs_v3_dot(a, gs_v3_cross(b, c)) / 6.0;
    }
    return s;
}

static int build(const char *spec, double chord, gs_mesh *m)
{
    gs_err e;
    gs_status st;
    gs_mesh_init(m);
    st = gs_target_build(spec, chord, m, &e);
    if (st) {
        gt_check(0, "build %s chord %g: status %d (%s)", spec, chord, st, e.msg);
        return 0;
    }
    return 1;
}

/* --------------------------------------------------------- distance to surfaces */

static double ellipse_dist_q0(double e0, double e1, double y0, double y1);

/* Eberly, "Distance from a point to an ellipse": semi-axes e0 >= e1 > 0, y0, y1 >= 0. */
static double ellipse_root(double r0, double z0, double z1, double g)
{
    double n0 = r0 * z0, s0 = z1 - 1, s1 = g < 0 ? 0 : hypot(n0, z1) - 1, s = 0;
    int i;
    for (i = 0; i < 2000; i++) {
        double ratio0, ratio1;
        s = 0.5 * (s0 + s1);
        if (s == s0 || s == s1)
            break;
        ratio0 = n0 / (s + r0);
        ratio1 = z1 / (s + 1);
        g = ratio0 * ratio0 + ratio1 * ratio1 - 1;
        if (g > 0)
            s0 = s;
        else if (g < 0)
            s1 = s;
        else
            break;
    }
    return s;
}

static double ellipse_dist_q(double e0, double e1, double y0, double y1)
{
    /* a coordinate within 1e-9 of an axis is put on it (the root finder loses precision there);
     * that moves the point, and the distance, by at most 1e-9 e1 */
    double slack = 0;
    if (y1 > 0 && y1 < 1e-9 * e1) {
        slack = y1;
        y1 = 0;
    }
    if (y0 > 0 && y0 < 1e-9 * e1) {
        slack += y0;
        y0 = 0;
    }
    return slack + ellipse_dist_q0(e0, e1, y0, y1);
}

static double ellipse_dist_q0(double e0, double e1, double y0, double y1)
{
    if (y1 > 0) {
        if (y0 > 0) {
            double z0 = y0 / e0, z1 = y1 / e1, g = z0 * z0 + z1 * z1 - 1;
            if (g != 0) {
                double r0 = (e0 / e1) * (e0 / e1), sb = ellipse_root(r0, z0, z1, g);
                double x0 = r0 * y0 / (sb + r0), x1 = y1 / (sb + 1);
                return hypot(x0 - y0, x1 - y1);
            }
            return 0;
        }
        return fabs(y1 - e1);
    } else {
        double numer0 = e0 * y0, denom0 = e0 * e0 - e1 * e1;
        if (numer0 < denom0) {
            double xde0 = numer0 / denom0, x0 = e0 * xde0, x1 = e1 * sqrt(1 - xde0 * xde0);
            return hypot(x0 - y0, x1);
        }
        return fabs(y0 - e0);
    }
}

/* Distance in the plane from (y, z) to the ellipse with semi-axes Y (along y), Z (along z). */
static double ellipse_dist(double Y, double Z, double y, double z)
{
    y = fabs(y);
    z = fabs(z);
    if (Y < 1e-300 || Z < 1e-300)
        return hypot(y, z) + (Y > Z ? Y : Z);
    if (Y == Z)
        return fabs(hypot(y, z) - Y);
    return Y >= Z ? ellipse_dist_q(Y, Z, y, z) : ellipse_dist_q(Z, Y, z, y);
}

/* EMCC almond (REFERENCES section 4): semi-axes of the section at x and their x-derivatives.
 * piece: -1 front (t < 0), +1 aft (t > 0). */
static void almond_section(double d, double x, int piece, double *Y, double *Z, double *dY, double *dZ)
{
    double t = x / d;
    if (piece < 0) {
        double u = t / 0.416667, v = 1 - u * u, sq = v > 0 ? sqrt(v) : 0;
        double dsq = sq > 0 ? -(u / 0.416667) / sq / d : -1e300; /* d/dx */
        *Y = 0.193333 * d * sq;
        *Z = 0.064444 * d * sq;
        *dY = 0.193333 * d * dsq;
        *dZ = 0.064444 * d * dsq;
    } else {
        double u = t / 2.08335, v = 1 - u * u, sq = sqrt(v), f = sq - 0.96;
        double df = -(u / 2.08335) / sq / d;
        if (f < 0)
            f = 0;
        *Y = 4.83345 * d * f;
        *Z = 1.61115 * d * f;
        *dY = 4.83345 * d * df;
        *dZ = 1.61115 * d * df;
    }
}

/* Outward normal of a section body (x, Y(x) cos psi, Z(x) sin psi) from the partial derivatives
 * P_x = (1, Y' cos, Z' sin), P_psi = (0, -Y sin, Z cos):  n ~ P_psi x P_x. */
static gs_vec3 section_normal(double Y, double Z, double dY, double dZ, double psi)
{
    double c = cos(psi), s = sin(psi);
    return gs_v3_unit(gs_v3(-(dY * Z * c * c + dZ * Y * s * s), Z * c, Y * s));
}

/* Limit normal at a tip where Y = A f, Z = B f, f -> 0 with df/dx = df. */
static gs_vec3 tip_normal(double A, double B, double df, double psi)
{
    return gs_v3_unit(gs_v3(-A * B * df, B * cos(psi), A * sin(psi)));
}

/* EMCC ogive scaled: rho(x) = sqrt(R^2 - x^2) - (R - r). */
typedef struct ogive_shape {
    double L, r, R;
} ogive_shape;

static double ogive_rho(const ogive_shape *o, double x)
{
    double v = o->R * o->R - x * x, rho = (v > 0 ? sqrt(v) : 0) - (o->R - o->r);
    return rho > 0 ? rho : 0;
}

static double ogive_drho(const ogive_shape *o, double x) { return -x / sqrt(o->R * o->R - x * x); }

/* --------------------------------------------------------------- target checks */

typedef enum { K_SPHERE, K_ELLIPSOID, K_CYLINDER, K_ALMOND, K_OGIVE } kind;

typedef struct shape {
    kind k;
    double p[3]; /* sphere r; ellipsoid a b c; cylinder r l; almond d; ogive L r */
} shape;

/* Distance (or an upper bound on it) from p to the true surface. */
static double surf_dist(const shape *s, gs_vec3 p)
{
    switch (s->k) {
    case K_SPHERE:
        return fabs(gs_v3_norm(p) - s->p[0]);
    case K_ELLIPSOID: {
        /* radial projection onto the ellipsoid: an upper bound on the distance */
        double F = sqrt(p.x * p.x / (s->p[0] * s->p[0]) + p.y * p.y / (s->p[1] * s->p[1]) +
                        p.z * p.z / (s->p[2] * s->p[2]));
        return gs_v3_norm(p) * fabs(1 - 1 / F);
    }
    case K_CYLINDER: {
        double r = s->p[0], h = 0.5 * s->p[1], rho = hypot(p.x, p.y), az = fabs(p.z);
        if (rho <= r && az <= h)
            return fmin(r - rho, h - az);
        return hypot(fmax(rho - r, 0), fmax(az - h, 0));
    }
    case K_ALMOND: {
        double d = s->p[0], Y, Z, dY, dZ, best = 1e300;
        int piece;
        for (piece = -1; piece <= 1; piece += 2) {
            double e;
            if ((piece < 0 && p.x > 1e-15 * d) || (piece > 0 && p.x < -1e-15 * d))
                continue;
            almond_section(d, p.x, piece, &Y, &Z, &dY, &dZ);
            e = ellipse_dist(Y, Z, p.y, p.z);
            best = e < best ? e : best;
        }
        return best;
    }
    case K_OGIVE: {
        ogive_shape o = {s->p[0], s->p[1], (0.25 * s->p[0] * s->p[0] + s->p[1] * s->p[1]) / (2 * s->p[1])};
        return fabs(hypot(p.y, p.z) - ogive_rho(&o, p.x));
    }
    }
    return 1e300;
}

/* Angle of a vector in the yz-plane scaled to the unit circle. */
static double psi_of(double y, double z, double Y, double Z) { return atan2(z / Z, y / Y); }

/* Mid-angle of the two ring vertices of tip face f (the vertices other than v). */
static double tip_mid_psi(const gs_mesh *m, size_t f, uint32_t v, double Y, double Z)
{
    double a[2];
    int k, n = 0;
    double mid;
    for (k = 0; k < 3; k++) {
        uint32_t w = m->tri[f][k];
        if (w != v && n < 2)
            a[n++] = psi_of(m->pos[w].y, m->pos[w].z, Y, Z);
    }
    if (fabs(a[0] - a[1]) > PI) {
        if (a[0] < a[1])
            a[0] += 2 * PI;
        else
            a[1] += 2 * PI;
    }
    mid = 0.5 * (a[0] + a[1]);
    return mid;
}

/* Analytic normal check for vertex v (face f uses it).  Returns the angle error, radians. */
static double normal_err(const shape *s, const gs_mesh *m, uint32_t v, size_t f, double *tol)
{
    gs_vec3 p = m->pos[v], n = m->nrm[v], ref = gs_v3(0, 0, 0);
    *tol = 1e-9;
    switch (s->k) {
    case K_SPHERE:
        ref = gs_v3_unit(p);
        break;
    case K_ELLIPSOID:
        ref = gs_v3_unit(gs_v3(p.x / (s->p[0] * s->p[0]), p.y / (s->p[1] * s->p[1]), p.z / (s->p[2] * s->p[2])));
        break;
    case K_CYLINDER:
        if (fabs(n.z) > 0.5) {
            /* cap vertex: on the cap plane of the same sign */
            ref = gs_v3(0, 0, p.z > 0 ? 1 : -1);
            if (fabs(fabs(p.z) - 0.5 * s->p[1]) > 1e-12 * s->p[1])
                return 1;
        } else {
            ref = gs_v3_unit(gs_v3(p.x, p.y, 0));
        }
        break;
    case K_ALMOND: {
        double d = s->p[0], Y, Z, dY, dZ, tip = 0.583333 * d, nose = -0.416667 * d;
        if (fabs(p.x - nose) < 1e-12 * d) {
            ref = gs_v3(-1, 0, 0);
        } else if (fabs(p.x - tip) < 1e-12 * d) {
            double u = 0.583333 / 2.08335, df = -(u / 2.08335) / sqrt(1 - u * u) / d;
            double psi = tip_mid_psi(m, f, v, 4.83345, 1.61115);
            ref = tip_normal(4.83345 * d, 1.61115 * d, df, psi);
        } else if (fabs(p.x) < 1e-15 * d) {
            /* the EMCC halves differ by 5e-6 d at t = 0: either half's normal, loosely */
            almond_section(d, p.x, -1, &Y, &Z, &dY, &dZ);
            ref = section_normal(Y, Z, 0, 0, psi_of(p.y, p.z, Y, Z));
            *tol = 3e-5;
        } else {
            almond_section(d, p.x, p.x < 0 ? -1 : 1, &Y, &Z, &dY, &dZ);
            ref = section_normal(Y, Z, dY, dZ, psi_of(p.y, p.z, Y, Z));
        }
        break;
    }
    case K_OGIVE: {
        ogive_shape o = {s->p[0], s->p[1], (0.25 * s->p[0] * s->p[0] + s->p[1] * s->p[1]) / (2 * s->p[1])};
        if (fabs(fabs(p.x) - 0.5 * o.L) < 1e-12 * o.L) {
            double psi = tip_mid_psi(m, f, v, 1, 1);
            ref = tip_normal(1, 1, ogive_drho(&o, p.x), psi);
        } else {
            double rho = ogive_rho(&o, p.x);
            ref = section_normal(rho, rho, ogive_drho(&o, p.x), ogive_drho(&o, p.x), atan2(p.z, p.y));
        }
        break;
    }
    }
    return atan2(gs_v3_norm(gs_v3_cross(n, ref)), gs_v3_dot(n, ref));
}

static double shape_volume(const shape *s)
{
    switch (s->k) {
    case K_SPHERE:
        return 4.0 / 3.0 * PI * pow(s->p[0], 3);
    case K_ELLIPSOID:
        return 4.0 / 3.0 * PI * s->p[0] * s->p[1] * s->p[2];
    case K_CYLINDER:
        return PI * s->p[0] * s->p[0] * s->p[1];
    case K_ALMOND:
    case K_OGIVE: {
        /* Simpson on pi Y Z over x */
        double x0, x1, sum = 0;
        int i, n = 20000;
        if (s->k == K_ALMOND) {
            x0 = -0.416667 * s->p[0];
            x1 = 0.583333 * s->p[0];
        } else {
            x0 = -0.5 * s->p[0];
            x1 = 0.5 * s->p[0];
        }
        for (i = 0; i <= n; i++) {
            double x = x0 + (x1 - x0) * i / n, Y, Z, dY, dZ, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
            if (s->k == K_ALMOND) {
                almond_section(s->p[0], x, x < 0 ? -1 : 1, &Y, &Z, &dY, &dZ);
            } else {
                ogive_shape o = {s->p[0], s->p[1], (0.25 * s->p[0] * s->p[0] + s->p[1] * s->p[1]) / (2 * s->p[1])};
                Y = Z = ogive_rho(&o, x);
            }
            sum += w * PI * Y * Z;
        }
        return sum * (x1 - x0) / n / 3;
    }
    }
    return 0;
}

/* Every check for a closed smooth target at one chord. */
static void check_closed(const char *spec, const shape *s, double chord, size_t *nfaces_out)
{
    gs_mesh m;
    size_t f, v, bad_orient = 0, bad_unit = 0, bad_nrm = 0, expected_creases = 0, bad_creases = 0;
    double worst = 0, worst_nrm = 0, worst_unit = 0, min_area = 1e300, vol, vref, area, min_angle = PI;
    const int S = 5;
    if (!build(spec, chord, &m))
        return;
    if (nfaces_out)
        *nfaces_out = m.nfaces;
    gt_check(m.nrm != NULL && m.nfaces > 0 && m.chord_m == chord, "%s chord %g: %zu faces, %zu vertices, normals, chord_m set",
             spec, chord, m.nfaces, m.nverts);
    for (f = 0; f < m.nfaces; f++) {
        int i, j, k;
        gs_vec3 w = gt_face_winding(&m, f), nm = gs_v3(0, 0, 0);
        double a = 0.5 * gs_v3_norm(w);
        min_area = a < min_area ? a : min_area;
        for (k = 0; k < 3; k++) {
            gs_vec3 p0 = m.pos[m.tri[f][k]], p1 = m.pos[m.tri[f][(k + 1) % 3]], p2 = m.pos[m.tri[f][(k + 2) % 3]];
            gs_vec3 e1 = gs_v3_sub(p1, p0), e2 = gs_v3_sub(p2, p0);
            double ang = atan2(gs_v3_norm(gs_v3_cross(e1, e2)), gs_v3_dot(e1, e2));
            min_angle = ang < min_angle ? ang : min_angle;
        }
        for (k = 0; k < 3; k++)
            nm = gs_v3_add(nm, m.nrm[m.tri[f][k]]);
        if (!(gs_v3_dot(w, nm) > 0))
            bad_orient++;
        for (i = 0; i <= S; i++) {
            for (j = 0; i + j <= S; j++) {
                double e = surf_dist(s, tri_point(&m, f, (double)i / S, (double)j / S));
                if (!(e <= worst))
                    worst = e;
            }
        }
        {
            double e = surf_dist(s, tri_point(&m, f, 1.0 / 3, 1.0 / 3));
            if (!(e <= worst))
                worst = e;
        }
        for (k = 0; k < 3; k++) {
            double tol, e;
            uint32_t vi = m.tri[f][k];
            e = normal_err(s, &m, vi, f, &tol);
            if (!(e <= tol))
                bad_nrm++;
            if (e / tol > worst_nrm)
                worst_nrm = e / tol;
        }
    }
    for (v = 0; v < m.nverts; v++) {
        double u = fabs(gs_v3_norm(m.nrm[v]) - 1);
        if (!(u <= 1e-12))
            bad_unit++;
        worst_unit = u > worst_unit ? u : worst_unit;
    }
    gt_check(worst <= chord, "%s chord %g: worst sampled distance from the surface %.3g m = %.3f chord (<= 1)", spec,
             chord, worst, worst / chord);
    if (chord <= 1e-3 * s->p[0])
        gt_check(worst >= 0.25 * chord, "%s chord %g: tessellation not wastefully fine (worst %.3f chord >= 0.25)", spec,
                 chord, worst / chord);
    gt_check(bad_orient == 0, "%s chord %g: every face CCW about its vertex normals (%zu not)", spec, chord, bad_orient);
    gt_check(bad_unit == 0, "%s chord %g: every vertex normal unit (worst |1-|n|| %.2g)", spec, chord, worst_unit);
    gt_check(bad_nrm == 0, "%s chord %g: every vertex normal equals the analytic normal (%zu off, worst %.3g of tol)",
             spec, chord, bad_nrm, worst_nrm);
    gt_check(min_area > 0 && min_angle >= MIN_ANGLE_DEG * DEG,
             "%s chord %g: no degenerate triangle (smallest area %.3g m^2, smallest angle %.2f deg >= %g)", spec, chord,
             min_area, min_angle / DEG, MIN_ANGLE_DEG);
    gt_check(gt_count_edges(&m, GS_EDGE_BOUNDARY) == 0, "%s chord %g: closed (%zu boundary edges)", spec, chord,
             gt_count_edges(&m, GS_EDGE_BOUNDARY));
    if (s->k == K_CYLINDER) {
        size_t i;
        for (v = 0; v < m.nverts; v++)
            if (m.pos[v].z == 0.5 * s->p[1] && fabs(m.nrm[v].z) < 0.5)
                expected_creases++;
        for (i = 0; i < m.nedges; i++) {
            const gs_edge *e = &m.edges[i];
            int kk;
            if (e->kind != GS_EDGE_CREASE)
                continue;
            for (kk = 0; kk < 2; kk++) {
                gs_vec3 p = m.pos[e->v[kk]];
                if (fabs(fabs(p.z) - 0.5 * s->p[1]) > 1e-12 || fabs(hypot(p.x, p.y) - s->p[0]) > 1e-12)
                    bad_creases++;
            }
        }
        expected_creases *= 2;
    }
    gt_check(gt_count_edges(&m, GS_EDGE_CREASE) == expected_creases && bad_creases == 0,
             "%s chord %g: %zu crease edges (expected %zu: %s), %zu off the rims", spec, chord,
             gt_count_edges(&m, GS_EDGE_CREASE), expected_creases, s->k == K_CYLINDER ? "the two rims" : "smooth",
             bad_creases);
    vol = mesh_volume(&m);
    vref = shape_volume(s);
    area = gt_mesh_area(&m);
    gt_check(vol <= vref * (1 + 1e-9) && vol >= vref - chord * area,
             "%s chord %g: volume %.6g m^3 within [V - chord*area, V] of analytic %.6g", spec, chord, vol, vref);
    gs_mesh_release(&m);
}

static void test_closed(void)
{
    static const struct {
        const char *spec;
        shape s;
    } cases[] = {
        {"sphere", {K_SPHERE, {1, 0, 0}}},
        {"sphere:r=0.07", {K_SPHERE, {0.07, 0, 0}}},
        {"ellipsoid", {K_ELLIPSOID, {1, 0.5, 0.25}}},
        {"ellipsoid:a=0.3,b=1.2,c=0.6", {K_ELLIPSOID, {0.3, 1.2, 0.6}}},
        {"cylinder", {K_CYLINDER, {0.5, 1, 0}}},
        {"cylinder:r=0.05,l=2", {K_CYLINDER, {0.05, 2, 0}}},
        {"almond", {K_ALMOND, {0.252374, 0, 0}}},
        {"almond:d=2", {K_ALMOND, {2, 0, 0}}},
        {"ogive", {K_OGIVE, {0.254, 0.0254, 0}}},
        {"ogive:length=1,radius=0.3", {K_OGIVE, {1, 0.3, 0}}},
    };
    static const double chords[] = {1e9, 1e-2, 3e-3, 1e-3, 3e-4};
    size_t c, k;
    for (c = 0; c < sizeof cases / sizeof *cases; c++)
        for (k = 0; k < sizeof chords / sizeof *chords; k++)
            check_closed(cases[c].spec, &cases[c].s, chords[k], NULL);
    {
        size_t ns = 0, na = 0;
        shape sp = {K_SPHERE, {1, 0, 0}}, al = {K_ALMOND, {0.252374, 0, 0}};
        check_closed("sphere:r=1", &sp, 3e-4, &ns);
        check_closed("almond", &al, 3e-4, &na);
        printf("info triangles at chord 3e-4: sphere r=1 %zu, almond %zu\n", ns, na);
        check_closed("sphere:r=1", &sp, 1e-4, &ns);
        printf("info triangles at chord 1e-4: sphere r=1 %zu\n", ns);
    }
}

/* ------------------------------------------------------------------ flat targets */

static void test_plate_disc(void)
{
    gs_mesh m;
    size_t f, v;
    int ok;
    if (build("plate:a=2,b=0.5", 1e-3, &m)) {
        gs_vec3 lo, hi;
        ok = m.nrm != NULL;
        for (v = 0; ok && v < m.nverts; v++)
            ok = m.pos[v].z == 0 && m.nrm[v].x == 0 && m.nrm[v].y == 0 && m.nrm[v].z == 1;
        for (f = 0; ok && f < m.nfaces; f++)
            ok = gt_face_winding(&m, f).z > 0;
        gs_mesh_bounds(&m, &lo, &hi);
        gt_check(fabs(gt_mesh_area(&m) - 1.0) < 1e-12, "plate 2 x 0.5: area %.15g m^2 (1)", gt_mesh_area(&m));
        gt_check(ok && m.nfaces <= 4, "plate: %zu faces in z=0, normals and windings +z", m.nfaces);
        gt_check(lo.x == -1 && hi.x == 1 && lo.y == -0.25 && hi.y == 0.25, "plate: x in [%g,%g] y in [%g,%g]", lo.x,
                 hi.x, lo.y, hi.y);
        gt_check(gt_count_edges(&m, GS_EDGE_BOUNDARY) == 4 && gt_count_edges(&m, GS_EDGE_CREASE) == 0,
                 "plate: 4 boundary edges (%zu), no creases", gt_count_edges(&m, GS_EDGE_BOUNDARY));
        gs_mesh_release(&m);
    }
    {
        static const double chords[] = {1e9, 1e-2, 1e-3, 1e-4};
        size_t k;
        double r = 0.5;
        for (k = 0; k < sizeof chords / sizeof *chords; k++) {
            double c = chords[k], a, worst = 0;
            size_t i, nb;
            if (!build("disc", c, &m))
                continue;
            a = gt_mesh_area(&m);
            ok = m.nrm != NULL;
            for (v = 0; ok && v < m.nverts; v++)
                ok = m.pos[v].z == 0 && m.nrm[v].z == 1 && hypot(m.pos[v].x, m.pos[v].y) <= r * (1 + 1e-15);
            for (f = 0; ok && f < m.nfaces; f++)
                ok = gt_face_winding(&m, f).z > 0;
            gt_check(ok, "disc chord %g: %zu faces in z=0 inside r, normals and windings +z", c, m.nfaces);
            nb = gt_count_edges(&m, GS_EDGE_BOUNDARY);
            for (i = 0; i < m.nedges; i++) {
                gs_vec3 p = m.pos[m.edges[i].v[0]], q = m.pos[m.edges[i].v[1]];
                double e = r - hypot(0.5 * (p.x + q.x), 0.5 * (p.y + q.y));
                worst = e > worst ? e : worst;
                if (fabs(hypot(p.x, p.y) - r) > 1e-15)
                    worst = 1e300;
            }
            if (c < 1)
                gt_check(worst <= c && a <= PI * r * r && a >= PI * (r - c) * (r - c),
                         "disc chord %g: rim sagitta %.3g m (<= chord), area %.9f in [pi (r-c)^2, pi r^2] = [%.9f, %.9f]",
                         c, worst, a, PI * (r - c) * (r - c), PI * r * r);
            gt_check(nb >= 8 && gt_count_edges(&m, GS_EDGE_CREASE) == 0 && m.nedges == nb,
                     "disc chord %g: %zu boundary rim edges on the circle, no creases", c, nb);
            gs_mesh_release(&m);
        }
    }
}

/* Sum of areas of the faces lying in the plane axis = 0, and whether their normals are +axis. */
static double plane_area(const gs_mesh *m, int axis, int *normals_ok, size_t *nf)
{
    double s = 0;
    size_t f;
    *normals_ok = 1;
    *nf = 0;
    for (f = 0; f < m->nfaces; f++) {
        int k, in = 1;
        for (k = 0; k < 3; k++) {
            gs_vec3 p = m->pos[m->tri[f][k]];
            double c = axis == 0 ? p.x : axis == 1 ? p.y : p.z;
            in &= c == 0;
        }
        if (!in)
            continue;
        (*nf)++;
        s += 0.5 * gs_v3_norm(gt_face_winding(m, f));
        {
            gs_vec3 w = gs_v3_unit(gt_face_winding(m, f));
            double wc = axis == 0 ? w.x : axis == 1 ? w.y : w.z;
            if (!(fabs(wc - 1) < 1e-15))
                *normals_ok = 0;
            for (k = 0; k < 3; k++) {
                gs_vec3 n = m->nrm[m->tri[f][k]];
                double nc = axis == 0 ? n.x : axis == 1 ? n.y : n.z;
                if (nc != 1)
                    *normals_ok = 0;
            }
        }
    }
    return s;
}

static void test_corners(void)
{
    gs_mesh m;
    int ok0, ok1, ok2;
    size_t n0, n1, n2, i;
    gs_vec3 lo, hi;
    if (build("dihedral:a=2,b=0.75", 1e-3, &m)) {
        double ay = plane_area(&m, 1, &ok1, &n1), ax = plane_area(&m, 0, &ok0, &n0);
        int crease_ok = 0;
        gs_mesh_bounds(&m, &lo, &hi);
        gt_check(n0 + n1 == m.nfaces, "dihedral: every face in y=0 or x=0 (%zu + %zu of %zu)", n1, n0, m.nfaces);
        gt_check(fabs(ay - 1.5) < 1e-12 && fabs(ax - 1.5) < 1e-12 && ok0 && ok1,
                 "dihedral 2 x 0.75: face y=0 area %.12g normal +y, face x=0 area %.12g normal +x (1.5 each)", ay, ax);
        gt_check(lo.x == 0 && hi.x == 0.75 && lo.y == 0 && hi.y == 0.75 && lo.z == -1 && hi.z == 1,
                 "dihedral: bounds [%g,%g] x [%g,%g] x [%g,%g]", lo.x, hi.x, lo.y, hi.y, lo.z, hi.z);
        for (i = 0; i < m.nedges; i++) {
            gs_vec3 p = m.pos[m.edges[i].v[0]], q = m.pos[m.edges[i].v[1]];
            if (m.edges[i].kind == GS_EDGE_CREASE && p.x == 0 && p.y == 0 && q.x == 0 && q.y == 0 &&
                fabs(p.z - q.z) == 2)
                crease_ok = 1;
        }
        gt_check(gt_count_edges(&m, GS_EDGE_CREASE) == 1 && crease_ok && gt_count_edges(&m, GS_EDGE_BOUNDARY) == 6,
                 "dihedral: one crease along the z axis from -a/2 to a/2, 6 boundary edges (%zu, %zu)",
                 gt_count_edges(&m, GS_EDGE_CREASE), gt_count_edges(&m, GS_EDGE_BOUNDARY));
        gs_mesh_release(&m);
    }
    {
        static const char *specs[] = {"trihedral:a=1.5", "trihedral:shape=square,a=1.5"};
        for (i = 0; i < 2; i++) {
            double want = i == 0 ? 1.5 * 1.5 / 2 : 1.5 * 1.5;
            double a0, a1, a2;
            if (!build(specs[i], 1e-3, &m))
                continue;
            a0 = plane_area(&m, 0, &ok0, &n0);
            a1 = plane_area(&m, 1, &ok1, &n1);
            a2 = plane_area(&m, 2, &ok2, &n2);
            gs_mesh_bounds(&m, &lo, &hi);
            gt_check(n0 + n1 + n2 == m.nfaces && ok0 && ok1 && ok2,
                     "%s: faces in x=0, y=0, z=0 with normals +x, +y, +z (into the octant)", specs[i]);
            gt_check(fabs(a0 - want) < 1e-12 && fabs(a1 - want) < 1e-12 && fabs(a2 - want) < 1e-12,
                     "%s: face areas %.12g %.12g %.12g (%.12g each)", specs[i], a0, a1, a2, want);
            gt_check(lo.x == 0 && lo.y == 0 && lo.z == 0 && hi.x == 1.5 && hi.y == 1.5 && hi.z == 1.5,
                     "%s: bounds [0,1.5]^3", specs[i]);
            gt_check(gt_count_edges(&m, GS_EDGE_CREASE) == 3 && gt_count_edges(&m, GS_EDGE_BOUNDARY) == (i ? 6u : 3u),
                     "%s: 3 creases along the axes, %zu boundary edges", specs[i],
                     gt_count_edges(&m, GS_EDGE_BOUNDARY));
            gs_mesh_release(&m);
        }
    }
}

/* ----------------------------------------------------------------- spec checks */

static void test_specs(void)
{
    static const struct {
        const char *spec;
        gs_status st;
        const char *msg;
    } bad[] = {
        {"", GS_ERR_ARG, "unknown target"},
        {"cube", GS_ERR_ARG, "target 'cube': unknown target (known: sphere,"},
        {"sphere:q=1", GS_ERR_ARG, "target 'sphere:q=1': unknown key 'q' (keys: r)"},
        {"cylinder:r=1,x=2", GS_ERR_ARG, "unknown key 'x' (keys: r, l)"},
        {"sphere:r=1,r=2", GS_ERR_ARG, "target 'sphere:r=1,r=2': duplicate key 'r'"},
        {"sphere:r=abc", GS_ERR_ARG, "target 'sphere:r=abc': r must be a number"},
        {"sphere:r=1m", GS_ERR_ARG, "r must be a number"},
        {"sphere:r=", GS_ERR_ARG, "r must be a number"},
        {"sphere:r", GS_ERR_ARG, "expected key=value, got 'r'"},
        {"sphere:", GS_ERR_ARG, "expected key=value"},
        {"sphere:r=1,", GS_ERR_ARG, "expected key=value"},
        {"sphere:r=-1", GS_ERR_ARG, "r must be positive"},
        {"sphere:r=0", GS_ERR_ARG, "r must be positive"},
        {"plate:a=1,b=-0", GS_ERR_ARG, "b must be positive"},
        {"sphere:r=inf", GS_ERR_ARG, "r must be finite"},
        {"sphere:r=nan", GS_ERR_ARG, "r must be finite"},
        {"sphere:r=1e999", GS_ERR_ARG, "target 'sphere:r=1e999': r must be"},
        {"trihedral:shape=round", GS_ERR_ARG, "shape must be one of triangular|square, got 'round'"},
        {"trihedral:a=x,shape=square", GS_ERR_ARG, "a must be a number"},
        {"almond:r=1", GS_ERR_ARG, "unknown key 'r' (keys: d)"},
        {"ogive:length=1,radius=0.5", GS_ERR_ARG, "radius must be less than length/2"},
        {"ogive:lenght=1", GS_ERR_ARG, "unknown key 'lenght' (keys: length, radius)"},
        {"sphere:r=1e6", GS_ERR_RANGE, "target 'sphere:r=1e6': chord"},
    };
    size_t i;
    for (i = 0; i < sizeof bad / sizeof *bad; i++) {
        gs_mesh m;
        gs_err e;
        gs_status st;
        gs_mesh_init(&m);
        strcpy(e.msg, "(none)");
        st = gs_target_build(bad[i].spec, 1e-4, &m, &e);
        gt_check(st == bad[i].st && strstr(e.msg, bad[i].msg) != NULL && m.nfaces == 0,
                 "spec '%s' rejected: status %d (want %d), \"%s\" contains \"%s\"", bad[i].spec, st, bad[i].st, e.msg,
                 bad[i].msg);
        gs_mesh_release(&m);
    }
    {
        gs_mesh m;
        gs_err e;
        static const double chords[] = {0, -1, NAN, INFINITY};
        for (i = 0; i < 4; i++) {
            gs_status st;
            gs_mesh_init(&m);
            st = gs_target_build("sphere", chords[i], &m, &e);
            gt_check(st == GS_ERR_ARG && strstr(e.msg, "chord"), "chord %g rejected: \"%s\"", chords[i],
                     st ? e.msg : "");
            gs_mesh_release(&m);
        }
        /* spaces around keys and values are allowed */
        if (build(" plate : a = 2 , b = 3 ", 1e-3, &m)) {
            gt_check(fabs(gt_mesh_area(&m) - 6) < 1e-12, "spaces in spec tolerated: plate area %g (6)",
                     gt_mesh_area(&m));
            gs_mesh_release(&m);
        }
        /* a non-empty mesh is refused and left alone */
        if (build("plate", 1e-3, &m)) {
            gs_status st = gs_target_build("sphere", 1e-3, &m, &e);
            gt_check(st == GS_ERR_ARG && m.nfaces == 2, "build into a non-empty mesh refused: \"%s\"", st ? e.msg : "");
            gs_mesh_release(&m);
        }
    }
}

static void test_list(void)
{
    const gs_target_info *t;
    size_t n = 0;
    static const char *want[] = {"sphere", "plate", "disc", "cylinder", "ellipsoid", "dihedral", "trihedral", "almond",
                                 "ogive"};
    size_t i;
    for (t = gs_targets_list(); t->name; t++) {
        const gs_target_param *p;
        int ok = t->help && strlen(t->help) > 10 && t->params;
        gs_mesh m;
        for (p = t->params; ok && p->key; p++) {
            double x;
            ok = p->def && p->help && *p->help;
            /* numeric parameters say their unit */
            if (ok && gs_parse_double(p->def, &x) == 0)
                ok = strstr(p->help, ", m") != NULL || strstr(p->help, ", degrees") != NULL;
        }
        gt_check(ok, "target %s: help \"%s\", parameters with defaults and units", t->name, t->help ? t->help : "");
        if (build(t->name, 1e-3, &m)) {
            gt_check(m.nfaces > 0 && m.nrm != NULL && m.nmats >= 1 && strcmp(m.mat_names[0], "default") == 0,
                     "target %s builds with defaults: %zu faces, material 0 \"default\"", t->name, m.nfaces);
            gs_mesh_release(&m);
        }
        n++;
    }
    for (i = 0; i < sizeof want / sizeof *want; i++) {
        int found = 0;
        for (t = gs_targets_list(); t->name; t++)
            found |= strcmp(t->name, want[i]) == 0;
        gt_check(found, "target %s listed", want[i]);
    }
    gt_check(n == sizeof want / sizeof *want, "%zu targets listed", n);
}

int main(void)
{
    test_list();
    test_specs();
    test_plate_disc();
    test_corners();
    test_closed();
    return gt_finish("test_targets");
}
