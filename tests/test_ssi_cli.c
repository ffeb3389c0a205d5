/*
 * grecosim ssi on the command line: the summary, the CSV contract (first line exactly
 * "component,kind,x,y,z"; points and, for the cubic, two control rows between consecutive
 * points; a closed component ending with its first point), points on both surfaces (checked
 * here with the implicit equations), the SVG, and bad input (one line, exit 2, no file left).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char out[1 << 16];



static void bad(const char *args, const char *expect)
{
    char cmd[8192], dir[1024];
    int rc, before;
    snprintf(dir, sizeof dir, "%s", gt_tmpdir());
    before = gt_count_files(dir);
    snprintf(cmd, sizeof cmd, "%s ssi %s --out %s/bad.csv --plot %s/bad.svg", gt_build_path("grecosim"), args, dir,
             dir);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && gt_count_lines(out) == 1 && strncmp(out, "grecosim: ", 10) == 0 && (!expect || strstr(out, expect)) &&
                 gt_count_files(dir) == before,
             "ssi %s -> exit %d, %d line(s), message: %.*s", args, rc, gt_count_lines(out), (int)strcspn(out, "\n"), out);
}

int main(void)
{
    char cmd[8192], csv[1024], svg[1024], line[512];
    FILE *f;
    int rc, rows = 0, points = 0, controls = 0, header_ok = 0, order_ok = 1, last_kind_ctrl = 0, ncontrol_run = 0;
    double first[3] = {0, 0, 0}, last[3] = {0, 0, 0}, worst_on = 0;
    snprintf(csv, sizeof csv, "%s/spheres.csv", gt_tmpdir());
    snprintf(svg, sizeof svg, "%s/spheres.svg", gt_tmpdir());
    snprintf(cmd, sizeof cmd,
             "%s ssi --a sphere:r=1.4142135623730951,cz=1 --b sphere:r=1.4142135623730951,cz=-1 --eps 1e-3 "
             "--out %s --plot %s",
             gt_build_path("grecosim"), csv, svg);
    rc = gt_run(cmd, out, sizeof out);
    printf("%s", out);
    gt_check(rc == 0 && strstr(out, "component 1: closed, 11 points") != NULL && strstr(out, "max error") != NULL,
             "ssi two spheres: exit %d, summary names the closed component, its points and measured error", rc);
    f = fopen(csv, "r");
    if (gt_check(f != NULL, "CSV written: %s", csv)) {
        while (fgets(line, sizeof line, f)) {
            int comp;
            char kind[16];
            double x, y, z;
            if (rows == 0) {
                header_ok = strcmp(line, "component,kind,x,y,z\n") == 0;
                rows++;
                continue;
            }
            rows++;
            if (sscanf(line, "%d,%15[a-z],%lf,%lf,%lf", &comp, kind, &x, &y, &z) != 5 || comp != 1) {
                order_ok = 0;
                continue;
            }
            if (strcmp(kind, "point") == 0) {
                double ra = sqrt(x * x + y * y + (z - 1) * (z - 1)), rb = sqrt(x * x + y * y + (z + 1) * (z + 1));
                worst_on = fmax(worst_on, fmax(fabs(ra - sqrt(2.0)), fabs(rb - sqrt(2.0))));
                if (points > 0 && (!last_kind_ctrl || ncontrol_run != 2))
                    order_ok = 0;
                if (points == 0) {
                    first[0] = x, first[1] = y, first[2] = z;
                }
                last[0] = x, last[1] = y, last[2] = z;
                points++;
                last_kind_ctrl = 0;
                ncontrol_run = 0;
            } else if (strcmp(kind, "control") == 0) {
                controls++;
                ncontrol_run++;
                last_kind_ctrl = 1;
            } else {
                order_ok = 0;
            }
        }
        fclose(f);
        gt_check(header_ok, "CSV first line is exactly component,kind,x,y,z");
        gt_check(points == 12 && controls == 22 && order_ok,
                 "CSV: 11 points + the first repeated = %d point rows, %d control rows (2 per segment), in order",
                 points, controls);
        gt_check(first[0] == last[0] && first[1] == last[1] && first[2] == last[2],
                 "closed component ends with its first point repeated");
        gt_check(worst_on < 1e-9, "interpolation points on both spheres (implicit equations), worst %.2g m", worst_on);
    }
    gt_check(gt_file_size(svg) > 500, "SVG written (%ld bytes)", gt_file_size(svg));

    /* linear: no control rows; Viviani: tangential point reported */
    snprintf(cmd, sizeof cmd, "%s ssi --a sphere:r=2 --b cylinder:r=1,cx=1 --eps 1e-2 --method linear --out %s",
             gt_build_path("grecosim"), csv);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "tangential point 1: (2, ") != NULL && strstr(out, "open (ends: tangent, tangent)"),
             "Viviani: exit %d, tangential point (2, 0, 0) reported, branches end at it", rc);
    {
        int ctrl = 0;
        f = fopen(csv, "r");
        while (f && fgets(line, sizeof line, f))
            ctrl += strstr(line, ",control,") != NULL;
        if (f)
            fclose(f);
        gt_check(f && ctrl == 0, "linear CSV has no control rows (%d)", ctrl);
    }
    snprintf(cmd, sizeof cmd, "%s ssi --help", gt_build_path("grecosim"));
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "--eps-c") && strstr(out, "adaptive-linear") && strstr(out, "FILE.svg"),
             "ssi --help lists the flags");

    bad("--a sphere:r=1 --eps 1e-3", "--b");
    bad("--a sphere:r=1 --b plane:nz=1", "--eps");
    bad("--a sphere:r=1 --b plane:nz=1 --eps 0", "--eps");
    bad("--a sphere:r=1 --b plane:nz=1 --eps 1e-3 --eps-c 1e-3", "--eps-c");
    bad("--a sphere:r=1 --b plane:nz=1 --eps 1e-3 --method quadratic", "--method");
    bad("--a sphere:r=1 --b cone:r=1 --eps 1e-3", "cone");
    bad("--a sphere:r=1,cq=2 --b plane:nz=1 --eps 1e-3", "cq");
    bad("--a sphere:r=1 --b plane:nz=1 --eps abc", "--eps");
    bad("--a sphere:r=1 --b plane:nz=1 --eps 1e-3 --bogus 1", "bogus");
    gt_cleanup_tmpdir();
    return gt_finish("test_ssi_cli");
}
