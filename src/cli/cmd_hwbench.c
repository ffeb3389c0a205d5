/* grecosim hwbench: synthetic workloads on the cycle-level model, and the calibration check. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "grecosim/data.h"
#include "grecosim/io.h"
#include "grecosim/sim.h"
#include "grecosim/workload.h"

#define CAL_DEFAULT "machines/calibration.txt" /* in the data folders (data.h) */
#define CAL_TOLERANCE 0.10 /* simulated / published must lie in 0.9 .. 1.1 */

static cli_opt hwbench_opts[] = {
    {"machine", "NAME|FILE", "accelerator description: a name (gtx: machines/gtx.ini in the data folders) or a file", NULL, NULL},
    {"workload", "SPEC", "KIND:key=value,... with KIND triangles|quads|vectors, keys count, pixels, lit, lights, z, strip", NULL, NULL},
    {"json", "FILE", "write the result as JSON", NULL, NULL},
    {"calibration", NULL, "run every calibration workload of every machine file and compare with the published rates", NULL, NULL},
    {"table", "FILE", "with --calibration: the calibration table (default " CAL_DEFAULT " of the data folders: $GRECOSIM_DATA, the install prefix's share/grecosim, the source tree)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_hwbench = {"hwbench",
                           "--machine FILE --workload SPEC [--json FILE] | --calibration [--table FILE]",
                           "synthetic workloads on the cycle-level model; the calibration check",
                           "Run a synthetic workload on the cycle-level model of a machine and print primitives\n"
                           "per second, pixels per second and the bottleneck stage.  --calibration runs every\n"
                           "workload of the calibration table and prints machine, workload, published rate,\n"
                           "simulated rate and their ratio, exiting 1 if a ratio is outside 0.9 .. 1.1.\n"
                           "Workload keys: count (primitives), pixels (area of each triangle or quad, length of\n"
                           "each vector), lit (0/1), lights (1..8), z (0/1: z-buffered), strip (0/1).",
                           hwbench_opts,
                           cmd_hwbench};

typedef struct bench_result {
    gs_workload w;
    gs_sim_stats ss;
    uint64_t vertices;
    double prims_per_s, verts_per_s, pixels_per_s;
} bench_result;

static gs_status bench(const gs_machine *m, const char *spec, bench_result *r, gs_err *err)
{
    gs_cmdbuf b;
    gs_frame fb = {0};
    gs_status st;
    size_t i;
    memset(r, 0, sizeof *r);
    if ((st = gs_workload_parse(spec, &r->w, err)))
        return st;
    gs_cmdbuf_init(&b);
    st = gs_workload_encode(&r->w, &b, err);
    if (!st)
        st = gs_sim_run(m, &b, &fb, &r->ss, NULL, err);
    for (i = 0; i < b.n; i++)
        r->vertices += b.cmd[i].op == GS_CMD_VERTEX;
    gs_cmdbuf_release(&b);
    gs_frame_release(&fb);
    if (st)
        return st;
    if (r->ss.frame_s > 0) {
        r->prims_per_s = (double)r->w.count / r->ss.frame_s;
        r->verts_per_s = (double)r->vertices / r->ss.frame_s;
        r->pixels_per_s = (double)r->ss.pixels / r->ss.frame_s;
    }
    return GS_OK;
}

static gs_status write_json(const char *path, const char *spec, const bench_result *r, gs_err *err)
{
    gs_outfile o;
    gs_status st = gs_outfile_open(&o, path, err);
    if (st)
        return st;
    fprintf(o.f,
            "{\"machine\": \"%s\", \"workload\": \"%s\", \"primitives\": %ld, \"vertices\": %llu, \"pixels\": %llu, "
            "\"cycles\": %llu, \"clock_hz\": %.9g, \"seconds\": %.9g, \"primitives_per_s\": %.9g, "
            "\"vertices_per_s\": %.9g, \"pixels_per_s\": %.9g, \"bottleneck\": \"%s\"}\n",
            r->ss.machine, spec, r->w.count, (unsigned long long)r->vertices, (unsigned long long)r->ss.pixels,
            (unsigned long long)r->ss.cycles, r->ss.clock_hz, r->ss.frame_s, r->prims_per_s, r->verts_per_s,
            r->pixels_per_s, r->ss.bottleneck);
    return gs_outfile_commit(&o, err);
}

/* One row of the calibration table: "MACHINE WORKLOAD RATE UNIT SOURCE...". */
typedef struct cal_row {
    char machine[512], workload[256], unit[32], source[512];
    double rate;
} cal_row;

static int parse_row(char *line, cal_row *r)
{
    char *p = line, *fields[4];
    int k;
    for (k = 0; k < 4; k++) {
        while (*p && isspace((unsigned char)*p))
            p++;
        if (!*p)
            return -1;
        fields[k] = p;
        while (*p && !isspace((unsigned char)*p))
            p++;
        if (*p)
            *p++ = 0;
    }
    while (*p && isspace((unsigned char)*p))
        p++;
    if (strlen(fields[0]) >= sizeof r->machine || strlen(fields[1]) >= sizeof r->workload ||
        strlen(fields[3]) >= sizeof r->unit || strlen(p) >= sizeof r->source)
        return -1;
    strcpy(r->machine, fields[0]);
    strcpy(r->workload, fields[1]);
    strcpy(r->unit, fields[3]);
    strcpy(r->source, p);
    {
        size_t n = strlen(r->source);
        while (n && isspace((unsigned char)r->source[n - 1]))
            r->source[--n] = 0;
    }
    if (gs_parse_double(fields[2], &r->rate) || !(r->rate > 0))
        return -1;
    if (strcmp(r->unit, "prims/s") && strcmp(r->unit, "vertices/s") && strcmp(r->unit, "pixels/s"))
        return -1;
    return 0;
}

static int calibration(const char *table)
{
    FILE *f = fopen(table, "r");
    char line[2048], dir[1024];
    long lineno = 0;
    int bad = 0, rows = 0;
    const char *slash = strrchr(table, '/');
    if (!f)
        return cli_usage_error("%s: %s", table, strerror(errno));
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - table) : 1, slash ? table : ".");
    printf("%-12s %-52s %14s %14s %7s  %-10s %s\n", "machine", "workload", "published", "simulated", "ratio", "bottleneck",
           "unit");
    while (fgets(line, sizeof line, f)) {
        cal_row r;
        gs_machine m;
        gs_err err = {{0}};
        bench_result br;
        char path[2048], *hash = strchr(line, '#');
        double sim;
        lineno++;
        if (hash)
            *hash = 0;
        {
            char *q = line;
            while (*q && isspace((unsigned char)*q))
                q++;
            if (!*q)
                continue;
        }
        if (parse_row(line, &r)) {
            fclose(f);
            return cli_usage_error("%s:%ld: expected MACHINE WORKLOAD RATE prims/s|vertices/s|pixels/s SOURCE", table, lineno);
        }
        snprintf(path, sizeof path, "%s/%s", dir, r.machine);
        if (gs_machine_load(&m, path, &err) || bench(&m, r.workload, &br, &err)) {
            fclose(f);
            return cli_usage_error("%s:%ld: %s", table, lineno, err.msg);
        }
        sim = !strcmp(r.unit, "prims/s") ? br.prims_per_s : !strcmp(r.unit, "vertices/s") ? br.verts_per_s : br.pixels_per_s;
        rows++;
        bad += fabs(sim / r.rate - 1.0) > CAL_TOLERANCE;
        printf("%-12s %-52s %14.0f %14.0f %7.3f  %-10s %s  (%s)\n", r.machine, r.workload, r.rate, sim, sim / r.rate,
               br.ss.bottleneck, r.unit, r.source);
    }
    fclose(f);
    if (!rows)
        return cli_usage_error("%s: no calibration rows", table);
    printf("%d workloads, %d outside %.1f .. %.1f\n", rows, bad, 1 - CAL_TOLERANCE, 1 + CAL_TOLERANCE);
    return bad ? CLI_EXIT_FAIL : CLI_EXIT_OK;
}

