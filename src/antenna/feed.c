/*
 * Feeds (include/grecosim/antenna.h): their specs, frames, far fields and normalisation.
 *
 * In the feed's frame (ex the polarisation, ez the aim; theta' from ez, phi' from ex):
 *   cos:n=,q=   E = A (cos^{n/2} theta' cos phi' theta-hat' - cos^{q/2} theta' sin phi' phi-hat'),
 *               0 behind (theta' > 90 deg): power gain C (cos^n cos^2 phi' + cos^q sin^2 phi'),
 *               C = 4 / (1/(n+1) + 1/(q+1)) (= 2 (n+1) when q = n; REFERENCES section 8);
 *   gaussian    balanced (as cos with both planes equal), power 10^{-(taper/10) (theta'/angle)^2}
 *               on the forward hemisphere, normalised numerically;
 *   dipole:l=   a centre-fed dipole of length l along ex: |E| = A (cos(k l/2 cos psi) - cos(k l/2))
 *               / sin psi, psi the angle from ex, polarised along ex's part normal to the ray
 *               (the short dipole's theta-hat cos theta cos phi - phi-hat sin phi when l << lambda);
 *   table:FILE  E_theta', E_phi' interpolated bilinearly on the file's grid (docs/antennas.md).
 * A is chosen for 1 W radiated: the integral of |E|^2 / (2 eta0) over the sphere is 1.
 */
#include "grecosim/antenna.h"
#include "grecosim/file.h"

#include "spec.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define FEED_TABLE_MAX 2000000 /* grid points a table may hold */

static gs_status table_load(const char *path, gs_feed *f, gs_err *err)
{
    char *data = NULL, *line, *next;
    size_t size, cap = 0, n = 0;
    double *rows = NULL; /* 6 per row */
    long lineno = 0;
    gs_status st;
    size_t i;
    int nt, np;
    if ((st = gs_read_file(path, &data, &size, err)))
        return st;
    for (line = data; line && *line; line = next) {
        double v[6];
        char *p, *e;
        int k;
        next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        lineno++;
        p = strchr(line, '#');
        if (p)
            *p = '\0';
        for (p = line; *p; p++)
            if (*p == ',' || *p == '\r' || *p == '\t')
                *p = ' ';
        p = line;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p)
            continue;
        for (k = 0; k < 6; k++) {
            v[k] = strtod(p, &e);
            if (e == p || !isfinite(v[k])) {
                st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: expected 6 numbers: theta_deg phi_deg re_Etheta im_Etheta "
                                                   "re_Ephi im_Ephi", path, lineno);
                goto fail;
            }
            p = e;
        }
        while (isspace((unsigned char)*p))
            p++;
        if (*p) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: trailing text '%.20s'", path, lineno, p);
            goto fail;
        }
        if (n >= FEED_TABLE_MAX) {
            st = gs_err_set(err, GS_ERR_RANGE, "%s:%ld: more than %d points", path, lineno, FEED_TABLE_MAX);
            goto fail;
        }
        if (n == cap) {
            size_t nc = cap ? 2 * cap : 256;
            double *r = realloc(rows, nc * 6 * sizeof *rows);
            if (!r) {
                st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
                goto fail;
            }
            rows = r;
            cap = nc;
        }
        memcpy(rows + 6 * n, v, sizeof v);
        n++;
    }
    /* the grid: theta outer, phi inner; phis 0, dp, .. < 360; thetas 0, dt, .. */
    for (np = 0; (size_t)np < n && rows[6 * (size_t)np] == rows[0]; np++)
        ;
    if (n < 4 || np < 2 || n % (size_t)np != 0) {
        st = gs_err_set(err, GS_ERR_PARSE, "%s: %zu points do not form a theta x phi grid (theta outer, phi inner)",
                        path, n);
        goto fail;
    }
    nt = (int)(n / (size_t)np);
    f->dt_rad = (rows[6 * (size_t)np] - rows[0]) * GS_PI / 180.0;
    f->dp_rad = 2 * GS_PI / np;
    for (i = 0; i < n; i++) {
        int it = (int)(i / (size_t)np), ip = (int)(i % (size_t)np);
        double t = it * f->dt_rad * 180 / GS_PI, ph = ip * f->dp_rad * 180 / GS_PI;
        if (fabs(rows[6 * i] - t) > 1e-6 * (1 + fabs(t)) || fabs(rows[6 * i + 1] - ph) > 1e-6 * (1 + fabs(ph))) {
            st = gs_err_set(err, GS_ERR_PARSE,
                            "%s: point %zu is (%g, %g) deg, the grid wants (%g, %g): thetas from 0 in equal steps, "
                            "phis 0 .. 360 - 360/%d",
                            path, i + 1, rows[6 * i], rows[6 * i + 1], t, ph, np);
            goto fail;
        }
    }
    if (rows[0] != 0 || !(f->dt_rad > 0) || (nt - 1) * f->dt_rad > GS_PI * (1 + 1e-9)) {
        st = gs_err_set(err, GS_ERR_PARSE, "%s: thetas must run from 0 up to at most 180 deg", path);
        goto fail;
    }
    f->tab = malloc(2 * n * sizeof *f->tab);
    if (!f->tab) {
        st = gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", path);
        goto fail;
    }
    for (i = 0; i < n; i++) {
        f->tab[2 * i] = rows[6 * i + 2] + I * rows[6 * i + 3];
        f->tab[2 * i + 1] = rows[6 * i + 4] + I * rows[6 * i + 5];
    }
    f->nt = nt;
    f->np = np;
    st = GS_OK;
