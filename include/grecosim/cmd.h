/*
 * The command stream: what the host driver writes into the accelerator's host-interface FIFO,
 * and what a trace file holds.  State writes (matrices, viewport, modes, clear, readback) travel
 * in the same stream as vertex data, each command tagged with its opcode, so a state change
 * needs no pipeline flush: it flows down behind the vertices before it (as on HP's and SGI's
 * accelerators).
 *
 * Semantics (the functional interpreter gs_hw_execute defines them; the cycle-level model must
 * produce identical buffers):
 *   XFORM, NXFORM, VIEWPORT, MODE   load gs_hw_state fields / the mode register
 *   CLEAR                           colour codes 0, depth codes all ones (2^z_bits - 1)
 *   BEGIN prim ... VERTEX ... END   primitives, assembled from the vertices in order:
 *       TRIANGLES  v0 v1 v2 | v3 v4 v5 | ...
 *       TRISTRIP   (v0 v1 v2), (v2 v1 v3), (v2 v3 v4), ... (every triangle keeps the first's winding)
 *       QUADS      v0 v1 v2 v3 -> triangles (v0 v1 v2), (v0 v2 v3)
 *       LINES      v0 v1 | v2 v3 | ...       LINESTRIP  (v0 v1), (v1 v2), ...
 *     incomplete trailing vertices are ignored at END.
 *   READBACK                        the host reads the colour and z buffers (timed by the cycle model)
 *   FINISH                          end of the frame
 * A vertex carries its object position (metres) and either its normal (MODE lighting on: the
 * geometry engine encodes it, gs_hw_transform_light), its colour index (MODE colour index:
 * gs_hw_transform_index) or its colour in [0,1] (otherwise).
 *
 * Further rules (checked by the command processor, hw/func/cmdproc.c, for both gs_hw_execute and
 * the cycle-level model):
 *   - every register starts at zero (mode 0, lights 0) and there is no frame buffer;
 *   - the first VIEWPORT gives a cleared buffer of its size (reusing the caller's arrays when they
 *     match); a later VIEWPORT of another size gives a new cleared buffer, of the same size keeps
 *     what is drawn; a stream with no VIEWPORT leaves the frame empty;
 *   - errors: a vertex outside BEGIN/END, END outside it, a nested BEGIN, any command but VERTEX
 *     and END inside BEGIN/END (every vertex of a primitive sees the same state), the stream ending
 *     inside BEGIN/END, a command after FINISH, drawing, CLEAR or READBACK before VIEWPORT, unknown
 *     opcodes, primitives or MODE bits, lights outside 0..GS_MAX_LIGHTS, a viewport outside
 *     1..GS_HW_MAX_VIEWPORT, non-finite payload; the message is "stream: command N: why" with N the
 *     0-based index (b->n for a stream that ends inside BEGIN/END);
 *   - lines are clipped in float to depth 0..1 and to the x/y guard band, then the setup trims the
 *     pixel run to the viewport.
 */
#ifndef GRECOSIM_CMD_H
#define GRECOSIM_CMD_H

#include "grecosim/common.h"
#include "grecosim/hw.h"
#include "grecosim/machine.h"

typedef enum gs_prim {
    GS_PRIM_TRIANGLES = 1,
    GS_PRIM_TRISTRIP = 2,
    GS_PRIM_QUADS = 3,
    GS_PRIM_LINES = 4,
    GS_PRIM_LINESTRIP = 5
} gs_prim;

typedef enum gs_cmd_op {
    GS_CMD_XFORM = 1,    /* f[0..11]: xform rows (3 x 4) */
    GS_CMD_NXFORM = 2,   /* f[0..8]: nxform rows (3 x 3) */
    GS_CMD_VIEWPORT = 3, /* i[0] width, i[1] height (pixels); f[0..2] vp_scale; f[3..5] vp_off */
    GS_CMD_MODE = 4,     /* i[0] GS_MODE_* flags; i[1] number of lights the lighting unit runs */
    GS_CMD_CLEAR = 5,
    GS_CMD_BEGIN = 6,    /* i[0] gs_prim */
    GS_CMD_VERTEX = 7,   /* f[0..2] position, m; f[3..5] normal (lighting on) or colour (off);
                            colour-index mode: f[3] the index */
    GS_CMD_END = 8,
    GS_CMD_READBACK = 9,
    GS_CMD_FINISH = 10
} gs_cmd_op;

#define GS_MODE_TWO_SIDED 1u  /* back-facing triangles show the negated normal */
#define GS_MODE_DEPTH_TEST 2u /* z test LESS and z write; off: colour written unconditionally */
#define GS_MODE_LIGHTING 4u   /* vertices carry normals, encoded by the lighting unit */
/* Perspective projection (gs_hw_state.perspective): the geometry engine forms homogeneous
 * coordinates with w = -screen z, the clipper clips them (near plane included) and divides. */
#define GS_MODE_PERSPECTIVE 0x100u
/* Colour-index mode: a vertex carries an integer index in f[3] (0 .. 2^24 - 1, exact in float);
 * triangles are drawn flat in their first vertex's index, packed into the colour planes low bits
 * first (gs_hw_snap_index), with no lighting and no two-sided complement.  Not with LIGHTING.
 * The cycle-level model costs setup at [colourindex] setup_cycles_per_triangle. */
