/* Machine description (.ini) through gs_machine_load. */
#include "fuzz.h"
#include "grecosim/machine.h"

static int fuzz_machine(const uint8_t *data, size_t size)
{
    gs_machine m;
    gs_err err;
    const char *p = fuzz_file(data, size, ".ini");
    if (!p)
        return 0;
    (void)gs_machine_load(&m, p, &err);
    remove(p);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_machine)
