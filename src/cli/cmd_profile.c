/* grecosim profile and grecosim trace record: the cycle-level model stage by stage. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "grecosim/driver.h"
#include "grecosim/io.h"
#include "grecosim/sim.h"

static cli_opt profile_opts[] = {
    {"target", "SPEC", "built-in target, e.g. sphere:r=1 (see 'grecosim targets')", NULL, NULL},
    {"model", "FILE", "model file: .stl or .obj (metres, or --unit), or .igs/.iges (IGES NURBS, its units)", NULL, NULL},
    CLI_UNIT_OPTS,
    {"trace", "FILE", "a recorded command stream (grecosim trace record) instead of a target", NULL, NULL},
    {"machine", "NAME|FILE", "accelerator description: a name (vgx: machines/vgx.ini in the data folders) or a file (required)", NULL, NULL},
    {"theta", "T", "theta of the radar direction, degrees (default 0)", NULL, NULL},
    {"phi", "P", "phi of the radar direction, degrees (default 0)", NULL, NULL},
    {"freq", "F", "frequency, Hz: sizes pixels with --ppw and the chordal error", NULL, NULL},
    {"ppw", "P", "pixels per wavelength at --freq (default 16)", NULL, NULL},
    {"res", "N", "pixels across the larger projected extent (default 512 without --freq)", NULL, NULL},
    {"max-res", "N", "largest image width or height, pixels (default 4096, at most 8192)", NULL, NULL},
    {"chord", "M", "chordal error of built-in targets, m (default wavelength/300, or size/2000)", NULL, NULL},
    {"json", "FILE", "write the profile as JSON", NULL, NULL},
    {"vcd", "FILE", "write a value-change dump of FIFO occupancies and box states (GTKWave)", NULL, NULL},
    {"csv-every", "N FILE", "sample every stage's counters every N cycles into FILE (CSV)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_profile = {"profile",
                           "(--target SPEC | --model FILE | --trace FILE) --machine FILE [--theta T --phi P]\n"
                           "                        [--res N | --freq F --ppw P] [--json FILE] [--vcd FILE]\n"
                           "                        [--csv-every N FILE]",
                           "the cycle-level model's per-stage profile of one frame",
                           "Run one frame on the cycle-level model of the machine and print, per stage, busy,\n"
                           "stalled and starved cycles, utilisation and items in and out; then the total cycles,\n"
                           "the simulated frame time, the bottleneck and the simulator's speed.",
                           profile_opts,
                           cmd_profile};

static cli_opt trace_opts[] = {
    {"target", "SPEC", "built-in target, e.g. sphere:r=1 (see 'grecosim targets')", NULL, NULL},
    {"model", "FILE", "model file: .stl or .obj (metres, or --unit), or .igs/.iges (IGES NURBS, its units)", NULL, NULL},
    CLI_UNIT_OPTS,
    {"theta", "T", "theta of the radar direction, degrees (default 0)", NULL, NULL},
    {"phi", "P", "phi of the radar direction, degrees (default 0)", NULL, NULL},
    {"freq", "F", "frequency, Hz: sizes pixels with --ppw and the chordal error", NULL, NULL},
    {"ppw", "P", "pixels per wavelength at --freq (default 16)", NULL, NULL},
    {"res", "N", "pixels across the larger projected extent (default 512 without --freq)", NULL, NULL},
    {"max-res", "N", "largest image width or height, pixels (default 4096, at most 8192)", NULL, NULL},
    {"chord", "M", "chordal error of built-in targets, m (default wavelength/300, or size/2000)", NULL, NULL},
    {"out", "FILE", "the trace file to write (required; format in docs/hardware.md)", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_trace = {"trace",
                         "record (--target SPEC | --model FILE) [--theta T --phi P] [--res N | --freq F --ppw P]\n"
                         "                       --out FILE",
                         "record the host driver's command stream of a frame to a file",
                         "Record the command stream the host driver sends for the GRECO frame of a target, so\n"
                         "that it can be replayed on any machine without the geometry code (grecosim profile\n"
                         "--trace FILE, grecosim render --trace FILE).",
                         trace_opts,
                         cmd_trace};

/* The command stream of --trace, or of --target/--model through the host driver. */
static gs_status frame_stream(const cli_cmd *cmd, gs_cmdbuf *b, gs_err *err)
{
    const char *trace = cli_get(cmd, "trace");
    gs_mesh mesh;
    gs_view v;
    gs_status st;
    double freq = 0;
    int capped = 0;
    const char *fs = cli_get(cmd, "freq");
    if (trace) {
        if (cli_get(cmd, "target") || cli_get(cmd, "model"))
            return gs_err_set(err, GS_ERR_ARG, "%s: --trace replays a recorded frame: give no --target or --model", cmd->name);
        return gs_trace_read(trace, b, err);
    }
    if (fs && (gs_parse_freq(fs, &freq) || !(freq > 0)))
        return gs_err_set(err, GS_ERR_ARG, "--freq: '%s' must be a positive frequency in Hz", fs);
    gs_mesh_init(&mesh);
    if (!(st = cli_load_target(cmd, freq, &mesh, err)) && !(st = cli_view(cmd, &mesh, 512, &v, &capped, err)))
        st = gs_driver_encode(&mesh, &v, b, err);
    gs_mesh_release(&mesh);
    return st;
}

