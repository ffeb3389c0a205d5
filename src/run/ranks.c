/*
 * The job across processes, one process: the build without MPI (include/grecosim/run.h).  A
 * WITH_MPI build compiles src/run/mpi.c instead of these definitions, and shares gs_ranks_chunk.
 */
#include "grecosim/run.h"

#include <stdlib.h>

#include "ranks_int.h"

size_t gs_ranks_chunk(size_t n, int nranks, size_t rows_per_aspect, size_t max_rows)
{
    size_t parts = (size_t)(nranks > 0 ? nranks : 1) * 8, c = (n + parts - 1) / parts, cap;
    cap = rows_per_aspect ? max_rows / rows_per_aspect : 1;
    if (c > cap)
        c = cap;
    return c < 1 ? 1 : c;
}

#ifndef GS_HAVE_MPI
static int ranks_started;

int gs_ranks_init(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return 1;
}
int gs_rank(void) { return 0; }
int gs_nranks(void) { return 1; }
int gs_ranks_started(void) { return ranks_started; }

gs_status gs_ranks_start(gs_status st, const char *msg, gs_err *err)
{
    ranks_started = 1;
    if (st)
        gs_err_set(err, st, "%s", msg ? msg : "failed");
    return st;
}

gs_status gs_rcs_run_ranks(const gs_rcs_job *job, gs_rcs_row **rows, size_t *nrows, gs_rcs_times *times,
                           gs_err *err)
{
    return gs_rcs_run(job, rows, nrows, times, err);
}

void gs_ranks_abort(int code) { exit(code); }
void gs_ranks_finish(void) {}
#endif
