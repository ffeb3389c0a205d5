/* Command-line helpers shared by the grecosim subcommands. */
#ifndef GRECOSIM_CLI_H
#define GRECOSIM_CLI_H

#include "grecosim/run.h"
#include "grecosim/common.h"
#include "grecosim/greco.h"
#include "grecosim/machine.h"
#include "grecosim/mesh.h"

#define CLI_EXIT_OK 0
#define CLI_EXIT_FAIL 1   /* internal failure (out of memory, a bug) */
#define CLI_EXIT_USAGE 2  /* bad input: flags, specs, files */

/* One flag of a command: "--name ARG", described by help (with unit and default). */
typedef struct cli_opt {
    const char *name;   /* without the leading "--" */
    const char *arg;    /* metavariable ("N FILE": the flag takes two values; ending in "...": the
                           flag may be repeated, cli_get_all), or NULL for a switch */
    const char *help;
    const char *value;  /* parsed value (switch: "1"), NULL if absent */
    const char *value2; /* the second value of a two-value flag */
} cli_opt;

typedef struct cli_cmd {
    const char *name;
    const char *usage;    /* synopsis after "grecosim NAME " */
    const char *brief;    /* one line for 'grecosim --help' */
    const char *summary;  /* a paragraph for 'grecosim NAME --help' */
    cli_opt *opts;        /* terminated by {NULL} */
    int (*run)(struct cli_cmd *cmd);
} cli_cmd;

/* Parse argv into cmd->opts.  Returns 0, 1 if --help was given (help printed), or exit code 2
 * after printing an error. */
int cli_parse(cli_cmd *cmd, int argc, char **argv);
void cli_help(const cli_cmd *cmd);
const char *cli_get(const cli_cmd *cmd, const char *name);
const char *cli_get2(const cli_cmd *cmd, const char *name); /* second value of a two-value flag */
/* Every value of a repeatable flag in command-line order: stores up to max in out, returns how
 * many were given (cli_get gives the first). */
int cli_get_all(const cli_cmd *cmd, const char *name, const char **out, int max);

