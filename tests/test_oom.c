/*
 * Allocation failure along each loader's and the rcs run's path: linked with
 * -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free (Makefile), so every allocation the
 * library makes passes through the counters below.  For each path, a first run counts its
 * allocation points N; then for every n in 1..N the n-th allocation fails: the call must return
 * GS_ERR_NOMEM (a file loader may also say GS_ERR_IO/PARSE only if it never saw the failure), with
 * every block it allocated freed (live count back to where it was: no leak) and, for writers, no
 * file or temporary left.  Under SANITIZE=address,undefined no report may appear either.  Prints
 * the allocation points of each path.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "grecosim/driver.h"
#include "grecosim/exr.h"
#include "grecosim/file.h"
#include "grecosim/io.h"
#include "grecosim/material.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/render.h"
#include "grecosim/run.h"
#include "grecosim/targets.h"

void *__real_malloc(size_t n);
void *__real_calloc(size_t k, size_t n);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t k, size_t n);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);

static long alloc_count, fail_at, live;
static int failed;

static int should_fail(void)
{
    alloc_count++;
    if (fail_at && alloc_count == fail_at) {
        failed = 1;
        return 1;
    }
    return 0;
}
void *__wrap_malloc(size_t n)
{
    void *p;
    if (should_fail())
        return NULL;
    if ((p = __real_malloc(n)))
        live++;
    return p;
}
void *__wrap_calloc(size_t k, size_t n)
{
    void *p;
    if (should_fail())
        return NULL;
    if ((p = __real_calloc(k, n)))
        live++;
    return p;
}
void *__wrap_realloc(void *p, size_t n)
{
    void *q;
    if (should_fail())
        return NULL;
    q = __real_realloc(p, n);
    if (q && !p)
        live++;
    if (p && n == 0 && !q)
        live--;
    return q;
}
void __wrap_free(void *p)
{
    if (p)
        live--;
    __real_free(p);
}

typedef gs_status (*path_fn)(gs_err *err);

static char dir[4096], stl_a[4200], stl_b[4200], obj[4200], igs[4200], ini[4200], mat[4200], trc[4200], exr[4200],
    outp[4200];

static gs_status p_stl_ascii(gs_err *e)
{
    gs_mesh m;
    gs_status st;
    gs_mesh_init(&m);
    st = gs_stl_load(stl_a, &m, e);
    gs_mesh_release(&m);
    return st;
}
static gs_status p_stl_binary(gs_err *e)
{
    gs_mesh m;
    gs_status st;
    gs_mesh_init(&m);
    st = gs_model_load(stl_b, &m, e);
    gs_mesh_release(&m);
    return st;
}
static gs_status p_obj(gs_err *e)
{
    gs_mesh m;
    gs_status st;
    gs_mesh_init(&m);
    st = gs_obj_load(obj, &m, e);
    gs_mesh_release(&m);
    return st;
}
static gs_status p_iges_tess(gs_err *e)
{
    gs_nurbs_model md;
    gs_mesh m;
    gs_status st;
    gs_nurbs_model_init(&md);
    gs_mesh_init(&m);
    st = gs_iges_read(igs, &md, NULL, NULL, NULL, e);
    if (!st)
        st = gs_nurbs_model_tessellate(&md, 0.01, &m, NULL, e);
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
    return st;
}
static gs_status p_machine(gs_err *e)
{
    gs_machine m;
    return gs_machine_load(&m, ini, e);
}
static gs_status p_materials(gs_err *e)
{
    gs_mat_specs t;
    gs_status st;
    gs_mat_specs_init(&t);
    st = gs_mat_specs_load(&t, mat, e);
    if (!st)
        st = gs_mat_specs_add(&t, "ram=resistive:rs=2", e);
    gs_mat_specs_release(&t);
    return st;
}
static gs_status p_trace(gs_err *e)
{
    gs_cmdbuf b;
    gs_machine m;
    gs_frame fb = {0};
    gs_exec_stats s;
    gs_status st;
    gs_cmdbuf_init(&b);
    gs_machine_default(&m);
    st = gs_trace_read(trc, &b, e);
    if (!st)
        st = gs_trace_check_work(trc, &b, e);
    if (!st)
        st = gs_hw_execute(&m, &b, &fb, &s, e);
    gs_frame_release(&fb);
    gs_cmdbuf_release(&b);
    return st;
}
static gs_status p_exr(gs_err *e)
{
    gs_exr_image img;
    gs_status st = gs_exr_read(exr, &img, e);
    if (!st)
        gs_exr_image_release(&img);
    return st;
}
static gs_status p_target(gs_err *e)
{
    gs_mesh m;
    gs_status st;
    gs_mesh_init(&m);
    st = gs_target_build("almond", 0.01, &m, e);
    gs_mesh_release(&m);
    return st;
}
/* the rcs command's path: target, job, run (view, render, chain of terms), the CSV's outfile */
static gs_status p_rcs(gs_err *e)
{
    gs_mesh m;
    gs_machine mach;
    gs_rcs_job job;
    gs_rcs_row *rows = NULL;
    size_t n = 0;
    gs_status st;
    gs_mesh_init(&m);
    gs_machine_default(&mach);
    if ((st = gs_target_build("plate:a=0.1,b=0.1", 0.01, &m, e)))
        return st;
    gs_rcs_job_init(&job, &m, &mach);
    job.threads = 1;
    if (!(st = gs_sweep_parse("0:20:10", "--theta", &job.theta_deg, e)) &&
        !(st = gs_sweep_parse("3e9:6e9:3e9", "--freq", &job.freq_hz, e))) {
        job.req.res = 32;
        st = gs_rcs_run(&job, &rows, &n, NULL, e);
    }
    if (!st) {
        gs_outfile o;
        if (!(st = gs_outfile_open(&o, outp, e))) {
            fprintf(o.f, "%zu rows\n", n);
            st = gs_outfile_commit(&o, e);
        }
    }
    free(rows);
    gs_mesh_release(&m);
    return st;
}