int cmd_trace(cli_cmd *cmd)
{
    gs_cmdbuf b;
    gs_err err = {{0}};
    gs_status st;
    const char *out = cli_get(cmd, "out");
    if (!out)
        return cli_usage_error("trace record: --out FILE is required");
    gs_cmdbuf_init(&b);
    st = frame_stream(cmd, &b, &err);
    if (!st)
        st = gs_trace_write(out, &b, &err);
    if (!st) {
        size_t i, words = 0;
        for (i = 0; i < b.n; i++)
            words += gs_cmd_words(&b.cmd[i]);
        printf("%zu commands, %zu host-bus words; wrote %s\n", b.n, words, out);
    }
    gs_cmdbuf_release(&b);
    return st ? cli_fail(st, &err) : CLI_EXIT_OK;
}

int cmd_profile(cli_cmd *cmd)
{
    gs_cmdbuf b;
    gs_machine mach;
    gs_err err = {{0}};
    gs_status st;
    gs_frame fb = {0};
    gs_sim_stats ss;
    gs_sim_trace tr = {NULL, NULL, 0};
    gs_outfile vcd, csv;
    const char *vcdp = cli_get(cmd, "vcd"), *json = cli_get(cmd, "json"), *every = cli_get(cmd, "csv-every");
    long n = 0;
    int have_vcd = 0, have_csv = 0, wrote_json = 0;

    if (!cli_get(cmd, "machine"))
        return cli_usage_error("profile: --machine FILE is required");
    if (every && (gs_parse_int(every, &n) || n < 1))
        return cli_usage_error("--csv-every: '%s' must be a whole number of cycles >= 1", every);
    if ((st = cli_load_machine(cmd, &mach, &err)))
        return cli_fail(st, &err);
    gs_cmdbuf_init(&b);
    if ((st = frame_stream(cmd, &b, &err)))
        goto fail;
    if (vcdp) {
        if ((st = gs_outfile_open(&vcd, vcdp, &err)))
            goto fail;
        have_vcd = 1;
        tr.vcd = vcd.f;
    }
    if (every) {
        if ((st = gs_outfile_open(&csv, cli_get2(cmd, "csv-every"), &err)))
            goto fail;
        have_csv = 1;
        tr.csv = csv.f;
        tr.csv_every = (uint64_t)n;
    }
    if ((st = gs_sim_run(&mach, &b, &fb, &ss, &tr, &err)))
        goto fail;
    if (json) {
        if ((st = gs_sim_write_json(json, &ss, &err)))
            goto fail;
        wrote_json = 1;
    }
    if (have_vcd && (st = gs_outfile_commit(&vcd, &err))) {
        have_vcd = 0;
        goto fail;
    }
    have_vcd = 0;
    if (have_csv && (st = gs_outfile_commit(&csv, &err))) {
        have_csv = 0;
        goto fail;
    }
    have_csv = 0;
    gs_sim_print_table(stdout, &ss);
    if (json)
        printf("wrote %s\n", json);
    if (vcdp)
        printf("wrote %s\n", vcdp);
    if (every)
        printf("wrote %s\n", cli_get2(cmd, "csv-every"));
    gs_cmdbuf_release(&b);
    gs_frame_release(&fb);
    return CLI_EXIT_OK;
fail:
    if (have_vcd)
        gs_outfile_abort(&vcd);
    if (have_csv)
        gs_outfile_abort(&csv);
    if (wrote_json)
        remove(json);
    gs_cmdbuf_release(&b);
    gs_frame_release(&fb);
    return cli_fail(st, &err);
}
