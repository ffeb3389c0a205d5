/*
 * The command processor (cmdproc.h): stream checking, the register file, primitive assembly,
 * the triangle fan and frame preparation, written once for the functional interpreter
 * (exec.c) and the cycle-level model (hw/sim), so that fast == sim holds by construction for
 * the command layer.  The rules are cmd.h's; the order of the units is src/render/fast.c's.
 */
#include "cmdproc.h"

#include <string.h>

/* Lights the lighting unit may be told to run (VGX: up to 8, REFERENCES section 5): cmd.h. */
#define CMD_MAX_LIGHTS GS_MAX_LIGHTS
#define CMD_MODE_BITS (GS_MODE_TWO_SIDED | GS_MODE_DEPTH_TEST | GS_MODE_LIGHTING | GS_MODE_COLOUR_INDEX)

/* ---- checking ---- */

void gs_cmdcheck_init(gs_cmdcheck *k)
{
    memset(k, 0, sizeof *k);
}

/*
 * PURPOSE  The stream's rules at command idx (cmd.h, "Further rules").
 * INPUT    k: the state after the commands before; c, idx.
 * OUTPUT   k advanced; GS_OK, or GS_ERR_ARG "stream: command IDX: why".
 */
gs_status gs_cmdcheck_step(gs_cmdcheck *k, const gs_cmd *c, size_t idx, gs_err *err)
{
    if (k->finished)
        return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: %s after FINISH", idx, gs_cmd_name(c->op));
    if (k->in_prim && c->op != GS_CMD_VERTEX && c->op != GS_CMD_END) {
        if (c->op == GS_CMD_BEGIN)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: nested BEGIN", idx);
        if (c->op < 1 || c->op > GS_CMD_FINISH)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: unknown opcode %u", idx, (unsigned)c->op);
        return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: %s inside BEGIN/END", idx, gs_cmd_name(c->op));
    }
    switch (c->op) {
    case GS_CMD_XFORM:
        if (!gs_cmd_finite(c))
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: XFORM: non-finite matrix entry", idx);
        return GS_OK;
    case GS_CMD_NXFORM:
        if (!gs_cmd_finite(c))
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: NXFORM: non-finite matrix entry", idx);
        return GS_OK;
    case GS_CMD_VIEWPORT:
        if (c->i[0] < 1 || c->i[1] < 1 || c->i[0] > GS_HW_MAX_VIEWPORT || c->i[1] > GS_HW_MAX_VIEWPORT)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: VIEWPORT: size %dx%d out of range (1..%d a side)",
                              idx, (int)c->i[0], (int)c->i[1], GS_HW_MAX_VIEWPORT);
        if (!gs_cmd_finite(c))
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: VIEWPORT: non-finite scale or offset", idx);
        k->have_fb = 1;
        return GS_OK;
    case GS_CMD_MODE:
        if ((uint32_t)c->i[0] & ~(uint32_t)CMD_MODE_BITS)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: MODE: unknown flag bits 0x%x", idx,
                              (unsigned)((uint32_t)c->i[0] & ~(uint32_t)CMD_MODE_BITS));
        if (((uint32_t)c->i[0] & GS_MODE_LIGHTING) && ((uint32_t)c->i[0] & GS_MODE_COLOUR_INDEX))
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: MODE: lighting and colour index together", idx);
        if (c->i[1] < 0 || c->i[1] > CMD_MAX_LIGHTS)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: MODE: %d lights (0..%d)", idx, (int)c->i[1],
                              CMD_MAX_LIGHTS);
        return GS_OK;
    case GS_CMD_CLEAR:
        if (!k->have_fb)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: CLEAR before any VIEWPORT", idx);
        return GS_OK;
    case GS_CMD_BEGIN:
        if (c->i[0] < GS_PRIM_TRIANGLES || c->i[0] > GS_PRIM_LINESTRIP)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: BEGIN: unknown primitive %d", idx, (int)c->i[0]);
        if (!k->have_fb)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: BEGIN before any VIEWPORT", idx);
        k->in_prim = 1;
        return GS_OK;
    case GS_CMD_VERTEX:
        if (!k->in_prim)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: VERTEX outside BEGIN/END", idx);
        if (!gs_cmd_finite(c))
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: VERTEX: non-finite position, normal or colour",
                              idx);
        return GS_OK;
    case GS_CMD_END:
        if (!k->in_prim)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: END outside BEGIN/END", idx);
        k->in_prim = 0;
        return GS_OK;
    case GS_CMD_READBACK:
        if (!k->have_fb)
            return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: READBACK before any VIEWPORT", idx);
        return GS_OK;
    case GS_CMD_FINISH:
        k->finished = 1;
        return GS_OK;
    default:
        return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: unknown opcode %u", idx, (unsigned)c->op);
    }
}