fail:
    free(rows);
    free(data);
    return st;
}

gs_status gs_feed_parse(const char *spec, gs_feed *f, gs_err *err)
{
    const char *W = "feed";
    ant_spec s;
    gs_status st;
    double deg = 0;
    memset(f, 0, sizeof *f);
    if (spec && strncmp(spec, "table:", 6) == 0) {
        f->kind = GS_FEED_TABLE;
        if (!spec[6])
            return gs_err_set(err, GS_ERR_ARG, "feed '%s': table needs a file", spec);
        return table_load(spec + 6, f, err);
    }
    if ((st = ant_spec_split(W, spec, &s, err)))
        return st;
    if (strcmp(s.name, "cos") == 0) {
        f->kind = GS_FEED_COS;
        if ((st = ant_spec_num(W, spec, &s, "n", NAN, 2, &f->n, err)) ||
            (st = ant_spec_num(W, spec, &s, "q", f->n, 2, &f->q, err)))
            return st;
        if (f->n > 1000 || f->q > 1000)
            return gs_err_set(err, GS_ERR_ARG, "feed '%s': exponents must be at most 1000", spec);
    } else if (strcmp(s.name, "dipole") == 0) {
        f->kind = GS_FEED_DIPOLE;
        if ((st = ant_spec_num(W, spec, &s, "l", NAN, 1, &f->len_m, err)))
            return st;
    } else if (strcmp(s.name, "gaussian") == 0) {
        f->kind = GS_FEED_GAUSSIAN;
        if ((st = ant_spec_num(W, spec, &s, "taper", NAN, 1, &f->taper_db, err)) ||
            (st = ant_spec_num(W, spec, &s, "angle", NAN, 1, &deg, err)))
            return st;
        if (!(deg <= 90))
            return gs_err_set(err, GS_ERR_ARG, "feed '%s': angle=%g must be in (0, 90] degrees", spec, deg);
        f->angle_rad = deg * GS_PI / 180;
    } else {
        return gs_err_set(err, GS_ERR_ARG, "feed '%s': unknown kind '%s' (dipole, cos, gaussian, table)", spec, s.name);
    }
    return ant_spec_done(W, spec, &s, err);
}

void gs_feed_release(gs_feed *f)
{
    free(f->tab);
    f->tab = NULL;
}

/* The unnormalised field in the feed frame: (E_theta', E_phi') at (theta', phi'); for the dipole
 * the magnitude along the transverse part of ex (returned in *et, *ep = 0, and *dip = 1). */
