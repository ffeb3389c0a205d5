/* Trace files (gs_trace_read), each one read and within the work limit (gs_trace_check_work)
 * replayed on the functional interpreter of the default machine (gs_hw_execute), as
 * render --trace does. */
#include "fuzz.h"
#include "grecosim/cmd.h"
#include "grecosim/hw.h"
#include "grecosim/io.h"
#include "grecosim/machine.h"

static int fuzz_trace(const uint8_t *data, size_t size)
{
    gs_cmdbuf b;
    gs_machine m;
    gs_frame fb = {0};
    gs_exec_stats st;
    gs_err err;
    const char *p = fuzz_file(data, size, ".trace");
    if (!p)
        return 0;
    gs_cmdbuf_init(&b);
    gs_machine_default(&m);
    if (gs_trace_read(p, &b, &err) == GS_OK && gs_trace_check_work(p, &b, &err) == GS_OK)
        (void)gs_hw_execute(&m, &b, &fb, &st, &err);
    gs_frame_release(&fb);
    gs_cmdbuf_release(&b);
    remove(p);
    return 0;
}
GS_FUZZ_ENTRY(fuzz_trace)
