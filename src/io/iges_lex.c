/*
 * IGES 5.3 file structure (ANSI/US PRO/IPO-100-1996, chapter 2): 80-column records with the
 * section letter in column 73 and the sequence number in columns 74-80; the Start, Global,
 * Directory Entry, Parameter Data and Terminate sections; the Global section's parameter and
 * record delimiters, Hollerith strings (nH...), numbers with D exponents, the unit flag and model
 * space scale; Directory Entries (two records of nine 8-column fields) and, on demand, one
 * entity's free-format parameters (columns 1-64, DE back pointer in 66-72).
 *
 * Every count and pointer is checked before use; a malformed file is GS_ERR_PARSE "FILE:LINE:
 * why".  The tolerated variants (docs/iges.md) are warned once each through the caller's hook.
 */
#include "iges_int.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

gs_status ig_error(ig_file *f, long line, const char *fmt, ...)
{
    char msg[GS_ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0)
        return gs_err_set(f->err, GS_ERR_PARSE, "%s:%ld: %s", f->path, line, msg);
    return gs_err_set(f->err, GS_ERR_PARSE, "%s: %s", f->path, msg);
}

void ig_warn(ig_file *f, long line, const char *fmt, ...)
{
    char msg[GS_ERR_MSG_MAX], full[GS_ERR_MSG_MAX + 256];
    va_list ap;
    if (!f->warn)
        return;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (line > 0)
        snprintf(full, sizeof full, "%s:%ld: %s", f->path, line, msg);
    else
        snprintf(full, sizeof full, "%s: %s", f->path, msg);
    f->warn(full, f->warn_ud);
}

int ig_parse_number(const char *s, int len, double *out, int *integral)
{
    char buf[80], *end;
    int i, n = 0, intg = 1;
    double v;
    if (len <= 0 || len >= (int)sizeof buf)
        return -1;
    for (i = 0; i < len; i++) {
        char c = s[i];
        if (c == ' ')
            continue; /* blanks inside a number (old fixed-field writers) */
        if (c == 'D' || c == 'd' || c == 'E' || c == 'e') {
            c = 'E';
            intg = 0;
        } else if (c == '.') {
            intg = 0;
        } else if (!isdigit((unsigned char)c) && c != '+' && c != '-') {
            return -1; /* no "nan", "inf", hex */
        }
        buf[n++] = c;
    }
    if (n == 0)
        return -1;
    buf[n] = 0;
    v = strtod(buf, &end);
    if (end != buf + n || !isfinite(v))
        return -1;
    *out = v;
    if (integral)
        *integral = intg;
    return 0;
}

/* ---------------------------------------------------------------- records ---- */

static gs_status add_record(ig_file *f, const char *s, size_t len, long line, size_t *cap)
{
    if (f->nrec == *cap) {
        size_t nc = *cap ? 2 * *cap : 256;
        char *nr = realloc(f->rec, nc * IG_REC);
        long *nl;
        if (!nr)
            return gs_err_set(f->err, GS_ERR_NOMEM, "%s: out of memory", f->path);
        f->rec = nr;
        nl = realloc(f->recline, nc * sizeof *nl);
        if (!nl)
            return gs_err_set(f->err, GS_ERR_NOMEM, "%s: out of memory", f->path);
        f->recline = nl;
        *cap = nc;
    }
    memset(f->rec + f->nrec * IG_REC, ' ', IG_REC);
    memcpy(f->rec + f->nrec * IG_REC, s, len < IG_REC ? len : IG_REC);
    f->recline[f->nrec] = line;
    f->nrec++;
    return GS_OK;
}

static int is_trail(char c) { return c == ' ' || c == '\r' || c == '\t' || c == '\x1a' || c == 0; }

/* Lines into 80-column records: LF, CRLF or CR, trailing blanks, records shorter than 80 columns but
 * holding column 73, and files without line breaks (80-character records back to back). */
