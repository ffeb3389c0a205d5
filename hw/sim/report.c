/*
 * Profile outputs of a run: the per-stage table and the JSON document.
 * Utilisation of a stage = busy / (cycles * units); the bottleneck is the stage where it is
 * highest.
 */
#include "grecosim/file.h"
#include "grecosim/sim.h"

#include <stdio.h>
#include <string.h>

static double util(const gs_sim_stats *s, const gs_stage_stats *g)
{
    return s->cycles && g->units ? (double)g->busy / ((double)s->cycles * (double)g->units) : 0.0;
}

/* JSON string body: the names here are plain, but quote and backslash are escaped anyway. */
static void json_str(FILE *f, const char *str)
{
    fputc('"', f);
    for (; *str; str++) {
        if (*str == '"' || *str == '\\')
            fputc('\\', f);
        if ((unsigned char)*str >= 0x20)
            fputc(*str, f);
    }
    fputc('"', f);
}

/*
 * PURPOSE  Write the profile as JSON (atomically: a failed write leaves no file).
 * OUTPUT   {"machine", "cycles", "clock_hz", "frame_s", "bottleneck", "primitives", "pixels",
 *          "fb_bytes", "host_s", "sim_cycles_per_s", "stages": [{"name", "units", "busy",
 *          "stalled", "starved", "items_in", "items_out", "utilisation"}, ...]}
 */
gs_status gs_sim_write_json(const char *path, const gs_sim_stats *s, gs_err *err)
{
    gs_outfile o;
    gs_status st = gs_outfile_open(&o, path, err);
    size_t k;
    if (st)
        return st;
    fputs("{\"machine\": ", o.f);
    json_str(o.f, s->machine);
    fprintf(o.f, ", \"cycles\": %llu, \"clock_hz\": %.9g, \"frame_s\": %.9g, \"bottleneck\": ",
            (unsigned long long)s->cycles, s->clock_hz, s->frame_s);
    json_str(o.f, s->bottleneck);
    fprintf(o.f,
            ", \"primitives\": %llu, \"pixels\": %llu, \"fb_bytes\": %llu, \"host_s\": %.6g, "
            "\"sim_cycles_per_s\": %.6g,\n \"stages\": [",
            (unsigned long long)s->primitives, (unsigned long long)s->pixels, (unsigned long long)s->fb_bytes,
            s->host_s, s->sim_cycles_per_s);
    for (k = 0; k < s->nstages; k++) {
        const gs_stage_stats *g = &s->stage[k];
        fprintf(o.f, "%s\n  {\"name\": ", k ? "," : "");
        json_str(o.f, g->name);
        fprintf(o.f,
                ", \"units\": %d, \"busy\": %llu, \"stalled\": %llu, \"starved\": %llu, \"items_in\": %llu, "
                "\"items_out\": %llu, \"utilisation\": %.6f}",
                g->units, (unsigned long long)g->busy, (unsigned long long)g->stalled, (unsigned long long)g->starved,
                (unsigned long long)g->items_in, (unsigned long long)g->items_out, util(s, g));
    }
    fputs("\n ]}\n", o.f);
    return gs_outfile_commit(&o, err);
}

/* The per-stage table: cycles summed over a stage's units, utilisation in percent. */
void gs_sim_print_table(FILE *f, const gs_sim_stats *s)
{
    size_t k;
    fprintf(f, "%-10s %5s %13s %13s %13s %7s %12s %12s\n", "stage", "units", "busy", "stalled", "starved", "util%",
            "items_in", "items_out");
    for (k = 0; k < s->nstages; k++) {
        const gs_stage_stats *g = &s->stage[k];
        fprintf(f, "%-10s %5d %13llu %13llu %13llu %7.2f %12llu %12llu\n", g->name, g->units,
                (unsigned long long)g->busy, (unsigned long long)g->stalled, (unsigned long long)g->starved,
                100.0 * util(s, g), (unsigned long long)g->items_in, (unsigned long long)g->items_out);
    }
    fprintf(f, "machine %s: %llu cycles = %.6g s at %.6g Hz; %llu primitives, %llu pixels written; bottleneck %s\n",
            s->machine, (unsigned long long)s->cycles, s->frame_s, s->clock_hz, (unsigned long long)s->primitives,
            (unsigned long long)s->pixels, s->bottleneck[0] ? s->bottleneck : "-");
    fprintf(f, "simulator: %.3f s host time, %.3g cycles per host second\n", s->host_s, s->sim_cycles_per_s);
}
