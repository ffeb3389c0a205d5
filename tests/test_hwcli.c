/* The hardware commands: rcs --renderer sim prints the CSV --renderer fast prints; trace record
 * and replay through render and profile; profile's table, JSON, VCD and CSV; hwbench and the
 * calibration check; bad input (exit 2, one line, no file). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

static char out[1 << 17], out2[1 << 17];

static int lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

static int file_has(const char *path, const char *needle)
{
    static char buf[1 << 16];
    FILE *f = fopen(path, "rb");
    size_t n;
    if (!f)
        return 0;
    n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return strstr(buf, needle) != NULL;
}

static void bad(const char *args, const char *expect)
{
    char cmd[4096];
    int rc;
    snprintf(cmd, sizeof cmd, "%s %s", gt_build_path("grecosim"), args);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 2 && lines(out) == 1 && strncmp(out, "grecosim: ", 10) == 0 && (!expect || strstr(out, expect)),
             "%s -> exit %d: %.*s", args, rc, (int)strcspn(out, "\n"), out);
}

int main(void)
{
    const char *cli = gt_build_path("grecosim"), *t = gt_tmpdir();
    char cmd[16384], a[512], b[512], c[512], d[512];
    int rc, rc2;

    /* rcs: sim == fast, to the last digit */
    /* the CSV alone (the almond's rim has k R < 15: a warning on stderr) */
    snprintf(cmd, sizeof cmd, "{ %s rcs --target almond --freq 7e9:9.92e9:1.46e9 --theta 90 --phi 0:180:30 --pol all 2>/dev/null; }", cli);
    rc = gt_run(cmd, out, sizeof out);
    snprintf(cmd, sizeof cmd,
             "{ %s rcs --target almond --freq 7e9:9.92e9:1.46e9 --theta 90 --phi 0:180:30 --pol all --renderer sim "
             "--machine hw/machines/vgx.ini 2>/dev/null; }",
             cli);
    rc2 = gt_run(cmd, out2, sizeof out2);
    gt_check(rc == 0 && rc2 == 0 && lines(out) == 1 + 7 * 3 * 4 && strcmp(out, out2) == 0,
             "almond rcs CSV with --renderer sim on vgx.ini is identical to --renderer fast (%d lines)", lines(out));
    snprintf(cmd, sizeof cmd,
             "%s rcs --target trihedral:a=0.2 --freq 10e9 --theta 54.7 --phi 45 --renderer sim --machine hw/machines/gt.ini "
             "--out %s/s.csv",
             cli, t);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "simulated on IRIS 4D"), "rcs --renderer sim --out reports the simulated frame time: %.*s",
             (int)strcspn(strstr(out, "simulated") ? strstr(out, "simulated") : out, "\n"),
             strstr(out, "simulated") ? strstr(out, "simulated") : out);

    /* trace record -> render --trace (fast and sim) == render --target */
    snprintf(a, sizeof a, "%s/f.trc", t);
    snprintf(cmd, sizeof cmd, "%s trace record --target cylinder:r=0.1,l=0.3 --theta 70 --phi 20 --res 96 --out %s", cli, a);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && gt_file_size(a) > 196, "trace record wrote %s (%ld bytes): %.*s", a, gt_file_size(a), (int)strcspn(out, "\n"), out);
    snprintf(b, sizeof b, "%s/direct.ppm", t);
    snprintf(c, sizeof c, "%s/replay.ppm", t);
    snprintf(d, sizeof d, "%s/replay_sim.ppm", t);
    snprintf(cmd, sizeof cmd,
             "%s render --target cylinder:r=0.1,l=0.3 --theta 70 --phi 20 --res 96 --colour %s >/dev/null && "
             "%s render --trace %s --colour %s >/dev/null && "
             "%s render --trace %s --renderer sim --colour %s >/dev/null && cmp %s %s && cmp %s %s",
             cli, b, cli, a, c, cli, a, d, b, c, b, d);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0, "render --trace (fast, and sim) writes the image render --target writes (exit %d) %s", rc, out);
    snprintf(cmd, sizeof cmd,
             "%s render --target cylinder:r=0.1,l=0.3 --theta 70 --phi 20 --res 96 --machine hw/machines/crx24z.ini "
             "--colour %s >/dev/null && "
             "%s render --trace %s --renderer sim --machine hw/machines/crx24z.ini --colour %s >/dev/null && cmp %s %s",
             cli, b, cli, a, d, b, d);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0, "on crx24z.ini too (4 sub-pixel bits): replay on the cycle model == direct render (exit %d) %s", rc, out);

    /* profile: table, JSON, VCD, CSV */
    snprintf(a, sizeof a, "%s/p.json", t);
    snprintf(b, sizeof b, "%s/p.vcd", t);
    snprintf(c, sizeof c, "%s/p.csv", t);
    snprintf(cmd, sizeof cmd,
             "%s profile --target sphere:r=0.2 --freq 10e9 --res 128 --machine hw/machines/vgx.ini --json %s --vcd %s "
             "--csv-every 1000 %s",
             cli, a, b, c);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "geometry") && strstr(out, "image") && strstr(out, "bottleneck") &&
                 strstr(out, "cycles per host second"),
             "profile prints per-stage rows, the bottleneck and the simulator's speed");
    gt_check(file_has(a, "\"machine\"") && file_has(a, "\"cycles\"") && file_has(a, "\"clock_hz\"") && file_has(a, "\"frame_s\"") &&
                 file_has(a, "\"bottleneck\"") && file_has(a, "\"stages\"") && file_has(a, "\"busy\"") && file_has(a, "\"stalled\"") &&
                 file_has(a, "\"starved\"") && file_has(a, "\"items_in\"") && file_has(a, "\"items_out\"") &&
                 file_has(a, "\"host_s\"") && file_has(a, "\"sim_cycles_per_s\""),
             "profile --json has the documented keys");
    gt_check(file_has(b, "$timescale") && file_has(b, "$var") && file_has(b, "$enddefinitions") && file_has(b, "#"),
             "profile --vcd writes a value-change dump (%ld bytes)", gt_file_size(b));
    gt_check(file_has(c, "cycle") && gt_file_size(c) > 100, "profile --csv-every writes samples (%ld bytes)", gt_file_size(c));
    snprintf(a, sizeof a, "%s/f.trc", t);
    snprintf(cmd, sizeof cmd, "%s profile --trace %s --machine hw/machines/ideal.ini", cli, a);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "bottleneck"), "profile --trace on ideal.ini");

    /* hwbench */
    snprintf(a, sizeof a, "%s/h.json", t);
    snprintf(cmd, sizeof cmd, "%s hwbench --machine hw/machines/gtx.ini --workload quads:count=2000,pixels=16,lit=1 --json %s", cli, a);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && strstr(out, "primitives/s") && strstr(out, "bottleneck: geometry") && file_has(a, "\"primitives_per_s\""),
             "hwbench small lit quads on gtx.ini: geometry-bound, JSON written");
    snprintf(cmd, sizeof cmd, "%s hwbench --machine hw/machines/gtx.ini --workload quads:count=500,pixels=4000,lit=1", cli);
    rc = gt_run(cmd, out, sizeof out);
    gt_check(rc == 0 && !strstr(out, "bottleneck: geometry") && !strstr(out, "bottleneck: host"),
             "hwbench 4000-pixel quads on gtx.ini: fill-bound (%s)", strstr(out, "bottleneck") ? strstr(out, "bottleneck") : out);
    snprintf(cmd, sizeof cmd, "%s hwbench --calibration", cli);
    rc = gt_run(cmd, out, sizeof out);
    printf("%s", out);
    gt_check(rc == 0 && strstr(out, "0 outside 0.9 .. 1.1"), "hwbench --calibration: every published rate within 10 percent");

    /* bad input */
    bad("hwbench --machine hw/machines/gtx.ini --workload blobs:count=3", "blobs");
    bad("hwbench --machine hw/machines/gtx.ini --workload quads:count=0", "count");
    bad("hwbench --machine hw/machines/gtx.ini --workload quads:sides=5", "sides");
    bad("hwbench --workload quads", "--machine");
    bad("profile --target sphere --res 32", "--machine");
    bad("profile --target sphere --res 32 --machine /nonexistent.ini", "/nonexistent.ini");
    bad("profile --trace /nonexistent.trc --machine hw/machines/vgx.ini", "/nonexistent.trc");
    bad("trace record --target sphere --res 32", "--out");
    bad("trace replay --target sphere", "record");
    bad("rcs --target sphere --freq 1e9 --renderer gpu", "gpu");
    bad("profile --target sphere --res 32 --machine hw/machines/vgx.ini --csv-every 0 x.csv", "--csv-every");
    {
        char junk[1024];
        FILE *f;
        snprintf(junk, sizeof junk, "%s/junk.trc", t);
        f = fopen(junk, "wb");
        if (f) {
            fputs("GRECOTRC but not really a trace", f);
            fclose(f);
        }
        snprintf(cmd, sizeof cmd, "profile --trace %s --machine hw/machines/vgx.ini --json %s/never.json", junk, t);
        bad(cmd, "junk.trc");
        snprintf(a, sizeof a, "%s/never.json", t);
        gt_check(!gt_exists(a), "no JSON written after a bad trace");
    }
    return gt_finish("test_hwcli");
}
