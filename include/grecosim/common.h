/*
 * grecosim common definitions: status codes, error messages, small vector helpers.
 *
 * Error convention: every library function that can fail returns a gs_status and, when it
 * is not GS_OK, fills the caller's gs_err with one line "what: why" (no trailing newline,
 * no "grecosim:" prefix; the CLI adds that).  Library code never prints and never exits.
 */
#ifndef GRECOSIM_COMMON_H
#define GRECOSIM_COMMON_H

#include <stddef.h>
#include <stdint.h>

typedef enum gs_status {
    GS_OK = 0,
    GS_ERR_NOMEM,   /* allocation failed */
    GS_ERR_IO,      /* a file could not be opened, read or written */
    GS_ERR_PARSE,   /* malformed input file (message carries file:line) */
    GS_ERR_ARG,     /* bad argument / spec / flag value */
    GS_ERR_RANGE,   /* value outside its allowed range */
    GS_ERR_INTERNAL /* broken invariant: a bug */
} gs_status;

#define GS_ERR_MSG_MAX 512

typedef struct gs_err {
    char msg[GS_ERR_MSG_MAX]; /* one line, "what: why" */
} gs_err;

/* printf-style; err may be NULL. Always returns st so callers can `return gs_err_set(...)`. */
gs_status gs_err_set(gs_err *err, gs_status st, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Physical constants (SI). */
#define GS_C0 299792458.0 /* speed of light, m/s */
#define GS_PI 3.14159265358979323846

typedef struct gs_vec3 {
    double x, y, z;
} gs_vec3;

static inline gs_vec3 gs_v3(double x, double y, double z) { gs_vec3 v = {x, y, z}; return v; }
static inline gs_vec3 gs_v3_add(gs_vec3 a, gs_vec3 b) { return gs_v3(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline gs_vec3 gs_v3_sub(gs_vec3 a, gs_vec3 b) { return gs_v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline gs_vec3 gs_v3_scale(gs_vec3 a, double s) { return gs_v3(a.x * s, a.y * s, a.z * s); }
static inline double gs_v3_dot(gs_vec3 a, gs_vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline gs_vec3 gs_v3_cross(gs_vec3 a, gs_vec3 b)
{
    return gs_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
double gs_v3_norm(gs_vec3 a);
/* Unit vector; returns (0,0,0) for a zero vector. */
gs_vec3 gs_v3_unit(gs_vec3 a);

/* Radar direction and polarisation basis (REFERENCES section 1), angles in radians. */
gs_vec3 gs_radar_dir(double theta_rad, double phi_rad);   /* r: target -> radar */
gs_vec3 gs_theta_hat(double theta_rad, double phi_rad);   /* V */
gs_vec3 gs_phi_hat(double theta_rad, double phi_rad);     /* H */

/* Parse a finite decimal double / a (signed, decimal) integer fully, no trailing junk: 0 on success,
 * -1 otherwise.  Hex ("0x10"), "inf", "nan" and white space are not numbers; subnormals are. */
int gs_parse_double(const char *s, double *out);
int gs_parse_int(const char *s, long *out);
/* A frequency in Hz: a decimal number with an optional unit Hz, kHz, MHz or GHz (any case, no
 * space): "9.92GHz" gives the same double as "9.92e9". */
int gs_parse_freq(const char *s, double *hz);

/* sin and cos of x[0..n) into s, c (either may be NULL), in blocks the compiler can keep in
 * vector registers: Cody-Waite reduction by pi/2 in three parts (exact products for |x| below
 * GS_SINCOS_FAST_MAX) and the fdlibm kernel polynomials on [-pi/4, pi/4]; within 2^-52 absolute
 * of libm (tests/test_po_unit.c checks it); beyond GS_SINCOS_FAST_MAX, and for non-finite x, libm.
 * The same x gives the same bits whatever n and the position in the array. */
#define GS_SINCOS_FAST_MAX 1.0e6
void gs_sincos_n(const double *x, size_t n, double *s, double *c);

/* Trim leading and trailing white space (isspace) in place; returns the new start. */
char *gs_str_trim(char *s);

/* fn(items + k * item_size) for k < n: k = 1 .. GS_PAR_MAX - 1 on threads of their own, the
 * others on this one, all done before it returns; an item whose thread cannot be started runs on
 * this thread. */
#define GS_PAR_MAX 64
void gs_run_parallel(int n, void *(*fn)(void *), void *items, size_t item_size);

#endif