static gs_status split_records(ig_file *f, const char *data, size_t size)
{
    size_t p = 0, cap = 0;
    long line = 0;
    gs_status st;
    /* LF or CRLF; old Macintosh files end lines with CR alone */
    char nl = memchr(data, '\n', size) || !memchr(data, '\r', size) ? '\n' : '\r';
    while (p < size) {
        size_t e = p, len, lt;
        const char *s = data + p;
        while (e < size && data[e] != nl)
            e++;
        len = e - p;
        line++;
        p = e < size ? e + 1 : e;
        lt = len;
        while (lt > 0 && is_trail(s[lt - 1]))
            lt--;
        if (lt == 0) {
            if (!(f->warned & IG_W_BLANKLINE) && p < size) {
                f->warned |= IG_W_BLANKLINE;
                ig_warn(f, line, "blank line ignored");
            }
            continue;
        }
        if (lt > IG_REC && lt < 2 * IG_REC)
            return ig_error(f, line, "record of %zu characters, expected 80", lt);
        if (lt > IG_REC) {
            /* no line breaks: fixed 80-character records concatenated; lines count records */
            size_t k, n = (lt + IG_REC - 1) / IG_REC;
            if (!(f->warned & IG_W_NOBREAK)) {
                f->warned |= IG_W_NOBREAK;
                ig_warn(f, line, "no line breaks: read as 80-character records (line numbers below count records)");
            }
            for (k = 0; k < n; k++) {
                size_t l = k + 1 < n ? IG_REC : lt - k * IG_REC;
                if (l < 73)
                    return ig_error(f, (long)f->nrec + 1, "record of %zu characters, expected 80 (truncated)", l);
                if ((st = add_record(f, s + k * IG_REC, l, (long)f->nrec + 1, &cap)))
                    return st;
            }
            continue;
        }
        if (lt < 73)
            return ig_error(f, line, "record of %zu characters, expected 80 with the section letter in column 73 "
                                     "(truncated)", lt);
        if ((st = add_record(f, s, lt, line, &cap)))
            return st;
    }
    return GS_OK;
}

static int section_index(char c)
{
    switch (c) {
    case 'S': return IG_S;
    case 'G': return IG_G;
    case 'D': return IG_D;
    case 'P': return IG_P;
    case 'T': return IG_T;
    default: return -1;
    }
}

static const char sect_letter[IG_NSECT] = {'S', 'G', 'D', 'P', 'T'};

/* Columns 74-80 as a sequence number: 0 and *seq, -1 if not a number. */
static int parse_seq(const char *r, long *seq, int *zeropad)
{
    int i = 73, n = 0;
    long v = 0;
    while (i < IG_REC && r[i] == ' ')
        i++;
    *zeropad = i < IG_REC - 1 && r[i] == '0';
    for (; i < IG_REC && isdigit((unsigned char)r[i]); i++, n++)
        v = v * 10 + (r[i] - '0');
    while (i < IG_REC && r[i] == ' ')
        i++;
    if (n == 0 || i != IG_REC)
        return -1;
    *seq = v;
    return 0;
}

static gs_status find_sections(ig_file *f)
{
    size_t r;
    int cur = -1, s;
    for (s = 0; s < IG_NSECT; s++)
        f->first[s] = f->count[s] = 0;
    for (r = 0; r < f->nrec; r++) {
        const char *rec = f->rec + r * IG_REC;
        char c = rec[72];
        long seq;
        int zp;
        if (cur == IG_T) {
            if (!(f->warned & IG_W_AFTER_T)) {
                f->warned |= IG_W_AFTER_T;
                ig_warn(f, f->recline[r], "%zu record(s) after the Terminate section ignored", f->nrec - r);
            }
            f->nrec = r;
            break;
        }
        if (c == 'C' || c == 'B')
            return ig_error(f, f->recline[r], "%s IGES (section letter '%c') is not supported; export ASCII "
                                              "fixed-format IGES", c == 'C' ? "compressed" : "binary", c);
        s = section_index(c);
        if (s < 0) {
            if (isprint((unsigned char)c))
                return ig_error(f, f->recline[r], "bad section letter '%c' in column 73 (expected S, G, D, P or T)", c);
            return ig_error(f, f->recline[r], "bad section letter (byte 0x%02x) in column 73 (expected S, G, D, P or T)",
                            (unsigned char)c);
        }
        if (s < cur)
            return ig_error(f, f->recline[r], "'%c' record after the %c section (sections must come in the order S, G, "
                                              "D, P, T)", c, sect_letter[cur]);
        if (s != cur) {
            f->first[s] = r;
            cur = s;
        }
        f->count[s]++;
        if (parse_seq(rec, &seq, &zp))
            return ig_error(f, f->recline[r], "bad sequence number '%.7s' in columns 74-80", rec + 73);
        if (zp && !(f->warned & IG_W_ZEROPAD)) {
            f->warned |= IG_W_ZEROPAD;
            ig_warn(f, f->recline[r], "zero-padded sequence numbers");
        }
        if (seq != (long)f->count[s] && !(f->warned & IG_W_SEQ)) {
            f->warned |= IG_W_SEQ;
            ig_warn(f, f->recline[r], "sequence number %ld, expected %zu: records are taken in file order", seq,
                    f->count[s]);
        }
    }
    if (f->nrec == 0)
        return ig_error(f, 0, "empty file (no IGES records)");
    if (cur != IG_T)
        return ig_error(f, f->recline[f->nrec - 1], "no Terminate (T) section: the file is truncated");
    if (!f->count[IG_G])
        return ig_error(f, f->recline[f->first[IG_T]], "no Global (G) section");
    return GS_OK;
}

