/*
 * The journal of a sweep (include/grecosim/journal.h): finished aspects appended in order, cut
 * back to the last whole aspect on resume, read back for the output at the end.
 */
#include "grecosim/journal.h"
#include "grecosim/file.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#define JOURNAL_HEAD_MAX 256 /* the first line, bytes, at most */
#define JOURNAL_SETTINGS_MAX (1u << 20)
#define JOURNAL_BLOCK 8192 /* records encoded and written at a time */

static const char *host_order(void)
{
    uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b ? "le" : "be";
}

static void encode(unsigned char *rec, size_t aspect, const gs_rcs_row *r)
{
    uint64_t a = aspect;
    double d[12];
    uint32_t u[2];
    int p;
    d[0] = r->theta_deg;
    d[1] = r->phi_deg;
    d[2] = r->freq_hz;
    for (p = 0; p < GS_NPOL; p++) {
        d[3 + 2 * p] = creal(r->S.s[p]);
        d[4 + 2 * p] = cimag(r->S.s[p]);
    }
    d[11] = r->go_m2;
    u[0] = (uint32_t)r->go_kind;
    u[1] = r->warnings;
    memcpy(rec, &a, 8);
    memcpy(rec + 8, d, sizeof d);
    memcpy(rec + 104, u, sizeof u);
}

static void decode(const unsigned char *rec, uint64_t *aspect, gs_rcs_row *r)
{
    double d[12];
    uint32_t u[2];
    int p;
    memcpy(aspect, rec, 8);
    memcpy(d, rec + 8, sizeof d);
    memcpy(u, rec + 104, sizeof u);
    memset(r, 0, sizeof *r);
    r->theta_deg = d[0];
    r->phi_deg = d[1];
    r->freq_hz = d[2];
    for (p = 0; p < GS_NPOL; p++)
        r->S.s[p] = d[3 + 2 * p] + I * d[4 + 2 * p];
    r->go_m2 = d[11];
    r->go_kind = (int)u[0];
    r->warnings = u[1];
}

static gs_status write_all(int fd, const void *buf, size_t n, const char *path, gs_err *err)
{
    const char *p = buf;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return gs_err_set(err, GS_ERR_IO, "%s: write failed: %s", path, strerror(w < 0 ? errno : EIO));
        p += w;
        n -= (size_t)w;
    }
    return GS_OK;
}

static gs_status read_at(int fd, void *buf, size_t n, long long off, const char *path, gs_err *err)
{
    char *p = buf;
    while (n > 0) {
        ssize_t r = pread(fd, p, n, (off_t)off);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return gs_err_set(err, GS_ERR_IO, "%s: read failed: %s", path, r < 0 ? strerror(errno) : "short file");
        p += r;
        n -= (size_t)r;
        off += r;
    }
    return GS_OK;
}

/* An existing journal: check its first line against the job, count and check its whole aspects,
 * cut what follows them. */
static gs_status journal_resume(gs_journal *j, gs_err *err)
{
    char head[JOURNAL_HEAD_MAX + 1], order[8];
    struct stat stb;
    unsigned long long hash, na, nf, rec, ks;
    long long size, nrec;
    size_t i, n;
    int len = 0;
    gs_status st;
    unsigned char *buf = NULL;

    if (fstat(j->fd, &stb) != 0)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", j->path, strerror(errno));
    size = (long long)stb.st_size;
    n = size < JOURNAL_HEAD_MAX ? (size_t)size : JOURNAL_HEAD_MAX;
    if (n && (st = read_at(j->fd, head, n, 0, j->path, err)))
        return st;
    head[n] = 0;
    if (!strchr(head, '\n') ||
        sscanf(head, "grecosim-journal 1 job=%16llx aspects=%llu freqs=%llu record=%llu order=%7s settings=%llu\n%n",
               &hash, &na, &nf, &rec, order, &ks, &len) != 6 ||
        len == 0)
        return gs_err_set(err, GS_ERR_ARG, "--resume: %s is not a grecosim journal (remove it or run without --resume)",
                          j->path);
    if (hash != j->hash)
        return gs_err_set(err, GS_ERR_ARG,
                          "--resume: %s was written by a job with other settings (job %016llx, this job %016" PRIx64
                          "): remove it or run without --resume",
                          j->path, hash, j->hash);
    if (na != j->naspect || nf != j->nfreq || rec != GS_JOURNAL_RECORD || strcmp(order, host_order()) != 0)
        return gs_err_set(err, GS_ERR_ARG, "--resume: %s: layout differs (%llu aspects x %llu frequencies, %llu-byte %s records)",
                          j->path, na, nf, rec, order);
    j->data_off = (long long)len + (long long)ks + 1;
    if (size < j->data_off)
        return gs_err_set(err, GS_ERR_ARG, "--resume: %s: cut short in its header", j->path);
    nrec = (size - j->data_off) / GS_JOURNAL_RECORD;
    j->done = (size_t)nrec / j->nfreq;
    if (j->done > j->naspect)
        j->done = j->naspect;
    /* every record of the whole aspects names its aspect: a check that they are what they say */
    if (j->done) {
        size_t per = j->nfreq * GS_JOURNAL_RECORD, a;
        if (!(buf = malloc(per)))
            return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", j->path);
        for (a = 0; a < j->done; a++) {
            if ((st = read_at(j->fd, buf, per, j->data_off + (long long)(a * per), j->path, err)))
                goto done;
            for (i = 0; i < j->nfreq; i++) {
                uint64_t ai;
                memcpy(&ai, buf + i * GS_JOURNAL_RECORD, 8);
                if (ai != a) {
                    st = gs_err_set(err, GS_ERR_ARG, "--resume: %s: record %zu of aspect %zu names aspect %llu", j->path,
                                    i, a, (unsigned long long)ai);
                    goto done;
                }
            }
        }
    }
    if (ftruncate(j->fd, (off_t)(j->data_off + (long long)(j->done * j->nfreq) * GS_JOURNAL_RECORD)) != 0 ||
        lseek(j->fd, 0, SEEK_END) < 0) {
        st = gs_err_set(err, GS_ERR_IO, "%s: %s", j->path, strerror(errno));
        goto done;
    }
    st = GS_OK;
done:
    free(buf);
    return st;
}

