/*
 * Jobs over many aspects (src/run/): sweeps of aspects x frequencies on threads, with progress.
 *
 * The run layer sits above the renderers (src/render) and the GRECO aspect pipeline
 * (src/greco, include/grecosim/aspect.h): for each aspect it fits the view, renders every frame
 * the chain asks for (the normal frame; the material ID pass), hands them to gs_aspect_eval, and
 * renders again where the chain asks for a finer frame (a faded silhouette term).  gs_rcs_run is
 * the sweep; gs_eval is the same evaluation for one aspect at a time (compare, preview, the EXR
 * channels, programs that drive their own loops).
 */
#ifndef GRECOSIM_RUN_H
#define GRECOSIM_RUN_H

#include "grecosim/aspect.h"
#include "grecosim/idpass.h"
#include "grecosim/render.h"

/* START:STOP:STEP (inclusive) or a single value; n >= 1 values start + i*step. */
typedef struct gs_sweep {
    double start, stop, step;
    size_t n;
} gs_sweep;
#define GS_SWEEP_MAX 10000000
/* Parse a sweep; what names it in messages ("--phi").  Values must be finite; the step must
 * point from START to STOP. */
gs_status gs_sweep_parse(const char *text, const char *what, gs_sweep *sw, gs_err *err);
/* The same with every value a frequency (gs_parse_freq: "8GHz:12GHz:250MHz"). */
gs_status gs_sweep_parse_freq(const char *text, const char *what, gs_sweep *sw, gs_err *err);
double gs_sweep_value(const gs_sweep *sw, size_t i);
double gs_sweep_max(const gs_sweep *sw);

/* One value as a sweep. */
gs_sweep gs_sweep_point(double v);

/* A monostatic RCS sweep: one frame per aspect, reused for every frequency.  Set it up with
 * gs_rcs_job_init, which gives the rcs command's defaults; gs_rcs_run refuses a job that was not. */
typedef struct gs_rcs_job {
    unsigned magic;            /* set by gs_rcs_job_init */
    const gs_mesh *mesh;
    const gs_machine *machine; /* the machine's formats and, for the cycle-level renderer, its timing */
    gs_renderer_fn render;     /* default gs_render_fast */
    gs_sweep theta_deg, phi_deg, freq_hz; /* default: theta 0, phi 0, no frequency (must be set) */
    gs_view_req req;           /* default 16 pixels per wavelength, res 0, max_res 4096, margin 2 px;
                                  freq_hz is set from the sweep's highest frequency */
    gs_aspect_opts terms;      /* the chain's options (gs_aspect_opts_init) */
    int threads;               /* aspects rendered and summed in parallel (default: the cores); the rows
                                  are the same, bit for bit, whatever the count */
    /* Called after each aspect with the number of aspects done and in all (from the worker
     * threads, one at a time); may be NULL (default). */
    void (*progress)(size_t done, size_t total, void *ud);
    void *progress_ud;
    /* ---- which aspects, and their rows as they finish (resume, ranks: gs_rcs_run_ranks) ----
     * Aspect index a = itheta * phi_deg.n + iphi (bistatic: ((itheta * phi_deg.n + iphi) *
     * rx_theta_deg.n + irx_theta) * rx_phi_deg.n + irx_phi).  The run evaluates the aspects a >= aspect_first
     * whose chunk (a - aspect_first) / part_chunk equals part_index modulo part_count
     * (gs_rcs_job_init: every aspect; 0, part 0 of 1, chunk 1). */
    size_t aspect_first;
    int part_index, part_count;
    size_t part_chunk;
    /* Called with each evaluated aspect's rows (freq_hz.n of them) in increasing aspect order, as
     * soon as that aspect and every one evaluated before it are done (from the worker threads, one
     * at a time, so rows are written in order whatever the thread count); a return other than
     * GS_OK stops the run with that status and err.  May be NULL (default). */
    gs_status (*emit)(size_t aspect, const gs_rcs_row *rows, size_t nrows, void *ud, gs_err *err);
    void *emit_ud;
    /* ---- bistatic (include/grecosim/bistatic.h): theta_deg, phi_deg are the transmitter's ---- */
    int bistatic;              /* 1: a receiver apart from the transmitter, its frame rendered beside the
                                  transmitter's; the rows run theta, phi, rx_theta, rx_phi, then frequency;
                                  the terms must hold bistatically (gs_aspect_opts_bistatic) */
    int rx_ref;                /* GS_RX_ABSOLUTE (default), GS_RX_SPECULAR, GS_RX_FORWARD: what the rx
                                  sweeps are relative to (gs_bi_rx_direction) */
    gs_sweep rx_theta_deg, rx_phi_deg; /* the receiver's sweeps, degrees (default 0, 0) */
} gs_rcs_job;
#define GS_RCS_JOB_MAGIC 0x6a6f6231u

/* The rcs command's defaults for mesh on machine (either may be NULL and set later). */
void gs_rcs_job_init(gs_rcs_job *job, const gs_mesh *mesh, const gs_machine *machine);

