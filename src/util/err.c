/* Error messages: gs_err_set (common.h). */
#include "grecosim/common.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

/* Control bytes (a line break, a tab, ESC, DEL, ...) copied from an input file would break the
 * one-line contract or drive the terminal: each becomes \xNN (a backslash stays itself). */
static void escape_controls(char *msg, size_t cap)
{
    char out[GS_ERR_MSG_MAX];
    size_t i, n = 0;
    for (i = 0; msg[i] && n + 5 < sizeof out; i++) {
        unsigned char c = (unsigned char)msg[i];
        if (c < 0x20 || c == 0x7f)
            n += (size_t)snprintf(out + n, sizeof out - n, "\\x%02x", c);
        else
            out[n++] = (char)c;
    }
    out[n] = 0;
    snprintf(msg, cap, "%s", out);
}

gs_status gs_err_set(gs_err *err, gs_status st, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        size_t i;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
        for (i = 0; err->msg[i]; i++)
            if ((unsigned char)err->msg[i] < 0x20 || err->msg[i] == 0x7f) {
                escape_controls(err->msg, sizeof err->msg);
                break;
            }
    }
    return st;
}
