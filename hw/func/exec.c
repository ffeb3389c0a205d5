/*
 * The functional interpreter of the command stream (include/grecosim/cmd.h): the definition of
 * what a stream draws.  The cycle-level model (hw/sim/) must leave the same buffers bit for bit.
 *
 * Registers and their reset values.  At the start of a stream every register is zero: xform,
 * nxform, vp_scale, vp_off zero matrices / vectors, mode 0 (no depth test, no lighting, one-sided),
 * lights 0, and there is no frame buffer.
 *   VIEWPORT   width, height (1..GS_HW_MAX_VIEWPORT), vp_scale, vp_off.  The first VIEWPORT of a
 *              stream gives a cleared width x height frame buffer in the machine's formats; a later
 *              one of a different size replaces it by a cleared one; one of the same size keeps
 *              the buffer's contents (as a register write on the hardware would).
 *   XFORM, NXFORM, MODE   load the registers.  MODE's flags must be GS_MODE_* bits and its light
 *              count 0..GS_MAX_LIGHTS (the lighting unit's encoding does not depend on it; the
 *              cycle model times it).
 *   CLEAR      colour codes 0, depth codes 2^z_bits - 1.
 *   BEGIN p .. END   a primitive of type p; between them only VERTEX commands may come (as
 *              between glBegin and glEnd), so every vertex of a primitive sees the same state.
 *   VERTEX     transformed at once: gs_hw_transform_light with MODE lighting on (f[3..5] the
 *              normal), gs_hw_transform_colour with it off (f[3..5] the colour).
 *   READBACK   no effect on the buffers (the host reads them; the cycle model times it).
 *   FINISH     the end of the frame: nothing may follow it.  A stream may also simply end.
 * Triangles: gs_hw_clip_triangle, then the clipped polygon's fan (p0, pi, pi+1), each through
 * gs_hw_snap, gs_hw_setup (two-sided from MODE) and per row gs_hw_edge_span and, with the depth
 * test on, gs_hw_raster_span (z test LESS and write); with it off the colour is written to every
 * covered pixel and z is left alone.  This is the order of src/render/fast.c.
 * Lines: both ends clipped to depth [0,1] and the x/y guard band (parametrically in float,
 * from the inside end towards the outside one, the clipped coordinate set exactly to the plane),
 * snapped, gs_hw_line_setup and gs_hw_line_pixel (which clip to the viewport), then the same z
 * test and write as triangles (or the colour write alone with the depth test off).
 *
 * The checking, the registers, the primitive assembly, the fan and the frame a VIEWPORT gives
 * are the command processor's (cmdproc.c), which the cycle-level model's prepass and geometry box
 * share; this file adds what the functional units do with its triangles and lines.
 *
 * Errors: GS_ERR_ARG "stream: command N: why" (N counts from 0, the index in the buffer), for a
 * vertex or END outside BEGIN/END, a non-VERTEX command inside, a stream ending inside, an
 * unknown opcode, primitive or mode flag, drawing or clearing before any VIEWPORT, a viewport
 * size out of range, a non-finite float in the payload, a command after FINISH.  On an error the
 * buffer keeps what was drawn before the bad command.
 */
#include "grecosim/cmd.h"

#include "cmdproc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct exec_ctx {
    const gs_machine *m;
    gs_frame *fb;
    gs_cmdcheck chk; /* the stream's rules */
    gs_cmdproc p;    /* registers and primitive assembly; emits to emit_tri / emit_line */
    int have_fb;     /* a VIEWPORT has given the frame buffer */
    uint64_t cmds, tris_setup, fragments, writes;
} exec_ctx;

/* ---- image writes ---- */

/* Depth test off: the colour of covered pixels x0..x1 of row y written unconditionally, z left
 * alone; the codes are gs_hw_frag's.  Returns the pixels written. */
static uint64_t raster_span_nodepth(const gs_machine *m, const gs_hw_tri *t, int y, int x0, int x1, gs_frame *fb)
{
    uint64_t written = 0;
    int x;
    if (y < 0 || y >= fb->height)
        return 0;
    if (x0 < 0)
        x0 = 0;
    if (x1 > fb->width - 1)
        x1 = fb->width - 1;
    for (x = x0; x <= x1; x++) {
        uint32_t z;
        uint16_t *c = fb->rgb + 3 * ((size_t)y * (size_t)fb->width + (size_t)x);
        gs_hw_frag(m, t, x, y, &z, c);
        written++;
    }
    return written;
}

/* One fragment of a line: z test and write, or the colour alone with the depth test off. */
static int write_pixel(exec_ctx *c, int x, int y, uint32_t z, const uint16_t rgb[3])
{
    gs_frame *fb = c->fb;
    if (c->p.mode & GS_MODE_DEPTH_TEST)
        return gs_hw_zwrite(fb, x, y, z, rgb);
    if (x < 0 || y < 0 || x >= fb->width || y >= fb->height)
        return 0;
    memcpy(fb->rgb + 3 * ((size_t)y * (size_t)fb->width + (size_t)x), rgb, 3 * sizeof *rgb);
    return 1;
}

