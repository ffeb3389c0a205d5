/* Number parsing and white-space trimming (common.h). */
#include "grecosim/common.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A decimal number: optional sign, digits with at most one point, optional exponent.  Rejects
 * what strtod would also take: hex floats ("0x10"), "inf", "nan", leading white space. */
static int is_decimal(const char *s, size_t n)
{
    size_t i = 0, digits = 0;
    if (i < n && (s[i] == '+' || s[i] == '-'))
        i++;
    while (i < n && isdigit((unsigned char)s[i]))
        i++, digits++;
    if (i < n && s[i] == '.') {
        i++;
        while (i < n && isdigit((unsigned char)s[i]))
            i++, digits++;
    }
    if (!digits)
        return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        size_t e = 0;
        i++;
        if (i < n && (s[i] == '+' || s[i] == '-'))
            i++;
        while (i < n && isdigit((unsigned char)s[i]))
            i++, e++;
        if (!e)
            return 0;
    }
    return i == n;
}

/* The first n characters of s as a finite double.  Subnormal results and underflow to zero are
 * numbers (strtod's ERANGE on underflow is not an error); overflow is not. */
static int parse_decimal(const char *s, size_t n, double *out)
{
    char buf[128], *end;
    double v;
    if (n == 0 || n >= sizeof buf || !is_decimal(s, n))
        return -1;
    memcpy(buf, s, n);
    buf[n] = 0;
    errno = 0;
    v = strtod(buf, &end);
    if (end != buf + n || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

int gs_parse_double(const char *s, double *out)
{
    if (!s)
        return -1;
    return parse_decimal(s, strlen(s), out);
}

int gs_parse_freq(const char *s, double *hz)
{
    /* longest suffix first; the exponent appended to the digits so that "9.92GHz" is rounded
     * once, exactly as "9.92e9" */
    static const struct {
        const char *suffix, *exp10;
        double scale;
    } units[] = {{"ghz", "e9", 1e9}, {"mhz", "e6", 1e6}, {"khz", "e3", 1e3}, {"hz", "", 1}};
    size_t n, k, j, m;
    double v;
    if (!s)
        return -1;
    n = strlen(s);
    for (k = 0; k < sizeof units / sizeof *units; k++) {
        m = strlen(units[k].suffix);
        if (n <= m)
            continue;
        for (j = 0; j < m; j++)
            if (tolower((unsigned char)s[n - m + j]) != units[k].suffix[j])
                break;
        if (j < m)
            continue;
        if (parse_decimal(s, n - m, &v))
            return -1;
        if (!memchr(s, 'e', n - m) && !memchr(s, 'E', n - m)) {
            char buf[160];
            snprintf(buf, sizeof buf, "%.*s%s", (int)(n - m), s, units[k].exp10);
            v = strtod(buf, NULL);
        } else {
            v *= units[k].scale; /* "1e3MHz": the number's own exponent, then the unit */
        }
        if (!isfinite(v))
            return -1;
        *hz = v;
        return 0;
    }
    return parse_decimal(s, n, hz);
}

int gs_parse_int(const char *s, long *out)
{
    char *end;
    long v;
    size_t i = 0;
    if (!s || !*s)
        return -1;
    if (s[0] == '+' || s[0] == '-')
        i++;
    if (!s[i])
        return -1;
    for (; s[i]; i++)
        if (!isdigit((unsigned char)s[i]))
            return -1;
    errno = 0;
    v = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return -1;
    *out = v;
    return 0;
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