static void pattern(const gs_feed *f, double t, double p, double complex *et, double complex *ep)
{
    double ct = cos(t);
    *et = *ep = 0;
    switch (f->kind) {
    case GS_FEED_COS:
        if (ct <= 0)
            return;
        *et = pow(ct, 0.5 * f->n) * cos(p);
        *ep = -pow(ct, 0.5 * f->q) * sin(p);
        return;
    case GS_FEED_GAUSSIAN: {
        double a;
        if (ct <= 0)
            return;
        a = pow(10.0, -0.05 * f->taper_db * (t / f->angle_rad) * (t / f->angle_rad));
        *et = a * cos(p);
        *ep = -a * sin(p);
        return;
    }
    case GS_FEED_TABLE: {
        double u = t / f->dt_rad, v, fu, fv;
        int it, ip, ip1, k;
        double complex c[2][2][2];
        if (u > f->nt - 1)
            return;
        it = (int)u;
        if (it >= f->nt - 1)
            it = f->nt - 2;
        fu = u - it;
        v = p / f->dp_rad;
        v -= floor(v / f->np) * f->np;
        ip = (int)v;
        if (ip >= f->np)
            ip = 0;
        fv = v - ip;
        ip1 = (ip + 1) % f->np;
        for (k = 0; k < 2; k++) {
            c[0][0][k] = f->tab[2 * ((size_t)it * f->np + ip) + k];
            c[0][1][k] = f->tab[2 * ((size_t)it * f->np + ip1) + k];
            c[1][0][k] = f->tab[2 * ((size_t)(it + 1) * f->np + ip) + k];
            c[1][1][k] = f->tab[2 * ((size_t)(it + 1) * f->np + ip1) + k];
        }
        *et = (1 - fu) * ((1 - fv) * c[0][0][0] + fv * c[0][1][0]) + fu * ((1 - fv) * c[1][0][0] + fv * c[1][1][0]);
        *ep = (1 - fu) * ((1 - fv) * c[0][0][1] + fv * c[0][1][1]) + fu * ((1 - fv) * c[1][0][1] + fv * c[1][1][1]);
        return;
    }
    case GS_FEED_DIPOLE:
        return; /* handled in gs_feed_field */
    }
}

/* Dipole magnitude at psi from its axis. */
static double dipole_mag(const gs_feed *f, double cpsi)
{
    double s2 = 1 - cpsi * cpsi, h = 0.5 * f->k * f->len_m;
    if (s2 <= 1e-24)
        return 0;
    return (cos(h * cpsi) - cos(h)) / sqrt(s2);
}

/* The integral of |pattern|^2 over the sphere (the unnormalised power times 2 eta0). */
static double pattern_power(const gs_feed *f)
{
    const int N = 4000; /* Simpson intervals in theta' (and psi) */
    double sum = 0;
    int i, j;
    switch (f->kind) {
    case GS_FEED_COS:
        return GS_PI * (1 / (f->n + 1) + 1 / (f->q + 1));
    case GS_FEED_GAUSSIAN:
        for (i = 0; i <= N; i++) {
            double t = 0.5 * GS_PI * i / N, a = pow(10.0, -0.1 * f->taper_db * (t / f->angle_rad) * (t / f->angle_rad));
            sum += (i == 0 || i == N ? 1 : i % 2 ? 4 : 2) * a * sin(t);
        }
        return 2 * GS_PI * sum * (0.5 * GS_PI / N) / 3; /* the phi' integral of cos^2 + sin^2 is 2 pi */
    case GS_FEED_DIPOLE:
        for (i = 0; i <= N; i++) {
            double psi = GS_PI * i / N, m = dipole_mag(f, cos(psi));
            sum += (i == 0 || i == N ? 1 : i % 2 ? 4 : 2) * m * m * sin(psi);
        }
        return 2 * GS_PI * sum * (GS_PI / N) / 3;
    case GS_FEED_TABLE:
        /* trapezoid in theta' (weights sin theta'), the periodic rule in phi' */
        for (i = 0; i < f->nt; i++) {
            double t = i * f->dt_rad, w = (i == 0 || i == f->nt - 1 ? 0.5 : 1) * sin(t), row = 0;
            for (j = 0; j < f->np; j++) {
                double complex a = f->tab[2 * ((size_t)i * f->np + j)], b = f->tab[2 * ((size_t)i * f->np + j) + 1];
                row += creal(a * conj(a) + b * conj(b));
            }
            sum += w * row;
        }
        return sum * f->dt_rad * f->dp_rad;
    }
    return 0;
}

