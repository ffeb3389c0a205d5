/*
 * Machine description files (ini): a table of keys drives the defaults, the parser and the range
 * checks, so a new parameter is one table row plus its field in gs_machine and its line in
 * hw/machines/default.ini.  Key types: integers, numbers (doubles, for clocks and rates), names
 * (an enumeration, also accepted as its index) and text.  Checks between keys run after the file
 * is read (check_machine) and report the line of the later key involved.
 *
 * Syntax, one item per line:
 *   # comment            ; comment       (a '#' or ';' anywhere starts a comment to end of line)
 *   [section]
 *   key = value          (spaces around key and value are ignored; the value is one word or,
 *                         for text keys, the rest of the line)
 * Keys belong to a section; each key may be set once per file; keys not set keep the defaults.
 * Errors: GS_ERR_PARSE "FILE:LINE: why", GS_ERR_IO "FILE: strerror".
 */
#include "grecosim/machine.h"

#include <ctype.h>
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum mkey_type {
    MKEY_INT,    /* int field, range min..max */
    MKEY_DOUBLE, /* double field, range dmin..dmax */
    MKEY_ENUM,   /* int field holding the index of one of names[] (the name or its index in the file) */
    MKEY_TEXT    /* char[] field, length min..max */
} mkey_type;

typedef struct mkey {
    const char *section; /* e.g. "framebuffer" */
    const char *key;     /* e.g. "z_bits" */
    mkey_type type;
    long min, max;            /* allowed range (MKEY_INT; MKEY_TEXT: length in characters) */
    double dmin, dmax;        /* allowed range (MKEY_DOUBLE) */
    size_t offset;            /* offsetof(gs_machine, field) */
    long def;                 /* default value (MKEY_INT, MKEY_ENUM) */
    double ddef;              /* default value (MKEY_DOUBLE) */
    const char *def_text;     /* default value (MKEY_TEXT) */
    const char *const *names; /* MKEY_ENUM: the value names, NULL-terminated */
    const char *unit;         /* unit of the value, for documentation */
    const char *comment;      /* what it is, for documentation */
} mkey;

