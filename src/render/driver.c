/*
 * The host driver: encode the GRECO frame of a mesh into the accelerator's command stream
 * (include/grecosim/cmd.h).  Replaying the stream with gs_hw_execute (or the cycle-level model)
 * gives bit for bit the buffers of gs_render_fast: the registers are gs_view_state's floats, and
 * each corner carries the float position and normal fast.c gives the geometry engine.
 */
#include "grecosim/driver.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* 1 and the float of each coordinate if all three are finite in float, else 0. */
static int to_float(gs_vec3 v, float f[3])
{
    const double c[3] = {v.x, v.y, v.z};
    int k;
    for (k = 0; k < 3; k++) {
        if (!(fabs(c[k]) <= FLT_MAX))
            return 0;
        f[k] = (float)c[k];
    }
    return 1;
}

static gs_status push(gs_cmdbuf *b, const gs_cmd *c, gs_err *err)
{
    return gs_cmdbuf_push(b, c, err);
}

static gs_status push_op(gs_cmdbuf *b, gs_cmd_op op, int32_t i0, int32_t i1, gs_err *err)
{
    gs_cmd c;
    memset(&c, 0, sizeof c);
    c.op = op;
    c.i[0] = i0;
    c.i[1] = i1;
    return push(b, &c, err);
}

/*
 * PURPOSE  Append the GRECO frame of mesh seen through v to b.
 * INPUT    mesh: triangles (smooth if mesh->nrm, else flat); v: the view (1..GS_HW_MAX_VIEWPORT
 *          pixels a side); b: an initialised buffer.
 * OUTPUT   b gains VIEWPORT, XFORM, NXFORM (gs_view_state), MODE GS_MODE_GRECO with
 *          GS_GRECO_LIGHTS lights, CLEAR, BEGIN TRIANGLES, three VERTEX per face in mesh order
 *          (position and vertex normal; for a flat mesh the face normal of gs_mesh_face_normal
 *          at all three corners), END, READBACK, FINISH.  Errors: GS_ERR_RANGE for a view size
 *          out of range or a coordinate beyond float range, GS_ERR_ARG for a face index out of
 *          range, GS_ERR_NOMEM; b is then as it was.
 * METHOD   fast.c lights a flat face once from its first corner and copies the colour to the
 *          three corners; the geometry engine's colour does not depend on the position nor the
 *          window position on the normal, so lighting each corner with the face normal gives
 *          the same bits.
 */
static gs_status encode(const gs_mesh *mesh, const struct gs_view *v, int faces, gs_cmdbuf *b, gs_err *err)
{
    const size_t n0 = b->n;
    gs_hw_state st;
    gs_cmd c;
    gs_status rc;
    size_t f;
    int r, k;

    if (v->width < 1 || v->height < 1 || v->width > GS_HW_MAX_VIEWPORT || v->height > GS_HW_MAX_VIEWPORT)
        return gs_err_set(err, GS_ERR_RANGE, "driver: view size %dx%d out of range (1..%d a side)", v->width, v->height,
                          GS_HW_MAX_VIEWPORT);
    gs_view_state(v, &st);

    memset(&c, 0, sizeof c);
    c.op = GS_CMD_VIEWPORT;
    c.i[0] = st.width;
    c.i[1] = st.height;
    for (k = 0; k < 3; k++) {
        c.f[k] = st.vp_scale[k];
        c.f[3 + k] = st.vp_off[k];
    }
    if ((rc = push(b, &c, err)) != GS_OK)
        goto fail;
    memset(&c, 0, sizeof c);
    c.op = GS_CMD_XFORM;
    for (r = 0; r < 3; r++)
        for (k = 0; k < 4; k++)
            c.f[4 * r + k] = st.xform[r][k];
    if ((rc = push(b, &c, err)) != GS_OK)
        goto fail;
    memset(&c, 0, sizeof c);
    c.op = GS_CMD_NXFORM;
    for (r = 0; r < 3; r++)
        for (k = 0; k < 3; k++)
            c.f[3 * r + k] = st.nxform[r][k];
    if ((rc = push(b, &c, err)) != GS_OK)
        goto fail;
    if (faces && mesh->nfaces > GS_FACE_ID_MAX)
        return gs_err_set(err, GS_ERR_RANGE, "driver: %zu faces, but a colour index names at most %lu", mesh->nfaces,
                          (unsigned long)GS_FACE_ID_MAX);
    if ((rc = push_op(b, GS_CMD_MODE, faces ? (int32_t)(GS_MODE_COLOUR_INDEX | GS_MODE_DEPTH_TEST) : (int32_t)GS_MODE_GRECO,
                      faces ? 0 : GS_GRECO_LIGHTS, err)) != GS_OK ||
        (rc = push_op(b, GS_CMD_CLEAR, 0, 0, err)) != GS_OK ||
        (rc = push_op(b, GS_CMD_BEGIN, GS_PRIM_TRIANGLES, 0, err)) != GS_OK)
        goto fail;

    for (f = 0; f < mesh->nfaces; f++) {
        const uint32_t *ix = mesh->tri[f];
        float fn[3];
        if (ix[0] >= mesh->nverts || ix[1] >= mesh->nverts || ix[2] >= mesh->nverts) {
            rc = gs_err_set(err, GS_ERR_ARG, "driver: face %zu has a vertex index out of range", f);
            goto fail;
        }
        if (!faces && !mesh->nrm && !to_float(gs_mesh_face_normal(mesh, f), fn)) {
            rc = gs_err_set(err, GS_ERR_RANGE, "driver: face %zu: normal not finite", f);
            goto fail;
        }
        for (k = 0; k < 3; k++) {
            memset(&c, 0, sizeof c);
            c.op = GS_CMD_VERTEX;
            if (!to_float(mesh->pos[ix[k]], &c.f[0]) ||
                (!faces && mesh->nrm && !to_float(mesh->nrm[ix[k]], &c.f[3]))) {
                rc = gs_err_set(err, GS_ERR_RANGE, "driver: vertex %u: position or normal beyond float range",
                                (unsigned)ix[k]);
                goto fail;
            }
            if (faces)
                c.f[3] = (float)(f + 1); /* exact: f + 1 <= GS_FACE_ID_MAX < 2^24 */
            else if (!mesh->nrm)
                memcpy(&c.f[3], fn, sizeof fn);
            if ((rc = push(b, &c, err)) != GS_OK)
                goto fail;
        }
    }

    if ((rc = push_op(b, GS_CMD_END, 0, 0, err)) != GS_OK || (rc = push_op(b, GS_CMD_READBACK, 0, 0, err)) != GS_OK ||
        (rc = push_op(b, GS_CMD_FINISH, 0, 0, err)) != GS_OK)
        goto fail;
    return GS_OK;
fail:
    b->n = n0;
    return rc;
}

gs_status gs_driver_encode(const gs_mesh *mesh, const struct gs_view *v, gs_cmdbuf *b, gs_err *err)
{
    return encode(mesh, v, 0, b, err);
}

/*
 * PURPOSE  Append the face-ID frame of mesh seen through v to b.
 * OUTPUT   As gs_driver_encode, but MODE GS_MODE_COLOUR_INDEX | GS_MODE_DEPTH_TEST (no lighting,
 *          one-sided: no complement) and each corner of face f carries the index f + 1 (0 is the
 *          clear colour: no face).  GS_ERR_RANGE for more than GS_FACE_ID_MAX faces.
 */
gs_status gs_driver_encode_faces(const gs_mesh *mesh, const struct gs_view *v, gs_cmdbuf *b, gs_err *err)
{
    return encode(mesh, v, 1, b, err);
}
