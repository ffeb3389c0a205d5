/*
 * The job across MPI ranks (include/grecosim/run.h, gs_rcs_run_ranks): built only WITH_MPI, the
 * one file of grecosim that uses MPI.
 *
 * METHOD  The aspects after job->aspect_first are cut into chunks (gs_ranks_chunk), chunk c
 *         evaluated by rank c mod N: each rank runs gs_rcs_run on its share (part_index = rank,
 *         part_count = N) on a thread of its own, with job->threads workers, and its rows come out
 *         of that run in aspect order.  The rank's main thread (the only one that calls MPI:
 *         MPI_THREAD_FUNNELED) sends each finished chunk to rank 0; rank 0 takes the chunks in
 *         order, its own from its run and the others' by message, and hands every aspect to
 *         job->emit and job->progress in order.  Each aspect's rows are those of a one-process run
 *         (an aspect's evaluation does not depend on which others run beside it), so the rows are
 *         the same for any N.  A rank that fails sends its error (tag TAG_ERR), which rank 0 polls
 *         for while it waits; rank 0 returns it as "rank K: ..." and the caller ends the job
 *         (gs_ranks_abort: MPI_Abort).  Rows travel as bytes: the ranks must share one ABI
 *         (a homogeneous cluster).
 */
#include "grecosim/run.h"

#include <mpi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ranks_int.h"

#define TAG_DATA 11
#define TAG_ERR 12
#define TAG_TIMES 13
#define TAG_START 14
#define CHUNK_MAX_ROWS ((size_t)1 << 18) /* rows per message at most (about 27 MB) */

static int mpi_on, mpi_rank, mpi_size = 1, ranks_started;

static void nap(void)
{
    struct timespec ts = {0, 200000};
    nanosleep(&ts, NULL);
}

/* Wait for a request without spinning: Open MPI's blocking calls poll at full speed, which on a
 * node whose cores the rank's own threads use takes a core from them. */
static void wait_idle(MPI_Request *req)
{
    int flag = 0;
    for (;;) {
        MPI_Test(req, &flag, MPI_STATUS_IGNORE);
        if (flag)
            return;
        nap();
    }
}

int gs_ranks_init(int *argc, char ***argv)
{
    int prov = 0;
    /* only under a launcher: a plain run of the binary stays a plain process */
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMIX_RANK") && !getenv("PMI_RANK"))
        return 1;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &prov) != MPI_SUCCESS)
        return 1;
    mpi_on = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &mpi_rank);
    MPI_Comm_size(MPI_COMM_WORLD, &mpi_size);
    return mpi_size;
}

int gs_rank(void) { return mpi_rank; }
int gs_nranks(void) { return mpi_size; }
int gs_ranks_started(void) { return ranks_started; }

void gs_ranks_abort(int code)
{
    if (mpi_on && mpi_size > 1)
        MPI_Abort(MPI_COMM_WORLD, code);
    exit(code);
}

void gs_ranks_finish(void)
{
    if (mpi_on && mpi_size > 1) { /* wait for rank 0's writing without spinning, then finalise */
        MPI_Request req;
        MPI_Ibarrier(MPI_COMM_WORLD, &req);
        wait_idle(&req);
    }
    if (mpi_on)
        MPI_Finalize();
    mpi_on = 0;
}

gs_status gs_ranks_start(gs_status st, const char *msg, gs_err *err)
{
    int mine, first, code = (int)st;
    ranks_started = 1;
    if (!mpi_on || mpi_size == 1) {
        if (st)
            gs_err_set(err, st, "%s", msg ? msg : "failed");
        return st;
    }
    mine = st ? mpi_rank : mpi_size;
    {
        MPI_Request req;
        MPI_Iallreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &req);
        wait_idle(&req);
    }
    if (first == mpi_size)
        return GS_OK;
    MPI_Bcast(&code, 1, MPI_INT, first, MPI_COMM_WORLD);
    if (first == 0) {
        if (mpi_rank == 0)
            gs_err_set(err, (gs_status)code, "%s", msg ? msg : "failed");
    } else if (mpi_rank == first) {
        char buf[GS_ERR_MSG_MAX];
        snprintf(buf, sizeof buf, "%s", msg ? msg : "failed");
        MPI_Send(buf, (int)strlen(buf) + 1, MPI_CHAR, 0, TAG_START, MPI_COMM_WORLD);
    } else if (mpi_rank == 0) {
        char buf[GS_ERR_MSG_MAX];
        MPI_Recv(buf, (int)sizeof buf, MPI_CHAR, first, TAG_START, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        buf[sizeof buf - 1] = 0;
        gs_err_set(err, (gs_status)code, "rank %d: %s", first, buf);
    }
    return (gs_status)code;
}

/* This rank's share, run on a thread of its own; its rows collected in order. */
typedef struct local_run {
    gs_rcs_job job;
    size_t nf;
    gs_rcs_row *rows;          /* the share's rows, in order */
    size_t cap;                /* aspects rows can hold */
    pthread_mutex_t lock;
    pthread_cond_t cond;
    size_t ready;              /* aspects in rows */
    int finished, cancel;
    gs_status st;
    gs_err err;
    gs_rcs_times tm;
} local_run;

