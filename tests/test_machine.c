/*
 * Machine files: hw/machines/default.ini equals gs_machine_default and lists every key; each key
 * is read into its field; malformed files give GS_ERR_PARSE with "FILE:LINE: why" at the right
 * line, unreadable ones GS_ERR_IO "FILE: ...", and leave the machine at the defaults.  The timing
 * keys of the cycle-level model: numbers (doubles), names (geometry mode), checks between keys
 * (high-water mark above the FIFO depth, both host-bus keys, ...), and every machine file under
 * hw/machines/ loads.
 */
#include "testutil.h"

#include "grecosim/machine.h"

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Tests run from the repository root (tests/run.sh, make test). */
#define DEFAULT_INI "hw/machines/default.ini"

/* Every field, one by one (the struct has padding, so no memcmp). */
static int machines_equal(const gs_machine *a, const gs_machine *b)
{
#define EQ(f) (a->f == b->f)
    return strcmp(a->name, b->name) == 0 && EQ(clock_hz) && EQ(stall_cycles) && EQ(z_bits) && EQ(colour_bits) &&
           EQ(subpixel_bits) && EQ(z_frac_bits) && EQ(colour_frac_bits) && EQ(host.bus_words_per_cycle) &&
           EQ(host.bus_bytes_per_s) && EQ(host.fifo_depth) && EQ(host.fifo_high_water) && EQ(host.latency) &&
           EQ(geometry.engines) && EQ(geometry.mode) && EQ(geometry.cycles_per_vertex) &&
           EQ(geometry.cycles_per_light) && EQ(geometry.cycles_per_state) && EQ(geometry.cycles_clip_test) &&
           EQ(geometry.cycles_clipped) && EQ(geometry.fifo_depth) && EQ(geometry.latency) &&
           EQ(setup.cycles_per_triangle) && EQ(setup.cycles_per_line) && EQ(setup.fifo_depth) && EQ(setup.latency) &&
           EQ(edge.cycles_per_triangle) && EQ(edge.cycles_per_span) && EQ(edge.fifo_depth) && EQ(edge.latency) &&
           EQ(span.processors) && EQ(span.cycles_per_span) && EQ(span.cycles_per_pixel) && EQ(span.fifo_depth) &&
           EQ(span.latency) && EQ(image.engines_per_span) && EQ(image.cycles_z_read) && EQ(image.cycles_z_write) &&
           EQ(image.cycles_colour_write) && EQ(image.mem_bits) && EQ(image.page_pixels) && EQ(image.cycles_page_miss) &&
           EQ(image.banks) && EQ(image.clear_pixels_per_cycle) && EQ(video.pixel_clock_hz) && EQ(video.h_total) &&
           EQ(video.v_total) && EQ(video.v_active) && EQ(video.refresh_cycles_per_line) && EQ(readback.bus_bytes) &&
           EQ(readback.bus_clock_hz) && EQ(colourindex.index_bits) &&
           EQ(colourindex.setup_cycles_per_triangle) && EQ(colourtable.entries) && EQ(colourtable.gamma);
#undef EQ
}

static const char *write_file(const char *name, const char *text)
{
    static char path[4096];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", gt_tmpdir(), name);
    f = fopen(path, "w");
    if (!f) {
        perror(path);
        exit(1);
    }
    fputs(text, f);
    fclose(f);
    return path;
}

