/* Sweeps (gs_sweep_parse, every value and the largest) and numbers (gs_parse_double, gs_parse_int). */
#include "fuzz.h"
#include "grecosim/common.h"
#include "grecosim/run.h"

static int fuzz_sweep(const uint8_t *data, size_t size)
{
    gs_sweep sw;
    gs_err err;
    double d;
    long l;
    char *s = fuzz_string(data, size, 256);
    if (!s)
        return 0;
    if (gs_sweep_parse(s, "--fuzz", &sw, &err) == GS_OK) {
        volatile double acc = gs_sweep_max(&sw);
        size_t i, step = sw.n / 64 + 1;
        for (i = 0; i < sw.n; i += step)
            acc += gs_sweep_value(&sw, i);
        (void)acc;
    }
    (void)gs_parse_double(s, &d);
    (void)gs_parse_int(s, &l);
    free(s);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_sweep)
