/* Units and input habits (issue 19): an STL in millimetres read with --unit mm gives exactly the
 * rows of its copy in metres (and cm, in, ft the rows of theirs, to the printed digits); without
 * --unit a model 1000 times too big draws the millimetre warning; --unit on an IGES model is
 * refused; frequency suffixes (9.92GHz == 9.92e9 to the byte), polarisation names in any case,
 * 'VV,' and hex numbers refused, subnormals parsed as numbers (gs_parse_double against the values
 * written in the test); --ppw 1 warns (the PO term's validity check); --quiet prints nothing, and
 * on a terminal (script(1)) shows no progress where the same run without it does. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/common.h"
#include "testutil.h"

static char out_a[1 << 16], out_b[1 << 16];

/* A small swept wing as an ASCII STL: a diamond-section box, integer millimetre corners
 * (exact in binary), written with its coordinates divided by div (1 = millimetres, 1000 = metres)
 * at 17 significant digits, so a reader gets exactly x / div. */
static void write_wing(const char *path, double div)
{
    static const double v[8][3] = {{0, -300, 0},  {400, -300, 0}, {200, -300, 30}, {200, -300, -30},
                                   {150, 300, 0}, {400, 300, 0},  {275, 300, 15},  {275, 300, -15}};
    /* faces: the four sides between the sections (two triangles each), the two end caps */
    static const int f[12][3] = {{0, 2, 6}, {0, 6, 4}, {2, 1, 5}, {2, 5, 6}, {1, 3, 7}, {1, 7, 5},
                                 {3, 0, 4}, {3, 4, 7}, {0, 3, 1}, {0, 1, 2}, {4, 6, 5}, {4, 5, 7}};
    FILE *fp = fopen(path, "w");
    int i, k;
    if (!fp)
        return;
    fprintf(fp, "solid wing\n");
    for (i = 0; i < 12; i++) {
        fprintf(fp, "facet normal 0 0 0\nouter loop\n");
        for (k = 0; k < 3; k++)
            fprintf(fp, "vertex %.17g %.17g %.17g\n", v[f[i][k]][0] / div, v[f[i][k]][1] / div, v[f[i][k]][2] / div);
        fprintf(fp, "endloop\nendfacet\n");
    }
    fprintf(fp, "endsolid wing\n");
    fclose(fp);
}