/* clang-format off */
#define MK_INT(sec, name, lo, hi, dflt, unit, what) \
    {sec, #name, MKEY_INT, lo, hi, 0, 0, offsetof(gs_machine, name), dflt, 0, NULL, NULL, unit, what}
/* a key of a sub-struct: [sec] key is field sub.key */
#define MK_SUB(sec, sub, key, lo, hi, dflt, unit, what) \
    {sec, #key, MKEY_INT, lo, hi, 0, 0, offsetof(gs_machine, sub.key), dflt, 0, NULL, NULL, unit, what}
#define MK_DBL(sec, field, key, lo, hi, dflt, unit, what) \
    {sec, key, MKEY_DOUBLE, 0, 0, lo, hi, offsetof(gs_machine, field), 0, dflt, NULL, NULL, unit, what}
/* clang-format on */

static const char *const geo_modes[] = {"pipelined", "parallel", NULL};

/* Every key of a machine file.  hw/machines/default.ini must list each with its default; the
 * timing defaults describe a GTX-like machine (hw/machines/gtx.ini has the calibration notes). */
static const mkey machine_keys[] = {
    {"machine", "name", MKEY_TEXT, 1, GS_MACHINE_NAME_MAX - 1, 0, 0, offsetof(gs_machine, name), 0, 0, "default", NULL,
     "text", "machine name, shown in reports"},
    MK_DBL("machine", clock_hz, "clock_hz", 1e3, 1e10, 10e6, "Hz", "core clock of the cycle-level model"),
    MK_INT("machine", stall_cycles, 100, 1000000000, 100000, "cycles",
           "a run in which no box progresses for this long ends as stalled (GS_ERR_RANGE)"),
    MK_INT("framebuffer", z_bits, 16, 32, 24, "bits", "depth bits per pixel"),
    MK_INT("framebuffer", colour_bits, 4, 12, 8, "bits", "bits per colour channel"),
    MK_INT("raster", subpixel_bits, 0, 8, 8, "bits",
           "fractional bits of window x,y after the viewport snap (early hardware 4, D3D10 8)"),
    MK_INT("raster", z_frac_bits, 0, 16, 14, "bits",
           "fractional bits of the depth iterator below the z LSB (GR1: 24.14)"),
    MK_INT("raster", colour_frac_bits, 0, 16, 11, "bits", "fractional bits of the colour iterator (GR1: 8.11)"),

    MK_DBL("host", host.bus_words_per_cycle, "bus_words_per_cycle", 1.0 / 4096, 64, 0.5, "words/cycle",
           "64-bit host-bus words the host writes per core cycle"),
    MK_DBL("host", host.bus_bytes_per_s, "bus_bytes_per_s", 0, 1e12, 0, "bytes/s",
           "the host-bus rate in bytes per second instead of bus_words_per_cycle (0: unused)"),
    MK_SUB("host", host, fifo_depth, 1, 65536, 512, "entries", "host-interface FIFO depth, 64-bit entries"),
    MK_SUB("host", host, fifo_high_water, 0, 65536, 256, "entries",
           "the host stalls while more entries than this are queued (GR1: above 256)"),
    MK_SUB("host", host, latency, 0, 1000000, 2, "cycles", "host write to word readable by the geometry"),

    MK_SUB("geometry", geometry, engines, 1, 64, 5, "engines", "geometry engines"),
    {"geometry", "mode", MKEY_ENUM, 0, 1, 0, 0, offsetof(gs_machine, geometry.mode), GS_GEO_PIPELINED, 0, NULL,
     geo_modes, "pipelined|parallel",
     "pipelined: engines in series, each doing 1/engines of every item; parallel: whole items in turn"},
    MK_SUB("geometry", geometry, cycles_per_vertex, 1, 1000000, 55, "cycles", "engine cycles per vertex"),
    MK_SUB("geometry", geometry, cycles_per_light, 0, 1000000, 65, "cycles", "extra per vertex per light"),
    MK_SUB("geometry", geometry, cycles_per_state, 1, 1000000, 50, "cycles", "engine cycles per state command"),
    MK_SUB("geometry", geometry, cycles_clip_test, 0, 1000000, 10, "cycles", "clip test per primitive"),
    MK_SUB("geometry", geometry, cycles_clipped, 0, 1000000, 200, "cycles", "extra per primitive clipped"),
    MK_SUB("geometry", geometry, fifo_depth, 1, 65536, 16, "primitives", "geometry -> setup FIFO depth"),
    MK_SUB("geometry", geometry, latency, 0, 1000000, 1, "cycles", "geometry -> setup FIFO latency"),

    MK_SUB("setup", setup, cycles_per_triangle, 1, 1000000, 40, "cycles", "polygon setup per triangle"),
    MK_SUB("setup", setup, cycles_per_line, 1, 1000000, 25, "cycles", "setup per line"),
    MK_SUB("setup", setup, fifo_depth, 1, 65536, 8, "primitives", "setup -> edge FIFO depth"),
    MK_SUB("setup", setup, latency, 0, 1000000, 1, "cycles", "setup -> edge FIFO latency"),

    MK_SUB("edge", edge, cycles_per_triangle, 0, 1000000, 4, "cycles", "edge processor start per triangle"),
    MK_SUB("edge", edge, cycles_per_span, 1, 1000000, 4, "cycles", "per span (covered row) emitted"),
    MK_SUB("edge", edge, fifo_depth, 1, 65536, 64, "spans", "span bus (edge -> span processors) depth"),
    MK_SUB("edge", edge, latency, 0, 1000000, 1, "cycles", "span bus latency"),

    MK_SUB("span", span, processors, 1, 16, 5, "processors", "span processors, column-interleaved"),
    MK_SUB("span", span, cycles_per_span, 0, 1000000, 2, "cycles", "per span received"),
    MK_SUB("span", span, cycles_per_pixel, 1, 1000000, 2, "cycles", "per pixel of its own columns"),
    MK_SUB("span", span, fifo_depth, 1, 65536, 8, "fragments", "each image engine's input FIFO depth"),
    MK_SUB("span", span, latency, 0, 1000000, 1, "cycles", "span processor -> image engine latency"),

    MK_SUB("image", image, engines_per_span, 1, 16, 4, "engines", "image engines per span processor"),
    MK_SUB("image", image, cycles_z_read, 0, 1000000, 1, "cycles", "per memory word of the z read"),
    MK_SUB("image", image, cycles_z_write, 0, 1000000, 1, "cycles", "per memory word of the z write"),
    MK_SUB("image", image, cycles_colour_write, 0, 1000000, 1, "cycles", "per memory word of the colour write"),
    MK_SUB("image", image, mem_bits, 1, 256, 32, "bits", "memory width: bits per access word"),
    MK_SUB("image", image, page_pixels, 1, 1 << 20, 512, "pixels", "pixels per open row (power of 2)"),
    MK_SUB("image", image, cycles_page_miss, 0, 1000000, 4, "cycles", "extra cycles to open another row"),
    MK_SUB("image", image, banks, 1, 64, 2, "banks", "banks per engine, one open row each (power of 2)"),
    MK_SUB("image", image, clear_pixels_per_cycle, 1, 1024, 4, "pixels/cycle",
           "pixels (colour and z) a clear fills per cycle per engine (VRAM block write)"),

    MK_DBL("video", video.pixel_clock_hz, "pixel_clock_hz", 0, 1e10, 107.352e6, "Hz", "video pixel clock"),
    MK_SUB("video", video, h_total, 1, 100000, 1680, "pixels", "pixels per line, blanking included"),
    MK_SUB("video", video, v_total, 1, 100000, 1065, "lines", "lines per frame, blanking included"),
    MK_SUB("video", video, v_active, 0, 100000, 1024, "lines", "displayed lines (each reloads the VRAM)"),
    MK_SUB("video", video, refresh_cycles_per_line, 0, 1000000, 2, "cycles",
           "memory cycles every displayed line takes from each image engine (0: no refresh)"),

    MK_SUB("readback", readback, bus_bytes, 1, 1024, 4, "bytes", "bytes per readback transfer"),
    MK_DBL("readback", readback.bus_clock_hz, "bus_clock_hz", 0, 1e10, 10e6, "Hz",
           "readback transfers per second (0: readback takes no time)"),

    MK_SUB("colourindex", colourindex, index_bits, 8, 24, 24, "bits",
           "bits of the colour index in colour-index mode (the frame keeps at most 3 colour_bits), low bits in R"),
    MK_SUB("colourindex", colourindex, setup_cycles_per_triangle, 1, 1000000, 24, "cycles",
           "polygon setup per triangle in colour-index mode (flat: the depth plane only)"),

    MK_SUB("colourtable", colourtable, entries, 2, GS_COLOURTABLE_MAX, 4096, "entries",
           "colour table entries the frame-buffer codes index"),
    MK_SUB("colourtable", colourtable, gamma, 100, 10000, 1000, "gamma x 1000",
           "gamma of the per-channel 8 -> 8 bit map (1000: linear)"),
};

enum { N_KEYS = sizeof machine_keys / sizeof machine_keys[0] };

static int *field_int(gs_machine *m, const mkey *k)
{
    return (int *)(void *)((char *)m + k->offset);
}
static double *field_double(gs_machine *m, const mkey *k)
{
    return (double *)(void *)((char *)m + k->offset);
}
static char *field_text(gs_machine *m, const mkey *k)
{
    return (char *)m + k->offset;
}

void gs_machine_default(gs_machine *m)
{
    size_t i;
    memset(m, 0, sizeof *m);
    for (i = 0; i < N_KEYS; i++) {
        const mkey *k = &machine_keys[i];
        if (k->type == MKEY_INT || k->type == MKEY_ENUM)
            *field_int(m, k) = (int)k->def;
        else if (k->type == MKEY_DOUBLE)
            *field_double(m, k) = k->ddef;
        else
            snprintf(field_text(m, k), (size_t)k->max + 1, "%s", k->def_text);
    }
}

double gs_machine_host_words_per_cycle(const gs_machine *m)
{
    if (m->host.bus_bytes_per_s > 0)
        return m->host.bus_bytes_per_s / 8.0 / m->clock_hz;
    return m->host.bus_words_per_cycle;
}

static int section_known(const char *name)
{
    size_t i;
    for (i = 0; i < N_KEYS; i++)
        if (strcmp(machine_keys[i].section, name) == 0)
            return 1;
    return 0;
}

/* Index of (section, key), or -1. */
static int key_find(const char *section, const char *key)
{
    size_t i;
    for (i = 0; i < N_KEYS; i++)
        if (strcmp(machine_keys[i].section, section) == 0 && strcmp(machine_keys[i].key, key) == 0)
            return (int)i;
    return -1;
}

/* Section of the first key called key, or NULL. */
static const char *key_home(const char *key)
{
    size_t i;
    for (i = 0; i < N_KEYS; i++)
        if (strcmp(machine_keys[i].key, key) == 0)
            return machine_keys[i].section;
    return NULL;
}


/* Parse one "key = value" line (comment already stripped, trimmed, non-empty, not a header). */
static gs_status parse_assignment(gs_machine *m, const char *path, long lineno, const char *section, char *line,
                                  long *seen, gs_err *err)
{
    char *eq = strchr(line, '='), *key, *val;
    const mkey *k;
    int idx;

    if (!eq)
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: expected 'key = value' or '[section]', got '%s'", path, lineno,
                          line);
    *eq = '\0';
    key = gs_str_trim(line);
    val = gs_str_trim(eq + 1);
    if (!*key)
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: missing key before '='", path, lineno);
    if (!section)
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: key '%s' before any [section]", path, lineno, key);
    idx = key_find(section, key);
    if (idx < 0) {
        const char *home = key_home(key);
        if (home)
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: unknown key '%s' in [%s] (it belongs in [%s])", path, lineno,
                              key, section, home);
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: unknown key '%s' in [%s]", path, lineno, key, section);
    }
    k = &machine_keys[idx];
    if (seen[idx])
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: duplicate key '%s' (first set on line %ld)", path, lineno, key,
                          seen[idx]);
    seen[idx] = lineno;
    if (!*val)
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s has no value", path, lineno, key);
    if (k->type == MKEY_INT) {
        long x;
        if (gs_parse_int(val, &x) != 0)
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s = '%s' is not an integer", path, lineno, key, val);
        if (x < k->min || x > k->max)
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s = %ld out of range (%ld..%ld)", path, lineno, key, x,
                              k->min, k->max);
        *field_int(m, k) = (int)x;
    } else if (k->type == MKEY_DOUBLE) {
        double x;
        if (gs_parse_double(val, &x) != 0)
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s = '%s' is not a number", path, lineno, key, val);
        if (!(x >= k->dmin && x <= k->dmax))
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s = %s out of range (%g..%g)", path, lineno, key, val,
                              k->dmin, k->dmax);
        *field_double(m, k) = x;
    } else if (k->type == MKEY_ENUM) {
        long x = -1, n;
        for (n = 0; k->names[n]; n++)
            if (strcmp(val, k->names[n]) == 0)
                x = n;
        if (x < 0 && gs_parse_int(val, &x) == 0 && (x < 0 || x >= n))
            x = -1;
        if (x < 0) {
            char list[256] = "";
            for (n = 0; k->names[n]; n++)
                snprintf(list + strlen(list), sizeof list - strlen(list), "%s%s (%ld)", n ? ", " : "", k->names[n], n);
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s = '%s' is not one of %s", path, lineno, key, val, list);
        }
        *field_int(m, k) = (int)x;
    } else {
        size_t len = strlen(val);
        if ((long)len < k->min || (long)len > k->max)
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: %s is %zu characters long (%ld..%ld allowed)", path, lineno,
                              key, len, k->min, k->max);
        memcpy(field_text(m, k), val, len + 1);
    }
    return GS_OK;
}

