/*
 * The cycle-level renderer: the host driver's stream of a mesh (driver.c) run on the cycle-level
 * model of hw/sim, beside the fast renderer (fast.c) and the OpenGL reference (osmesa.c).  It
 * lives here, above hw/, because it starts from a mesh and a view.
 */
#include "grecosim/driver.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"

#include <string.h>

/*
 * PURPOSE  gs_renderer_fn: the GRECO frame of mesh seen through v, on the cycle-level model.
 * OUTPUT   fb; stats (may be NULL): tris_in faces, tris_setup, fragments, writes as
 *          gs_render_fast counts them, sim_cycles and sim_frame_s.
 */
static gs_status render_sim(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, int faces, gs_frame *fb,
                            gs_render_stats *stats, gs_err *err)
{
    gs_cmdbuf b;
    gs_sim_stats ss;
    gs_status rc;
    if (faces && (rc = gs_render_face_check(m, mesh, err)) != GS_OK)
        return rc;
    gs_cmdbuf_init(&b);
    rc = faces ? gs_driver_encode_faces(mesh, v, &b, err) : gs_driver_encode(mesh, v, &b, err);
    if (rc != GS_OK)
        goto done;
    rc = gs_sim_run(m, &b, fb, &ss, NULL, err);
    if (rc == GS_OK && stats) {
        memset(stats, 0, sizeof *stats);
        stats->tris_in = ss.counts.tris_in;
        stats->tris_setup = ss.counts.tris_setup;
        stats->fragments = ss.counts.fragments;
        stats->writes = ss.counts.writes;
        stats->sim_cycles = ss.cycles;
        stats->sim_frame_s = ss.frame_s;
    }
done:
    gs_cmdbuf_release(&b);
    return rc;
}

gs_status gs_render_sim(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                        gs_render_stats *stats, gs_err *err)
{
    return render_sim(m, mesh, v, 0, fb, stats, err);
}

/* gs_renderer_fn: the face-ID frame (gs_render_fast_faces) on the cycle-level model, from the
 * colour-index stream of gs_driver_encode_faces; the same buffers as gs_render_fast_faces. */
gs_status gs_render_sim_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                              gs_render_stats *stats, gs_err *err)
{
    return render_sim(m, mesh, v, 1, fb, stats, err);
}