/* Every key, section and key, and a valid non-default value for each (set alone). */
static const struct {
    const char *section, *key, *other;
} keys[] = {
    {"machine", "name", "other"},
    {"framebuffer", "z_bits", "16"},
    {"framebuffer", "colour_bits", "12"},
    {"raster", "subpixel_bits", "4"},
    {"raster", "z_frac_bits", "0"},
    {"raster", "colour_frac_bits", "16"},
    {"machine", "clock_hz", "16.5e6"},
    {"machine", "stall_cycles", "5000"},
    {"host", "bus_words_per_cycle", "0.25"},
    {"host", "bus_bytes_per_s", "64e6"},
    {"host", "fifo_depth", "1024"},
    {"host", "fifo_high_water", "100"},
    {"host", "latency", "5"},
    {"geometry", "engines", "4"},
    {"geometry", "mode", "parallel"},
    {"geometry", "cycles_per_vertex", "30"},
    {"geometry", "cycles_per_light", "8"},
    {"geometry", "cycles_per_state", "16"},
    {"geometry", "cycles_clip_test", "4"},
    {"geometry", "cycles_clipped", "100"},
    {"geometry", "fifo_depth", "32"},
    {"geometry", "latency", "3"},
    {"setup", "cycles_per_triangle", "12"},
    {"setup", "cycles_per_line", "8"},
    {"setup", "fifo_depth", "1"},
    {"setup", "latency", "0"},
    {"edge", "cycles_per_triangle", "2"},
    {"edge", "cycles_per_span", "2"},
    {"edge", "fifo_depth", "16"},
    {"edge", "latency", "7"},
    {"span", "processors", "8"},
    {"span", "cycles_per_span", "1"},
    {"span", "cycles_per_pixel", "3"},
    {"span", "fifo_depth", "2"},
    {"span", "latency", "2"},
    {"image", "engines_per_span", "2"},
    {"image", "cycles_z_read", "2"},
    {"image", "cycles_z_write", "3"},
    {"image", "cycles_colour_write", "2"},
    {"image", "mem_bits", "16"},
    {"image", "page_pixels", "1024"},
    {"image", "cycles_page_miss", "9"},
    {"image", "banks", "4"},
    {"image", "clear_pixels_per_cycle", "16"},
    {"video", "pixel_clock_hz", "135e6"},
    {"video", "h_total", "1728"},
    {"video", "v_total", "1085"},
    {"video", "v_active", "1000"},
    {"video", "refresh_cycles_per_line", "0"},
    {"readback", "bus_bytes", "8"},
    {"readback", "bus_clock_hz", "0"},
    {"colourindex", "index_bits", "16"},
    {"colourindex", "setup_cycles_per_triangle", "30"},
    {"colourtable", "entries", "256"},
    {"colourtable", "gamma", "1700"},
};
enum { NKEYS = sizeof keys / sizeof keys[0] };

static void test_default_file(void)
{
    gs_machine a, b;
    gs_err err;
    const char *path = DEFAULT_INI;
    gs_status st;
    FILE *f;
    char line[1024], section[64] = "";
    int found[NKEYS] = {0}, k, all = 1, commented = 1, prev_comment = 0;

    gs_machine_default(&a);
    memset(&b, 0x5a, sizeof b);
    st = gs_machine_load(&b, path, &err);
    gt_check(st == GS_OK, "load %s: %s", path, st == GS_OK ? "ok" : err.msg);
    gt_check(machines_equal(&a, &b),
             "default.ini == gs_machine_default (every field): name '%s'/'%s' z_bits %d/%d colour_bits %d/%d "
             "subpixel_bits %d/%d z_frac_bits %d/%d colour_frac_bits %d/%d clock %g/%g engines %d/%d",
             b.name, a.name, b.z_bits, a.z_bits, b.colour_bits, a.colour_bits, b.subpixel_bits, a.subpixel_bits,
             b.z_frac_bits, a.z_frac_bits, b.colour_frac_bits, a.colour_frac_bits, b.clock_hz, a.clock_hz,
             b.geometry.engines, a.geometry.engines);
    gt_check(strcmp(a.name, "default") == 0 && a.z_bits == 24 && a.colour_bits == 8 && a.subpixel_bits == 8 &&
                 a.z_frac_bits == 14 && a.colour_frac_bits == 11,
             "defaults are the brief's: z 24, colour 8, subpixel 8, z_frac 14, colour_frac 11 (GR1)");

    /* every key appears in default.ini, in its section, with a comment line (unit) above it */
    f = fopen(path, "r");
    if (!f) {
        gt_check(0, "open %s", path);
        return;
    }
    while (fgets(line, sizeof line, f)) {
        char key[64];
        if (line[0] == '#') {
            prev_comment = 1;
            continue;
        }
        if (sscanf(line, "[%63[^]]]", section) == 1) {
            prev_comment = 0;
            continue;
        }
        if (sscanf(line, " %63[a-z_] =", key) == 1 && strchr(line, '=')) {
            int known = 0;
            for (k = 0; k < NKEYS; k++)
                if (strcmp(keys[k].key, key) == 0 && strcmp(keys[k].section, section) == 0)
                    found[k]++, known = 1;
            if (!known)
                printf("note: default.ini key [%s] %s is not in this test's list\n", section, key);
            if (!prev_comment)
                commented = 0;
        }
        prev_comment = 0;
    }
    fclose(f);
    for (k = 0; k < NKEYS; k++)
        if (found[k] != 1) {
            all = 0;
            printf("missing or repeated in default.ini: [%s] %s\n", keys[k].section, keys[k].key);
        }
    gt_check(all && commented, "default.ini lists each of the %d keys once, each under a comment line", NKEYS);

    /* each key reaches its own field: a file setting only that key differs from the default */
    {
        int moved = 0;
        for (k = 0; k < NKEYS; k++) {
            char text[256];
            gs_machine m;
            snprintf(text, sizeof text, "[%s]\n%s = %s\n", keys[k].section, keys[k].key, keys[k].other);
            st = gs_machine_load(&m, write_file("one.ini", text), &err);
            if (st == GS_OK && !machines_equal(&m, &a))
                moved++;
            else
                printf("key %s = %s: %s\n", keys[k].key, keys[k].other, st == GS_OK ? "no change" : err.msg);
        }
        gt_check(moved == NKEYS, "each key set alone changes the machine (%d of %d)", moved, NKEYS);
    }
    {
        gs_machine m;
        st = gs_machine_load(&m,
                             write_file("full.ini", "; a comment\n  [machine]  \nname = GR1 clone  # inline comment\n"
                                                    "[raster]\r\nsubpixel_bits=4\r\n\n[framebuffer]\n z_bits = 32 \n"
                                                    "[raster]\ncolour_frac_bits = 0\n"),
                             &err);
        gt_check(st == GS_OK && strcmp(m.name, "GR1 clone") == 0 && m.subpixel_bits == 4 && m.z_bits == 32 &&
                     m.colour_frac_bits == 0 && m.colour_bits == 8 && m.z_frac_bits == 14,
                 "syntax: comments (# and ;, inline), spaces, CRLF, no spaces round '=', a section "
                 "reopened, missing keys default (%s: name '%s' subpixel %d z %d)",
                 st == GS_OK ? "ok" : err.msg, m.name, m.subpixel_bits, m.z_bits);
    }
}

