/*
 * The journal of a sweep (src/run/journal.c): each finished aspect's rows appended to OUT.part in
 * aspect order as the sweep runs, so a run killed at any point (SIGKILL included) leaves every
 * finished aspect on disk, and `--resume` continues after the last whole aspect.  The output file
 * itself (CSV, HDF5) is written from the journal's rows at the end, atomically, and the journal
 * removed.  docs/formats.md describes the layout.
 *
 * Layout: one text line "grecosim-journal 1 job=<16 hex digits> aspects=N freqs=F record=112
 * order=le settings=K\n", then K bytes of the job's settings text (what the hash is of) and "\n",
 * then fixed records of 112 bytes in the host's byte order (stated by order=): uint64 aspect index,
 * float64 theta_deg, phi_deg, freq_hz, re/im of S_VV, S_HH, S_HV, S_VH (m), go_m2, uint32 go_kind,
 * uint32 warnings.  A record cut short by a kill is dropped, and so is an aspect with fewer than
 * F records.  (Version 1 is monostatic: a bistatic sweep needs a version 2 record with the
 * receiver's direction, which the header's version and record= fields let resume tell apart.)
 */
#ifndef GRECOSIM_JOURNAL_H
#define GRECOSIM_JOURNAL_H

#include "grecosim/file.h"
#include "grecosim/greco.h"

#define GS_JOURNAL_RECORD 112

typedef struct gs_journal {
    int fd;                   /* open, locked (flock) journal; -1 when closed */
    char path[4096];          /* OUT.part */
    uint64_t hash;            /* the job's hash */
    size_t naspect, nfreq;    /* the job's aspects, and rows per aspect */
    size_t done;              /* whole aspects in the journal: 0 .. done-1 */
    long long data_off;       /* where the records start, bytes */
} gs_journal;

/*
 * PURPOSE  Open the journal of the output out (out + ".part") for a job of naspect aspects of
 *          nfreq rows each whose settings text is settings (hashed: gs_fnv64).
 * INPUT    resume: 0 starts a new journal (an old one is replaced); 1 continues an existing one
 *          after its last whole aspect (cutting off what follows), or starts a new one if there is
 *          none.
 * OUTPUT   j->done: the aspects already there.
 * RETURNS  GS_OK; GS_ERR_ARG when resuming a journal of another job ("settings differ") or of
 *          another layout; GS_ERR_IO when it cannot be created, read, locked (another run is
 *          writing it) or cut.
 */
gs_status gs_journal_open(gs_journal *j, const char *out, const char *settings, size_t naspect, size_t nfreq,
                          int resume, gs_err *err);
/* Append aspect's rows (n == nfreq; aspect must be j->done). */
gs_status gs_journal_append(gs_journal *j, size_t aspect, const gs_rcs_row *rows, size_t n, gs_err *err);
/* All rows of the whole aspects, in order: *rows (malloc'd, caller frees), *n = done * nfreq. */
gs_status gs_journal_read(gs_journal *j, gs_rcs_row **rows, size_t *n, gs_err *err);
/* Close (the file stays); safe on a closed journal. */
void gs_journal_close(gs_journal *j);
/* Close and remove the file (after the output was committed). */
void gs_journal_remove(gs_journal *j);

#endif
