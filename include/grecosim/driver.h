/*
 * The host driver (src/render/driver.c): the GRECO frame of a mesh, seen through a view, encoded
 * into the accelerator's command stream (cmd.h).  It sits above hw/: the stream format knows
 * nothing of meshes or views.
 */
#ifndef GRECOSIM_DRIVER_H
#define GRECOSIM_DRIVER_H

#include "grecosim/cmd.h"
#include "grecosim/mesh.h"
#include "grecosim/render.h"

/* The GRECO frame of mesh seen through v (gs_view_state, MODE_GRECO, CLEAR, the triangles in mesh
 * order as TRIANGLES with per-corner normals - the face normal for a flat mesh -, READBACK,
 * FINISH) appended to b.  Replaying it gives exactly the buffers of gs_render_fast. */
gs_status gs_driver_encode(const gs_mesh *mesh, const gs_view *v, gs_cmdbuf *b, gs_err *err);
/* The face-ID frame (render.h, gs_render_fast_faces): the same stream in colour-index mode, each
 * corner of face f carrying the index f + 1; GS_ERR_RANGE beyond GS_FACE_ID_MAX faces. */
gs_status gs_driver_encode_faces(const gs_mesh *mesh, const gs_view *v, gs_cmdbuf *b, gs_err *err);

#endif