/* ---------------------------------------------------------------- free format ---- */

/* Tokenize len characters of t (a section's data columns concatenated, cols per record, the
 * first at record rec0) into *out.  Stops at the record delimiter or the end. */
static gs_status tokenize(ig_file *f, const char *t, size_t len, size_t rec0, size_t base, int cols, int pnum0,
                          const char *what, ig_tok **out, int *nout)
{
    size_t pos = 0;
    ig_tok *tok = NULL;
    int n = 0, cap = 0;
    gs_status st = GS_OK;
#define LINE_AT(o) (f->recline[rec0 + (base + (o)) / (size_t)cols])
    for (;;) {
        ig_tok tk;
        while (pos < len && t[pos] == ' ')
            pos++;
        if (pos >= len || t[pos] == f->rdelim)
            break;
        memset(&tk, 0, sizeof tk);
        tk.line = LINE_AT(pos);
        if (t[pos] == f->pdelim) {
            tk.kind = IG_EMPTY;
            pos++;
        } else {
            size_t q = pos;
            long cnt = 0;
            while (q < len && isdigit((unsigned char)t[q]) && cnt < 100000000L)
                cnt = cnt * 10 + (t[q++] - '0');
            if (q > pos && q < len && (t[q] == 'H' || t[q] == 'h')) {
                if ((size_t)cnt > len - q - 1) {
                    st = ig_error(f, tk.line, "%s: parameter %d: Hollerith string of %ld characters runs past the end",
                                  what, pnum0 + n, cnt);
                    goto fail;
                }
                tk.kind = IG_STR;
                tk.s = t + q + 1;
                tk.slen = (int)cnt;
                pos = q + 1 + (size_t)cnt;
                while (pos < len && t[pos] == ' ')
                    pos++;
                if (pos < len && t[pos] != f->pdelim && t[pos] != f->rdelim) {
                    st = ig_error(f, LINE_AT(pos), "%s: parameter %d: '%c' after a %ld-character Hollerith string "
                                                   "(wrong count?)", what, pnum0 + n, t[pos], cnt);
                    goto fail;
                }
            } else {
                size_t e = pos, te;
                while (e < len && t[e] != f->pdelim && t[e] != f->rdelim)
                    e++;
                te = e;
                while (te > pos && t[te - 1] == ' ')
                    te--;
                tk.kind = IG_NUM;
                tk.s = t + pos;
                tk.slen = (int)(te - pos);
                if (ig_parse_number(tk.s, tk.slen, &tk.num, &tk.integral)) {
                    st = ig_error(f, tk.line, "%s: parameter %d: '%.*s' is not a finite number", what, pnum0 + n,
                                  tk.slen > 40 ? 40 : tk.slen, tk.s);
                    goto fail;
                }
                pos = e;
            }
            if (pos < len && t[pos] == f->pdelim)
                pos++;
        }
        if (n == cap) {
            int nc = cap ? 2 * cap : 32;
            ig_tok *nt;
            if (nc > IG_MAX_PARAMS) {
                st = ig_error(f, tk.line, "%s: more than %d parameters", what, IG_MAX_PARAMS);
                goto fail;
            }
            nt = realloc(tok, (size_t)nc * sizeof *nt);
            if (!nt) {
                st = gs_err_set(f->err, GS_ERR_NOMEM, "%s: out of memory", f->path);
                goto fail;
            }
            tok = nt;
            cap = nc;
        }
        tok[n++] = tk;
        if (pos < len && t[pos] == f->rdelim)
            break;
    }
#undef LINE_AT
    *out = tok;
    *nout = n;
    return GS_OK;
fail:
    free(tok);
    return st;
}