int main(void)
{
    static const struct {
        const char *name;
        path_fn fn;
        int needs_exr;
    } paths[] = {{"STL (ASCII)", p_stl_ascii, 0}, {"STL (binary, gs_model_load)", p_stl_binary, 0}, {"OBJ", p_obj, 0},
                 {"IGES read + tessellate", p_iges_tess, 0}, {"machine .ini", p_machine, 0},
                 {"material file + flag", p_materials, 0}, {"trace read + replay", p_trace, 0},
                 {"EXR read", p_exr, 1}, {"target build (almond)", p_target, 0},
                 {"rcs: target, gs_rcs_run, CSV outfile", p_rcs, 0}};
    size_t k;
    gs_err e;
    int base_files;
    snprintf(dir, sizeof dir, "%s", gt_tmpdir());
    snprintf(stl_a, sizeof stl_a, "%s/a.stl", dir);
    snprintf(stl_b, sizeof stl_b, "%s/b.stl", dir);
    snprintf(obj, sizeof obj, "%s/m.obj", dir);
    snprintf(igs, sizeof igs, "%s/m.igs", dir);
    snprintf(ini, sizeof ini, "hw/machines/vgx.ini");
    snprintf(mat, sizeof mat, "%s/m.mat", dir);
    snprintf(trc, sizeof trc, "%s/m.trace", dir);
    snprintf(exr, sizeof exr, "%s/m.exr", dir);
    snprintf(outp, sizeof outp, "%s/out.csv", dir);
    gt_write_file(stl_a, "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                         "endfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n"
                         "endfacet\nendsolid t\n");
    gt_write_file(obj, "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nusemtl paint\nf 1//1 2//1 3//1 4//1\n"
                       "usemtl ram\nf 1 3 2\n");
    gt_write_file(mat, "# m\npaint = impedance:eta=0.5+0.1j\nram = resistive:rs=1\n");
    {
        gs_mesh m;
        gs_nurbs_model md;
        gs_view v;
        gs_view_req rq = {0, 0, 24, 64, 2};
        gs_cmdbuf b;
        gs_machine mach;
        gs_frame fb = {0};
        int capped;
        gs_mesh_init(&m);
        gs_nurbs_model_init(&md);
        gs_cmdbuf_init(&b);
        gs_machine_default(&mach);
        if (gs_target_build("trihedral:a=0.2", 0.02, &m, &e) || gs_stl_write(stl_b, &m, &e) ||
            gs_target_build_nurbs("sphere:r=0.2", &md, &e) || gs_iges_write(igs, &md, &e) ||
            gs_view_fit(&v, &m, 0.7, 0.3, &rq, &capped, &e) || gs_driver_encode(&m, &v, &b, &e) ||
            gs_trace_write(trc, &b, &e) || gs_render_fast(&mach, &m, &v, &fb, NULL, &e) ||
            (gs_exr_available() && gs_exr_write_frame(exr, &fb, &v, NULL, &e))) {
            gt_check(0, "inputs written: %s", e.msg);
            return gt_finish("test_oom");
        }
        gs_frame_release(&fb);
        gs_cmdbuf_release(&b);
        gs_nurbs_model_release(&md);
        gs_mesh_release(&m);
    }
    base_files = gt_count_files(dir);
    for (k = 0; k < sizeof paths / sizeof paths[0]; k++) {
        long n, total, bad_status = 0, leaks = 0, files = 0, first_bad = 0;
        char why[600] = "";
        gs_status st;
        if (paths[k].needs_exr && !gs_exr_available())
            continue;
        fail_at = 0;
        alloc_count = 0;
        st = paths[k].fn(&e);
        total = alloc_count;
        if (!gt_check(st == GS_OK, "%s: runs (%s)", paths[k].name, st ? e.msg : "ok"))
            continue;
        remove(outp);
        for (n = 1; n <= total; n++) {
            long live0 = live;
            alloc_count = 0;
            fail_at = n;
            failed = 0;
            e.msg[0] = 0;
            st = paths[k].fn(&e);
            fail_at = 0;
            if (failed && st != GS_ERR_NOMEM) {
                if (!bad_status++)
                    first_bad = n, snprintf(why, sizeof why, "status %d: %s", (int)st, e.msg);
            }
            if (live != live0)
                leaks++;
            if (gt_count_files(dir) != base_files)
                files++; /* a partial output or a temporary left */
            remove(outp);
        }
        if (bad_status)
            printf("  %s: first wrong status at allocation %ld: %s\n", paths[k].name, first_bad, why);
        gt_check(bad_status == 0 && leaks == 0 && files == 0,
                 "%s: %ld allocation points, each failed in turn: %ld not GS_ERR_NOMEM, %ld leaked, %ld left a file",
                 paths[k].name, total, bad_status, leaks, files);
    }
    gt_cleanup_tmpdir();
    return gt_finish("test_oom");
}