/* Line on which (section, key) was set, 0 if it was not. */
static long key_line(const long *seen, const char *section, const char *key)
{
    int i = key_find(section, key);
    return i < 0 ? 0 : seen[i];
}

static long max_line(long a, long b)
{
    return a > b ? a : b;
}

static int is_pow2(long x)
{
    return x > 0 && (x & (x - 1)) == 0;
}

/*
 * PURPOSE  Checks that involve more than one key, after the whole file is read.
 * INPUT    m: the machine read; path; seen: the line each key was set on (0: not set).
 * OUTPUT   GS_OK, or GS_ERR_PARSE "FILE:LINE: why" at the later of the keys involved.
 */
static gs_status check_machine(const gs_machine *m, const char *path, const long *seen, gs_err *err)
{
    static const char *const lat_secs[] = {"host", "geometry", "setup", "edge", "span"};
    const int lats[] = {m->host.latency, m->geometry.latency, m->setup.latency, m->edge.latency, m->span.latency};
    long line;
    size_t i;

    if (m->host.fifo_high_water > m->host.fifo_depth) {
        line = max_line(key_line(seen, "host", "fifo_high_water"), key_line(seen, "host", "fifo_depth"));
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: host fifo_high_water = %d is above fifo_depth = %d", path, line,
                          m->host.fifo_high_water, m->host.fifo_depth);
    }
    if (m->host.bus_bytes_per_s > 0 && key_line(seen, "host", "bus_words_per_cycle")) {
        line = max_line(key_line(seen, "host", "bus_words_per_cycle"), key_line(seen, "host", "bus_bytes_per_s"));
        return gs_err_set(err, GS_ERR_PARSE,
                          "%s:%ld: give the host bus as bus_words_per_cycle or bus_bytes_per_s, not both", path, line);
    }
    {
        double wpc = gs_machine_host_words_per_cycle(m);
        if (!(wpc >= 1.0 / 4096 && wpc <= 64)) {
            line = max_line(key_line(seen, "host", "bus_bytes_per_s"), key_line(seen, "machine", "clock_hz"));
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: host bus of %g words per cycle out of range (1/4096..64)",
                              path, line, wpc);
        }
    }
    for (i = 0; i < sizeof lats / sizeof lats[0]; i++)
        if (lats[i] >= m->stall_cycles) {
            line = max_line(key_line(seen, lat_secs[i], "latency"), key_line(seen, "machine", "stall_cycles"));
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: [%s] latency = %d must be below stall_cycles = %d", path,
                              line, lat_secs[i], lats[i], m->stall_cycles);
        }
    if (!is_pow2(m->image.page_pixels))
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: page_pixels = %d is not a power of 2", path,
                          key_line(seen, "image", "page_pixels"), m->image.page_pixels);
    if (!is_pow2(m->image.banks))
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: banks = %d is not a power of 2", path,
                          key_line(seen, "image", "banks"), m->image.banks);
    if (m->video.v_active > m->video.v_total) {
        line = max_line(key_line(seen, "video", "v_active"), key_line(seen, "video", "v_total"));
        return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: v_active = %d is above v_total = %d", path, line,
                          m->video.v_active, m->video.v_total);
    }
    if (m->video.refresh_cycles_per_line > 0 && m->video.v_active > 0) {
        double period = m->video.pixel_clock_hz > 0 ? m->video.h_total * m->clock_hz / m->video.pixel_clock_hz : 0;
        line =
            max_line(max_line(key_line(seen, "video", "refresh_cycles_per_line"), key_line(seen, "video", "h_total")),
                     max_line(key_line(seen, "video", "pixel_clock_hz"), key_line(seen, "machine", "clock_hz")));
        if (!(m->video.pixel_clock_hz > 0))
            return gs_err_set(err, GS_ERR_PARSE, "%s:%ld: refresh needs pixel_clock_hz > 0", path, line);
        if (!(period >= 2.0 * m->video.refresh_cycles_per_line) || period > 4e9)
            return gs_err_set(err, GS_ERR_PARSE,
                              "%s:%ld: a video line of %.6g core cycles cannot carry refresh_cycles_per_line = %d "
                              "(needs at least twice that, and at most 4e9 cycles)",
                              path, line, period, m->video.refresh_cycles_per_line);
    }
    return GS_OK;
}