int cmd_hwbench(cli_cmd *cmd)
{
    gs_machine m;
    gs_err err = {{0}};
    gs_status st;
    bench_result r;
    const char *spec = cli_get(cmd, "workload"), *json = cli_get(cmd, "json");
    if (cli_get(cmd, "calibration")) {
        if (spec || cli_get(cmd, "machine") || json)
            return cli_usage_error("hwbench: --calibration takes no --machine, --workload or --json");
        {
            char table[4096];
            gs_err terr = {{0}};
            gs_status tst;
            if (cli_get(cmd, "table"))
                return calibration(cli_get(cmd, "table"));
            if ((tst = gs_data_find(CAL_DEFAULT, table, sizeof table, &terr)))
                return cli_fail(tst, &terr);
            return calibration(table);
        }
    }
    if (cli_get(cmd, "table"))
        return cli_usage_error("hwbench: --table goes with --calibration");
    if (!cli_get(cmd, "machine") || !spec)
        return cli_usage_error("hwbench: give --machine FILE and --workload SPEC, or --calibration");
    if ((st = cli_load_machine(cmd, &m, &err)) || (st = bench(&m, spec, &r, &err)))
        return cli_fail(st, &err);
    if (json && (st = write_json(json, spec, &r, &err)))
        return cli_fail(st, &err);
    printf("machine %s, workload %s\n", r.ss.machine, spec);
    printf("%ld %s, %llu vertices, %llu pixels in %llu cycles = %.6g s at %.6g Hz\n", r.w.count,
           gs_workload_kind_name(r.w.kind), (unsigned long long)r.vertices, (unsigned long long)r.ss.pixels,
           (unsigned long long)r.ss.cycles, r.ss.frame_s, r.ss.clock_hz);
    printf("%.6g primitives/s, %.6g vertices/s, %.6g pixels/s; bottleneck: %s\n", r.prims_per_s, r.verts_per_s,
           r.pixels_per_s, r.ss.bottleneck);
    if (json)
        printf("wrote %s\n", json);
    return CLI_EXIT_OK;
}
