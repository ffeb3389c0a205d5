/*
 * Machine description: the formats and the timing of one accelerator, read from a plain-text ini
 * file under hw/machines/ (hw/machines/default.ini lists every key with its unit, range and
 * default; the cycle-level model of hw/sim/ reads the timing, the functional units the formats).
 *
 * File format: '#' or ';' start a comment; "[section]" headers; "key = value" lines.
 * Unknown sections or keys, out-of-range values and inconsistent combinations (a host FIFO
 * high-water mark above its depth, say) are GS_ERR_PARSE "FILE:LINE: why".
 *
 * FIFOs: each box's section gives the depth and latency of the FIFO the box *writes* ([host]:
 * the host-interface FIFO the geometry engines read, [geometry]: geometry -> setup, [setup]:
 * setup -> edge, [edge]: the span bus every span processor reads, [span]: each image engine's
 * input FIFO).  An item pushed at cycle t can be popped from cycle t + latency.
 */
#ifndef GRECOSIM_MACHINE_H
#define GRECOSIM_MACHINE_H

#include "grecosim/common.h"

#define GS_MACHINE_NAME_MAX 64

/* Geometry subsystem organisation ([geometry] mode). */
#define GS_GEO_PIPELINED 0 /* the engines in series, each doing a share of every item (GT, GTX) */
#define GS_GEO_PARALLEL 1  /* each engine takes whole items in turn, output kept in order (VGX) */

/* Largest colour table ([colourtable] entries). */
#define GS_COLOURTABLE_MAX 4096

typedef struct gs_machine {
    char name[GS_MACHINE_NAME_MAX]; /* [machine] name */
    double clock_hz;                /* [machine] core clock of the cycle-level model, Hz */
    int stall_cycles;               /* [machine] cycles with no box progressing that end a run as stalled */
    /* [framebuffer] */
    int z_bits;      /* depth bits per pixel, 16..32 */
    int colour_bits; /* bits per colour channel, 4..12 */
    /* [raster] */
    int subpixel_bits;    /* fractional bits of window x,y after viewport snapping, 0..8 */
    int z_frac_bits;      /* fractional bits carried by the depth iterator below the z LSB, 0..16 */
    int colour_frac_bits; /* fractional bits carried by the colour iterator, 0..16 */

    struct {
        double bus_words_per_cycle; /* 64-bit host-bus words per core cycle */
        double bus_bytes_per_s;     /* > 0: the bus rate in bytes/s instead (words/cycle derived) */
        int fifo_depth;             /* host-interface FIFO, 64-bit entries */
        int fifo_high_water;        /* the host stalls while more entries than this are queued */
        int latency;                /* cycles from a host write to the word being readable */
    } host;
    struct {
        int engines;           /* geometry engines */
        int mode;              /* GS_GEO_PIPELINED or GS_GEO_PARALLEL */
        int cycles_per_vertex; /* engine cycles to transform (and project) one vertex */
        int cycles_per_light;  /* extra engine cycles per vertex per light, lighting on */
        int cycles_per_state;  /* engine cycles per state command (matrix, viewport, mode, ...) */
        int cycles_clip_test;  /* engine cycles per primitive for the clip test */
        int cycles_clipped;    /* extra engine cycles for a primitive that is actually clipped */
        int fifo_depth;        /* geometry -> setup FIFO, primitives */
        int latency;           /* its latency, cycles */
    } geometry;
    struct {
        int cycles_per_triangle; /* polygon setup of one triangle (kept or rejected) */
        int cycles_per_line;     /* setup of one line */
        int fifo_depth;          /* setup -> edge FIFO, primitives */
        int latency;
    } setup;
    struct {
        int cycles_per_triangle; /* edge processor start-up per triangle */
        int cycles_per_span;     /* per span (covered row) it emits */
        int fifo_depth;          /* the span bus to the span processors, spans */
        int latency;
    } edge;
    struct {
        int processors;       /* S span processors; processor i owns the columns x mod S = i */
        int cycles_per_span;  /* per span received (every processor receives every span) */
        int cycles_per_pixel; /* per pixel of its own columns */
        int fifo_depth;       /* each image engine's input FIFO, fragments */
        int latency;
    } span;
    struct {
        int engines_per_span;       /* M image engines per span processor: engine (x mod S, y mod M) */
        int cycles_z_read;          /* memory cycles per access word of the z read (depth test on) */
        int cycles_z_write;         /* per access word of the z write */
        int cycles_colour_write;    /* per access word of the colour write */
        int mem_bits;               /* memory width: bits per access word */
        int page_pixels;            /* pixels per open row (page) of an engine's memory, a power of 2 */
        int cycles_page_miss;       /* extra cycles to open another row */
        int banks;                  /* banks per engine, each with its own open row, a power of 2 */
        int clear_pixels_per_cycle; /* pixels (colour and z) a CLEAR fills per cycle (block write) */
    } image;
    struct {
        double pixel_clock_hz;       /* video pixel clock, Hz */
        int h_total, v_total;        /* pixels per line and lines per frame, blanking included */
        int v_active;                /* displayed lines (those that reload the VRAM shift registers) */
        int refresh_cycles_per_line; /* memory cycles each displayed line takes from every engine */
    } video;
    struct {
        int bus_bytes;       /* bytes per readback transfer */
        double bus_clock_hz; /* transfers per second; 0: readback takes no time */
    } readback;
    struct {
        int index_bits;                /* bits of the colour index the colour-index mode writes, 8..24; a
                                          frame holds min(index_bits, 3 colour_bits) of them
                                          (gs_hw_index_bits), packed low bits first into R, G, B */
        int setup_cycles_per_triangle; /* polygon setup of one triangle in colour-index mode (flat: the
                                          depth plane only, no colour planes) */
    } colourindex;
    struct {
        int entries; /* colour table entries (RAMDAC look-up), 2..4096 */
        int gamma;   /* gamma x 1000 of the 8 -> 8 bit map per channel (1000: linear) */
    } colourtable;
} gs_machine;

