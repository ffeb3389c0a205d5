/* Common helpers: error messages, vectors, radar basis, number parsing, trimming, parallel runs. */
#include "grecosim/common.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

gs_status gs_err_set(gs_err *err, gs_status st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return st;
}

double gs_v3_norm(gs_vec3 a) { return sqrt(gs_v3_dot(a, a)); }

gs_vec3 gs_v3_unit(gs_vec3 a)
{
    double n = gs_v3_norm(a);
    if (n == 0.0)
        return gs_v3(0, 0, 0);
    return gs_v3_scale(a, 1.0 / n);
}

gs_vec3 gs_radar_dir(double t, double p) { return gs_v3(sin(t) * cos(p), sin(t) * sin(p), cos(t)); }
gs_vec3 gs_theta_hat(double t, double p) { return gs_v3(cos(t) * cos(p), cos(t) * sin(p), -sin(t)); }
gs_vec3 gs_phi_hat(double t, double p) { (void)t; return gs_v3(-sin(p), cos(p), 0.0); }

int gs_parse_double(const char *s, double *out)
{
    char *end;
    double v;
    if (!s || !*s)
        return -1;
    errno = 0;
    v = strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int gs_parse_int(const char *s, long *out)
{
    char *end;
    long v;
    if (!s || !*s)
        return -1;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return -1;
    *out = v;
    return 0;
}

void gs_run_parallel(int n, void *(*fn)(void *), void *items, size_t item_size)
{
    pthread_t tid[GS_PAR_MAX];
    int started[GS_PAR_MAX], k, nt = n < GS_PAR_MAX ? n : GS_PAR_MAX;
    char *base = items;
    for (k = 1; k < nt; k++)
        started[k] = pthread_create(&tid[k], NULL, fn, base + (size_t)k * item_size) == 0;
    if (n > 0)
        fn(base);
    for (k = nt; k < n; k++) /* beyond GS_PAR_MAX: here, one after another */
        fn(base + (size_t)k * item_size);
    for (k = 1; k < nt; k++) {
        if (started[k])
            pthread_join(tid[k], NULL);
        else
            fn(base + (size_t)k * item_size);
    }
}

char *gs_str_trim(char *s)
{
    char *e;
    while (*s && isspace((unsigned char)*s))
        s++;
    e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = '\0';
    return s;
}