static gs_status local_emit(size_t aspect, const gs_rcs_row *rows, size_t n, void *ud, gs_err *err)
{
    local_run *L = ud;
    gs_status st = GS_OK;
    (void)aspect;
    pthread_mutex_lock(&L->lock);
    if (L->cancel)
        st = gs_err_set(err, GS_ERR_INTERNAL, "stopped");
    else if (L->ready >= L->cap)
        st = gs_err_set(err, GS_ERR_INTERNAL, "rank %d: more aspects than its share", mpi_rank);
    else {
        memcpy(L->rows + L->ready * L->nf, rows, n * sizeof *rows);
        L->ready++;
        pthread_cond_broadcast(&L->cond);
    }
    pthread_mutex_unlock(&L->lock);
    return st;
}

static void *local_main(void *arg)
{
    local_run *L = arg;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_err e = {{0}};
    gs_status st = gs_rcs_run(&L->job, &rows, &n, &L->tm, &e);
    free(rows);
    pthread_mutex_lock(&L->lock);
    L->st = st;
    if (st)
        L->err = e;
    L->finished = 1;
    pthread_cond_broadcast(&L->cond);
    pthread_mutex_unlock(&L->lock);
    return NULL;
}

/* Wait (up to about a millisecond) until the local run has need aspects or has failed.  1 when
 * they are there, 0 to wait more, -1 on failure (err set). */
static int local_wait(local_run *L, size_t need, gs_err *err, gs_status *st)
{
    int r;
    struct timespec ts;
    pthread_mutex_lock(&L->lock);
    if (L->ready < need && !L->finished) {
        clock_gettime(CLOCK_REALTIME, &ts);
        ts.tv_nsec += 1000000;
        if (ts.tv_nsec >= 1000000000) {
            ts.tv_sec++;
            ts.tv_nsec -= 1000000000;
        }
        pthread_cond_timedwait(&L->cond, &L->lock, &ts);
    }
    if (L->ready >= need)
        r = 1;
    else if (L->finished) {
        *st = L->st ? L->st : GS_ERR_INTERNAL;
        gs_err_set(err, *st, "%s", L->st ? L->err.msg : "a rank's run ended early");
        r = -1;
    } else
        r = 0;
    pthread_mutex_unlock(&L->lock);
    return r;
}

typedef struct err_msg {
    int st;
    char msg[GS_ERR_MSG_MAX];
} err_msg;

/* Rank 0: an error sent by another rank, if one is waiting. */
static int remote_error(gs_err *err, gs_status *st)
{
    int flag = 0;
    MPI_Status s;
    err_msg m;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_ERR, MPI_COMM_WORLD, &flag, &s);
    if (!flag)
        return 0;
    MPI_Recv(&m, (int)sizeof m, MPI_BYTE, s.MPI_SOURCE, TAG_ERR, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    m.msg[sizeof m.msg - 1] = 0;
    *st = m.st ? (gs_status)m.st : GS_ERR_INTERNAL;
    gs_err_set(err, *st, "rank %d: %s", s.MPI_SOURCE, m.msg);
    return 1;
}