/* ---------------------------------------------------------------- Global section ---- */

typedef struct ig_unit {
    int flag;
    const char *name, *alt;
    double m;
} ig_unit;

/* IGES 5.3 section 2.2.4.3, Global parameter 14 (unit flag) and 15 (unit name). */
static const ig_unit units[] = {
    {1, "INCH", "IN", 0.0254},  {2, "MM", NULL, 1e-3},      {4, "FT", "FOOT", 0.3048},
    {5, "MI", "MILE", 1609.344}, {6, "M", "METER", 1.0},     {7, "KM", NULL, 1e3},
    {8, "MIL", NULL, 2.54e-5},  {9, "UM", "MICRON", 1e-6},  {10, "CM", NULL, 1e-2},
    {11, "UIN", "MICROINCH", 2.54e-8}};
#define NUNITS (sizeof units / sizeof *units)

static const ig_unit *unit_by_name(const char *s, int len)
{
    char buf[16];
    int i, n = 0;
    size_t u;
    for (i = 0; i < len && n < (int)sizeof buf - 1; i++)
        if (s[i] != ' ')
            buf[n++] = (char)toupper((unsigned char)s[i]);
    buf[n] = 0;
    if (n == 0 || i < len)
        return NULL;
    for (u = 0; u < NUNITS; u++)
        if (strcmp(buf, units[u].name) == 0 || (units[u].alt && strcmp(buf, units[u].alt) == 0))
            return &units[u];
    return NULL;
}

static int bad_delim(char c)
{
    return c == ' ' || isalnum((unsigned char)c) || c == '.' || c == '+' || c == '-' || !isprint((unsigned char)c);
}

