/* OpenEXR (gs_exr_read; nothing to do in a build without OpenEXR). */
#include "fuzz.h"
#include "grecosim/exr.h"

static int fuzz_exr(const uint8_t *data, size_t size)
{
    gs_exr_image img;
    gs_err err;
    const char *p;
    if (!gs_exr_available() || !(p = fuzz_file(data, size, ".exr")))
        return 0;
    memset(&img, 0, sizeof img);
    if (gs_exr_read(p, &img, &err) == GS_OK)
        gs_exr_image_release(&img);
    remove(p);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_exr)