/* The built-in default (the same values as hw/machines/default.ini). */
void gs_machine_default(gs_machine *m);
/* Parse a machine file; on error *m is left as gs_machine_default. */
gs_status gs_machine_load(gs_machine *m, const char *path, gs_err *err);
/* Host-bus words per core cycle: bus_words_per_cycle, or bus_bytes_per_s / 8 / clock_hz. */
double gs_machine_host_words_per_cycle(const gs_machine *m);

/*
 * The colour table and RAMDAC (hw/func/ramdac.c): frame-buffer colour codes index the table
 * (entries of 8-bit R, G, B), the result goes through an 8 -> 8 bit gamma map per channel: the
 * picture the display (and the preview window) shows.  An RGB frame looks each channel up
 * separately (code c of colour_bits bits -> entry round(c (entries - 1) / (2^colour_bits - 1))).
 */
typedef struct gs_colourtable {
    int entries;                        /* used entries, 2..GS_COLOURTABLE_MAX */
    uint8_t map[GS_COLOURTABLE_MAX][3]; /* entry -> 8-bit R, G, B */
    uint8_t gamma[3][256];              /* per channel, 8 -> 8 bits */
} gs_colourtable;

/* The machine's table: a linear ramp over its entries and its gamma map. */
void gs_colourtable_init(gs_colourtable *t, const gs_machine *m);
/* Load one entry (entry < t->entries; others ignored). */
void gs_colourtable_set(gs_colourtable *t, int entry, uint8_t r, uint8_t g, uint8_t b);
/* What the display shows of a colour code of a colour_bits-bit channel ch (0 R, 1 G, 2 B). */
uint8_t gs_colourtable_lookup(const gs_colourtable *t, int colour_bits, int ch, unsigned code);
/* The colour buffer through the table and gamma: 3*width*height bytes, R,G,B per pixel, top row
 * first (the buffer's row height-1 first), into out (the caller's array). */
struct gs_frame;
void gs_colourtable_image(const gs_colourtable *t, const struct gs_frame *fb, uint8_t *out);

#endif