static gs_status read_global(ig_file *f)
{
    size_t nr = f->count[IG_G], r0 = f->first[IG_G], len = nr * IG_GS_COLS, pos = 0, r;
    char *t = malloc(len + 1);
    ig_tok *tok = NULL;
    int ntok = 0, k;
    long line0 = f->recline[r0];
    gs_status st;
    const ig_unit *byname = NULL;
    if (!t)
        return gs_err_set(f->err, GS_ERR_NOMEM, "%s: out of memory", f->path);
    for (r = 0; r < nr; r++)
        memcpy(t + r * IG_GS_COLS, f->rec + (r0 + r) * IG_REC, IG_GS_COLS);
    t[len] = 0;
    f->pdelim = ',';
    f->rdelim = ';';
    /* parameter 1: the parameter delimiter, empty (',') or 1Hc */
    while (pos < len && t[pos] == ' ')
        pos++;
    if (pos < len && t[pos] == ',') {
        pos++;
    } else if (pos + 3 <= len && t[pos] == '1' && (t[pos + 1] == 'H' || t[pos + 1] == 'h')) {
        f->pdelim = t[pos + 2];
        pos += 3;
        while (pos < len && t[pos] == ' ')
            pos++;
        if (bad_delim(f->pdelim) || pos >= len || t[pos] != f->pdelim) {
            st = ig_error(f, line0, "Global section: bad parameter delimiter '%c'", f->pdelim);
            goto out;
        }
        pos++;
    } else {
        st = ig_error(f, line0, "Global section: parameter 1 must be empty or 1Hc (the parameter delimiter), "
                                "found '%.8s'", t + pos);
        goto out;
    }
    /* parameter 2: the record delimiter, empty (';') or 1Hc */
    while (pos < len && t[pos] == ' ')
        pos++;
    if (pos < len && t[pos] == f->pdelim) {
        pos++;
    } else if (pos + 3 <= len && t[pos] == '1' && (t[pos + 1] == 'H' || t[pos + 1] == 'h')) {
        f->rdelim = t[pos + 2];
        pos += 3;
        while (pos < len && t[pos] == ' ')
            pos++;
        if (bad_delim(f->rdelim) || f->rdelim == f->pdelim || pos >= len ||
            (t[pos] != f->pdelim && t[pos] != f->rdelim)) {
            st = ig_error(f, line0, "Global section: bad record delimiter '%c'", f->rdelim);
            goto out;
        }
        if (t[pos] == f->pdelim)
            pos++;
    } else {
        st = ig_error(f, line0, "Global section: parameter 2 must be empty or 1Hc (the record delimiter), "
                                "found '%.8s'", t + pos);
        goto out;
    }
    if ((st = tokenize(f, t + pos, len - pos, r0, pos, IG_GS_COLS, 3, "Global section", &tok, &ntok)))
        goto out;
    /* parameters 13, 14, 15 (scale, unit flag, unit name) are tok[10], tok[11], tok[12] */
    f->scale = 1.0;
    f->unit_flag = 1;
    if (ntok > 10 && tok[10].kind == IG_NUM) {
        if (!(tok[10].num > 0)) {
            st = ig_error(f, tok[10].line, "Global section: model space scale %g must be positive", tok[10].num);
            goto out;
        }
        f->scale = tok[10].num;
    } else if (ntok > 10 && tok[10].kind == IG_STR) {
        st = ig_error(f, tok[10].line, "Global section: parameter 13 (model space scale) is a string");
        goto out;
    }
    if (ntok > 12 && tok[12].kind == IG_STR && tok[12].slen > 0)
        byname = unit_by_name(tok[12].s, tok[12].slen);
    if (ntok > 11 && tok[11].kind == IG_NUM) {
        if (!tok[11].integral || tok[11].num < 1 || tok[11].num > 11) {
            st = ig_error(f, tok[11].line, "Global section: unit flag %.*s is not one of 1..11", tok[11].slen, tok[11].s);
            goto out;
        }
        f->unit_flag = (int)tok[11].num;
    } else if (ntok > 11 && tok[11].kind == IG_STR) {
        st = ig_error(f, tok[11].line, "Global section: parameter 14 (unit flag) is a string");
        goto out;
    } else if (byname) {
        f->unit_flag = byname->flag;
    } else {
        f->warned |= IG_W_UNITS;
        ig_warn(f, line0, "Global section: no unit flag: the IGES default, inches");
    }
    if (f->unit_flag == 3) {
        if (!byname) {
            st = ig_error(f, ntok > 12 ? tok[12].line : line0, "Global section: unit flag 3 needs a known unit name "
                                                               "(parameter 15), found '%.*s'",
                          ntok > 12 && tok[12].kind == IG_STR ? (tok[12].slen > 20 ? 20 : tok[12].slen) : 0,
                          ntok > 12 && tok[12].kind == IG_STR ? tok[12].s : "");
            goto out;
        }
        f->unit_m = byname->m;
    } else {
        for (k = 0; k < (int)NUNITS; k++)
            if (units[k].flag == f->unit_flag)
                f->unit_m = units[k].m;
        if (ntok > 12 && tok[12].kind == IG_STR && tok[12].slen > 0 && byname && byname->flag != f->unit_flag) {
            f->warned |= IG_W_UNITS;
            ig_warn(f, tok[12].line, "Global section: unit name '%.*s' disagrees with unit flag %d: the flag is used",
                    tok[12].slen > 20 ? 20 : tok[12].slen, tok[12].s, f->unit_flag);
        }
    }
    f->to_m = f->unit_m / f->scale;
    st = GS_OK;
out:
    free(tok);
    free(t);
    return st;
}

/* ---------------------------------------------------------------- Directory Entries ---- */

/* Field k (0..8) of a DE record as an integer; blank is 0.  0 or -1 if not a number. */
static int de_field(const char *rec, int k, long *out)
{
    const char *s = rec + 8 * k;
    int i = 0, neg = 0, n = 0;
    long v = 0;
    while (i < 8 && s[i] == ' ')
        i++;
    if (i < 8 && (s[i] == '-' || s[i] == '+'))
        neg = s[i++] == '-';
    for (; i < 8 && isdigit((unsigned char)s[i]); i++, n++)
        v = v * 10 + (s[i] - '0');
    while (i < 8 && s[i] == ' ')
        i++;
    if (i != 8 || (n == 0 && neg))
        return -1;
    *out = neg ? -v : v;
    return 0;
}

