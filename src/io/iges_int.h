/*
 * Internal to the library (not installed): the IGES 5.3 file structure shared by the reader's
 * two halves.  src/io/iges_lex.c splits the file into 80-column records and sections, reads the
 * Global section, the Directory Entries and, on demand, one entity's free-format parameters;
 * src/io/iges_read.c turns entities into a gs_nurbs_model.  See docs/iges.md.
 */
#ifndef GRECOSIM_IO_IGES_INT_H
#define GRECOSIM_IO_IGES_INT_H

#include "grecosim/nurbs_model.h"

#include <stddef.h>

#define IG_REC 80           /* columns of a record */
#define IG_PD_COLS 64       /* data columns of a Parameter Data record */
#define IG_GS_COLS 72       /* data columns of a Start or Global record */
#define IG_MAX_PARAMS 10000000 /* parameters of one entity, at most */

enum { IG_S, IG_G, IG_D, IG_P, IG_T, IG_NSECT };

/* Once-only warnings (bits of ig_file.warned). */
enum {
    IG_W_NOBREAK = 1 << 0,
    IG_W_ZEROPAD = 1 << 1,
    IG_W_SEQ = 1 << 2,
    IG_W_SHORT = 1 << 3,
    IG_W_TCOUNT = 1 << 4,
    IG_W_AFTER_T = 1 << 5,
    IG_W_UNITS = 1 << 6,
    IG_W_NORD = 1 << 7,
    IG_W_BLANKLINE = 1 << 8
};

typedef enum ig_tok_kind { IG_EMPTY = 0, IG_NUM, IG_STR } ig_tok_kind;

/* One free-format parameter. */
typedef struct ig_tok {
    ig_tok_kind kind;
    double num;        /* IG_NUM: its value (finite) */
    int integral;      /* IG_NUM: written as an integer (no '.', exponent) */
    const char *s;     /* IG_STR: the Hollerith string's characters (not NUL-terminated); IG_NUM: text */
    int slen;
    long line;         /* file line where the parameter starts */
} ig_tok;

/* One Directory Entry (two records), the fields used and, once parsed, its parameters. */
typedef struct ig_de {
    int type;          /* entity type number */
    long pd;           /* first Parameter Data record (1-based sequence) */
    long xform;        /* DE pointer of a 124, 0 for none */
    int blank;         /* status BB: 0 visible, 1 blanked */
    int subord;        /* status DD: 0 independent, 1 physically, 2 logically, 3 both dependent */
    int use;           /* status UU */
    long colour;       /* colour number; negative: -(DE pointer of a 314) */
    long pcount;       /* Parameter Data record count */
    int form;          /* form number */
    long line;         /* file line of its first record */
    /* filled by ig_params */
    int parsed;        /* 0 not yet, 1 parsed */
    int busy;          /* being converted (detects reference cycles) */
    int used;          /* consumed as part of a face */
    char *text;        /* its parameter text (columns 1-64 of its records, concatenated) */
    ig_tok *tok;       /* ntok parameters; tok[0] is the entity type */
    int ntok;
} ig_de;

typedef struct ig_file {
    const char *path;
    char *rec;         /* nrec records of IG_REC characters (padded with blanks), not NUL-terminated */
    long *recline;     /* file line of each record (in a file without line breaks: its record number) */
    size_t nrec;
    size_t first[IG_NSECT], count[IG_NSECT]; /* record range of each section */
    char pdelim, rdelim;
    double unit_m;     /* model unit, metres */
    double scale;      /* model space scale (model units per real-world unit) */
    double to_m;       /* coordinate factor to metres: unit_m / scale */
    int unit_flag;
    int nde;
    ig_de *de;
    gs_warn_fn warn;
    void *warn_ud;
    unsigned warned;
    gs_err *err;
} ig_file;

/* "FILE:LINE: " + message, as GS_ERR_PARSE (or st). */
gs_status ig_error(ig_file *f, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* A warning "FILE:LINE: ..." through f->warn (nothing if it is NULL). */
void ig_warn(ig_file *f, long line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Split data (size bytes, NUL after them) into records and sections, read the Global section and
 * the Directory Entries.  f->path, warn, warn_ud and err set by the caller; the rest is filled. */
gs_status ig_load(ig_file *f, const char *data, size_t size);
void ig_release(ig_file *f);

/* Parse entity index i's parameters (once); checks the back pointers of its records and that the
 * first parameter is its type. */
gs_status ig_params(ig_file *f, int i);

/* The DE index of pointer ptr (an odd DE sequence number): GS_OK and *idx, or an error naming
 * the parameter's line; ptr 0 gives *idx = -1 when allow_null. */
gs_status ig_de_index(ig_file *f, long line, long ptr, int allow_null, int *idx);

/* Entity i's parameter k (1 = the first after the type) as an integer / a finite real / a DE
 * index (ig_de_index) / a string; an empty parameter is 0 (an empty string), a missing one (k at
 * or past ntok) an error.  Errors name the entity, the parameter and its line. */
gs_status ig_int(ig_file *f, int i, int k, long *out);
gs_status ig_real(ig_file *f, int i, int k, double *out);
gs_status ig_ptr(ig_file *f, int i, int k, int allow_null, int *idx);
gs_status ig_str(ig_file *f, int i, int k, const char **s, int *len);
/* Error "entity T (DE n): parameter k: why" at the parameter's line. */
gs_status ig_perr(ig_file *f, int i, int k, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Line of entity i's parameter k (its DE's line if there is no such parameter). */
long ig_pline(const ig_file *f, int i, int k);
/* DE sequence number of entity index i. */
static inline long ig_seq(int i) { return 2L * i + 1; }
/* Parse a free-format number (D or d exponents allowed): 0 and *out when finite, -1 otherwise. */
int ig_parse_number(const char *s, int len, double *out, int *integral);

#endif
