#include "testutil.h"

#include "grecosim/machine.h"
#include "grecosim/run.h"

#include <complex.h>

#include <dirent.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

int gt_failures;
int gt_checks;

int gt_check(int cond, const char *fmt, ...)
{
    va_list ap;
    gt_checks++;
    if (!cond)
        gt_failures++;
    printf("%s ", cond ? "ok  " : "FAIL");
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    printf("\n");
    return cond;
}

int gt_finish(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, gt_checks, gt_failures);
    if (gt_checks == 0)
        return 1;
    return gt_failures ? 1 : 0;
}

int gt_skip(const char *reason)
{
    printf("skipped: %s\n", reason);
    return 77;
}

const char *gt_build_path(const char *rel)
{
    static char buf[4096];
    const char *b = getenv("GS_BUILD");
    snprintf(buf, sizeof buf, "%s/%s", b && *b ? b : "build", rel);
    return buf;
}

const char *gt_tmpdir(void)
{
    static char dir[4096];
    if (!dir[0]) {
        const char *t = getenv("TMPDIR");
        snprintf(dir, sizeof dir, "%s/grecosim-test-XXXXXX", t && *t ? t : "/tmp");
        if (!mkdtemp(dir)) {
            perror("mkdtemp");
            exit(1);
        }
    }
    return dir;
}

int gt_run2(const char *cmd, char *out, size_t outcap, char *errbuf, size_t errcap)
{
    char full[8192], errpath[4200];
    FILE *p, *e;
    size_t n = 0;
    int st;
    {
        const char *t = getenv("TMPDIR");
        int fd;
        snprintf(errpath, sizeof errpath, "%s/gt-stderr-XXXXXX", t && *t ? t : "/tmp");
        if ((fd = mkstemp(errpath)) < 0)
            return -1;
        close(fd);
    }
    snprintf(full, sizeof full, "{ %s\n} 2>'%s'", cmd, errpath);
    p = popen(full, "r");
    if (!p)
        return -1;
    if (out && outcap) {
        n = fread(out, 1, outcap - 1, p);
        out[n] = 0;
    }
    {
        char sink[4096];
        while (fread(sink, 1, sizeof sink, p) > 0)
            ;
    }
    st = pclose(p);
    if (errbuf && errcap) {
        errbuf[0] = 0;
        if ((e = fopen(errpath, "rb"))) {
            size_t k = fread(errbuf, 1, errcap - 1, e);
            errbuf[k] = 0;
            fclose(e);
        }
    }
    remove(errpath);
    if (st == -1 || !WIFEXITED(st))
        return -1;
    return WEXITSTATUS(st);
}

int gt_run(const char *cmd, char *buf, size_t cap)
{
    char *err;
    int rc;
    size_t n;
    if (!buf || !cap)
        return gt_run2(cmd, NULL, 0, NULL, 0);
    if (!(err = malloc(cap)))
        return -1;
    rc = gt_run2(cmd, buf, cap, err, cap);
    n = strlen(buf); /* then what it said on stderr: after the data, never inside it */
    snprintf(buf + n, cap - n, "%s", err);
    free(err);
    return rc;
}

long gt_file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    long n;
    if (!f)
        return -1;
    fseek(f, 0, SEEK_END);
    n = ftell(f);
    fclose(f);
    return n;
}

int gt_exists(const char *path)
{
    struct stat s;
    return stat(path, &s) == 0;
}

double gt_db(double x) { return 10.0 * log10(x); }

void gt_cleanup_tmpdir(void)
{
    char cmd[4200];
    if (gt_failures)
        return;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", gt_tmpdir());
    gt_run(cmd, NULL, 0);
}

uint64_t gt_rand(uint64_t *state)
{
    *state ^= *state >> 12;
    *state ^= *state << 25;
    *state ^= *state >> 27;
    return *state * 2685821657736338717ull;
}

uint64_t gt_xorshift(uint64_t *state)
{
    *state ^= *state << 13;
    *state ^= *state >> 7;
    *state ^= *state << 17;
    return *state;
}

double gt_urand(uint64_t *state)
{
    return (double)(gt_xorshift(state) >> 11) * (1.0 / 9007199254740992.0);
}

double gt_urange(uint64_t *state, double lo, double hi)
{
    return lo + (hi - lo) * gt_urand(state);
}

uint32_t gt_rand32(uint64_t *state)
{
    return (uint32_t)(gt_xorshift(state) >> 11);
}

int64_t gt_rand_range(uint64_t *state, int64_t lo, int64_t hi)
{
    return lo + (int64_t)(gt_rand32(state) % (uint32_t)(hi - lo + 1));
}

gs_cmd gt_cmd(gs_cmd_op op, int32_t i0, int32_t i1)
{
    gs_cmd c;
    memset(&c, 0, sizeof c);
    c.op = op;
    c.i[0] = i0;
    c.i[1] = i1;
    return c;
}

void gt_cmd_push(gs_cmdbuf *b, const gs_cmd *c)
{
    gs_err err;
    if (gs_cmdbuf_push(b, c, &err) != GS_OK) {
        printf("push: %s\n", err.msg);
        exit(1);
    }
}