static gs_status read_directory(ig_file *f)
{
    size_t nd = f->count[IG_D], r0 = f->first[IG_D];
    int i;
    if (nd % 2)
        return ig_error(f, f->recline[r0 + nd - 1], "odd number of Directory Entry records (%zu): the last entry is "
                                                    "truncated", nd);
    if (nd / 2 > (size_t)IG_MAX_PARAMS)
        return ig_error(f, f->recline[r0], "too many Directory Entries");
    f->de = calloc(nd / 2 ? (size_t)(nd / 2) : 1, sizeof *f->de);
    f->nde = f->de ? (int)(nd / 2) : 0; /* ig_release frees nde entries: none without the array */
    if (!f->de)
        return gs_err_set(f->err, GS_ERR_NOMEM, "%s: out of memory", f->path);
    for (i = 0; i < f->nde; i++) {
        const char *a = f->rec + (r0 + 2 * (size_t)i) * IG_REC, *b = a + IG_REC;
        long la = f->recline[r0 + 2 * (size_t)i], lb = f->recline[r0 + 2 * (size_t)i + 1], v;
        ig_de *d = &f->de[i];
        int k;
        char status[9];
        d->line = la;
        if (de_field(a, 0, &v) || v < 0 || v > 9999)
            return ig_error(f, la, "DE %ld: entity type '%.8s' is not a number", ig_seq(i), a);
        d->type = (int)v;
        if (de_field(b, 0, &v) || v != d->type)
            return ig_error(f, lb, "DE %ld: second record's entity type '%.8s' differs from %d (misaligned entries?)",
                            ig_seq(i), b, d->type);
        if (de_field(a, 1, &d->pd))
            return ig_error(f, la, "DE %ld: parameter data pointer '%.8s' is not a number", ig_seq(i), a + 8);
        if (de_field(a, 6, &d->xform))
            return ig_error(f, la, "DE %ld: transformation matrix pointer '%.8s' is not a number", ig_seq(i), a + 48);
        /* status "BBDDUUHH", right-justified, blanks as zeros */
        for (k = 0; k < 8; k++) {
            char c = a[64 + k];
            if (c == ' ')
                c = '0';
            if (!isdigit((unsigned char)c))
                return ig_error(f, la, "DE %ld: status number '%.8s' is not 8 digits", ig_seq(i), a + 64);
            status[k] = c;
        }
        status[8] = 0;
        d->blank = (status[0] - '0') * 10 + (status[1] - '0');
        d->subord = (status[2] - '0') * 10 + (status[3] - '0');
        d->use = (status[4] - '0') * 10 + (status[5] - '0');
        if (de_field(b, 2, &d->colour))
            return ig_error(f, lb, "DE %ld: colour number '%.8s' is not a number", ig_seq(i), b + 16);
        if (de_field(b, 3, &d->pcount))
            return ig_error(f, lb, "DE %ld: parameter line count '%.8s' is not a number", ig_seq(i), b + 24);
        if (de_field(b, 4, &v) || v < 0 || v > 9999)
            return ig_error(f, lb, "DE %ld: form number '%.8s' is not a number", ig_seq(i), b + 32);
        d->form = (int)v;
        if (d->type == 0)
            continue; /* null entity: its fields are not used */
        if (d->pd < 1 || (size_t)d->pd > f->count[IG_P])
            return ig_error(f, la, "DE %ld (entity %d): parameter data pointer %ld is outside the P section (1..%zu)",
                            ig_seq(i), d->type, d->pd, f->count[IG_P]);
        if (d->xform < 0 || (d->xform && (d->xform % 2 == 0 || d->xform > 2L * f->nde - 1)))
            return ig_error(f, la, "DE %ld (entity %d): transformation matrix pointer %ld is not a DE (1..%ld, odd)",
                            ig_seq(i), d->type, d->xform, 2L * f->nde - 1);
        if (d->colour < 0 && (-d->colour % 2 == 0 || -d->colour > 2L * f->nde - 1))
            return ig_error(f, lb, "DE %ld (entity %d): colour pointer %ld is not a DE (1..%ld, odd)", ig_seq(i),
                            d->type, -d->colour, 2L * f->nde - 1);
    }
    return GS_OK;
}

