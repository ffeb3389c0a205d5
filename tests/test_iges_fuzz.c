/* The IGES reader on mutated files: a few thousand truncations and mutations (a byte changed, a
 * digit changed, a byte deleted or inserted, a number replaced by NaN, 1e999, -1 or a huge count,
 * a record delimiter moved) of valid files, from a fixed seed.  Every read must end in GS_OK with
 * a model that passes gs_nurbs_model_check, or in an error whose one-line message starts with the
 * file's name, with the model left empty; under SANITIZE=address,undefined nothing may be
 * reported.  Prints how the cases ended.  GS_FUZZ_CASES and GS_FUZZ_SEED (environment) change
 * the number of cases and the seed for longer runs by hand. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/nurbs_model.h"
#include "testutil.h"

#define NCASES_DEFAULT 3000

/* the last seed is a file gs_iges_write makes here (a sphere and a plate with a hole) */
static const char *seeds[] = {"tests/data/iges/hole.igs", "tests/data/iges/brep.igs", "tests/data/iges/colour.igs",
                              "tests/data/iges/xform.igs", "tests/data/iges/knots_fix.igs", "tests/data/iges/cube_brep.igs",
                              "tests/data/iges/bounded.igs", "tests/data/iges/cptr.igs", NULL};
#define NSEEDS (sizeof seeds / sizeof *seeds)

static int written_seed(const char *path)
{
    gs_nurbs_model md;
    gs_nurbs_face f;
    gs_err e;
    int ok;
    gs_nurbs_model_init(&md);
    gs_nurbs_face_init(&f);
    ok = !gs_nurbs_surface_sphere(&f.surf, gs_v3(0, 0, 0), gs_v3(0, 0, 1), 1, &e) && !gs_nurbs_model_add_face(&md, &f, &e);
    gs_nurbs_face_init(&f);
    if (ok && !gs_nurbs_surface_bilinear(&f.surf, gs_v3(0, 0, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), gs_v3(1, 1, 0), &e)) {
        f.loops = calloc(2, sizeof *f.loops);
        f.nloops = 2;
        f.loops[0].ncurves = f.loops[1].ncurves = 1;
        f.loops[0].curves = calloc(1, sizeof(gs_nurbs_curve));
        f.loops[1].curves = calloc(1, sizeof(gs_nurbs_curve));
        ok = !gs_nurbs_curve_arc(&f.loops[0].curves[0], gs_v3(0.5, 0.5, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.45, 0,
                                 2 * GS_PI, &e) &&
             !gs_nurbs_curve_arc(&f.loops[1].curves[0], gs_v3(0.5, 0.5, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.2, 0,
                                 2 * GS_PI, &e) &&
             !gs_nurbs_model_add_face(&md, &f, &e) && !gs_iges_write(path, &md, &e);
    }
    gs_nurbs_face_release(&f);
    gs_nurbs_model_release(&md);
    return ok;
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long sz;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)sz + 64);
    if (b && fread(b, 1, (size_t)sz, f) != (size_t)sz) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b)
        *n = (size_t)sz;
    return b;
}

static void on_warn(const char *msg, void *ud)
{
    (void)msg;
    ++*(int *)ud;
}

/* Replace the number starting at or after pos with s (the buffer has room for 64 more bytes). */
static size_t replace_number(char *b, size_t n, size_t pos, const char *s)
{
    size_t a = pos, e, ls = strlen(s);
    while (a < n && !(b[a] >= '0' && b[a] <= '9'))
        a++;
    if (a >= n)
        return n;
    e = a;
    while (e < n && ((b[e] >= '0' && b[e] <= '9') || b[e] == '.' || b[e] == 'E' || b[e] == 'D'))
        e++;
    if (n - (e - a) + ls > n + 60)
        return n;
    memmove(b + a + ls, b + e, n - e);
    memcpy(b + a, s, ls);
    return n - (e - a) + ls;
}