/* Print "grecosim: msg" and return the exit code for the status. */
int cli_fail(gs_status st, const gs_err *err);
int cli_usage_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;
void cli_warn(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* Flag value parsers: print the error and return 2 on failure, 0 on success. */
int cli_double(const cli_cmd *cmd, const char *name, double def, int positive, double *out);
int cli_long(const cli_cmd *cmd, const char *name, long def, long lo, long hi, long *out);

/* The target of --target SPEC or --model FILE (exactly one), tessellated for the highest
 * frequency fmax_hz (0 if none): chord = --chord, or lambda/300, or without a frequency 1/2000 of
 * the target's size. */
gs_status cli_load_target(const cli_cmd *cmd, double fmax_hz, gs_mesh *m, gs_err *err);
/* --unit / --scale of cmd: metres = x * mul / div (gs_load_target applies it). */
gs_status cli_model_unit(const cli_cmd *cmd, double *mul, double *div, gs_err *err);
/* IGES models: warnings through cli_warn (a gs_warn_fn); the chord for a NURBS model (chord_m if
 * > 0, else lambda/300 at fmax_hz, else 1/2000 of the model's size); read and tessellate path
 * (the model kept in *keep, init'ed, when keep is not NULL; the report in *rep if not NULL). */
struct gs_nurbs_model;
struct gs_tess_report;
void cli_iges_warn(const char *msg, void *ud);
gs_status cli_load_iges(const char *path, double chord_m, double fmax_hz, gs_mesh *m, struct gs_nurbs_model *keep,
                        struct gs_tess_report *rep, gs_err *err);
/* --machine FILE or the built-in default. */
gs_status cli_load_machine(const cli_cmd *cmd, gs_machine *m, gs_err *err);
/* --renderer fast|sim. */
int cli_renderer(const cli_cmd *cmd, gs_renderer_fn *fn);
/* The view of --theta/--phi with --res N or --freq F [--ppw P] (default_res when neither). */
gs_status cli_view(const cli_cmd *cmd, const gs_mesh *m, int default_res, gs_view *v, int *capped, gs_err *err);
/* The view request of --theta, --phi, --freq, --ppw, --res, --max-res (default_res pixels without
 * --freq or --res), as cli_view fits it; theta_deg, phi_deg may be NULL. */
gs_status cli_view_req(const cli_cmd *cmd, int default_res, gs_view_req *req, double *theta_deg, double *phi_deg,
                       gs_err *err);
/* The unit flags of --model (STL and OBJ): --unit m|cm|mm|in|ft, --scale S; cli_load_target
 * applies them (and warns, without them, of a model over CLI_MM_WARN_M across: millimetres read
 * as metres?). */
#define CLI_MM_WARN_M 100.0
#define CLI_UNIT_OPTS                                                                                                  \
    {"unit", "m|cm|mm|in|ft", "length unit of an STL or OBJ --model (default m; IGES files carry their own)", NULL, NULL}, \
        {"scale", "S", "multiply an STL or OBJ --model's coordinates by S to get metres (instead of --unit)", NULL, NULL}

/* The chain flags every command that computes RCS takes: --facets auto|exact|pixels, --quad sinc|plain, --silhouette on|off,
 * --subpixel-edges on|off, --edges mec|bitmap|none, into o (after gs_aspect_opts_init).  Returns 0 or
 * CLI_EXIT_USAGE after the message. */
int cli_terms(const cli_cmd *cmd, gs_aspect_opts *o);
/* Their option entries, for a command's cli_opt table. */
#define CLI_TERM_OPTS                                                                                                  \
    {"facets", "auto|exact|pixels",                                                                                    \
     "flat faces by the exact PO integral over their visible polygons, visibility from the machine's colour-index "    \
     "face-ID frame (auto, the default: a face is flat when the mesh has no vertex normals or its three vertex "       \
     "normals equal its face normal within 0.08 deg; curved faces keep the pixel sum, and so does every face with "   \
     "--quad plain or beyond the 16,777,215 faces a 24-bit index names), exact (the same, an error where the "        \
     "face-ID frame cannot be drawn), or pixels (every face by the pixel sum); flat faces are never tapered by the "   \
     "silhouette window",                                                                                              \
     NULL, NULL},                                                                                                      \
        {"quad", "Q", "pixel quadrature: sinc (tangent-plane facet, default) or plain", NULL, NULL},                       \
        {"silhouette", "on|off",                                                                                       \
         "with --quad sinc: add the silhouette term of PO from the model, faded out where k R < 15 (none below 5) "     \
         "with a warning (default on)",                                                                                \
         NULL, NULL},                                                                                                  \
        {"subpixel-edges", "on|off",                                                                                   \
         "with --quad sinc: place the model's edges to sub-pixel accuracy, dropped below 2 pixels per wavelength "      \
         "(default on)",                                                                                               \
         NULL, NULL},                                                                                                  \
        {"edges", "mec|bitmap|none",                                                                                   \
         "edge diffraction by equivalent edge currents: on the model's edges with visibility from the z-buffer, plus "  \
         "the double diffraction across flat faces between opposite parallel boundary edges (mec, the default where "   \
         "the model has boundary or crease edges), on edges found in the image (bitmap), or none (plain PO)",          \
         NULL, NULL}

/* Ranks other than 0 under mpirun: no warnings, progress or errors printed; the last error's
 * text kept in cli_last_error (rank 0 reports it: gs_ranks_start). */
extern int cli_quiet_rank;
extern char cli_last_error[GS_ERR_MSG_MAX];
/* The process's argv (main), and it as one shell-quoted line (malloc'd; NULL if out of memory). */
void cli_set_argv(int argc, char **argv);
char *cli_command_line(void);
const char *cli_version(void);
/* The settings of a command that decide its results, one "name=value" line per flag given, in the
 * command's table order (so the order on the command line does not matter), after a first line
 * "grecosim VERSION COMMAND": flags named in skip (NULL-terminated) left out, flags named in files
 * given with the FNV-1a 64 hash and size of the file's contents.  *out malloc'd. */
gs_status cli_settings(const cli_cmd *cmd, const char *const *skip, const char *const *files, char **out,
                       gs_err *err);

/* Progress on stderr when it is a terminal and the job has run over a second. */
typedef struct cli_progress {
    const char *what;
    double t0, last;
    int shown, tty;
} cli_progress;
void cli_progress_start(cli_progress *p, const char *what);
void cli_progress_cb(size_t done, size_t total, void *ud);
void cli_progress_end(cli_progress *p);
double cli_now(void);

int cmd_rcs(cli_cmd *cmd);
int cmd_render(cli_cmd *cmd);
int cmd_targets(cli_cmd *cmd);
int cmd_profile(cli_cmd *cmd);
int cmd_trace(cli_cmd *cmd);
int cmd_hwbench(cli_cmd *cmd);
int cmd_compare(cli_cmd *cmd);
int cmd_preview(cli_cmd *cmd);
int cmd_info(cli_cmd *cmd);
int cmd_convert(cli_cmd *cmd);
extern cli_cmd cli_cmd_rcs, cli_cmd_render, cli_cmd_targets, cli_cmd_profile, cli_cmd_trace, cli_cmd_hwbench,
    cli_cmd_compare, cli_cmd_preview, cli_cmd_info;
extern cli_cmd cli_cmd_convert;
int cmd_ssi(cli_cmd *cmd);
extern cli_cmd cli_cmd_ssi;
extern cli_cmd cli_cmd_isar, cli_cmd_hrrp; /* src/cli/cmd_isar.c */
int cmd_optimise(cli_cmd *cmd);
extern cli_cmd cli_cmd_optimise;

#endif
