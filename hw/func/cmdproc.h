/*
 * The command processor (cmdproc.c): internal to hw/ (not installed).  The one reading of the
 * command stream (include/grecosim/cmd.h) that the functional interpreter (exec.c) and the
 * cycle-level model (hw/sim: sim.c's prepass, geometry.c's geometry box) share, so that both
 * check the same rules, hold the same registers and draw the same primitives by construction.
 */
#ifndef GRECOSIM_HW_CMDPROC_H
#define GRECOSIM_HW_CMDPROC_H

#include "grecosim/cmd.h"

/* ---- checking: the stream's rules (cmd.h), one command at a time ---- */
typedef struct gs_cmdcheck {
    int in_prim;  /* between BEGIN and END */
    int have_fb;  /* a VIEWPORT has come (there is a frame buffer) */
    int finished; /* FINISH has come */
} gs_cmdcheck;

void gs_cmdcheck_init(gs_cmdcheck *k);
/* Command idx of a stream: GS_OK, or GS_ERR_ARG "stream: command IDX: why" if the stream breaks
 * a rule there (k then says no more).  Call it for each command in order, then gs_cmdcheck_end. */
gs_status gs_cmdcheck_step(gs_cmdcheck *k, const gs_cmd *c, size_t idx, gs_err *err);
/* The stream ends after n commands: GS_ERR_ARG if it ends inside BEGIN/END. */
gs_status gs_cmdcheck_end(const gs_cmdcheck *k, size_t n, gs_err *err);

/* ---- frames: the frame buffer a VIEWPORT gives ---- */
/* have_fb 0 (the stream's first VIEWPORT): fb's arrays are reused, cleared, when their size and
 * formats match, else fb is released and a cleared w x h buffer allocated.  have_fb 1: fb is kept
 * as it is when its size is w x h, else replaced by a cleared one.  GS_ERR_RANGE (machine formats
 * out of range) or GS_ERR_NOMEM, "stream: command IDX: why". */
gs_status gs_cmdproc_frame(const gs_machine *m, gs_frame *fb, int have_fb, int w, int h, size_t idx, gs_err *err);

/* ---- registers, primitive assembly and the fan ---- */
/* What the processor hands on: a triangle of a clipped triangle's fan, snapped (v[0] the
 * polygon's first vertex, then two neighbours), or a clipped line, snapped.  ctx is
 * gs_cmdproc.ctx. */
typedef struct gs_cmdproc_emit {
    void (*tri)(void *ctx, const gs_hw_wvert v[3]);
    void (*line)(void *ctx, const gs_hw_wvert v[2]);
} gs_cmdproc_emit;

typedef struct gs_cmdproc {
    const gs_machine *m;
    gs_hw_state st;      /* registers: XFORM, NXFORM, VIEWPORT; two_sided mirrors the mode */
    unsigned mode;       /* MODE's GS_MODE_* flags */
    int lights;          /* MODE's light count */
    int prim;            /* gs_prim of the open primitive */
    uint64_t nvert;      /* vertices since BEGIN */
    gs_hw_cvert pend[4]; /* vertices waiting for their primitive (strips: the last two / one) */
    int npend;
    gs_cmdproc_emit emit;
    void *ctx;
    /* counts since gs_cmdproc_init */
    uint64_t vertices; /* VERTEX commands */
    uint64_t tris_in;  /* triangles assembled (a quad is two) */
    uint64_t lines;    /* lines assembled */
    uint64_t clipped;  /* triangles and lines the clipper cut and kept */
} gs_cmdproc;

/* Every register zero (cmd.h: the state at the start of a stream), counts zero. */
void gs_cmdproc_init(gs_cmdproc *p, const gs_machine *m, const gs_cmdproc_emit *emit, void *ctx);
/* Apply command c, which gs_cmdcheck_step has passed: load the registers (XFORM, NXFORM,
 * VIEWPORT, MODE), open or close a primitive (BEGIN, END), or transform a vertex (VERTEX: with
 * MODE lighting gs_hw_transform_light, else gs_hw_transform_colour) and assemble it; every
 * triangle completed is clipped, snapped and emitted as its fan, every line clipped, snapped
 * and emitted.  CLEAR, READBACK and FINISH change nothing here.  Returns 1 if c was a VERTEX
 * that completed a primitive (whatever the clipper left of it), else 0. */
int gs_cmdproc_apply(gs_cmdproc *p, const gs_cmd *c);

#endif