/* T section: counts of S, G, D, P records ("S0000001G0000004D0000010P0000020"). */
static void check_terminate(ig_file *f)
{
    const char *t = f->rec + f->first[IG_T] * IG_REC;
    int s;
    for (s = 0; s < 4; s++) {
        const char *fld = t + 8 * s;
        long v = 0;
        int k, ok = fld[0] == sect_letter[s];
        for (k = 1; k < 8 && ok; k++) {
            if (fld[k] == ' ')
                continue;
            if (!isdigit((unsigned char)fld[k]))
                ok = 0;
            else
                v = v * 10 + (fld[k] - '0');
        }
        if ((!ok || v != (long)f->count[s]) && !(f->warned & IG_W_TCOUNT)) {
            f->warned |= IG_W_TCOUNT;
            ig_warn(f, f->recline[f->first[IG_T]], "Terminate section: %c count '%.7s' differs from the %zu records "
                                                   "read", sect_letter[s], fld + 1, f->count[s]);
        }
    }
}

gs_status ig_load(ig_file *f, const char *data, size_t size)
{
    gs_status st;
    f->rec = NULL;
    f->recline = NULL;
    f->nrec = 0;
    f->de = NULL;
    f->nde = 0;
    f->warned = 0;
    f->unit_m = 0.0254;
    f->scale = 1;
    f->to_m = 0.0254;
    if ((st = split_records(f, data, size)))
        return st;
    if ((st = find_sections(f)))
        return st;
    if ((st = read_global(f)))
        return st;
    if ((st = read_directory(f)))
        return st;
    check_terminate(f);
    return GS_OK;
}

void ig_release(ig_file *f)
{
    int i;
    for (i = 0; i < f->nde; i++) {
        free(f->de[i].text);
        free(f->de[i].tok);
    }
    free(f->de);
    free(f->rec);
    free(f->recline);
    f->de = NULL;
    f->rec = NULL;
    f->recline = NULL;
    f->nde = 0;
    f->nrec = 0;
}

/* ---------------------------------------------------------------- Parameter Data ---- */

gs_status ig_params(ig_file *f, int i)
{
    ig_de *d = &f->de[i];
    size_t r0 = f->first[IG_P] + (size_t)d->pd - 1, n = 0, k;
    long back;
    char what[48];
    gs_status st;
    if (d->parsed)
        return GS_OK;
    /* the entity's records: from its pointer, while the back pointer (cols 66-72) is this DE */
    while ((size_t)d->pd - 1 + n < f->count[IG_P]) {
        const char *rec = f->rec + (r0 + n) * IG_REC;
        char bp[8];
        int e = 7;
        memcpy(bp, rec + 65, 7);
        while (e > 0 && bp[e - 1] == ' ')
            e--;
        bp[e] = 0; /* right- or left-justified */
        if (gs_parse_int(bp + strspn(bp, " "), &back) || back != ig_seq(i)) {
            if (n == 0) {
                if (gs_parse_int(bp + strspn(bp, " "), &back))
                    return ig_error(f, f->recline[r0], "parameter record for DE %ld (entity %d) has no DE back pointer "
                                                       "in columns 66-72 ('%.7s')", ig_seq(i), d->type, rec + 65);
                return ig_error(f, f->recline[r0], "DE %ld (entity %d) points to parameter record %ld, which belongs to "
                                                   "DE %ld (bad pointer)", ig_seq(i), d->type, d->pd, back);
            }
            break;
        }
        n++;
    }
    if ((long)n != d->pcount)
        ig_warn(f, d->line, "DE %ld (entity %d): parameter line count %ld, but %zu record(s) point back to it: "
                            "%zu used", ig_seq(i), d->type, d->pcount, n, n);
    d->text = malloc(n * IG_PD_COLS + 1);
    if (!d->text)
        return gs_err_set(f->err, GS_ERR_NOMEM, "%s: out of memory", f->path);
    for (k = 0; k < n; k++)
        memcpy(d->text + k * IG_PD_COLS, f->rec + (r0 + k) * IG_REC, IG_PD_COLS);
    d->text[n * IG_PD_COLS] = 0;
    snprintf(what, sizeof what, "entity %d (DE %ld)", d->type, ig_seq(i));
    if ((st = tokenize(f, d->text, n * IG_PD_COLS, r0, 0, IG_PD_COLS, 0, what, &d->tok, &d->ntok)))
        return st;
    if (d->ntok < 1 || d->tok[0].kind != IG_NUM || d->tok[0].num != d->type)
        return ig_error(f, f->recline[r0], "%s: parameter data starts with '%.*s', not the entity type", what,
                        d->ntok >= 1 && d->tok[0].slen < 20 ? d->tok[0].slen : 0, d->ntok >= 1 ? d->tok[0].s : "");
    d->parsed = 1;
    return GS_OK;
}

