#include "testutil.h"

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

typedef struct gt_edge_rec {
    uint32_t a, b; /* a < b */
    int dir;       /* +1 if the triangle runs a -> b */
} gt_edge_rec;

static int gt_cmp_edge(const void *x, const void *y)
{
    const gt_edge_rec *p = x, *q = y;
    if (p->a != q->a)
        return p->a < q->a ? -1 : 1;
    if (p->b != q->b)
        return p->b < q->b ? -1 : 1;
    return p->dir - q->dir;
}

/* Position representative of every vertex: the lowest index at exactly its position (vertices
 * at one position with different normals, as along a crease, are one point of the surface). */
static const gs_mesh *gt_sort_mesh;
static int gt_cmp_vert(const void *x, const void *y)
{
    const gs_vec3 *a = &gt_sort_mesh->pos[*(const uint32_t *)x], *b = &gt_sort_mesh->pos[*(const uint32_t *)y];
    if (a->x != b->x)
        return a->x < b->x ? -1 : 1;
    if (a->y != b->y)
        return a->y < b->y ? -1 : 1;
    if (a->z != b->z)
        return a->z < b->z ? -1 : 1;
    return *(const uint32_t *)x < *(const uint32_t *)y ? -1 : 1;
}

/* Edges (by position) not used exactly twice in opposite directions (0: closed and consistently
 * oriented). */
size_t gt_open_edges(const gs_mesh *m)
{
    gt_edge_rec *e = malloc(3 * m->nfaces * sizeof *e + 1);
    uint32_t *order = malloc((m->nverts + 1) * sizeof *order), *rep = malloc((m->nverts + 1) * sizeof *rep);
    size_t n = 0, i, bad = 0;
    int k;
    if (!e || !order || !rep)
        return (size_t)-1;
    for (i = 0; i < m->nverts; i++)
        order[i] = (uint32_t)i;
    gt_sort_mesh = m;
    qsort(order, m->nverts, sizeof *order, gt_cmp_vert);
    for (i = 0; i < m->nverts; i++) {
        const gs_vec3 *a = &m->pos[order[i]], *b = i ? &m->pos[order[i - 1]] : NULL;
        rep[order[i]] = (b && a->x == b->x && a->y == b->y && a->z == b->z) ? rep[order[i - 1]] : order[i];
    }
    for (i = 0; i < m->nfaces; i++)
        for (k = 0; k < 3; k++) {
            uint32_t a = rep[m->tri[i][k]], b = rep[m->tri[i][(k + 1) % 3]];
            e[n].a = a < b ? a : b;
            e[n].b = a < b ? b : a;
            e[n].dir = a < b ? 1 : -1;
            n++;
        }
    qsort(e, n, sizeof *e, gt_cmp_edge);
    for (i = 0; i < n;) {
        size_t j = i;
        while (j < n && e[j].a == e[i].a && e[j].b == e[i].b)
            j++;
        if (j - i != 2 || e[i].dir == e[i + 1].dir)
            bad++;
        i = j;
    }
    free(e);
    free(order);
    free(rep);
    return bad;
}
