/* Material files (gs_mat_specs_load), and the first line as a --material flag and as a kind. */
#include "fuzz.h"
#include "grecosim/material.h"

static int fuzz_materials(const uint8_t *data, size_t size)
{
    gs_mat_specs t;
    gs_material mat;
    gs_err err;
    char *s;
    const char *p = fuzz_file(data, size, ".mat");
    gs_mat_specs_init(&t);
    if (p) {
        (void)gs_mat_specs_load(&t, p, &err);
        remove(p);
    }
    if ((s = fuzz_string(data, size, 512))) {
        s[strcspn(s, "\n")] = 0;
        (void)gs_mat_specs_add(&t, s, &err);
        (void)gs_material_parse(s, &mat, &err);
        free(s);
    }
    gs_mat_specs_release(&t);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_materials)