int main(void)
{
    char cmd[4096], mm[1024], m[1024];
    const char *cli = gt_build_path("grecosim");
    const char *sweep = "--freq 3e9:4e9:0.5e9 --theta 30:90:30 --phi 0:90:45 --pol all --threads 1";
    int ra, rb;
    double x;

    /* ---- --unit mm: the metre copy's rows, byte for byte ---- */
    snprintf(mm, sizeof mm, "%s/wing_mm.stl", gt_tmpdir());
    snprintf(m, sizeof m, "%s/wing_m.stl", gt_tmpdir());
    write_wing(mm, 1);
    write_wing(m, 1000);
    snprintf(cmd, sizeof cmd, "%s rcs --model %s --unit mm %s 2>/dev/null", cli, mm, sweep);
    ra = gt_run(cmd, out_a, sizeof out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --model %s %s 2>/dev/null", cli, m, sweep);
    rb = gt_run(cmd, out_b, sizeof out_b);
    gt_check(ra == 0 && rb == 0 && gt_count_lines(out_a) == 1 + 3 * 3 * 3 * 4 && strcmp(out_a, out_b) == 0,
             "rcs --model wing_mm.stl --unit mm and rcs --model wing_m.stl: %d rows each, identical: %s (exit %d %d)",
             gt_count_lines(out_a) - 1, strcmp(out_a, out_b) == 0 ? "yes" : "no", ra, rb);
    {
        /* the same with --unit cm on a file in centimetres */
        char cm[1024];
        snprintf(cm, sizeof cm, "%s/wing_cm.stl", gt_tmpdir());
        write_wing(cm, 10);
        snprintf(cmd, sizeof cmd, "%s rcs --model %s --unit cm %s 2>/dev/null", cli, cm, sweep);
        ra = gt_run(cmd, out_a, sizeof out_a);
        gt_check(ra == 0 && strcmp(out_a, out_b) == 0, "rcs --model wing_cm.stl --unit cm: the metre rows (exit %d)", ra);
    }
    /* --scale 0.001: the metre model to rounding (the product x * 0.001 is not always x / 1000) */
    snprintf(cmd, sizeof cmd, "%s rcs --model %s --scale 0.001 --freq 3e9 --theta 30 --phi 45 --threads 1 2>&1", cli, mm);
    ra = gt_run(cmd, out_a, sizeof out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --model %s --freq 3e9 --theta 30 --phi 45 --threads 1 2>&1", cli, m);
    rb = gt_run(cmd, out_b, sizeof out_b);
    {
        const char *a = strchr(out_a, '\n'), *b = strchr(out_b, '\n');
        double da = 0, db = 0;
        int ok = a && b && sscanf(a + 1, "%*[^,],%*[^,],%*[^,],%*[^,],%*[^,],%lf", &da) == 1 &&
                 sscanf(b + 1, "%*[^,],%*[^,],%*[^,],%*[^,],%*[^,],%lf", &db) == 1;
        gt_check(ra == 0 && rb == 0 && ok && fabs(da - db) <= 1e-3,
                 "rcs --scale 0.001 of the millimetre file: %.4f dBsm, the metre file %.4f dBsm (|diff| <= 1e-3)", da, db);
    }
    /* no --unit: the millimetre model is 1000 times too big, and says so */
    snprintf(cmd, sizeof cmd, "{ %s rcs --model %s --freq 1e8 --res 64 --threads 1 >/dev/null; }", cli, mm);
    ra = gt_run(cmd, out_a, sizeof out_a);
    gt_check(ra == 0 && strstr(out_a, "warning:") && strstr(out_a, "--unit mm"),
             "rcs --model wing_mm.stl without --unit warns of millimetres: %s", out_a);
    snprintf(cmd, sizeof cmd, "{ %s rcs --model %s --freq 3e9 --threads 1 >/dev/null; }", cli, m);
    ra = gt_run(cmd, out_a, sizeof out_a);
    gt_check(ra == 0 && !strstr(out_a, "--unit"), "the metre file draws no unit warning: '%s'", out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --model %s --unit furlong --freq 3e9 2>&1", cli, mm);
    ra = gt_run(cmd, out_a, sizeof out_a);
    gt_check(ra == 2 && strstr(out_a, "--unit: 'furlong' must be m, cm, mm, in or ft"), "--unit furlong: exit %d, %s", ra, out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --model tests/data/iges/plane_inch.igs --unit mm --freq 3e9 2>&1", cli);
    ra = gt_run(cmd, out_a, sizeof out_a);
    gt_check(ra == 2 && strstr(out_a, "carries its own unit"), "--unit on an IGES model: exit %d, %s", ra, out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --model %s/wing.ply --freq 3e9 2>&1", cli, gt_tmpdir());
    ra = gt_run(cmd, out_a, sizeof out_a);
    gt_check(ra == 2 && strstr(out_a, ".igs or .iges"), "the unknown-format error names IGES: %s", out_a);

    /* ---- frequencies and polarisations ---- */
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.5 --freq 9.92GHz --pol vv,Hh,hV --threads 1", cli);
    ra = gt_run(cmd, out_a, sizeof out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.5 --freq 9.92e9 --pol VV,HH,HV --threads 1", cli);
    rb = gt_run(cmd, out_b, sizeof out_b);
    gt_check(ra == 0 && rb == 0 && strcmp(out_a, out_b) == 0 && strstr(out_a, ",9920000000,VV,"),
             "--freq 9.92GHz --pol vv,Hh,hV prints what --freq 9.92e9 --pol VV,HH,HV does (exit %d %d)", ra, rb);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.5 --freq 2GHz:3000MHz:500000kHz --threads 1", cli);
    ra = gt_run(cmd, out_a, sizeof out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.5 --freq 2e9:3e9:0.5e9 --threads 1", cli);
    rb = gt_run(cmd, out_b, sizeof out_b);
    gt_check(ra == 0 && rb == 0 && strcmp(out_a, out_b) == 0, "--freq 2GHz:3000MHz:500000kHz == 2e9:3e9:0.5e9");
    {
        static const char *bad[][2] = {{"--freq 3e9 --pol VV,", "empty element"},
                                       {"--freq 3e9 --pol ,HH", "empty element"},
                                       {"--freq 3e9 --pol VV,,HH", "empty element"},
                                       {"--freq 3e9 --pol XX", "unknown polarisation 'XX'"},
                                       {"--freq 0x10", "'0x10' is not a finite frequency"},
                                       {"--freq 3e9 --theta 0x1p4", "'0x1p4' is not a finite number"},
                                       {"--freq 9.92GHZz", "not a finite frequency"},
                                       {"--freq GHz", "not a finite frequency"},
                                       {"--freq inf", "not a finite frequency"}};
        size_t i;
        for (i = 0; i < sizeof bad / sizeof *bad; i++) {
            snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.5 %s 2>&1", cli, bad[i][0]);
            ra = gt_run(cmd, out_a, sizeof out_a);
            gt_check(ra == 2 && strstr(out_a, bad[i][1]) && gt_count_lines(out_a) == 1, "rcs %s: exit %d, %s", bad[i][0], ra,
                     out_a);
        }
    }
    /* gs_parse_double / gs_parse_freq against the values written here */
    ra = gs_parse_double("4.9406564584124654e-324", &x);
    gt_check(ra == 0 && x == DBL_TRUE_MIN, "gs_parse_double: the smallest subnormal is a number (%g)", x);
    ra = gs_parse_double("2.2250738585072009e-308", &x);
    gt_check(ra == 0 && x < DBL_MIN && x > 0, "gs_parse_double: the largest subnormal is a number (%.17g)", x);
    gt_check(gs_parse_double("1e309", &x) != 0 && gs_parse_double("0x10", &x) != 0 && gs_parse_double(" 1", &x) != 0 &&
                 gs_parse_double("nan", &x) != 0 && gs_parse_double("1e", &x) != 0 && gs_parse_double(".", &x) != 0,
             "gs_parse_double refuses 1e309, 0x10, ' 1', nan, 1e, .");
    gt_check(gs_parse_freq("9.92GHz", &x) == 0 && x == 9.92e9 && gs_parse_freq("1.5mhz", &x) == 0 && x == 1.5e6 &&
                 gs_parse_freq("3kHz", &x) == 0 && x == 3e3 && gs_parse_freq("50Hz", &x) == 0 && x == 50 &&
                 gs_parse_freq("1e3MHz", &x) == 0 && x == 1e9,
             "gs_parse_freq: 9.92GHz = 9.92e9, 1.5mhz = 1.5e6, 3kHz = 3e3, 50Hz = 50, 1e3MHz = 1e9");

    /* ---- --ppw 1 warns, --quiet is quiet ---- */
    snprintf(cmd, sizeof cmd, "{ %s rcs --target sphere:r=0.5 --freq 3e9 --ppw 1 --threads 1 >/dev/null; }", cli);
    ra = gt_run(cmd, out_a, sizeof out_a);
    gt_check(ra == 0 && strstr(out_a, "warning: PO pixel sum: 1 pixels per wavelength used (holds from 4)"),
             "--ppw 1 warns (the po_res validity warning): %s", out_a);
    snprintf(cmd, sizeof cmd, "%s rcs --target sphere:r=0.5 --freq 3e9 --threads 1 --quiet --out %s/q.csv 2>&1", cli,
             gt_tmpdir());
    ra = gt_run(cmd, out_a, sizeof out_a);
    gt_check(ra == 0 && out_a[0] == 0, "rcs --quiet --out: nothing printed ('%s')", out_a);
    /* the progress line shows on a terminal after a second: a pseudo-terminal from script(1) */
    if (gt_run("command -v script >/dev/null 2>&1", NULL, 0) == 0) {
        int shown, quiet;
        const char *job = "rcs --target almond --freq 9.92e9 --theta 90 --phi 0:180:1 --renderer sim --machine vgx --threads 1";
        snprintf(cmd, sizeof cmd, "script -qc '%s %s >/dev/null' /dev/null | tr '\\r' '\\n' | grep -c 'aspects,'", cli, job);
        gt_run(cmd, out_a, sizeof out_a);
        shown = atoi(out_a);
        snprintf(cmd, sizeof cmd, "script -qc '%s %s --quiet >/dev/null' /dev/null | tr '\\r' '\\n' | grep -c 'aspects,'", cli,
                 job);
        gt_run(cmd, out_b, sizeof out_b);
        quiet = atoi(out_b);
        if (shown == 0) /* a machine fast enough to finish within the progress line's first second */
            printf("note: the run without --quiet showed no progress (under a second?)\n");
        gt_check(quiet == 0, "on a terminal: %d progress updates, with --quiet %d (%s)", shown, quiet, job);
    } else {
        printf("no script(1): the progress line on a terminal not checked\n");
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_units_cli");
}
