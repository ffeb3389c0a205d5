/* IGES read (gs_iges_read): a model read must pass gs_nurbs_model_check. */
#include "fuzz.h"
#include "grecosim/nurbs_model.h"

static int fuzz_iges(const uint8_t *data, size_t size)
{
    gs_nurbs_model md;
    gs_err err;
    const char *p = fuzz_file(data, size, ".igs");
    if (!p)
        return 0;
    gs_nurbs_model_init(&md);
    if (gs_iges_read(p, &md, NULL, NULL, NULL, &err) == GS_OK && gs_nurbs_model_check(&md, &err) != GS_OK)
        abort(); /* a model read is a valid model */
    gs_nurbs_model_release(&md);
    remove(p);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_iges)
