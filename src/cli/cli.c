/* Argument parsing, error reporting, target/machine loading and progress for the CLI. */
#include "grecosim/run.h"
#include "cli.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "grecosim/data.h"
#include "grecosim/file.h"
#include "grecosim/journal.h"
#include "grecosim/load.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/osmesa.h"
#include "grecosim/render.h"
#include "grecosim/sim.h"
#include "grecosim/targets.h"

/* ---- ranks other than 0 (mpirun): messages kept, not printed (rank 0 speaks for the job) ---- */
int cli_quiet_rank;
char cli_last_error[GS_ERR_MSG_MAX];

int cli_usage_error(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (cli_quiet_rank)
        vsnprintf(cli_last_error, sizeof cli_last_error, fmt, ap);
    else {
        fputs("grecosim: ", stderr);
        vfprintf(stderr, fmt, ap);
        fputc('\n', stderr);
    }
    va_end(ap);
    return CLI_EXIT_USAGE;
}

void cli_warn(const char *fmt, ...)
{
    va_list ap;
    if (cli_quiet_rank)
        return;
    fputs("grecosim: warning: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_fail(gs_status st, const gs_err *err)
{
    const char *msg = err && err->msg[0] ? err->msg : "unknown error";
    if (cli_quiet_rank)
        snprintf(cli_last_error, sizeof cli_last_error, "%s", msg);
    else
        fprintf(stderr, "grecosim: %s\n", msg);
    switch (st) {
    case GS_ERR_ARG:
    case GS_ERR_PARSE:
    case GS_ERR_RANGE:
    case GS_ERR_IO:
        return CLI_EXIT_USAGE;
    default:
        return CLI_EXIT_FAIL;
    }
}

void cli_help(const cli_cmd *cmd)
{
    const cli_opt *o;
    printf("usage: grecosim %s %s\n\n%s\n\noptions:\n", cmd->name, cmd->usage, cmd->summary);
    for (o = cmd->opts; o->name; o++) {
        char left[64];
        snprintf(left, sizeof left, "--%s%s%s", o->name, o->arg ? " " : "", o->arg ? o->arg : "");
        printf("  %-23s  %s\n", left, o->help); /* two spaces: tools/gen-man.sh splits there */
    }
    printf("  %-23s  %s\n", "--help", "show this help");
}

/* ---- repeatable flags: a metavariable ending in "..." (cli.h); the values of every occurrence,
 * in order, pointing into argv ---- */
#define CLI_REPEAT_MAX 256
static const cli_opt *repeat_opt[CLI_REPEAT_MAX];
static const char *repeat_val[CLI_REPEAT_MAX];
static int repeat_n;

static int is_repeatable(const cli_opt *o)
{
    size_t n = o->arg ? strlen(o->arg) : 0;
    return n > 3 && strcmp(o->arg + n - 3, "...") == 0;
}

int cli_get_all(const cli_cmd *cmd, const char *name, const char **out, int max)
{
    const cli_opt *o;
    int i, n = 0;
    for (o = cmd->opts; o->name; o++)
        if (strcmp(o->name, name) == 0)
            break;
    if (!o->name)
        return 0;
    for (i = 0; i < repeat_n; i++)
        if (repeat_opt[i] == o) {
            if (n < max)
                out[n] = repeat_val[i];
            n++;
        }
    return n;
}
/* ---- end repeatable flags ---- */

int cli_parse(cli_cmd *cmd, int argc, char **argv)
{
    int i;
    for (i = 0; i < argc; i++) {
        const char *a = argv[i], *eq;
        char name[64];
        size_t len;
        cli_opt *o;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            cli_help(cmd);
            return 1;
        }
        if (strncmp(a, "--", 2) != 0)
            return cli_usage_error("%s: unexpected argument '%s' (see 'grecosim %s --help')", cmd->name, a, cmd->name);
        a += 2;
        eq = strchr(a, '=');
        len = eq ? (size_t)(eq - a) : strlen(a);
        if (len >= sizeof name)
            len = sizeof name - 1;
        memcpy(name, a, len);
        name[len] = 0;
        for (o = cmd->opts; o->name; o++)
            if (strcmp(o->name, name) == 0)
                break;
        if (!o->name)
            return cli_usage_error("%s: unknown flag '--%s' (see 'grecosim %s --help')", cmd->name, name, cmd->name);
        if (o->value && !is_repeatable(o))
            return cli_usage_error("%s: --%s given twice", cmd->name, name);
        if (is_repeatable(o)) {
            const char *val;
            if (eq)
                val = eq + 1;
            else if (i + 1 >= argc)
                return cli_usage_error("%s: --%s needs a value (%s)", cmd->name, name, o->arg);
            else
                val = argv[++i];
            if (!*val)
                return cli_usage_error("%s: --%s: empty value", cmd->name, name);
            if (repeat_n == CLI_REPEAT_MAX)
                return cli_usage_error("%s: more than %d repeated flags", cmd->name, CLI_REPEAT_MAX);
            repeat_opt[repeat_n] = o;
            repeat_val[repeat_n++] = val;
            if (!o->value)
                o->value = val;
            continue;
        }
        if (!o->arg) {
            if (eq)
                return cli_usage_error("%s: --%s takes no value", cmd->name, name);
            o->value = "1";
        } else if (strchr(o->arg, ' ')) {
            if (eq || i + 2 >= argc)
                return cli_usage_error("%s: --%s needs two values (%s)", cmd->name, name, o->arg);
            o->value = argv[++i];
            o->value2 = argv[++i];
            if (!*o->value2)
                return cli_usage_error("%s: --%s: empty value", cmd->name, name);
        } else if (eq) {
            o->value = eq + 1;
        } else {
            if (i + 1 >= argc)
                return cli_usage_error("%s: --%s needs a value (%s)", cmd->name, name, o->arg);
            o->value = argv[++i];
        }
        if (o->arg && !*o->value)
            return cli_usage_error("%s: --%s: empty value", cmd->name, name);
    }
    return 0;
}

const char *cli_get(const cli_cmd *cmd, const char *name)
{
    const cli_opt *o;
    for (o = cmd->opts; o->name; o++)
        if (strcmp(o->name, name) == 0)
            return o->value;
    return NULL;
}

const char *cli_get2(const cli_cmd *cmd, const char *name)
{
    const cli_opt *o;
    for (o = cmd->opts; o->name; o++)
        if (strcmp(o->name, name) == 0)
            return o->value2;
    return NULL;
}

int cli_double(const cli_cmd *cmd, const char *name, double def, int positive, double *out)
{
    const char *v = cli_get(cmd, name);
    if (!v) {
        *out = def;
        return 0;
    }
    if (strcmp(name, "freq") == 0 ? gs_parse_freq(v, out) : gs_parse_double(v, out))
        return cli_usage_error("--%s: '%s' is not a finite %s", name, v,
                               strcmp(name, "freq") == 0 ? "frequency (Hz, or with kHz, MHz, GHz)" : "number");
    if (positive && !(*out > 0))
        return cli_usage_error("--%s: %s must be positive", name, v);
    return 0;
}

int cli_long(const cli_cmd *cmd, const char *name, long def, long lo, long hi, long *out)
{
    const char *v = cli_get(cmd, name);
    if (!v) {
        *out = def;
        return 0;
    }
    if (gs_parse_int(v, out))
        return cli_usage_error("--%s: '%s' is not an integer", name, v);
    if (*out < lo || *out > hi)
        return cli_usage_error("--%s: %ld is out of range (%ld..%ld)", name, *out, lo, hi);
    return 0;
}

/* --unit / --scale as metres = x * mul / div: the metric units divide (x / 1000 for mm is the
 * double nearest the metre value whenever x is exact, so a file in millimetres gives the same
 * mesh as its metre copy), inch and foot multiply by their exact definitions. */
gs_status cli_model_unit(const cli_cmd *cmd, double *mul, double *div, gs_err *err)
{
    const char *u = cli_get(cmd, "unit"), *sc = cli_get(cmd, "scale");
    *mul = *div = 1;
    if (u && sc)
        return gs_err_set(err, GS_ERR_ARG, "%s: give --unit or --scale, not both", cmd->name);
    if (sc && (gs_parse_double(sc, mul) || !(*mul > 0)))
        return gs_err_set(err, GS_ERR_ARG, "--scale: '%s' must be a positive number", sc);
    if (u && gs_load_unit(u, mul, div))
        return gs_err_set(err, GS_ERR_ARG, "--unit: '%s' must be m, cm, mm, in or ft", u);
    return GS_OK;
}


gs_status cli_load_target(const cli_cmd *cmd, double fmax_hz, gs_mesh *m, gs_err *err)
{
    const char *spec = cli_get(cmd, "target"), *model = cli_get(cmd, "model"), *cs = cli_get(cmd, "chord");
    double chord = 0, mul = 1, div = 1;
    gs_status st;
    if (!spec == !model)
        return gs_err_set(err, GS_ERR_ARG, "%s: give exactly one of --target SPEC or --model FILE", cmd->name);
    if (cs && (gs_parse_double(cs, &chord) || !(chord > 0)))
        return gs_err_set(err, GS_ERR_ARG, "--chord: '%s' must be a positive length in metres", cs);
    if (model && gs_is_iges_path(model) && (cli_get(cmd, "unit") || cli_get(cmd, "scale")))
        return gs_err_set(err, GS_ERR_ARG, "%s: an IGES file carries its own unit: give no --unit or --scale", model);
    if ((st = cli_model_unit(cmd, &mul, &div, err)) ||
        (st = gs_load_target(spec, model, fmax_hz, chord, mul, div, cli_iges_warn, NULL, m, err)))
        return st;
    if (model && !gs_is_iges_path(model) && !cli_get(cmd, "unit") && !cli_get(cmd, "scale")) {
        gs_vec3 lo, hi;
        double size;
        gs_mesh_bounds(m, &lo, &hi);
        size = gs_v3_norm(gs_v3_sub(hi, lo));
        if (size > CLI_MM_WARN_M)
            cli_warn("%s is %.4g m across: if its unit is millimetres, give --unit mm (or --unit cm, in, ft, --scale S)",
                     model, size);
    }
    return GS_OK;
}

/* ---- IGES models (--model FILE.igs) ---- */

void cli_iges_warn(const char *msg, void *ud)
{
    (void)ud;
    cli_warn("%s", msg);
}

gs_status cli_load_iges(const char *path, double chord_m, double fmax_hz, gs_mesh *m, gs_nurbs_model *keep,
                        gs_tess_report *rep, gs_err *err)
{
    return gs_load_iges(path, chord_m, fmax_hz, m, keep, rep, cli_iges_warn, NULL, err);
}

gs_status cli_load_machine(const cli_cmd *cmd, gs_machine *m, gs_err *err)
{
    const char *name = cli_get(cmd, "machine");
    char path[4096];
    gs_status st;
    gs_machine_default(m);
    if (!name)
        return GS_OK;
    if ((st = gs_data_machine(name, path, sizeof path, err)))
        return st;
    return gs_machine_load(m, path, err);
}

int cli_renderer(const cli_cmd *cmd, gs_renderer_fn *fn)
{
    const char *r = cli_get(cmd, "renderer");
    if (!r || strcmp(r, "fast") == 0) {
        *fn = gs_render_fast;
        return 0;
    }
    if (strcmp(r, "sim") == 0) {
        *fn = gs_render_sim;
        return 0;
    }
    if (strcmp(r, "osmesa") == 0) {
        *fn = gs_render_osmesa;
        return 0;
    }
    return cli_usage_error("--renderer: unknown renderer '%s' (fast, sim or osmesa)", r);
}

gs_status cli_view_req(const cli_cmd *cmd, int default_res, gs_view_req *req, double *theta_deg, double *phi_deg,
                       gs_err *err)
{
    double th = 0, ph = 0, freq = 0, ppw = 16;
    long res = 0, maxres = 4096;
    const char *s;
    if ((s = cli_get(cmd, "theta")) && gs_parse_double(s, &th))
        return gs_err_set(err, GS_ERR_ARG, "--theta: '%s' is not a finite number", s);
    if ((s = cli_get(cmd, "phi")) && gs_parse_double(s, &ph))
        return gs_err_set(err, GS_ERR_ARG, "--phi: '%s' is not a finite number", s);
    if ((s = cli_get(cmd, "freq")) && (gs_parse_freq(s, &freq) || !(freq > 0)))
        return gs_err_set(err, GS_ERR_ARG, "--freq: '%s' must be a positive frequency in Hz", s);
    if ((s = cli_get(cmd, "ppw")) && (gs_parse_double(s, &ppw) || !(ppw > 0)))
        return gs_err_set(err, GS_ERR_ARG, "--ppw: '%s' must be positive", s);
    if ((s = cli_get(cmd, "res")) && (gs_parse_int(s, &res) || res < 1 || res > 65536))
        return gs_err_set(err, GS_ERR_ARG, "--res: '%s' must be a whole number 1..65536", s);
    if ((s = cli_get(cmd, "max-res")) && (gs_parse_int(s, &maxres) || maxres < 8 || maxres > GS_HW_MAX_VIEWPORT))
        return gs_err_set(err, GS_ERR_ARG, "--max-res: '%s' must be a whole number 8..%d", s, GS_HW_MAX_VIEWPORT);
    if (cli_get(cmd, "ppw") && !cli_get(cmd, "freq"))
        return gs_err_set(err, GS_ERR_ARG, "%s: --ppw needs --freq", cmd->name);
    if (cli_get(cmd, "ppw") && cli_get(cmd, "res"))
        return gs_err_set(err, GS_ERR_ARG, "%s: give --ppw or --res, not both", cmd->name);
    req->freq_hz = freq;
    req->ppw = ppw;
    req->res = res ? (int)res : (freq > 0 ? 0 : default_res);
    req->max_res = (int)maxres;
    req->margin_px = 2;
    if (theta_deg)
        *theta_deg = th;
    if (phi_deg)
        *phi_deg = ph;
    return GS_OK;
}

gs_status cli_view(const cli_cmd *cmd, const gs_mesh *m, int default_res, gs_view *v, int *capped, gs_err *err)
{
    gs_view_req req;
    double th, ph;
    gs_status st;
    if ((st = cli_view_req(cmd, default_res, &req, &th, &ph, err)))
        return st;
    return gs_view_fit(v, m, th * GS_PI / 180, ph * GS_PI / 180, &req, capped, err);
}

/* on|off of a flag into *on (default 1). */
static int on_off(const cli_cmd *cmd, const char *name, int *on)
{
    const char *s = cli_get(cmd, name);
    if (!s || strcmp(s, "on") == 0)
        *on = 1;
    else if (strcmp(s, "off") == 0)
        *on = 0;
    else
        return cli_usage_error("--%s: '%s' must be on or off", name, s);
    return 0;
}

int cli_terms(const cli_cmd *cmd, gs_aspect_opts *o)
{
    const char *qs = cli_get(cmd, "quad"), *es = cli_get(cmd, "edges"), *fs = cli_get(cmd, "facets");
    int rc;
    if (!fs || strcmp(fs, "auto") == 0)
        o->facets.mode = GS_FACETS_AUTO;
    else if (strcmp(fs, "exact") == 0)
        o->facets.mode = GS_FACETS_EXACT;
    else if (strcmp(fs, "pixels") == 0)
        o->facets.mode = GS_FACETS_PIXELS;
    else
        return cli_usage_error("--facets: '%s' must be auto, exact or pixels", fs);
    if (!qs || strcmp(qs, "sinc") == 0)
        o->po.quad = GS_QUAD_SINC;
    else if (strcmp(qs, "plain") == 0)
        o->po.quad = GS_QUAD_PLAIN;
    else
        return cli_usage_error("--quad: unknown quadrature '%s' (sinc or plain)", qs);
    if ((rc = on_off(cmd, "silhouette", &o->silhouette.on)) || (rc = on_off(cmd, "subpixel-edges", &o->subpixel_edges.on)))
        return rc;
    if (!es || strcmp(es, "mec") == 0) /* the default: on the model's edges, none where it has none */
        o->edge_currents.mode = GS_EDGES_MEC;
    else if (strcmp(es, "bitmap") == 0)
        o->edge_currents.mode = GS_EDGES_BITMAP;
    else if (strcmp(es, "none") == 0)
        o->edge_currents.mode = GS_EDGES_NONE;
    else
        return cli_usage_error("--edges: '%s' must be mec, bitmap or none", es);
    return 0;
}

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void cli_progress_start(cli_progress *p, const char *what)
{
    p->what = what;
    p->t0 = cli_now();
    p->last = 0;
    p->shown = 0;
    p->tty = isatty(2) && !cli_quiet_rank;
}

void cli_progress_cb(size_t done, size_t total, void *ud)
{
    cli_progress *p = ud;
    double t = cli_now(), el = t - p->t0, rate;
    if (!p->tty || el < 1.0 || (t - p->last < 0.2 && done < total))
        return;
    p->last = t;
    rate = done / el;
    fprintf(stderr, "\r%s: %zu/%zu aspects, %.1f/s, %.0f s left   ", p->what, done, total, rate,
            rate > 0 ? (total - done) / rate : 0.0);
    p->shown = 1;
}

void cli_progress_end(cli_progress *p)
{
    if (p->shown)
        fputc('\n', stderr);
}

/* ---- the command line and the settings of a job (resume, HDF5 attributes) ---- */
static int cli_argc_saved;
static char **cli_argv_saved;

void cli_set_argv(int argc, char **argv)
{
    cli_argc_saved = argc;
    cli_argv_saved = argv;
}

char *cli_command_line(void)
{
    size_t n = 1, k = 0;
    int i;
    char *s;
    for (i = 0; i < cli_argc_saved; i++)
        n += strlen(cli_argv_saved[i]) * 4 + 3;
    if (!(s = malloc(n)))
        return NULL;
    for (i = 0; i < cli_argc_saved; i++) {
        const char *a = cli_argv_saved[i];
        int plain = *a != 0;
        const char *c;
        for (c = a; *c; c++)
            if (!(isalnum((unsigned char)*c) || strchr("-_.,:=/+@%", *c)))
                plain = 0;
        if (i)
            s[k++] = ' ';
        if (plain) {
            strcpy(s + k, a);
            k += strlen(a);
        } else { /* single-quoted for a shell */
            s[k++] = '\'';
            for (c = a; *c; c++) {
                if (*c == '\'') {
                    memcpy(s + k, "'\\''", 4);
                    k += 4;
                } else
                    s[k++] = *c;
            }
            s[k++] = '\'';
        }
    }
    s[k] = 0;
    return s;
}

gs_status cli_settings(const cli_cmd *cmd, const char *const *skip, const char *const *files, char **out,
                       gs_err *err)
{
    const cli_opt *o;
    size_t cap = 4096, len = 0;
    char *s = malloc(cap);
    gs_status st = GS_OK;
    *out = NULL;
    if (!s)
        return gs_err_set(err, GS_ERR_NOMEM, "settings: out of memory");
    len = (size_t)snprintf(s, cap, "grecosim %s %s\n", cli_version(), cmd->name);
    for (o = cmd->opts; o->name; o++) {
        const char *const *k;
        const char *vals[CLI_REPEAT_MAX];
        char line[1024];
        int nv, v, isfile = 0;
        for (k = skip; k && *k; k++)
            if (strcmp(*k, o->name) == 0)
                break;
        if (k && *k)
            continue;
        for (k = files; k && *k; k++)
            if (strcmp(*k, o->name) == 0)
                isfile = 1;
        nv = 0;
        if (o->value && o->arg && strstr(o->arg, "..."))
            nv = cli_get_all(cmd, o->name, vals, CLI_REPEAT_MAX);
        else if (o->value)
            vals[nv++] = o->value;
        if (nv > CLI_REPEAT_MAX)
            nv = CLI_REPEAT_MAX;
        for (v = 0; v < nv; v++) {
            int n;
            if (isfile) {
                /* a file by its contents: FNV-1a 64 of its bytes (unreadable: the loader says why) */
                char *data = NULL;
                size_t size = 0;
                gs_err e2 = {{0}};
                uint64_t h = 0;
                if (gs_read_file(vals[v], &data, &size, &e2) == GS_OK)
                    h = gs_fnv64(GS_FNV64_INIT, data, size);
                free(data);
                n = snprintf(line, sizeof line, "%s=%s fnv64=%016llx bytes=%zu\n", o->name, vals[v], (unsigned long long)h,
                             size);
            } else
                n = snprintf(line, sizeof line, "%s=%s%s%s\n", o->name, vals[v], o->value2 ? " " : "",
                             o->value2 ? o->value2 : "");
            if (n < 0 || (size_t)n >= sizeof line) {
                st = gs_err_set(err, GS_ERR_ARG, "--%s: value too long", o->name);
                goto done;
            }
            if (len + (size_t)n + 1 > cap) {
                char *t;
                cap = 2 * (len + (size_t)n + 1);
                if (!(t = realloc(s, cap))) {
                    st = gs_err_set(err, GS_ERR_NOMEM, "settings: out of memory");
                    goto done;
                }
                s = t;
            }
            memcpy(s + len, line, (size_t)n + 1);
            len += (size_t)n;
        }
    }
done:
    if (st) {
        free(s);
        return st;
    }
    *out = s;
    return GS_OK;
}