int main(void)
{
    static const char *const nums[] = {"NaN", "1e999", "-1", "99999999", "0", "3", "-0.5", "2147483648", "1D308"};
    char *base[NSEEDS];
    size_t len[NSEEDS], k;
    uint64_t rng = 0x1234abcd5678ef01ULL;
    unsigned long long seed0;
    char path[1024];
    int ok = 0, parse = 0, other = 0, bad = 0, warned = 0, c, ncases = NCASES_DEFAULT;
    const char *env = getenv("GS_FUZZ_CASES");
    if (env && atoi(env) > 0)
        ncases = atoi(env);
    if ((env = getenv("GS_FUZZ_SEED")) && strtoull(env, NULL, 0))
        rng = strtoull(env, NULL, 0);
    snprintf(path, sizeof path, "%s/seed.igs", gt_tmpdir());
    if (!gt_check(written_seed(path), "write the seed %s with gs_iges_write", path))
        return gt_finish("test_iges_fuzz");
    seeds[NSEEDS - 1] = path;
    seed0 = (unsigned long long)rng;
    for (k = 0; k < NSEEDS; k++) {
        base[k] = slurp(seeds[k], &len[k]);
        if (!gt_check(base[k] != NULL, "read seed file %s", seeds[k]))
            return gt_finish("test_iges_fuzz");
    }
    snprintf(path, sizeof path, "%s/fuzz.igs", gt_tmpdir());
    for (c = 0; c < ncases; c++) {
        int s = (int)gt_rand_range(&rng, 0, NSEEDS - 1), kind = (int)gt_rand_range(&rng, 0, 7), nmut, m, nw = 0;
        size_t n = len[s];
        char *b = malloc(n + 64 * 8 + 64);
        gs_nurbs_model md;
        gs_err err;
        gs_status st;
        FILE *f;
        memcpy(b, base[s], n);
        nmut = kind == 0 ? 1 : (int)gt_rand_range(&rng, 1, 3);
        for (m = 0; m < nmut && n > 0; m++) {
            size_t pos = (size_t)gt_rand_range(&rng, 0, (int64_t)n - 1);
            switch (kind) {
            case 0: /* truncation */
                n = pos;
                break;
            case 1: /* any printable byte */
                b[pos] = (char)gt_rand_range(&rng, 32, 126);
                break;
            case 2: /* a digit for a digit */
                while (pos < n && !(b[pos] >= '0' && b[pos] <= '9'))
                    pos++;
                if (pos < n)
                    b[pos] = (char)gt_rand_range(&rng, '0', '9');
                break;
            case 3: /* delete a byte */
                memmove(b + pos, b + pos + 1, n - pos - 1);
                n--;
                break;
            case 4: /* insert a byte */
                memmove(b + pos + 1, b + pos, n - pos);
                b[pos] = (char)gt_rand_range(&rng, 32, 126);
                n++;
                break;
            case 5: /* a number replaced, in place (records keep their columns when the lengths agree) */
            case 6:
                n = replace_number(b, n, pos, nums[gt_rand_range(&rng, 0, sizeof nums / sizeof *nums - 1)]);
                break;
            default: /* a byte of a random kind: delimiters, H, newline, NUL */
                b[pos] = ",;H\n\r 0D-."[gt_rand_range(&rng, 0, 10)];
                if (gt_rand_range(&rng, 0, 9) == 0)
                    b[pos] = 0;
                break;
            }
        }
        f = fopen(path, "wb");
        if (!f || fwrite(b, 1, n, f) != n) {
            gt_check(0, "write %s", path);
            if (f)
                fclose(f);
            free(b);
            break;
        }
        fclose(f);
        free(b);
        gs_nurbs_model_init(&md);
        st = gs_iges_read(path, &md, NULL, on_warn, &nw, &err);
        warned += nw > 0;
        if (st == GS_OK) {
            gs_err e2;
            if (gs_nurbs_model_check(&md, &e2) || md.nfaces < 1) {
                bad++;
                printf("case %d: read OK but the model fails its check: %s\n", c, e2.msg);
            } else {
                ok++;
            }
        } else {
            int oneline = !strchr(err.msg, '\n') && strncmp(err.msg, path, strlen(path)) == 0;
            if (!oneline || md.nfaces != 0) {
                bad++;
                printf("case %d: status %d, message \"%s\", %d faces left\n", c, st, err.msg, md.nfaces);
            } else if (st == GS_ERR_PARSE) {
                parse++;
            } else {
                other++;
                if (other <= 3)
                    printf("case %d: status %d: %s\n", c, st, err.msg);
            }
        }
        gs_nurbs_model_release(&md);
    }
    gt_check(bad == 0 && ok + parse + other == ncases,
             "%d mutated files (seed 0x%llx): %d read (model checked), %d parse errors with FILE:..., %d other errors, "
             "%d with warnings, %d bad outcomes (0)", ncases, seed0, ok, parse, other, warned, bad);
    for (k = 0; k < NSEEDS; k++)
        free(base[k]);
    gt_cleanup_tmpdir();
    return gt_finish("test_iges_fuzz");
}
