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

/* Run the job; *rows (malloc'd, caller frees) receives theta-major, then phi, then frequency
 * rows, *nrows their count. */
gs_status gs_rcs_run(const gs_rcs_job *job, gs_rcs_row **rows, size_t *nrows, gs_rcs_times *times,
                     gs_err *err);

/* ---- one aspect at a time ----
 *
 * gs_eval renders and evaluates one aspect as gs_rcs_run does (the same view fit, frames,
 * re-render and chain), on the calling thread, so its rows equal gs_rcs_run's, bit for bit.
 * The job's theta and phi sweeps are not used; its frequencies are. */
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