gs_status gs_cmdcheck_end(const gs_cmdcheck *k, size_t n, gs_err *err)
{
    if (k->in_prim)
        return gs_err_set(err, GS_ERR_ARG, "stream: command %zu: the stream ends inside BEGIN/END", n);
    return GS_OK;
}

/* ---- frames ---- */

gs_status gs_cmdproc_frame(const gs_machine *m, gs_frame *fb, int have_fb, int w, int h, size_t idx, gs_err *err)
{
    gs_status rc;
    if (have_fb && fb->width == w && fb->height == h)
        return GS_OK;
    if (!have_fb && fb->z && fb->rgb && fb->width == w && fb->height == h && fb->z_bits == m->z_bits &&
        fb->colour_bits == m->colour_bits) {
        gs_frame_clear(fb);
        return GS_OK;
    }
    gs_frame_release(fb);
    rc = gs_frame_alloc(fb, w, h, m);
    if (rc == GS_ERR_RANGE)
        return gs_err_set(err, rc, "stream: command %zu: machine formats out of range (z %d bits, colour %d bits)", idx,
                          m->z_bits, m->colour_bits);
    if (rc != GS_OK)
        return gs_err_set(err, rc, "stream: command %zu: cannot allocate a %dx%d frame buffer", idx, w, h);
    return GS_OK;
}

/* ---- the fan and lines ---- */

/* A triangle assembled: clipped (gs_hw_clip_triangle), the polygon snapped, emitted as the fan
 * (p0, pi, pi+1). */
static void triangle(gs_cmdproc *p, const gs_hw_cvert *a, const gs_hw_cvert *b, const gs_hw_cvert *d)
{
    gs_hw_cvert tri[3], poly[9];
    gs_hw_wvert w[9], fan[3];
    int np, i;
    tri[0] = *a;
    tri[1] = *b;
    tri[2] = *d;
    p->tris_in++;
    np = gs_hw_clip_triangle(&p->st, tri, poly);
    if (np < 3)
        return;
    if (np != 3 || memcmp(poly, tri, sizeof tri) != 0)
        p->clipped++;
    for (i = 0; i < np; i++)
        if (p->st.colour_index)
            gs_hw_snap_index(p->m, &poly[i], &w[i]);
        else
            gs_hw_snap(p->m, &poly[i], &w[i]);
    fan[0] = w[0];
    for (i = 1; i + 1 < np; i++) {
        fan[1] = w[i];
        fan[2] = w[i + 1];
        p->emit.tri(p->ctx, fan);
    }
}

/* A line assembled: clipped in float (gs_hw_clip_line), both ends snapped, emitted. */
static void line(gs_cmdproc *p, const gs_hw_cvert *a, const gs_hw_cvert *b)
{
    gs_hw_cvert seg[2], orig[2];
    gs_hw_wvert w[2];
    int i;
    seg[0] = orig[0] = *a;
    seg[1] = orig[1] = *b;
    p->lines++;
    if (!gs_hw_clip_line(seg))
        return;
    if (memcmp(seg, orig, sizeof seg) != 0)
        p->clipped++;
    for (i = 0; i < 2; i++)
        if (p->st.colour_index)
            gs_hw_snap_index(p->m, &seg[i], &w[i]);
        else
            gs_hw_snap(p->m, &seg[i], &w[i]);
    p->emit.line(p->ctx, w);
}

/* ---- primitive assembly ---- */

/* A vertex transformed and assembled (cmd.h's primitive table); returns 1 if it completed a
 * primitive. */
