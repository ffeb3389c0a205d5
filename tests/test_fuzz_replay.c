/*
 * The fuzz harnesses of tests/fuzz/ as a plain program (gcc; under SANITIZE=address,undefined in
 * CI).  With no arguments: for every harness, the seeds the project's own writers make (STL,
 * IGES, trace and EXR writers, machine files, material and spec texts), 24 deterministic
 * mutations of each (truncations, byte flips, a byte deleted or repeated) and every crash or hang
 * file kept under tests/data/fuzz/NAME/ are fed to it; each input must return (no sanitizer
 * report, no abort) within 10 s.  Prints the inputs per harness and the slowest one.
 *   test_fuzz_replay --seeds DIR        write the seed corpora to DIR/NAME/ (make fuzz uses it)
 *   test_fuzz_replay NAME FILE|DIR...   replay files through harness NAME
 */
#include "testutil.h"

#include <dirent.h>
#include <errno.h>
#include <sys/stat.h>
#include <time.h>

#include "grecosim/driver.h"
#include "grecosim/exr.h"
#include "grecosim/file.h"
#include "grecosim/material.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/render.h"
#include "grecosim/targets.h"

#include "fuzz/fuzz_exr.c"
#include "fuzz/fuzz_iges.c"
#include "fuzz/fuzz_iges_tess.c"
#include "fuzz/fuzz_machine.c"
#include "fuzz/fuzz_materials.c"
#include "fuzz/fuzz_obj.c"
#include "fuzz/fuzz_spec.c"
#include "fuzz/fuzz_stl.c"
#include "fuzz/fuzz_sweep.c"
#include "fuzz/fuzz_trace.c"

#define MAX_INPUT_S 10.0

typedef int (*harness_fn)(const uint8_t *, size_t);
typedef struct harness {
    const char *name;
    harness_fn fn;
} harness;

static const harness harnesses[] = {
    {"stl", fuzz_stl},         {"obj", fuzz_obj},   {"iges", fuzz_iges}, {"iges_tess", fuzz_iges_tess},
    {"machine", fuzz_machine}, {"materials", fuzz_materials}, {"trace", fuzz_trace}, {"exr", fuzz_exr},
    {"spec", fuzz_spec},       {"sweep", fuzz_sweep}, {NULL, NULL}};

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* The file's bytes (gs_read_file: the caller frees), NULL if it cannot be read. */
static unsigned char *slurp(const char *path, size_t *n)
{
    char *d = NULL;
    gs_err e;
    return gs_read_file(path, &d, n, &e) == GS_OK ? (unsigned char *)d : NULL;
}

static void put(const char *dir, const char *name, const void *data, size_t n)
{
    char p[4300];
    FILE *f;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    if ((f = fopen(p, "wb"))) {
        fwrite(data, 1, n, f);
        fclose(f);
    }
}

static void put_text(const char *dir, const char *name, const char *text) { put(dir, name, text, strlen(text)); }

static void copy_file(const char *dir, const char *name, const char *from)
{
    size_t n = 0;
    unsigned char *b = slurp(from, &n);
    if (b) {
        put(dir, name, b, n);
        free(b);
    }
}

/* An OBJ of the mesh: v, vn-free f, a usemtl before each half of the faces. */
static void write_obj(const char *path, const gs_mesh *m)
{
    FILE *f = fopen(path, "w");
    size_t i;
    if (!f)
        return;
    fprintf(f, "# written by test_fuzz_replay\no target\n");
    for (i = 0; i < m->nverts; i++)
        fprintf(f, "v %.9g %.9g %.9g\n", m->pos[i].x, m->pos[i].y, m->pos[i].z);
    for (i = 0; i < m->nfaces; i++) {
        if (i == 0)
            fprintf(f, "usemtl paint\n");
        if (i == m->nfaces / 2)
            fprintf(f, "usemtl ram\n");
        fprintf(f, "f %u %u %u\n", m->tri[i][0] + 1, m->tri[i][1] + 1, m->tri[i][2] + 1);
    }
    fclose(f);
}