gs_status gs_feed_place(gs_feed *f, gs_vec3 at, gs_vec3 aim, double freq_hz, gs_err *err)
{
    gs_vec3 x = gs_v3(1, 0, 0);
    double p;
    if (!(gs_v3_norm(aim) > 0) || !isfinite(aim.x + aim.y + aim.z) || !isfinite(at.x + at.y + at.z))
        return gs_err_set(err, GS_ERR_ARG, "feed: position or aim not finite, or a zero aim");
    if (!(freq_hz > 0) || !isfinite(freq_hz))
        return gs_err_set(err, GS_ERR_ARG, "feed: frequency must be positive");
    f->pos_m = at;
    f->ez = gs_v3_unit(aim);
    if (fabs(gs_v3_dot(x, f->ez)) > 0.99)
        x = gs_v3(0, 1, 0);
    f->ex = gs_v3_unit(gs_v3_sub(x, gs_v3_scale(f->ez, gs_v3_dot(x, f->ez))));
    f->ey = gs_v3_cross(f->ez, f->ex);
    f->k = 2 * GS_PI * freq_hz / GS_C0;
    f->amp = 1;
    p = pattern_power(f);
    if (!(p > 0) || !isfinite(p))
        return gs_err_set(err, GS_ERR_ARG, "feed: the pattern radiates no power (a table of zeros, or a dipole of "
                                           "whole wavelengths?)");
    f->amp = sqrt(2 * GS_ETA0 / p);
    return GS_OK;
}

void gs_feed_field(const gs_feed *f, gs_vec3 dir, double complex e[3])
{
    double dx = gs_v3_dot(dir, f->ex), dy = gs_v3_dot(dir, f->ey), dz = gs_v3_dot(dir, f->ez);
    int k;
    if (f->kind == GS_FEED_DIPOLE) {
        /* along ex's part normal to the ray */
        gs_vec3 tr = gs_v3_sub(f->ex, gs_v3_scale(dir, dx));
        double n = gs_v3_norm(tr), m = dipole_mag(f, dx);
        if (!(n > 1e-12)) {
            e[0] = e[1] = e[2] = 0;
            return;
        }
        e[0] = f->amp * m * tr.x / n;
        e[1] = f->amp * m * tr.y / n;
        e[2] = f->amp * m * tr.z / n;
        return;
    }
    {
        double t = acos(fmax(-1.0, fmin(1.0, dz))), p = atan2(dy, dx), st = sin(t);
        double complex et, ep;
        gs_vec3 th, ph;
        if (st < 1e-12)
            p = 0; /* on the axis: theta-hat' = ex, phi-hat' = ey at phi' = 0 */
        pattern(f, t, p, &et, &ep);
        /* theta-hat' and phi-hat' in the antenna frame */
        th = gs_v3_add(gs_v3_add(gs_v3_scale(f->ex, cos(t) * cos(p)), gs_v3_scale(f->ey, cos(t) * sin(p))),
                       gs_v3_scale(f->ez, -st));
        ph = gs_v3_add(gs_v3_scale(f->ex, -sin(p)), gs_v3_scale(f->ey, cos(p)));
        for (k = 0; k < 3; k++) {
            double tk = k == 0 ? th.x : k == 1 ? th.y : th.z, pk = k == 0 ? ph.x : k == 1 ? ph.y : ph.z;
            e[k] = f->amp * (et * tk + ep * pk);
        }
    }
}

double gs_feed_gain(const gs_feed *f, gs_vec3 dir)
{
    double complex e[3];
    gs_feed_field(f, dir, e);
    return 2 * GS_PI * creal(e[0] * conj(e[0]) + e[1] * conj(e[1]) + e[2] * conj(e[2])) / GS_ETA0;
}
