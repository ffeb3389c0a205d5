/* Target specs (gs_target_build at a 10 cm chord (the parser, not the triangle budget, is under test), and gs_target_build_nurbs). */
#include "fuzz.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"

static int fuzz_spec(const uint8_t *data, size_t size)
{
    gs_mesh m;
    gs_nurbs_model md;
    gs_err err;
    char *s = fuzz_string(data, size, 256);
    if (!s)
        return 0;
    gs_mesh_init(&m);
    (void)gs_target_build(s, 0.1, &m, &err);
    gs_mesh_release(&m);
    gs_nurbs_model_init(&md);
    (void)gs_target_build_nurbs(s, &md, &err);
    gs_nurbs_model_release(&md);
    free(s);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_spec)
