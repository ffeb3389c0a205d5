/* Wavefront OBJ (v, f, usemtl, ...) through gs_obj_load. */
#include "fuzz.h"
#include "grecosim/targets.h"

static int fuzz_obj(const uint8_t *data, size_t size)
{
    gs_mesh m;
    gs_err err;
    const char *p = fuzz_file(data, size, ".obj");
    if (!p)
        return 0;
    gs_mesh_init(&m);
    (void)gs_obj_load(p, &m, &err);
    gs_mesh_release(&m);
    remove(p);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_obj)