/* ---- what the command processor emits ---- */

/* A triangle of a fan: set up (two-sided from MODE), then per row the covered span, z-tested and
 * written (src/render/fast.c's order). */
static void emit_tri(void *ctx, const gs_hw_wvert v[3])
{
    exec_ctx *c = ctx;
    gs_hw_tri t;
    int y, x0, x1;
    if (!gs_hw_setup(c->m, &c->p.st, v, &t))
        return;
    c->tris_setup++;
    for (y = t.ymin; y <= t.ymax; y++) {
        if (!gs_hw_edge_span(&t, y, &x0, &x1))
            continue;
        c->fragments += (uint64_t)(x1 - x0 + 1);
        if (c->p.mode & GS_MODE_DEPTH_TEST)
            c->writes += (uint64_t)gs_hw_raster_span(c->m, &t, y, x0, x1, c->fb);
        else
            c->writes += raster_span_nodepth(c->m, &t, y, x0, x1, c->fb);
    }
}

/* A clipped, snapped line: set up, then its pixels. */
static void emit_line(void *ctx, const gs_hw_wvert v[2])
{
    exec_ctx *c = ctx;
    gs_hw_line l;
    int k;
    if (!gs_hw_line_setup(c->m, &c->p.st, v, &l))
        return;
    for (k = 0; k < l.n; k++) {
        int x, y;
        uint32_t z;
        uint16_t rgb[3];
        if (!gs_hw_line_pixel(c->m, &l, k, &x, &y, &z, rgb))
            continue;
        c->fragments++;
        c->writes += (uint64_t)write_pixel(c, x, y, z, rgb);
    }
}

/* ---- the interpreter ---- */

/* Execute one command (index idx): checked, the frame buffer's part (VIEWPORT, CLEAR), then the
 * command processor's. */
static gs_status step(exec_ctx *c, const gs_cmd *cmd, size_t idx, gs_err *err)
{
    gs_status rc = gs_cmdcheck_step(&c->chk, cmd, idx, err);
    if (rc != GS_OK)
        return rc;
    if (cmd->op == GS_CMD_VIEWPORT) {
        rc = gs_cmdproc_frame(c->m, c->fb, c->have_fb, cmd->i[0], cmd->i[1], idx, err);
        if (rc != GS_OK)
            return rc;
        c->have_fb = 1;
    } else if (cmd->op == GS_CMD_CLEAR) {
        gs_frame_clear(c->fb);
    }
    gs_cmdproc_apply(&c->p, cmd);
    return GS_OK;
}

/*
 * PURPOSE  Run a command stream on the functional units (see the file comment for the semantics).
 * INPUT    m: machine formats; b: the stream; fb: zero-initialised or a frame from an earlier
 *          call (its arrays are reused when the first VIEWPORT's size and the formats match).
 * OUTPUT   fb: the frame (the caller frees it with gs_frame_release); a stream without a
 *          VIEWPORT leaves it empty.  stats (may be NULL): cmds executed, vertices, tris_in
 *          triangles assembled, tris_setup triangles set up (after clipping and fanning), lines
 *          assembled, fragments (covered pixels of triangles, viewport pixels of lines), writes
 *          (fragments written).  GS_ERR_ARG for a malformed stream, GS_ERR_RANGE for machine
 *          formats out of range, GS_ERR_NOMEM.
 */
gs_status gs_hw_execute(const gs_machine *m, const gs_cmdbuf *b, gs_frame *fb, gs_exec_stats *stats, gs_err *err)
{
    static const gs_cmdproc_emit emit = {emit_tri, emit_line};
    exec_ctx c;
    gs_status rc = GS_OK;
    size_t i;

    memset(&c, 0, sizeof c);
    c.m = m;
    c.fb = fb;
    gs_cmdcheck_init(&c.chk);
    gs_cmdproc_init(&c.p, m, &emit, &c);
    for (i = 0; i < b->n; i++) {
        rc = step(&c, &b->cmd[i], i, err);
        if (rc != GS_OK)
            break;
        c.cmds++;
    }
    if (rc == GS_OK)
        rc = gs_cmdcheck_end(&c.chk, b->n, err);
    if (!c.have_fb)
        gs_frame_release(fb);
    if (stats) {
        stats->cmds = c.cmds;
        stats->vertices = c.p.vertices;
        stats->tris_in = c.p.tris_in;
        stats->tris_setup = c.tris_setup;
        stats->lines = c.p.lines;
        stats->fragments = c.fragments;
        stats->writes = c.writes;
    }
    return rc;
}
