/* IGES on the command line: info --model (counts, unit, triangles, measured chordal error),
 * malformed files through info and rcs (one line "grecosim: FILE:LINE: why", exit 2, no output
 * file), convert IGES -> IGES -> STL (atomic, refusals leave nothing), and rcs of the 10 x 5 inch
 * IGES plate at normal incidence against the PO closed form 4 pi A^2 / lambda^2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define DATA "tests/data/iges/"

static char out[1 << 16];



static int run(const char *fmt, const char *a, const char *b, const char *c)
{
    char args[4096], cmd[8192];
    snprintf(args, sizeof args, fmt, a, b, c);
    snprintf(cmd, sizeof cmd, "%s %s", gt_build_path("grecosim"), args);
    return gt_run(cmd, out, sizeof out);
}

/* A malformed file through a command: exit 2, one line "grecosim: FILE:LINE: ", no file left. */
static void bad(const char *cmdfmt, const char *file, int line, const char *dir)
{
    char prefix[1024];
    int rc, before = gt_count_files(dir);
    rc = run(cmdfmt, file, dir, dir);
    snprintf(prefix, sizeof prefix, "grecosim: %s:%d: ", file, line);
    gt_check(rc == 2 && gt_count_lines(out) == 1 && strncmp(out, prefix, strlen(prefix)) == 0 && gt_count_files(dir) == before,
             "'%.40s...' on %s: exit %d (2), %d line(s) (1), files in the output folder %d -> %d: %.*s", cmdfmt, file,
             rc, gt_count_lines(out), before, gt_count_files(dir), (int)strcspn(out, "\n"), out);
}