void gt_cmd_op(gs_cmdbuf *b, gs_cmd_op op, int32_t i0, int32_t i1)
{
    gs_cmd c = gt_cmd(op, i0, i1);
    gt_cmd_push(b, &c);
}

void gt_cmd_viewport(gs_cmdbuf *b, int w, int h, double zscale)
{
    gs_cmd c = gt_cmd(GS_CMD_VIEWPORT, w, h);
    int r;
    c.f[0] = c.f[1] = 1.0f;
    c.f[2] = (float)zscale;
    gt_cmd_push(b, &c);
    c = gt_cmd(GS_CMD_XFORM, 0, 0);
    for (r = 0; r < 3; r++)
        c.f[4 * r + r] = 1.0f;
    gt_cmd_push(b, &c);
    c = gt_cmd(GS_CMD_NXFORM, 0, 0);
    for (r = 0; r < 3; r++)
        c.f[3 * r + r] = 1.0f;
    gt_cmd_push(b, &c);
}

void gt_cmd_vertex(gs_cmdbuf *b, double x, double y, double z, double a, double bb, double cc)
{
    gs_cmd c = gt_cmd(GS_CMD_VERTEX, 0, 0);
    c.f[0] = (float)x;
    c.f[1] = (float)y;
    c.f[2] = (float)z;
    c.f[3] = (float)a;
    c.f[4] = (float)bb;
    c.f[5] = (float)cc;
    gt_cmd_push(b, &c);
}

gs_vec3 gt_face_winding(const gs_mesh *m, size_t f)
{
    gs_vec3 a = m->pos[m->tri[f][0]], b = m->pos[m->tri[f][1]], c = m->pos[m->tri[f][2]];
    return gs_v3_cross(gs_v3_sub(b, a), gs_v3_sub(c, a));
}

double gt_mesh_area(const gs_mesh *m)
{
    double s = 0;
    size_t f;
    for (f = 0; f < m->nfaces; f++)
        s += 0.5 * gs_v3_norm(gt_face_winding(m, f));
    return s;
}

size_t gt_count_edges(const gs_mesh *m, gs_edge_kind kind)
{
    size_t i, n = 0;
    for (i = 0; i < m->nedges; i++)
        n += m->edges[i].kind == kind;
    return n;
}

int gt_count_files(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return -1;
    while ((e = readdir(d)))
        if (e->d_name[0] != '.')
            n++;
    closedir(d);
    return n;
}

void gt_write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    if (f) {
        fputs(text, f);
        fclose(f);
    }
}

int gt_count_lines(const char *s)
{
    int n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

int gt_box_mesh(gs_mesh *m, double w, double l)
{
    static const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    uint32_t id[8];
    int i;
    gs_mesh_init(m);
    for (i = 0; i < 8; i++) {
        gs_vec3 p = gs_v3(i & 4 ? w / 2 : -w / 2, i & 2 ? l / 2 : -l / 2, i & 1 ? w / 2 : -w / 2);
        if (gs_mesh_add_vertex(m, p, gs_v3(0, 0, 1), &id[i]))
            return -1;
    }
    for (i = 0; i < 6; i++) {
        const int *q = quads[i];
        if (gs_mesh_add_face(m, id[q[0]], id[q[1]], id[q[2]], 0) || gs_mesh_add_face(m, id[q[0]], id[q[2]], id[q[3]], 0))
            return -1;
    }
    return gs_mesh_find_edges(m, 30 * GS_PI / 180) ? -1 : 0;
}

size_t gt_open_edges(const gs_mesh *m) { return gs_mesh_open_edges(m); }

size_t gt_rcs_po(const gs_mesh *m, const gs_machine *mach, double freq_hz, const char *theta, const char *phi,
                 double *vv, double *hh, size_t cap)
{
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    gs_machine def;
    size_t n = 0, i;
    gs_err err;
    gs_machine_default(&def);
    gs_rcs_job_init(&job, NULL, NULL);
    job.terms.edge_currents.mode = GS_EDGES_NONE; /* PO references: no edge currents */
    job.threads = 1;
    job.mesh = m;
    job.machine = mach ? mach : &def;
    if (gs_sweep_parse(theta, "--theta", &job.theta_deg, &err) || gs_sweep_parse(phi, "--phi", &job.phi_deg, &err)) {
        printf("sweep: %s\n", err.msg);
        return 0;
    }
    job.freq_hz.start = job.freq_hz.stop = freq_hz;
    job.freq_hz.n = 1;
    job.req.ppw = 16;
    job.req.max_res = 4096;
    job.req.margin_px = 2;
    job.terms.po.quad = GS_QUAD_SINC;
    job.terms.silhouette.on = 1;
    job.terms.subpixel_edges.on = 1;
    if (gs_rcs_run(&job, &rows, &n, NULL, &err) || n > cap) {
        printf("rcs failed: %s\n", n > cap ? "too many rows" : err.msg);
        free(rows);
        return 0;
    }
    for (i = 0; i < n; i++) {
        double complex a = rows[i].S.s[GS_POL_VV], b = rows[i].S.s[GS_POL_HH];
        vv[i] = creal(a) * creal(a) + cimag(a) * cimag(a);
        hh[i] = creal(b) * creal(b) + cimag(b) * cimag(b);
    }
    free(rows);
    return n;
}
