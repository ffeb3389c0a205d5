/* Error messages: gs_err_set (common.h). */
#include "grecosim/common.h"

#include <stdarg.h>
#include <stdio.h>

gs_status gs_err_set(gs_err *err, gs_status st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return st;
}