/* Timing of the job, seconds of host time. */
typedef struct gs_rcs_times {
    double render_s;           /* every frame drawn: the normal frame, the ID pass, re-renders */
    double decode_s;           /* the terms' prepare: decoding, contours, edges (not the rays) */
    double sum_s;              /* the terms' add: the sums */
    int capped;                /* 1 if some aspect's image hit max_res */
    double min_ppw;            /* lowest pixels per wavelength actually used */
    int max_width, max_height; /* largest image */
    uint64_t sim_cycles;       /* cycle-level renderer: simulated cycles, all aspects and passes */
    double sim_frame_s;        /* cycle-level renderer: simulated frame time, all aspects and passes, s */
    double trace_s;            /* multiple reflections: ray tracing, all aspects, s */
    size_t rerendered;         /* aspects drawn again on a finer frame (gs_aspect_out.want_res) */
    gs_aspect_measures meas;   /* what the chain's validity checks measured (warnings) */
} gs_rcs_times;

/* The number of cores, at most GS_MAX_THREADS. */
int gs_default_threads(void);

/* Run the job; *rows (malloc'd, caller frees) receives theta-major, then phi, (bistatic: then
 * rx_theta, then rx_phi,) then frequency rows of the aspects evaluated (all of them unless
 * aspect_first or part_* say otherwise), *nrows their count. */
gs_status gs_rcs_run(const gs_rcs_job *job, gs_rcs_row **rows, size_t *nrows, gs_rcs_times *times,
                     gs_err *err);
/* Add the times and measures of t into into (the times of several runs or ranks as one). */
void gs_rcs_times_add(gs_rcs_times *into, const gs_rcs_times *t);

/* ---- the job across processes (src/run/ranks.c; MPI in src/run/mpi.c, built WITH_MPI) ----
 *
 * gs_ranks_init starts MPI when the process was launched by mpirun (Open MPI's or PMIx's
 * environment) in a WITH_MPI build; otherwise, and always in a build without MPI, the job has one
 * rank.  gs_rcs_run_ranks runs the job's aspects split across the ranks in chunks (round robin),
 * each rank's share on its job->threads threads; rank 0 receives every row in aspect order, calls
 * job->emit and job->progress with them and returns them all; the other ranks return no rows.
 * The rows equal gs_rcs_run's bit for bit for any number of ranks.  An error on any rank comes
 * back from rank 0's call as "rank K: message" (the caller then ends the job, gs_ranks_abort). */
int gs_ranks_init(int *argc, char ***argv);   /* returns the number of ranks */
int gs_rank(void);                             /* 0 .. gs_nranks() - 1 */
int gs_nranks(void);
/* Every rank calls this once after setting up its job and before gs_rcs_run_ranks, with its own
 * status and message: if any rank failed, every rank gets back the lowest failing rank's status,
 * and rank 0 its message in err ("rank K: ..." for K > 0).  One rank: returns st. */
gs_status gs_ranks_start(gs_status st, const char *msg, gs_err *err);
int gs_ranks_started(void);                    /* 1 once gs_ranks_start was called */
gs_status gs_rcs_run_ranks(const gs_rcs_job *job, gs_rcs_row **rows, size_t *nrows, gs_rcs_times *times,
                           gs_err *err);
void gs_ranks_abort(int code);                 /* stop every rank with exit status code */
void gs_ranks_finish(void);                    /* MPI_Finalize where gs_ranks_init started it */

/* ---- one aspect at a time ----
 *
 * gs_eval renders and evaluates one aspect as gs_rcs_run does (the same view fit, frames,
 * re-render and chain), on the calling thread, so its rows equal gs_rcs_run's, bit for bit.
 * The job's theta and phi sweeps are not used; its frequencies are (and for a bistatic job its
 * receiver: the first value of each rx sweep, relative as job->rx_ref says). */
typedef struct gs_eval gs_eval;
gs_status gs_eval_open(gs_eval **e, const gs_rcs_job *job, gs_err *err);
void gs_eval_close(gs_eval *e);
/* Evaluate at (theta_deg, phi_deg) with the job's view request, or req when not NULL (its freq_hz
 * is set here): rows receive job->freq_hz.n rows; times (may be NULL) this aspect's. */
gs_status gs_eval_aspect(gs_eval *e, double theta_deg, double phi_deg, const gs_view_req *req, gs_rcs_row *rows,
                         gs_rcs_times *times, gs_err *err);
/* The last aspect's view, normal frame and evaluator (gs_aspect_pixel_terms, gs_aspect_po_frame). */
const gs_view *gs_eval_view(const gs_eval *e);
const gs_frame *gs_eval_frame(const gs_eval *e);
const gs_aspect *gs_eval_chain(const gs_eval *e);

/* One "grecosim: warning: ..." text per warning bit set in m->warnings: calls say(text, ud) for
 * each, in bit order.  Returns the number of calls. */
int gs_rcs_warnings(const gs_aspect_measures *m, void (*say)(const char *text, void *ud), void *ud);

#endif