static void expect_error(const char *name, const char *text, gs_status want, int line, const char *why)
{
    gs_machine m, d;
    gs_err err;
    char prefix[4200];
    const char *path = write_file(name, text);
    gs_status st;
    memset(&err, 0, sizeof err);
    memset(&m, 0x33, sizeof m);
    st = gs_machine_load(&m, path, &err);
    gs_machine_default(&d);
    snprintf(prefix, sizeof prefix, "%s:%d: ", path, line);
    gt_check(st == want && strncmp(err.msg, prefix, strlen(prefix)) == 0 && strstr(err.msg, why) &&
                 machines_equal(&m, &d),
             "%s: status %d (want %d), message \"%s\" (want \"...%s:%d: ...%s...\"), machine left at "
             "defaults: %s",
             name, (int)st, (int)want, err.msg, name, line, why, machines_equal(&m, &d) ? "yes" : "no");
}

static void test_errors(void)
{
    expect_error("unknown_key.ini", "[framebuffer]\nz_bits = 16\n\n# ok so far\nzbits = 24\n", GS_ERR_PARSE, 5,
                 "unknown key 'zbits'");
    expect_error("wrong_section.ini", "[raster]\nz_bits = 16\n", GS_ERR_PARSE, 2, "unknown key 'z_bits'");
    expect_error("unknown_section.ini", "[machine]\nname = x\n[timing]\nclock_mhz = 10\n", GS_ERR_PARSE, 3,
                 "unknown section [timing]");
    expect_error("out_of_range.ini", "[machine]\nname = x\n\n[framebuffer]\ncolour_bits = 8\n\nz_bits = 40\n",
                 GS_ERR_PARSE, 7, "z_bits = 40 out of range (16..32)");
    expect_error("below_range.ini", "[raster]\nsubpixel_bits = -1\n", GS_ERR_PARSE, 2,
                 "subpixel_bits = -1 out of range (0..8)");
    expect_error("duplicate.ini", "[raster]\nz_frac_bits = 10\nsubpixel_bits = 4\nz_frac_bits = 12\n", GS_ERR_PARSE, 4,
                 "duplicate key 'z_frac_bits' (first set on line 2)");
    expect_error("missing_eq.ini", "[raster]\nsubpixel_bits 4\n", GS_ERR_PARSE, 2, "expected 'key = value'");
    expect_error("bad_number.ini", "[framebuffer]\n# depth\nz_bits = 24bits\n", GS_ERR_PARSE, 3,
                 "z_bits = '24bits' is not an integer");
    expect_error("float_number.ini", "[framebuffer]\nz_bits = 24.0\n", GS_ERR_PARSE, 2, "not an integer");
    expect_error("empty_value.ini", "[framebuffer]\nz_bits =\n", GS_ERR_PARSE, 2, "no value");
    expect_error("unterminated.ini", "[machine]\nname = x\n[raster\nsubpixel_bits = 4\n", GS_ERR_PARSE, 3,
                 "unterminated section header");
    expect_error("no_section.ini", "# header\nz_bits = 24\n", GS_ERR_PARSE, 2, "before any [section]");
    expect_error("long_name.ini",
                 "[machine]\nname = 0123456789012345678901234567890123456789012345678901234567890123456789\n",
                 GS_ERR_PARSE, 2, "name is 70 characters long");
    {
        gs_machine m, d;
        gs_err err;
        char path[4200];
        gs_status st;
        snprintf(path, sizeof path, "%s/no_such_machine.ini", gt_tmpdir());
        st = gs_machine_load(&m, path, &err);
        gs_machine_default(&d);
        gt_check(st == GS_ERR_IO && strncmp(err.msg, path, strlen(path)) == 0 && strstr(err.msg, "No such file") &&
                     machines_equal(&m, &d),
                 "unreadable (missing) file: status %d (want %d), message \"%s\"", (int)st, (int)GS_ERR_IO, err.msg);
        st = gs_machine_load(&m, gt_tmpdir(), &err);
        gt_check(st == GS_ERR_IO && strncmp(err.msg, gt_tmpdir(), strlen(gt_tmpdir())) == 0,
                 "unreadable (a directory): status %d (want %d), message \"%s\"", (int)st, (int)GS_ERR_IO, err.msg);
    }
}