int main(void)
{
    static const char *const bads[] = {"bad_truncated", "bad_noterm", "bad_section", "bad_nan", "bad_count",
                                       "bad_depointer", "bad_backptr", "bad_hollerith"};
    static const int bad_line[] = {6, 7, 4, 7, 7, 10, 8, 2};
    char dir[900], a[2048], b[2048], c[2048];
    const char *p;
    int rc, k;
    snprintf(dir, sizeof dir, "%s/out", gt_tmpdir());
    snprintf(a, sizeof a, "mkdir -p %s", dir);
    gt_run(a, out, sizeof out);

    /* info --model on a good file, and as a bare argument */
    rc = run("info --model %s --chord 1e-3%s%s", DATA "plane_inch.igs", "", "");
    p = strstr(out, "measured max chordal error");
    gt_check(rc == 0 && strstr(out, "model unit 0.0254 m") && strstr(out, "faces 1 (0 trimmed), surfaces 1") &&
                 strstr(out, ": 2 triangles, 4 vertices") && p,
             "info --model plane_inch.igs: exit %d, unit 0.0254 m, 1 face, the flat patch in 2 triangles, the "
             "measured error printed:\n%s", rc, out);
    rc = run("info %s%s%s", DATA "plane_inch.igs", "", "");
    gt_check(rc == 0 && strstr(out, "model unit 0.0254 m"), "info FILE.igs (bare argument): exit %d", rc);
    rc = run("info --model %s --chord 1e-3 --freq 1e9%s%s", DATA "plane_inch.igs", "", "");
    gt_check(rc == 2 && gt_count_lines(out) == 1, "info --chord with --freq: exit %d (2): %s", rc, out);

    /* malformed files: info and rcs */
    for (k = 0; k < (int)(sizeof bads / sizeof *bads); k++) {
        snprintf(a, sizeof a, DATA "%s.igs", bads[k]);
        bad("info --model %s%.0s%.0s", a, bad_line[k], dir);
        bad("rcs --model %s --freq 1e9 --out %s/o.csv --plot %s/o.svg", a, bad_line[k], dir);
    }
    /* a warning goes to stderr with the same prefix, and the command goes on */
    rc = run("info --model %s%s%s", DATA "knots_fix.igs", "", "");
    gt_check(rc == 0 && strstr(out, "grecosim: warning: " DATA "knots_fix.igs:6: "),
             "knots_fix.igs: exit %d, warning line \"grecosim: warning: FILE:6: ...\"", rc);

    /* convert: IGES -> IGES -> STL */
    snprintf(a, sizeof a, "%s/plate.igs", dir);
    snprintf(b, sizeof b, "%s/plate.stl", dir);
    rc = run("convert --model %s --out %s%s", DATA "plane_inch.igs", a, "");
    gt_check(rc == 0 && gt_exists(a) && strstr(out, "1 faces"), "convert plane_inch.igs -> %s: exit %d: %s", a, rc, out);
    rc = run("info --model %s%s%s", a, "", "");
    gt_check(rc == 0 && strstr(out, "model unit 1 m") && strstr(out, "size 0.254 m"),
             "the converted file: metres, size 0.254 m (10 in): exit %d\n%s", rc, out);
    rc = run("convert --model %s --out %s%s", a, b, "");
    gt_check(rc == 0 && gt_file_size(b) == 84 + 50 * 2, "convert %s -> STL: exit %d, %ld bytes (84 + 50 x 2)", a, rc,
             gt_file_size(b));
    rc = run("info --model %s%s%s", b, "", "");
    gt_check(rc == 0 && strstr(out, "2 triangles") && strstr(out, "(0.254, 0.127, 0)"),
             "info on the STL: 2 triangles, upper bound (0.254, 0.127, 0): %s", out);
    /* refusals: no file, nothing left in the folder */
    {
        int before = gt_count_files(dir);
        snprintf(c, sizeof c, "%s/x.igs", dir);
        rc = run("convert --model %s --out %s%s", b, c, "");
        gt_check(rc == 2 && gt_count_lines(out) == 1 && strstr(out, "needs a NURBS model") && gt_count_files(dir) == before,
                 "convert STL -> IGES: exit %d (2), one line: %s", rc, out);
        rc = run("convert --model %s --out %s%s", DATA "bad_nan.igs", c, "");
        gt_check(rc == 2 && gt_count_lines(out) == 1 && gt_count_files(dir) == before, "convert bad_nan.igs: exit %d, %d files "
                 "(%d): %s", rc, gt_count_files(dir), before, out);
        snprintf(c, sizeof c, "%s/x.stl", dir);
        rc = run("convert --model %s --out %s%s", DATA "bad_count.igs", c, "");
        gt_check(rc == 2 && gt_count_lines(out) == 1 && gt_count_files(dir) == before, "convert bad_count.igs -> STL: exit %d, "
                 "%d files (%d): %s", rc, gt_count_files(dir), before, out);
        rc = run("convert --model %s --out %s/x.obj%s", DATA "plane_inch.igs", dir, "");
        gt_check(rc == 2 && gt_count_lines(out) == 1 && gt_count_files(dir) == before, "convert to .obj: exit %d: %s", rc, out);
        rc = run("convert --model %s%s%s", DATA "plane_inch.igs", "", "");
        gt_check(rc == 2 && gt_count_lines(out) == 1, "convert without --out: exit %d: %s", rc, out);
    }

    /* rcs of the IGES plate at normal incidence: 4 pi A^2 / lambda^2, A = 0.254 x 0.127 m^2 */
    rc = run("rcs --model %s --freq 10e9 --theta 0 --phi 0%s%s", DATA "plane_inch.igs", "", "");
    {
        double lambda = 299792458.0 / 10e9, area = 0.254 * 0.127, ref = 4 * M_PI * area * area / (lambda * lambda);
        double got = 0, err_db;
        const char *l = strstr(out, "\n0,0,10000000000,VV,");
        if (l)
            got = atof(l + strlen("\n0,0,10000000000,VV,"));
        err_db = 10 * log10(got / ref);
        gt_check(rc == 0 && l && fabs(err_db) < 0.1, "rcs --model plane_inch.igs at 10 GHz, normal incidence: %.6g m^2, "
                 "closed form %.6g m^2, error %.4f dB (< 0.1)", got, ref, err_db);
    }
    /* trimmed faces at normal incidence: PO gives 4 pi A^2 / lambda^2 for any flat shape; A of the
     * 80 x 60 mm rectangle of cptr.igs and of the 100 mm square less a 25 mm circle of hole.igs */
    {
        static const char *const files[] = {DATA "cptr.igs", DATA "hole.igs"};
        const double areas[] = {0.08 * 0.06, 0.01 - M_PI * 0.025 * 0.025};
        for (k = 0; k < 2; k++) {
            double lambda = 299792458.0 / 10e9, ref = 4 * M_PI * areas[k] * areas[k] / (lambda * lambda), got = 0;
            const char *l;
            rc = run("rcs --model %s --freq 10e9 --theta 0 --phi 0%s%s", files[k], " --edges none", ""); /* the reference is PO */
            l = strstr(out, "\n0,0,10000000000,VV,");
            if (l)
                got = atof(l + strlen("\n0,0,10000000000,VV,"));
            gt_check(rc == 0 && l && fabs(10 * log10(got / ref)) < 0.1,
                     "rcs --model %s (trimmed) at 10 GHz, normal incidence: %.6g m^2, 4 pi A^2/lambda^2 = %.6g m^2, "
                     "error %.4f dB (< 0.1)", files[k], got, ref, 10 * log10(got / ref));
        }
    }
    rc = run("info --model %s --chord 1e-5%s%s", DATA "hole.igs", "", "");
    gt_check(rc == 0 && strstr(out, "faces 1 (1 trimmed), surfaces 1, trimming loops 2") && strstr(out, "triangles"),
             "info --model hole.igs --chord 1e-5: exit %d, 1 trimmed face, 2 loops, triangles:\n%s", rc, out);

    /* a built-in target's exact NURBS form through IGES: sphere r = 0.5 m, ka = 63 at 6 GHz, where
     * PO tends to the optics limit pi r^2 (the Mie series' ripple there is below 0.1 dB) */
    snprintf(a, sizeof a, "%s/sphere.igs", dir);
    rc = run("convert --target sphere:r=0.5 --out %s%s%s", a, "", "");
    gt_check(rc == 0 && strstr(out, "1 faces"), "convert --target sphere:r=0.5 --out sphere.igs: exit %d: %s", rc, out);
    rc = run("rcs --model %s --freq 6e9 --theta 30 --phi 10%s%s", a, "", "");
    {
        double ref = M_PI * 0.25, got = 0, err_db;
        const char *l = strstr(out, "\n30,10,6000000000,VV,");
        if (l)
            got = atof(l + strlen("\n30,10,6000000000,VV,"));
        err_db = 10 * log10(got / ref);
        gt_check(rc == 0 && l && fabs(err_db) < 0.25, "rcs --model sphere.igs (written by convert) at 6 GHz: %.6g m^2, "
                 "pi r^2 = %.6g m^2, error %.4f dB (< 0.25)", got, ref, err_db);
    }
    rc = run("convert --target almond --out %s/almond.igs%s%s", dir, "", "");
    gt_check(rc == 2 && gt_count_lines(out) == 1 && strstr(out, "no NURBS form"), "convert --target almond (no NURBS form) to "
             "IGES: exit %d (2): %s", rc, out);
    gt_cleanup_tmpdir();
    return gt_finish("test_iges_cli");
}
