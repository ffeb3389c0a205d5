/*
 * The cycle-level accelerator (hw/sim/): timed boxes joined by bounded FIFOs with latency, each
 * box calling the functional units of hw/func for its arithmetic, so the frame it leaves is the
 * frame gs_hw_execute leaves, bit for bit, while the cycle counts come from the machine file.
 *
 * Boxes (a stage may have several units):
 *   host      the host driver writing the command stream over the host bus into the host FIFO
 *             (stalls above the FIFO's high-water mark)
 *   geometry  the geometry engines: transform, lighting, clipping, projection (pipelined or parallel)
 *   setup     polygon setup: edge slopes, plane equations (triangles and lines)
 *   edge      the edge processor: spans of each row
 *   span      span processors, span processor i owning the columns x mod S = i
 *   image     image engines interleaved over pixels: z test, colour and z writes into banked
 *             frame-buffer memory with an open-row (page) model
 *   video     scan-out refresh, taking its share of memory cycles at the pixel clock
 *   readback  the colour and z buffers carried to the host over the readback bus
 * Each box counts busy cycles (working), stalled cycles (its output FIFO full), starved cycles
 * (its input empty while work remains upstream) and the items in and out.
 */
#ifndef GRECOSIM_SIM_H
#define GRECOSIM_SIM_H

#include <stdio.h>

#include "grecosim/cmd.h"

#define GS_SIM_MAX_STAGES 16
#define GS_SIM_NAME_MAX 32

typedef struct gs_stage_stats {
    char name[GS_SIM_NAME_MAX]; /* "host", "geometry", ... */
    int units;                  /* parallel units in the stage */
    uint64_t busy, stalled, starved; /* cycles, summed over the units */
    uint64_t items_in, items_out;    /* items consumed / produced (commands, vertices, triangles,
                                        spans, fragments, words, as the stage counts them) */
} gs_stage_stats;

typedef struct gs_sim_stats {
    char machine[GS_MACHINE_NAME_MAX];
    uint64_t cycles;             /* core clock cycles for the frame, readback included */
    double clock_hz;             /* core clock */
    double frame_s;              /* cycles / clock_hz */
    char bottleneck[GS_SIM_NAME_MAX]; /* the stage with the highest utilisation */
    size_t nstages;
    gs_stage_stats stage[GS_SIM_MAX_STAGES];
    double host_s;               /* host seconds the simulation took */
    double sim_cycles_per_s;     /* simulated cycles per host second */
    uint64_t primitives, pixels; /* primitives drawn, fragments written */
    uint64_t fb_bytes;           /* frame-buffer memory: colour + z planes, bytes */
    gs_exec_stats counts;        /* the functional counts, as gs_hw_execute gives them */
} gs_sim_stats;

/* Optional outputs while simulating; any field may be NULL / 0. */
typedef struct gs_sim_trace {
    FILE *vcd;            /* value-change dump: FIFO occupancies, box busy/stall states */
    FILE *csv;            /* counters sampled every csv_every cycles */
    uint64_t csv_every;
} gs_sim_trace;

/* Run a command stream on the machine; fb receives the frame (as gs_hw_execute would).  A box
 * that makes no progress for the machine's stall_cycles while work remains ends the run with
 * GS_ERR_RANGE "simulation stalled at cycle C: BOX waits on FIFO" (never a hang). */
gs_status gs_sim_run(const gs_machine *m, const gs_cmdbuf *b, gs_frame *fb, gs_sim_stats *stats,
                     const gs_sim_trace *trace, gs_err *err);

/* The renderer that encodes a mesh and simulates it, gs_render_sim, is in render.h. */

/* Profile outputs. */
gs_status gs_sim_write_json(const char *path, const gs_sim_stats *s, gs_err *err);
void gs_sim_print_table(FILE *f, const gs_sim_stats *s);

#endif