/* The timing keys: numbers with exponents, the geometry mode by name or index, sub-struct fields. */
static void test_timing_keys(void)
{
    gs_machine m;
    gs_err err;
    gs_status st;
    st = gs_machine_load(&m,
                         write_file("timing.ini",
                                    "[machine]\nclock_hz = 16e6\n[geometry]\nmode = parallel\nengines = 4\n"
                                    "[video]\npixel_clock_hz = 107.352e6\n[host]\nbus_bytes_per_s = 64e6\n"
                                    "[image]\npage_pixels = 2048\n"),
                         &err);
    gt_check(st == GS_OK && m.clock_hz == 16e6 && m.geometry.mode == GS_GEO_PARALLEL && m.geometry.engines == 4 &&
                 m.video.pixel_clock_hz == 107.352e6 && m.image.page_pixels == 2048 &&
                 fabs(gs_machine_host_words_per_cycle(&m) - 0.5) < 1e-12,
             "timing keys: clock %g Hz, mode %d, engines %d, pixel clock %g, page %d, host bus %g words/cycle "
             "from 64e6 bytes/s (%s)",
             m.clock_hz, m.geometry.mode, m.geometry.engines, m.video.pixel_clock_hz, m.image.page_pixels,
             gs_machine_host_words_per_cycle(&m), st == GS_OK ? "ok" : err.msg);
    st = gs_machine_load(&m, write_file("mode1.ini", "[geometry]\nmode = 1\n"), &err);
    gt_check(st == GS_OK && m.geometry.mode == GS_GEO_PARALLEL, "geometry mode given by its index: 1 = parallel (%s)",
             st == GS_OK ? "ok" : err.msg);
    st = gs_machine_load(&m, write_file("mode0.ini", "[geometry]\nmode = pipelined\n"), &err);
    gt_check(st == GS_OK && m.geometry.mode == GS_GEO_PIPELINED, "geometry mode pipelined (%s)",
             st == GS_OK ? "ok" : err.msg);
}