/*
 * PURPOSE  Read a machine description file.
 * INPUT    path: the ini file.
 * OUTPUT   *m: the defaults overridden by the file's keys.  GS_OK; GS_ERR_IO "FILE: strerror" if
 *          it cannot be opened or read; GS_ERR_PARSE "FILE:LINE: why" for unknown sections or
 *          keys, duplicate keys, a line with no '=', a bad or out-of-range number, an unterminated
 *          or malformed section header, and combinations check_machine rejects (a host FIFO
 *          high-water mark above its depth, both host-bus keys, a latency not below
 *          stall_cycles, a page or bank count that is not a power of 2, v_active above v_total,
 *          a video line too short for its refresh).  On error *m is gs_machine_default.
 * METHOD   Line by line (getline, any length); comments stripped; table lookup per key.
 */
gs_status gs_machine_load(gs_machine *m, const char *path, gs_err *err)
{
    gs_machine tmp;
    long seen[N_KEYS];
    char section[128];
    int have_section = 0;
    char *buf = NULL;
    size_t cap = 0;
    long lineno = 0;
    ssize_t got;
    FILE *f;
    gs_status st = GS_OK;

    gs_machine_default(m);
    gs_machine_default(&tmp);
    memset(seen, 0, sizeof seen);
    f = fopen(path, "r");
    if (!f)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno));

    errno = 0;
    while ((got = getline(&buf, &cap, f)) >= 0) {
        char *line, *c;
        lineno++;
        if (memchr(buf, '\0', (size_t)got)) {
            st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: NUL byte in line", path, lineno);
            goto done;
        }
        c = strpbrk(buf, "#;");
        if (c)
            *c = '\0';
        line = gs_str_trim(buf);
        if (!*line)
            continue;
        if (*line == '[') {
            char *close = strchr(line, ']'), *name;
            if (!close) {
                st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: unterminated section header '%s'", path, lineno, line);
                goto done;
            }
            if (close[1] != '\0') {
                st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: text after section header: '%s'", path, lineno, close + 1);
                goto done;
            }
            *close = '\0';
            name = gs_str_trim(line + 1);
            if (!section_known(name)) {
                st = gs_err_set(err, GS_ERR_PARSE, "%s:%ld: unknown section [%s]", path, lineno, name);
                goto done;
            }
            snprintf(section, sizeof section, "%s", name);
            have_section = 1;
            continue;
        }
        st = parse_assignment(&tmp, path, lineno, have_section ? section : NULL, line, seen, err);
        if (st != GS_OK)
            goto done;
        errno = 0;
    }
    if (ferror(f)) {
        st = gs_err_set(err, GS_ERR_IO, "%s: %s", path, strerror(errno ? errno : EIO));
        goto done;
    }
    st = check_machine(&tmp, path, seen, err);
    if (st != GS_OK)
        goto done;
    *m = tmp;
done:
    free(buf);
    fclose(f);
    return st;
}
