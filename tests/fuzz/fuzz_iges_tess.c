/* IGES read, then tessellate at 1/50 of the model's size (gs_nurbs_model_tessellate). */
#include "fuzz.h"
#include "grecosim/nurbs_model.h"

static int fuzz_iges_tess(const uint8_t *data, size_t size)
{
    gs_nurbs_model md;
    gs_mesh m;
    gs_err err;
    const char *p = fuzz_file(data, size, ".igs");
    if (!p)
        return 0;
    gs_nurbs_model_init(&md);
    gs_mesh_init(&m);
    if (gs_iges_read(p, &md, NULL, NULL, NULL, &err) == GS_OK) {
        double s = gs_nurbs_model_size(&md);
        if (s > 0 && s < 1e30)
            (void)gs_nurbs_model_tessellate(&md, s / 50, &m, NULL, &err);
    }
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
    remove(p);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_iges_tess)