static int vertex(gs_cmdproc *p, const gs_cmd *c)
{
    gs_hw_cvert v;
    uint64_t i;
    int drew = 0;
    if (p->mode & GS_MODE_LIGHTING)
        gs_hw_transform_light(&p->st, &c->f[0], &c->f[3], &v);
    else if (p->mode & GS_MODE_COLOUR_INDEX)
        gs_hw_transform_index(&p->st, &c->f[0], c->f[3], &v);
    else
        gs_hw_transform_colour(&p->st, &c->f[0], &c->f[3], &v);
    p->vertices++;
    i = p->nvert++;
    switch (p->prim) {
    case GS_PRIM_TRIANGLES:
        p->pend[p->npend++] = v;
        if (p->npend == 3) {
            triangle(p, &p->pend[0], &p->pend[1], &p->pend[2]);
            p->npend = 0;
            drew = 1;
        }
        break;
    case GS_PRIM_QUADS:
        p->pend[p->npend++] = v;
        if (p->npend == 4) {
            triangle(p, &p->pend[0], &p->pend[1], &p->pend[2]);
            triangle(p, &p->pend[0], &p->pend[2], &p->pend[3]);
            p->npend = 0;
            drew = 1;
        }
        break;
    case GS_PRIM_TRISTRIP:
        /* pend[0] = v(i-2), pend[1] = v(i-1); triangle i-2 is (v(i-2), v(i-1), v(i)) when i-2 is
         * even, (v(i-1), v(i-2), v(i)) when odd: every triangle keeps the first's winding */
        if (i >= 2) {
            if (((i - 2) & 1) == 0)
                triangle(p, &p->pend[0], &p->pend[1], &v);
            else
                triangle(p, &p->pend[1], &p->pend[0], &v);
            drew = 1;
        }
        if (i >= 1) {
            p->pend[0] = p->pend[1];
            p->pend[1] = v;
        } else {
            p->pend[1] = v;
        }
        break;
    case GS_PRIM_LINES:
        p->pend[p->npend++] = v;
        if (p->npend == 2) {
            line(p, &p->pend[0], &p->pend[1]);
            p->npend = 0;
            drew = 1;
        }
        break;
    default: /* GS_PRIM_LINESTRIP */
        if (i >= 1) {
            line(p, &p->pend[0], &v);
            drew = 1;
        }
        p->pend[0] = v;
        break;
    }
    return drew;
}

/* ---- registers ---- */

void gs_cmdproc_init(gs_cmdproc *p, const gs_machine *m, const gs_cmdproc_emit *emit, void *ctx)
{
    memset(p, 0, sizeof *p);
    p->m = m;
    p->emit = *emit;
    p->ctx = ctx;
}

int gs_cmdproc_apply(gs_cmdproc *p, const gs_cmd *c)
{
    int r, k;
    switch (c->op) {
    case GS_CMD_XFORM:
        for (r = 0; r < 3; r++)
            for (k = 0; k < 4; k++)
                p->st.xform[r][k] = c->f[4 * r + k];
        return 0;
    case GS_CMD_NXFORM:
        for (r = 0; r < 3; r++)
            for (k = 0; k < 3; k++)
                p->st.nxform[r][k] = c->f[3 * r + k];
        return 0;
    case GS_CMD_VIEWPORT:
        p->st.width = c->i[0];
        p->st.height = c->i[1];
        for (k = 0; k < 3; k++) {
            p->st.vp_scale[k] = c->f[k];
            p->st.vp_off[k] = c->f[3 + k];
        }
        return 0;
    case GS_CMD_MODE:
        p->mode = (unsigned)c->i[0];
        p->lights = c->i[1];
        p->st.two_sided = (p->mode & GS_MODE_TWO_SIDED) != 0;
        p->st.colour_index = (p->mode & GS_MODE_COLOUR_INDEX) != 0;
        return 0;
    case GS_CMD_BEGIN:
        p->prim = c->i[0];
        p->nvert = 0;
        p->npend = 0;
        return 0;
    case GS_CMD_VERTEX:
        return vertex(p, c);
    case GS_CMD_END:
        p->npend = 0; /* incomplete trailing vertices are dropped */
        return 0;
    default: /* CLEAR, READBACK, FINISH: the frame buffer's business */
        return 0;
    }
}