#define GS_MODE_COLOUR_INDEX 8u
/* The GRECO frame: two-sided, depth-tested, normal-encoding lighting with one signed light per
 * axis (3 lights). */
#define GS_MODE_GRECO (GS_MODE_TWO_SIDED | GS_MODE_DEPTH_TEST | GS_MODE_LIGHTING)
#define GS_GRECO_LIGHTS 3
#define GS_MAX_LIGHTS 8 /* MODE's light count is 0..GS_MAX_LIGHTS */

typedef struct gs_cmd {
    uint32_t op;  /* gs_cmd_op */
    int32_t i[2]; /* integer payload, as the op says */
    float f[12];  /* float payload, as the op says */
} gs_cmd;

/* Payload of an opcode: how many of i[] and f[] it uses; returns 0 for an unknown opcode. */
int gs_cmd_payload(uint32_t op, int *ni, int *nf);

/* The opcode's name ("VERTEX"; "?" if unknown), and 1 if every float of its payload is finite. */
const char *gs_cmd_name(uint32_t op);
int gs_cmd_finite(const gs_cmd *c);

/* 64-bit host-bus words a command occupies (one tag word plus its payload packed as 32-bit
 * values): what the host interface's transfer cost is counted in. */
unsigned gs_cmd_words(const gs_cmd *c);

typedef struct gs_cmdbuf {
    gs_cmd *cmd;  /* n commands, malloc'd, owned by the buffer */
    size_t n, cap;
} gs_cmdbuf;

void gs_cmdbuf_init(gs_cmdbuf *b);
void gs_cmdbuf_release(gs_cmdbuf *b);
gs_status gs_cmdbuf_push(gs_cmdbuf *b, const gs_cmd *c, gs_err *err);

/* The host driver that encodes a mesh into a stream lives above the hardware: driver.h. */

/* Functional interpreter: run the stream on the functional units into fb (allocated from the
 * VIEWPORT command and the machine's formats).  Errors for malformed streams (a vertex outside
 * BEGIN/END, no VIEWPORT before drawing, viewport over GS_HW_MAX_VIEWPORT, unknown opcode). */
typedef struct gs_exec_stats {
    uint64_t cmds, vertices, tris_in, tris_setup, lines, fragments, writes;
} gs_exec_stats;
gs_status gs_hw_execute(const gs_machine *m, const gs_cmdbuf *b, gs_frame *fb, gs_exec_stats *stats, gs_err *err);

/* Trace files (docs/hardware.md has the byte layout): write a stream, read one back.  A trace
 * that is truncated, has a bad magic/version, an unknown opcode or a count that does not match is
 * GS_ERR_PARSE "FILE: why (record N)". */
gs_status gs_trace_write(const char *path, const gs_cmdbuf *b, gs_err *err);
gs_status gs_trace_read(const char *path, gs_cmdbuf *b, gs_err *err);
/* Pixel work a stream asks for, counted before it runs: every CLEAR and READBACK its viewport's
 * pixels, a new frame buffer its pixels, every triangle and line the pixels of its window-space
 * bounding box within the viewport. */
double gs_cmd_pixel_work(const gs_cmdbuf *b);
/* Before replaying a trace read from path: GS_OK, or GS_ERR_RANGE "PATH: ... pixels of work
 * (limit ...)" above GS_TRACE_MAX_WORK (docs/limits.md).  gs_trace_read itself reads any stream
 * bit for bit. */
#define GS_TRACE_MAX_WORK 4e8
gs_status gs_trace_check_work(const char *path, const gs_cmdbuf *b, gs_err *err);

/* ---- lines (vectors) on the functional path ---- */
typedef struct gs_hw_line {
    int n;                 /* pixels the line covers */
    int x0, y0;            /* first pixel */
    int major_x;           /* 1: steps in x (|dx| >= |dy|), 0: steps in y */
    int step;              /* +1 or -1 along the major axis */
    int64_t minor0, dminor; /* minor coordinate of pixel k: (minor0 + k dminor) >> 32 (fixed 32.32) */
    int64_t z0, dz;        /* depth, fixed with z_frac_bits, at pixel k: z0 + k dz */
    int64_t c0[3], dc[3];  /* colour likewise with colour_frac_bits */
} gs_hw_line;
/* Set up the line v[0] -> v[1] (snapped): pixel centres along the major axis from the first
 * vertex up to but not including the last (half-open: a strip whose segments keep one major axis
 * and direction draws no pixel twice), trimmed to the viewport.  Returns 0 if it covers no pixel. */
int gs_hw_line_setup(const gs_machine *m, const gs_hw_state *st, const gs_hw_wvert v[2], gs_hw_line *l);
/* Pixel k (0 <= k < n) of the line: its coordinates, depth code and colour codes; returns 0 if
 * that pixel is outside the viewport. */
int gs_hw_line_pixel(const gs_machine *m, const gs_hw_line *l, int k, int *x, int *y, uint32_t *z, uint16_t rgb[3]);

#endif