/* The seed corpus of harness name in dir (made). */
static void make_seeds(const char *name, const char *dir)
{
    char p[4300];
    gs_err err;
    gs_mesh m;
    mkdir(dir, 0777);
    if (!strcmp(name, "stl") || !strcmp(name, "obj") || !strcmp(name, "trace") || !strcmp(name, "exr")) {
        static const char *specs[] = {"plate", "trihedral:a=0.2", "cylinder:r=0.1,l=0.2", "almond", NULL};
        int k;
        for (k = 0; specs[k]; k++) {
            gs_mesh_init(&m);
            if (gs_target_build(specs[k], 0.02, &m, &err) == GS_OK) {
                if (!strcmp(name, "stl")) {
                    snprintf(p, sizeof p, "%s/seed%d.stl", dir, k);
                    (void)gs_stl_write(p, &m, &err);
                } else if (!strcmp(name, "obj")) {
                    snprintf(p, sizeof p, "%s/seed%d.obj", dir, k);
                    write_obj(p, &m);
                } else {
                    gs_view v;
                    gs_view_req rq = {0, 0, 24, 64, 2};
                    int capped;
                    if (gs_view_fit(&v, &m, 0.7, 0.3, &rq, &capped, &err) == GS_OK) {
                        if (!strcmp(name, "trace")) {
                            gs_cmdbuf b;
                            gs_cmdbuf_init(&b);
                            snprintf(p, sizeof p, "%s/seed%d.trace", dir, k);
                            if (gs_driver_encode(&m, &v, &b, &err) == GS_OK)
                                (void)gs_trace_write(p, &b, &err);
                            gs_cmdbuf_release(&b);
                        } else if (gs_exr_available()) {
                            gs_machine mach;
                            gs_frame fb = {0};
                            gs_machine_default(&mach);
                            snprintf(p, sizeof p, "%s/seed%d.exr", dir, k);
                            if (gs_render_fast(&mach, &m, &v, &fb, NULL, &err) == GS_OK)
                                (void)gs_exr_write_frame(p, &fb, k ? &v : NULL, NULL, &err);
                            gs_frame_release(&fb);
                        }
                    }
                }
            }
            gs_mesh_release(&m);
        }
        if (!strcmp(name, "stl"))
            put_text(dir, "ascii.stl",
                     "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                     "endfacet\nendsolid t\n");
    } else if (!strcmp(name, "iges") || !strcmp(name, "iges_tess")) {
        static const char *specs[] = {"sphere:r=0.5", "plate", "cylinder:r=0.1,l=0.2", "almond", NULL};
        static const char *kept[] = {"hole", "brep", "colour", "xform", "bounded", "cptr", NULL};
        int k;
        for (k = 0; specs[k]; k++) {
            gs_nurbs_model md;
            gs_nurbs_model_init(&md);
            snprintf(p, sizeof p, "%s/seed%d.igs", dir, k);
            if (gs_target_build_nurbs(specs[k], &md, &err) == GS_OK)
                (void)gs_iges_write(p, &md, &err);
            gs_nurbs_model_release(&md);
        }
        for (k = 0; kept[k]; k++) {
            char from[256], to[64];
            snprintf(from, sizeof from, "tests/data/iges/%s.igs", kept[k]);
            snprintf(to, sizeof to, "%s.igs", kept[k]);
            copy_file(dir, to, from);
        }
    } else if (!strcmp(name, "machine")) {
        static const char *mm[] = {"vgx", "gt", "ideal", "crx24z", NULL};
        int k;
        for (k = 0; mm[k]; k++) {
            char from[256], to[64];
            snprintf(from, sizeof from, "hw/machines/%s.ini", mm[k]);
            snprintf(to, sizeof to, "%s.ini", mm[k]);
            copy_file(dir, to, from);
        }
    } else if (!strcmp(name, "materials")) {
        static const char *kinds[] = {"pec", "impedance:eta=0.3+0.2j", "resistive:rs=1.5", NULL};
        char text[1024] = "# materials\n";
        int k;
        for (k = 0; kinds[k]; k++) {
            gs_material mat;
            char line[128], buf[96];
            if (gs_material_parse(kinds[k], &mat, &err) == GS_OK) {
                gs_material_format(&mat, buf, sizeof buf);
                snprintf(line, sizeof line, "part %d = %s\n", k, buf);
                strcat(text, line);
                snprintf(line, sizeof line, "m%d.mat", k);
                put_text(dir, line, buf);
            }
        }
        put_text(dir, "file.mat", text);
    } else if (!strcmp(name, "spec")) {
        const gs_target_info *t;
        int k = 0;
        for (t = gs_targets_list(); t->name; t++) {
            char s[64];
            snprintf(s, sizeof s, "t%d", k++);
            put_text(dir, s, t->name);
        }
        put_text(dir, "params", "sphere:r=0.2,repr=nurbs");
        put_text(dir, "params2", "ellipsoid:a=0.2,b=0.1,c=0.05");
    } else if (!strcmp(name, "sweep")) {
        static const char *sw[] = {"0:180:1", "1e9", "6e9:12e9:2e9", "-5:5:0.5", "90", "1.5e-3", NULL};
        int k;
        for (k = 0; sw[k]; k++) {
            char s[16];
            snprintf(s, sizeof s, "s%d", k);
            put_text(dir, s, sw[k]);
        }
    }
}

typedef struct tally {
    long inputs;
    double slowest_s;
    char slowest[512];
    int slow; /* inputs over MAX_INPUT_S */
} tally;

static void run_one(const harness *h, const unsigned char *d, size_t n, const char *what, tally *t)
{
    double t0, dt;
    const char *last = getenv("GS_FUZZ_LAST"); /* each input written there first: the one a hang is in */
    if (last) {
        FILE *f = fopen(last, "wb");
        if (f) {
            fwrite(d, 1, n, f);
            fclose(f);
        }
    }
    t0 = now_s();
    h->fn(d, n);
    dt = now_s() - t0;
    t->inputs++;
    if (dt > t->slowest_s) {
        t->slowest_s = dt;
        snprintf(t->slowest, sizeof t->slowest, "%s", what);
    }
    if (dt > MAX_INPUT_S) {
        t->slow++;
        printf("  %s: %s took %.1f s (> %g)\n", h->name, what, dt, MAX_INPUT_S);
    }
}

/* The file, and with mutate its 24 deterministic mutations. */
static void run_file(const harness *h, const char *path, int mutate, tally *t)
{
    size_t n = 0, k;
    unsigned char *d = slurp(path, &n), *m;
    uint64_t rs = 0x9E3779B97F4A7C15ull ^ n;
    char what[600];
    if (!d)
        return;
    run_one(h, d, n, path, t);
    if (mutate && n > 0 && (m = malloc(n + 1))) {
        for (k = 0; k < 24; k++) {
            size_t len = n, at = (size_t)(gt_rand(&rs) % n);
            memcpy(m, d, n);
            switch (k % 4) {
            case 0: len = at; break;                                             /* truncated */
            case 1: m[at] ^= (unsigned char)(1u << (gt_rand(&rs) % 8)); break;  /* a bit flipped */
            case 2: memmove(m + at, m + at + 1, n - at - 1); len = n - 1; break; /* a byte deleted */
            default: m[at] = (unsigned char)"0919e-:,;\n "[gt_rand(&rs) % 11]; break; /* a digit or delimiter */
            }
            snprintf(what, sizeof what, "%s (mutation %zu)", path, k);
            run_one(h, m, len, what, t);
        }
        free(m);
    }
    free(d);
}

static void run_path(const harness *h, const char *path, int mutate, tally *t)
{
    struct stat s;
    DIR *dir;
    struct dirent *e;
    if (stat(path, &s) != 0)
        return;
    if (!S_ISDIR(s.st_mode)) {
        run_file(h, path, mutate, t);
        return;
    }
    if (!(dir = opendir(path)))
        return;
    while ((e = readdir(dir))) {
        char p[4300];
        if (e->d_name[0] == '.')
            continue;
        snprintf(p, sizeof p, "%s/%s", path, e->d_name);
        run_file(h, p, mutate, t);
    }
    closedir(dir);
}

static const harness *find(const char *name)
{
    const harness *h;
    for (h = harnesses; h->name; h++)
        if (!strcmp(h->name, name))
            return h;
    return NULL;
}

int main(int argc, char **argv)
{
    const harness *h;
    char dir[4300];
    if (argc == 3 && !strcmp(argv[1], "--seeds")) {
        mkdir(argv[2], 0777);
        for (h = harnesses; h->name; h++) {
            snprintf(dir, sizeof dir, "%s/%s", argv[2], h->name);
            make_seeds(h->name, dir);
        }
        return 0;
    }
    if (argc >= 3) {
        tally t = {0, 0, "", 0};
        int i;
        if (!(h = find(argv[1]))) {
            fprintf(stderr, "test_fuzz_replay: no harness '%s'\n", argv[1]);
            return 2;
        }
        for (i = 2; i < argc; i++)
            run_path(h, argv[i], 0, &t);
        printf("%s: %ld inputs, slowest %.3f s (%s)\n", h->name, t.inputs, t.slowest_s, t.slowest);
        return t.slow ? 1 : 0;
    }
    for (h = harnesses; h->name; h++) {
        tally t = {0, 0, "", 0};
        long kept;
        snprintf(dir, sizeof dir, "%s/%s", gt_tmpdir(), h->name);
        make_seeds(h->name, dir);
        run_path(h, dir, 1, &t);
        kept = t.inputs;
        snprintf(dir, sizeof dir, "tests/data/fuzz/%s", h->name);
        run_path(h, dir, 0, &t);
        gt_check(t.slow == 0, "%s: %ld seed inputs and mutations, %ld kept crash files, each returned; slowest %.3f s (<= %g)%s%s",
                 h->name, kept, t.inputs - kept, t.slowest_s, MAX_INPUT_S, t.slowest[0] ? ": " : "", t.slowest);
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_fuzz_replay");
}