gs_status gs_journal_open(gs_journal *j, const char *out, const char *settings, size_t naspect, size_t nfreq,
                          int resume, gs_err *err)
{
    size_t ks = strlen(settings);
    gs_status st;
    int exists;

    memset(j, 0, sizeof *j);
    j->fd = -1;
    j->naspect = naspect;
    j->nfreq = nfreq;
    j->hash = gs_fnv64(GS_FNV64_INIT, settings, ks);
    if (nfreq == 0 || ks > JOURNAL_SETTINGS_MAX)
        return gs_err_set(err, GS_ERR_ARG, "journal: %s", nfreq ? "settings too long" : "no frequency");
    if (strlen(out) + 6 >= sizeof j->path)
        return gs_err_set(err, GS_ERR_ARG, "%s: name too long", out);
    snprintf(j->path, sizeof j->path, "%s.part", out);
    exists = access(j->path, F_OK) == 0;
    j->fd = open(j->path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (j->fd < 0)
        return gs_err_set(err, GS_ERR_IO, "%s: %s", j->path, strerror(errno));
    if (flock(j->fd, LOCK_EX | LOCK_NB) != 0) {
        st = gs_err_set(err, GS_ERR_IO, "%s: another run is writing it", j->path);
        goto fail;
    }
    if (resume && exists) {
        if ((st = journal_resume(j, err)))
            goto fail;
        return GS_OK;
    }
    {
        char head[JOURNAL_HEAD_MAX];
        int len = snprintf(head, sizeof head,
                           "grecosim-journal 1 job=%016" PRIx64 " aspects=%zu freqs=%zu record=%d order=%s settings=%zu\n",
                           j->hash, naspect, nfreq, GS_JOURNAL_RECORD, host_order(), ks);
        if (ftruncate(j->fd, 0) != 0) {
            st = gs_err_set(err, GS_ERR_IO, "%s: %s", j->path, strerror(errno));
            goto fail;
        }
        if ((st = write_all(j->fd, head, (size_t)len, j->path, err)) ||
            (st = write_all(j->fd, settings, ks, j->path, err)) || (st = write_all(j->fd, "\n", 1, j->path, err)))
            goto fail;
        j->data_off = len + (long long)ks + 1;
        j->done = 0;
    }
    return GS_OK;
fail:
    close(j->fd);
    j->fd = -1;
    return st;
}

gs_status gs_journal_append(gs_journal *j, size_t aspect, const gs_rcs_row *rows, size_t n, gs_err *err)
{
    unsigned char *buf;
    size_t i, blk = n < JOURNAL_BLOCK ? n : JOURNAL_BLOCK;
    gs_status st = GS_OK;
    if (j->fd < 0 || aspect != j->done || n != j->nfreq || aspect >= j->naspect)
        return gs_err_set(err, GS_ERR_INTERNAL, "%s: aspect %zu appended after %zu", j->path, aspect, j->done);
    if (!(buf = malloc(blk * GS_JOURNAL_RECORD)))
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", j->path);
    /* one write per aspect (per JOURNAL_BLOCK records of a long one): a kill leaves at most this
     * aspect cut short, and resume drops it */
    for (i = 0; i < n && !st; i += blk) {
        size_t k, m = n - i < blk ? n - i : blk;
        for (k = 0; k < m; k++)
            encode(buf + k * GS_JOURNAL_RECORD, aspect, &rows[i + k]);
        st = write_all(j->fd, buf, m * GS_JOURNAL_RECORD, j->path, err);
    }
    free(buf);
    if (!st)
        j->done++;
    return st;
}

gs_status gs_journal_read(gs_journal *j, gs_rcs_row **rows, size_t *n, gs_err *err)
{
    size_t nr = j->done * j->nfreq, i, blk = 4096, k;
    unsigned char *buf = NULL;
    gs_rcs_row *r;
    gs_status st = GS_OK;
    *rows = NULL;
    *n = 0;
    if (!(r = malloc((nr ? nr : 1) * sizeof *r)) || !(buf = malloc(blk * GS_JOURNAL_RECORD))) {
        free(r);
        return gs_err_set(err, GS_ERR_NOMEM, "%s: out of memory", j->path);
    }
    for (i = 0; i < nr; i += blk) {
        size_t m = nr - i < blk ? nr - i : blk;
        if ((st = read_at(j->fd, buf, m * GS_JOURNAL_RECORD, j->data_off + (long long)i * GS_JOURNAL_RECORD, j->path,
                          err)))
            break;
        for (k = 0; k < m; k++) {
            uint64_t a;
            decode(buf + k * GS_JOURNAL_RECORD, &a, &r[i + k]);
            if (a != (i + k) / j->nfreq) {
                st = gs_err_set(err, GS_ERR_IO, "%s: record %zu names aspect %llu", j->path, i + k, (unsigned long long)a);
                break;
            }
        }
        if (st)
            break;
    }
    free(buf);
    if (st) {
        free(r);
        return st;
    }
    *rows = r;
    *n = nr;
    return GS_OK;
}

void gs_journal_close(gs_journal *j)
{
    if (j->fd >= 0)
        close(j->fd);
    j->fd = -1;
}

void gs_journal_remove(gs_journal *j)
{
    if (j->path[0])
        unlink(j->path);
    gs_journal_close(j);
}