gs_status gs_rcs_run_ranks(const gs_rcs_job *job, gs_rcs_row **rows_out, size_t *nrows_out, gs_rcs_times *times,
                           gs_err *err)
{
    local_run L;
    pthread_t tid;
    unsigned long long first64;
    size_t all, first, remaining, chunk, nchunks, nf = job->freq_hz.n, c, own = 0, have = 0, done = 0;
    gs_rcs_row *out = NULL;
    gs_status st = GS_OK;
    int started = 0, inited = 0;

    *rows_out = NULL;
    *nrows_out = 0;
    if (!mpi_on || mpi_size == 1)
        return gs_rcs_run(job, rows_out, nrows_out, times, err);
    if (job->part_count > 1)
        return gs_err_set(err, GS_ERR_ARG, "rcs job: already a part of a split job");
    /* rank 0 alone knows where a resumed run starts */
    first64 = job->aspect_first;
    {
        MPI_Request req;
        MPI_Ibcast(&first64, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD, &req);
        wait_idle(&req);
    }
    all = job->theta_deg.n * job->phi_deg.n;
    first = (size_t)first64;
    if (nf == 0 || first > all)
        return gs_err_set(err, GS_ERR_ARG, "rcs job: %s", nf ? "first aspect past the last" : "no frequency");
    if (nf > CHUNK_MAX_ROWS)
        return gs_err_set(err, GS_ERR_ARG, "--freq: %zu frequencies is more than %zu for a run across ranks", nf,
                          CHUNK_MAX_ROWS);
    remaining = all - first;
    chunk = gs_ranks_chunk(remaining, mpi_size, nf, CHUNK_MAX_ROWS);
    nchunks = (remaining + chunk - 1) / chunk;
    for (c = (size_t)mpi_rank; c < nchunks; c += (size_t)mpi_size)
        own += (first + (c + 1) * chunk <= all ? chunk : all - first - c * chunk);

    memset(&L, 0, sizeof L);
    L.job = *job;
    L.job.aspect_first = first;
    L.job.part_index = mpi_rank;
    L.job.part_count = mpi_size;
    L.job.part_chunk = chunk;
    L.job.emit = local_emit;
    L.job.emit_ud = &L;
    L.job.progress = NULL;
    L.nf = nf;
    L.cap = own;
    if (!(L.rows = malloc((own ? own : 1) * nf * sizeof *L.rows)) ||
        (mpi_rank == 0 && !(out = malloc((remaining ? remaining : 1) * nf * sizeof *out)))) {
        st = gs_err_set(err, GS_ERR_NOMEM, "rank %d: out of memory", mpi_rank);
        goto done;
    }
    pthread_mutex_init(&L.lock, NULL);
    pthread_cond_init(&L.cond, NULL);
    inited = 1;
    if (pthread_create(&tid, NULL, local_main, &L) != 0) {
        st = gs_err_set(err, GS_ERR_INTERNAL, "rank %d: cannot start a thread", mpi_rank);
        goto done;
    }
    started = 1;

    for (c = 0; c < nchunks && !st; c++) {
        size_t a0 = first + c * chunk, na = a0 + chunk <= all ? chunk : all - a0, k;
        int owner = (int)(c % (size_t)mpi_size), r;
        if (owner != mpi_rank && mpi_rank != 0)
            continue;
        if (owner == mpi_rank) {
            while ((r = local_wait(&L, have + na, err, &st)) == 0)
                if (mpi_rank == 0 && remote_error(err, &st))
                    break;
            if (st)
                break;
            if (mpi_rank == 0)
                memcpy(out + (a0 - first) * nf, L.rows + have * nf, na * nf * sizeof *out);
            else {
                MPI_Request req;
                MPI_Isend(L.rows + have * nf, (int)(na * nf * sizeof *L.rows), MPI_BYTE, 0, TAG_DATA, MPI_COMM_WORLD,
                          &req);
                wait_idle(&req);
            }
            have += na;
        } else { /* rank 0: another rank's chunk */
            MPI_Request req;
            int flag = 0;
            MPI_Irecv(out + (a0 - first) * nf, (int)(na * nf * sizeof *out), MPI_BYTE, owner, TAG_DATA,
                      MPI_COMM_WORLD, &req);
            while (!flag) {
                MPI_Test(&req, &flag, MPI_STATUS_IGNORE);
                if (flag)
                    break;
                if (remote_error(err, &st) || local_wait(&L, 0, err, &st) < 0) {
                    MPI_Cancel(&req);
                    MPI_Request_free(&req);
                    break;
                }
                nap();
            }
        }
        if (mpi_rank == 0 && !st)
            for (k = 0; k < na && !st; k++) {
                if (job->emit)
                    st = job->emit(a0 + k, out + (a0 - first + k) * nf, nf, job->emit_ud, err);
                if (job->progress)
                    job->progress(++done, remaining, job->progress_ud);
            }
    }
    if (st && mpi_rank != 0) {
        err_msg m;
        memset(&m, 0, sizeof m);
        m.st = (int)st;
        snprintf(m.msg, sizeof m.msg, "%s", err->msg);
        MPI_Send(&m, (int)sizeof m, MPI_BYTE, 0, TAG_ERR, MPI_COMM_WORLD);
    }
    if (st) { /* stop the local run; the caller ends the job */
        pthread_mutex_lock(&L.lock);
        L.cancel = 1;
        pthread_mutex_unlock(&L.lock);
    }
    pthread_join(tid, NULL);
    started = 0;
    if (!st) {
        /* the times and measures of every rank, summed on rank 0 */
        if (mpi_rank != 0)
            MPI_Send(&L.tm, (int)sizeof L.tm, MPI_BYTE, 0, TAG_TIMES, MPI_COMM_WORLD);
        else {
            int k;
            for (k = 1; k < mpi_size; k++) {
                gs_rcs_times t;
                MPI_Request req;
                MPI_Irecv(&t, (int)sizeof t, MPI_BYTE, k, TAG_TIMES, MPI_COMM_WORLD, &req);
                wait_idle(&req);
                gs_rcs_times_add(&L.tm, &t);
            }
        }
        if (times)
            *times = L.tm;
        if (mpi_rank == 0) {
            *rows_out = out;
            *nrows_out = remaining * nf;
            out = NULL;
        } else if (!(*rows_out = malloc(sizeof **rows_out)))
            st = gs_err_set(err, GS_ERR_NOMEM, "rank %d: out of memory", mpi_rank);
    }
done:
    if (started) {
        pthread_mutex_lock(&L.lock);
        L.cancel = 1;
        pthread_mutex_unlock(&L.lock);
        pthread_join(tid, NULL);
    }
    if (inited) {
        pthread_mutex_destroy(&L.lock);
        pthread_cond_destroy(&L.cond);
    }
    free(L.rows);
    free(out);
    return st;
}