long ig_pline(const ig_file *f, int i, int k)
{
    const ig_de *d = &f->de[i];
    if (d->parsed && k >= 0 && k < d->ntok)
        return d->tok[k].line;
    if (d->parsed && d->ntok > 0)
        return d->tok[d->ntok - 1].line;
    return d->line;
}

gs_status ig_perr(ig_file *f, int i, int k, const char *fmt, ...)
{
    char msg[GS_ERR_MSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    return ig_error(f, ig_pline(f, i, k), "entity %d (DE %ld): parameter %d: %s", f->de[i].type, ig_seq(i), k, msg);
}

static gs_status need(ig_file *f, int i, int k)
{
    if (k < f->de[i].ntok)
        return GS_OK;
    return ig_error(f, ig_pline(f, i, k), "entity %d (DE %ld): parameter %d missing (the entity has %d; wrong count?)",
                    f->de[i].type, ig_seq(i), k, f->de[i].ntok - 1);
}

gs_status ig_int(ig_file *f, int i, int k, long *out)
{
    const ig_tok *t;
    gs_status st;
    if ((st = need(f, i, k)))
        return st;
    t = &f->de[i].tok[k];
    if (t->kind == IG_EMPTY) {
        *out = 0;
        return GS_OK;
    }
    if (t->kind != IG_NUM || t->num != floor(t->num) || fabs(t->num) > 2147483647.0)
        return ig_perr(f, i, k, "expected an integer, found '%.*s'", t->slen > 30 ? 30 : t->slen, t->s);
    *out = (long)t->num;
    return GS_OK;
}

gs_status ig_real(ig_file *f, int i, int k, double *out)
{
    const ig_tok *t;
    gs_status st;
    if ((st = need(f, i, k)))
        return st;
    t = &f->de[i].tok[k];
    if (t->kind == IG_EMPTY) {
        *out = 0;
        return GS_OK;
    }
    if (t->kind != IG_NUM)
        return ig_perr(f, i, k, "expected a number, found a string");
    *out = t->num;
    return GS_OK;
}

/* 1 if ptr is the sequence number of a Directory Entry's first line (odd, 1 .. 2 nde - 1) */
static int de_pointer(const ig_file *f, long ptr) { return ptr >= 1 && ptr % 2 == 1 && ptr <= 2L * f->nde - 1; }

gs_status ig_de_index(ig_file *f, long line, long ptr, int allow_null, int *idx)
{
    if (ptr == 0 && allow_null) {
        *idx = -1;
        return GS_OK;
    }
    if (!de_pointer(f, ptr))
        return ig_error(f, line, "pointer %ld is not a Directory Entry (1..%ld, odd)", ptr, 2L * f->nde - 1);
    *idx = (int)((ptr - 1) / 2);
    return GS_OK;
}

gs_status ig_ptr(ig_file *f, int i, int k, int allow_null, int *idx)
{
    long v;
    gs_status st;
    if ((st = ig_int(f, i, k, &v)))
        return st;
    if (v == 0 && allow_null) {
        *idx = -1;
        return GS_OK;
    }
    if (!de_pointer(f, v))
        return ig_perr(f, i, k, "pointer %ld is not a Directory Entry (1..%ld, odd)", v, 2L * f->nde - 1);
    *idx = (int)((v - 1) / 2);
    if (f->de[*idx].type == 0)
        return ig_perr(f, i, k, "pointer %ld is a null entity", v);
    return GS_OK;
}

gs_status ig_str(ig_file *f, int i, int k, const char **s, int *len)
{
    const ig_tok *t;
    gs_status st;
    if ((st = need(f, i, k)))
        return st;
    t = &f->de[i].tok[k];
    if (t->kind == IG_EMPTY) {
        *s = "";
        *len = 0;
        return GS_OK;
    }
    if (t->kind != IG_STR)
        return ig_perr(f, i, k, "expected a string");
    *s = t->s;
    *len = t->slen;
    return GS_OK;
}