/* Values out of range and combinations that cannot work: FILE:LINE of the key that made it so. */
static void test_timing_errors(void)
{
    expect_error("mode_bad.ini", "[geometry]\nengines = 4\nmode = serial\n", GS_ERR_PARSE, 3,
                 "mode = 'serial' is not one of pipelined (0), parallel (1)");
    expect_error("mode_num.ini", "[geometry]\nmode = 2\n", GS_ERR_PARSE, 2, "is not one of");
    expect_error("clock_word.ini", "[machine]\nclock_hz = fast\n", GS_ERR_PARSE, 2,
                 "clock_hz = 'fast' is not a number");
    expect_error("clock_range.ini", "[machine]\nname = x\nclock_hz = 1e20\n", GS_ERR_PARSE, 3,
                 "clock_hz = 1e20 out of range");
    expect_error("high_water.ini", "[host]\nfifo_depth = 64\n# the mark\nfifo_high_water = 100\n", GS_ERR_PARSE, 4,
                 "fifo_high_water = 100 is above fifo_depth = 64");
    expect_error("high_water2.ini", "[host]\nfifo_high_water = 300\nfifo_depth = 256\n", GS_ERR_PARSE, 3,
                 "fifo_high_water = 300 is above fifo_depth = 256");
    expect_error("both_bus.ini", "[host]\nbus_words_per_cycle = 1\nbus_bytes_per_s = 8e6\n", GS_ERR_PARSE, 3,
                 "not both");
    expect_error("slow_bus.ini", "[machine]\nclock_hz = 1e9\n[host]\nbus_bytes_per_s = 100\n", GS_ERR_PARSE, 4,
                 "words per cycle out of range");
    expect_error("latency.ini", "[machine]\nstall_cycles = 100\n[span]\nlatency = 100\n", GS_ERR_PARSE, 4,
                 "[span] latency = 100 must be below stall_cycles = 100");
    expect_error("page.ini", "[image]\n\npage_pixels = 1000\n", GS_ERR_PARSE, 3,
                 "page_pixels = 1000 is not a power of 2");
    expect_error("banks.ini", "[image]\nbanks = 3\n", GS_ERR_PARSE, 2, "banks = 3 is not a power of 2");
    expect_error("v_active.ini", "[video]\nv_total = 500\n", GS_ERR_PARSE, 2, "v_active = 1024 is above v_total = 500");
    expect_error("refresh.ini", "[video]\nrefresh_cycles_per_line = 100\n", GS_ERR_PARSE, 2,
                 "cannot carry refresh_cycles_per_line = 100");
    expect_error("engines.ini", "[span]\nprocessors = 17\n", GS_ERR_PARSE, 2, "processors = 17 out of range (1..16)");
    expect_error("fifo0.ini", "[setup]\nfifo_depth = 0\n", GS_ERR_PARSE, 2, "fifo_depth = 0 out of range");
}

/* Every machine file under hw/machines/ loads, names itself and says what it is calibrated to. */
static void test_machine_files(void)
{
    DIR *d = opendir("hw/machines");
    struct dirent *de;
    int n = 0, ok = 0, named = 0, documented = 0;
    char names[32][GS_MACHINE_NAME_MAX];
    if (!d) {
        gt_check(0, "open hw/machines");
        return;
    }
    while ((de = readdir(d)) != NULL) {
        char path[4096], line[512];
        size_t len = strlen(de->d_name);
        gs_machine m;
        gs_err err;
        gs_status st;
        FILE *f;
        int k, dup = 0, calib = 0;
        if (len < 5 || strcmp(de->d_name + len - 4, ".ini") != 0)
            continue;
        snprintf(path, sizeof path, "hw/machines/%s", de->d_name);
        st = gs_machine_load(&m, path, &err);
        n++;
        if (st != GS_OK) {
            printf("%s: %s\n", path, err.msg);
            continue;
        }
        ok++;
        for (k = 0; k < named && k < 32; k++)
            if (strcmp(names[k], m.name) == 0)
                dup = 1;
        if (!dup && named < 32)
            snprintf(names[named++], GS_MACHINE_NAME_MAX, "%s", m.name);
        f = fopen(path, "r");
        while (f && fgets(line, sizeof line, f))
            if (line[0] == '#' && (strstr(line, "alibrat") || strstr(line, "erived") || strstr(line, "bound")))
                calib = 1;
        if (f)
            fclose(f);
        documented += calib;
        printf("%-28s %-20s clock %8.3g Hz, geometry %2d %s, %d span x %d image engines, z %d, colour %d, table %d, "
               "gamma %d\n",
               path, m.name, m.clock_hz, m.geometry.engines, m.geometry.mode ? "parallel" : "pipelined",
               m.span.processors, m.image.engines_per_span, m.z_bits, m.colour_bits, m.colourtable.entries,
               m.colourtable.gamma);
    }
    closedir(d);
    gt_check(n >= 6 && ok == n,
             "every machine file under hw/machines/ loads (%d of %d; default, gt, gtx, vgx, crx24z, ideal)", ok, n);
    gt_check(named == ok, "machine names are distinct (%d names for %d files)", named, ok);
    gt_check(documented == n, "every machine file says what it is calibrated to or derived from (%d of %d)", documented,
             n);
}

int main(void)
{
    test_default_file();
    test_errors();
    test_timing_keys();
    test_timing_errors();
    test_machine_files();
    return gt_finish("test_machine");
}
