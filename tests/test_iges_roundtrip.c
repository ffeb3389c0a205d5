/* IGES export and re-import: a model built from the nurbs.h constructors (a sphere, a reversed
 * torus with a material, a bilinear plate trimmed by the domain's rectangle with two holes: a
 * circle and a two-arc circle, which goes through a 102) written by gs_iges_write and read back
 * by gs_iges_read.  Knots and weights must come back bit for bit (17 significant digits), control
 * points to 1 ulp of the division x = (w x) / w, evaluated points to 1e-15 of the size; the
 * reversed face comes back transposed (u, v swapped), its normal must be the opposite of
 * unit(S_u x S_v) at the swapped parameters.  The same for the exact NURBS forms of the built-in
 * targets (gs_target_build_nurbs).  Then a tessellation through binary STL and back. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/nurbs_model.h"
#include "grecosim/targets.h"
#include "testutil.h"

static gs_status add(gs_nurbs_model *md, gs_nurbs_face *f)
{
    gs_err e;
    gs_status st = gs_nurbs_model_add_face(md, f, &e);
    if (st)
        printf("add_face: %s\n", e.msg);
    return st;
}

static void loop_of(gs_trim_loop *l, gs_nurbs_curve *c, int n)
{
    int k;
    l->ncurves = n;
    l->curves = malloc((size_t)n * sizeof *l->curves);
    for (k = 0; k < n; k++)
        l->curves[k] = c[k];
}

static int build(gs_nurbs_model *md)
{
    gs_nurbs_face f;
    gs_nurbs_curve c[4];
    gs_err e;
    int steel, k;
    gs_nurbs_model_init(md);
    /* sphere */
    gs_nurbs_face_init(&f);
    if (gs_nurbs_surface_sphere(&f.surf, gs_v3(0.1, -0.2, 0.3), gs_v3(0, 0, 1), 0.75, &e) || add(md, &f))
        return -1;
    /* torus, reversed, steel */
    gs_nurbs_face_init(&f);
    if (gs_nurbs_surface_torus(&f.surf, gs_v3(2, 0, 0), gs_v3(0.3, 0.4, 1), 0.5, 0.125, &e) ||
        gs_nurbs_model_material(md, "steel", &steel, &e))
        return -1;
    f.reversed = 1;
    f.material = steel;
    if (add(md, &f))
        return -1;
    /* trimmed plate: outer = the domain's rectangle, a circle hole, a two-arc hole */
    gs_nurbs_face_init(&f);
    if (gs_nurbs_surface_bilinear(&f.surf, gs_v3(-1, -1, -0.5), gs_v3(1.5, -1, -0.5), gs_v3(-1, 0.8, -0.5),
                                  gs_v3(1.5, 0.8, -0.25), &e))
        return -1;
    f.loops = calloc(3, sizeof *f.loops);
    f.nloops = 3;
    for (k = 0; k < 4; k++)
        gs_nurbs_curve_init(&c[k]);
    gs_nurbs_curve_line(&c[0], gs_v3(0, 0, 0), gs_v3(1, 0, 0), NULL);
    gs_nurbs_curve_line(&c[1], gs_v3(1, 0, 0), gs_v3(1, 1, 0), NULL);
    gs_nurbs_curve_line(&c[2], gs_v3(1, 1, 0), gs_v3(0, 1, 0), NULL);
    gs_nurbs_curve_line(&c[3], gs_v3(0, 1, 0), gs_v3(0, 0, 0), NULL);
    loop_of(&f.loops[0], c, 4);
    for (k = 0; k < 4; k++)
        gs_nurbs_curve_init(&c[k]);
    if (gs_nurbs_curve_arc(&c[0], gs_v3(0.3, 0.3, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.15, 0, 2 * GS_PI, &e))
        return -1;
    loop_of(&f.loops[1], c, 1);
    gs_nurbs_curve_init(&c[0]);
    if (gs_nurbs_curve_arc(&c[0], gs_v3(0.7, 0.65, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.2, 0, GS_PI, &e) ||
        gs_nurbs_curve_arc(&c[1], gs_v3(0.7, 0.65, 0), gs_v3(1, 0, 0), gs_v3(0, 1, 0), 0.2, GS_PI, 2 * GS_PI, &e))
        return -1;
    loop_of(&f.loops[2], c, 2);
    if (add(md, &f))
        return -1;
    return gs_nurbs_model_check(md, &e) ? -1 : 0;
}

/* Largest |a - b| over n doubles, and whether all are equal. */
static double maxdiff(const double *a, const double *b, int n, int *exact)
{
    double d = 0;
    int k;
    *exact = 1;
    for (k = 0; k < n; k++) {
        d = fmax(d, fabs(a[k] - b[k]));
        if (a[k] != b[k])
            *exact = 0;
    }
    return d;
}

/* Euclidean control points and weights of a against b (b possibly transposed). */
static void cmp_net(const char *what, const gs_nurbs_surface *a, const gs_nurbs_surface *b, int transposed,
                    double size)
{
    int i, j, wexact = 1;
    double worst = 0;
    for (j = 0; j < a->ncp_v; j++)
        for (i = 0; i < a->ncp_u; i++) {
            double wa, wb;
            gs_vec3 pa = gs_nurbs_surface_get_point(a, i, j, &wa);
            gs_vec3 pb = transposed ? gs_nurbs_surface_get_point(b, j, i, &wb) : gs_nurbs_surface_get_point(b, i, j, &wb);
            worst = fmax(worst, gs_v3_norm(gs_v3_sub(pa, pb)));
            if (wa != wb)
                wexact = 0;
        }
    gt_check(wexact && worst <= 1e-15 * size, "%s: weights identical %d, control points within %.3g m (<= 1e-15 x "
             "size %.3g)", what, wexact, worst, size);
}

static void cmp_face(int fi, const gs_nurbs_face *a, const gs_nurbs_face *b, double size)
{
    char what[64];
    const gs_nurbs_surface *sa = &a->surf, *sb = &b->surf;
    int tr = a->reversed != 0, ex_u, ex_v, k, l, c, i, j;
    double du, dv, worst = 0, nworst = 0;
    snprintf(what, sizeof what, "face %d%s", fi, tr ? " (reversed: transposed)" : "");
    if (!gt_check((tr ? sa->degree_u == sb->degree_v && sa->degree_v == sb->degree_u && sa->ncp_u == sb->ncp_v &&
                            sa->ncp_v == sb->ncp_u
                      : sa->degree_u == sb->degree_u && sa->degree_v == sb->degree_v && sa->ncp_u == sb->ncp_u &&
                            sa->ncp_v == sb->ncp_v) &&
                      b->reversed == 0 && b->nloops == a->nloops,
                  "%s: degrees (%d, %d) -> (%d, %d), net %d x %d -> %d x %d, %d loops -> %d, reversed -> %d", what,
                  sa->degree_u, sa->degree_v, sb->degree_u, sb->degree_v, sa->ncp_u, sa->ncp_v, sb->ncp_u, sb->ncp_v,
                  a->nloops, b->nloops, b->reversed))
        return;
    du = maxdiff(sa->knots_u, tr ? sb->knots_v : sb->knots_u, sa->nknots_u, &ex_u);
    dv = maxdiff(sa->knots_v, tr ? sb->knots_u : sb->knots_v, sa->nknots_v, &ex_v);
    gt_check(ex_u && ex_v, "%s: knots identical (u %d, v %d; max diff %.3g, %.3g)", what, ex_u, ex_v, du, dv);
    cmp_net(what, sa, sb, tr, size);
    for (j = 0; j <= 8; j++)
        for (i = 0; i <= 8; i++) {
            double u0, u1, v0, v1, u, v;
            gs_vec3 pa, pb, na, nb;
            gs_nurbs_surface_domain(sa, &u0, &u1, &v0, &v1);
            u = u0 + (u1 - u0) * (i + 0.5) / 9.5;
            v = v0 + (v1 - v0) * (j + 0.5) / 9.5;
            pa = gs_nurbs_surface_point(sa, u, v);
            pb = tr ? gs_nurbs_surface_point(sb, v, u) : gs_nurbs_surface_point(sb, u, v);
            worst = fmax(worst, gs_v3_norm(gs_v3_sub(pa, pb)));
            if (!gs_nurbs_surface_normal(sa, u, v, &na, NULL) &&
                !(tr ? gs_nurbs_surface_normal(sb, v, u, &nb, NULL) : gs_nurbs_surface_normal(sb, u, v, &nb, NULL))) {
                gs_vec3 outa = tr ? gs_v3_scale(na, -1) : na; /* the outward normals */
                nworst = fmax(nworst, gs_v3_norm(gs_v3_sub(outa, nb)));
            }
        }
    gt_check(worst <= 1e-15 * size && nworst <= 1e-12, "%s: 81 points within %.3g m (<= 1e-15 x size), outward normals "
             "within %.3g (<= 1e-12)", what, worst, nworst);
    for (l = 0; l < a->nloops; l++) {
        int ok = a->loops[l].ncurves == b->loops[l].ncurves, exact = 1;
        double cw = 0;
        for (c = 0; ok && c < a->loops[l].ncurves; c++) {
            const gs_nurbs_curve *ca = &a->loops[l].curves[c], *cb = &b->loops[l].curves[c];
            if (ca->ncp != cb->ncp || ca->degree != cb->degree) {
                ok = 0;
                break;
            }
            maxdiff(ca->knots, cb->knots, ca->nknots, &ex_u);
            exact &= ex_u;
            for (k = 0; k < ca->ncp; k++) {
                double wa, wb;
                gs_vec3 pa = gs_nurbs_curve_get_point(ca, k, &wa), pb = gs_nurbs_curve_get_point(cb, k, &wb);
                if (tr) {
                    double t = pb.x;
                    pb.x = pb.y;
                    pb.y = t;
                }
                cw = fmax(cw, fmax(fabs(pa.x - pb.x), fabs(pa.y - pb.y)));
                exact &= wa == wb;
            }
        }
        gt_check(ok && exact && cw <= 1e-15, "face %d loop %d: %d curves -> %d, knots and weights identical %d, (u, v) "
                 "points within %.3g (<= 1e-15)", fi, l, a->loops[l].ncurves, b->loops[l].ncurves, exact, cw);
    }
}

/* The whole model (sphere, torus, trimmed plate) tessellated, through binary STL and back. */
static void stl_roundtrip(const gs_nurbs_model *md)
{
    gs_nurbs_model sub = *md;
    gs_mesh m, back;
    gs_tess_report rep;
    gs_err e;
    gs_status st;
    char path[1024];
    size_t i;
    double worst = 0;
    gs_mesh_init(&m);
    gs_mesh_init(&back);
    snprintf(path, sizeof path, "%s/rt.stl", gt_tmpdir());
    st = gs_nurbs_model_tessellate(&sub, 2e-3, &m, &rep, &e);
    if (!gt_check(st == GS_OK, "tessellate sphere, torus and trimmed plate at 2 mm: %s", st ? e.msg : "ok"))
        return;
    st = gs_stl_write(path, &m, &e);
    if (!st)
        st = gs_stl_load(path, &back, &e);
    if (gt_check(st == GS_OK, "STL write and load: %s", st ? e.msg : "ok")) {
        /* every loaded vertex is a float rounding of a written one: check against the nearest */
        for (i = 0; i < back.nverts; i++) {
            double best = INFINITY;
            size_t j;
            for (j = 0; j < m.nverts; j++)
                best = fmin(best, gs_v3_norm(gs_v3_sub(back.pos[i], m.pos[j])));
            worst = fmax(worst, best);
        }
        gt_check(back.nfaces == m.nfaces && back.nverts == m.nverts && worst <= 3 * 2.4e-7,
                 "STL round trip: %zu -> %zu triangles, %zu -> %zu vertices, worst vertex moved %.3g m (float "
                 "rounding, <= 3 ulp at 2.5 m: 7.2e-7), chord error measured %.3g m (<= 2e-3)", m.nfaces, back.nfaces,
                 m.nverts, back.nverts, worst, rep.max_err_m);
        gt_check(rep.max_err_m <= 2e-3, "tessellation report: max chordal error %.3g m <= chord 2e-3", rep.max_err_m);
    }
    gs_mesh_release(&m);
    gs_mesh_release(&back);
}

int main(void)
{
    gs_nurbs_model md, back;
    gs_iges_info info;
    gs_err e;
    gs_status st;
    char path[1024], path2[1024];
    int f;
    double size;
    if (!gt_check(build(&md) == 0, "build the model: sphere, reversed torus (steel), plate with two holes"))
        return gt_finish("test_iges_roundtrip");
    size = gs_nurbs_model_size(&md);
    snprintf(path, sizeof path, "%s/rt.igs", gt_tmpdir());
    st = gs_iges_write(path, &md, &e);
    if (!gt_check(st == GS_OK, "gs_iges_write %s: %s (%ld bytes)", path, st ? e.msg : "ok", gt_file_size(path)))
        return gt_finish("test_iges_roundtrip");
    gs_nurbs_model_init(&back);
    st = gs_iges_read(path, &back, &info, NULL, NULL, &e);
    if (gt_check(st == GS_OK && back.nfaces == md.nfaces && info.unit_m == 1.0,
                 "read back: %s, %d faces (%d), unit %.17g m (1)", st ? e.msg : "ok", back.nfaces, md.nfaces,
                 info.unit_m)) {
        for (f = 0; f < md.nfaces; f++)
            cmp_face(f, &md.faces[f], &back.faces[f], size);
        gt_check(strcmp(back.mat_names[back.faces[1].material], "steel") == 0 && back.faces[0].material == 0,
                 "materials: face 1 '%s' (steel, through a 314's CNAME), face 0 '%s' (default)",
                 back.mat_names[back.faces[1].material], back.mat_names[back.faces[0].material]);
        /* the file written again from what was read gives the same model again */
        snprintf(path2, sizeof path2, "%s/rt2.igs", gt_tmpdir());
        {
            gs_nurbs_model again;
            gs_nurbs_model_init(&again);
            st = gs_iges_write(path2, &back, &e);
            if (!st)
                st = gs_iges_read(path2, &again, NULL, NULL, NULL, &e);
            if (gt_check(st == GS_OK && again.nfaces == back.nfaces, "second round trip: %s", st ? e.msg : "ok")) {
                int same = 1, k;
                for (f = 0; f < back.nfaces; f++) {
                    const gs_nurbs_surface *a = &back.faces[f].surf, *b = &again.faces[f].surf;
                    same &= a->ncp_u == b->ncp_u && a->ncp_v == b->ncp_v;
                    for (k = 0; same && k < 4 * a->ncp_u * a->ncp_v; k++)
                        same &= fabs(a->cpw[k] - b->cpw[k]) <= 1e-15 * size;
                }
                gt_check(same, "second round trip: every face's homogeneous net within 1e-15 x size of the first");
            }
            gs_nurbs_model_release(&again);
        }
    }
    /* the writer's refusals leave no file */
    {
        gs_nurbs_model empty;
        char bad[1024];
        gs_nurbs_model_init(&empty);
        snprintf(bad, sizeof bad, "%s/empty.igs", gt_tmpdir());
        st = gs_iges_write(bad, &empty, &e);
        gt_check(st == GS_ERR_ARG && !gt_exists(bad), "write an empty model: status %d (GS_ERR_ARG), \"%s\", no file",
                 st, e.msg);
        st = gs_iges_write("/nonexistent-dir/x.igs", &md, &e);
        gt_check(st == GS_ERR_IO, "write into a missing folder: status %d (GS_ERR_IO), \"%s\"", st, e.msg);
    }
    /* the built-in targets' exact NURBS forms through IGES and back, face by face */
    {
        static const char *const specs[] = {"sphere:r=0.7", "plate:a=1,b=0.5", "disc:r=0.3", "cylinder:r=0.5,l=1",
                                            "ellipsoid", "dihedral", "trihedral:shape=square", "ogive"};
        size_t t;
        for (t = 0; t < sizeof specs / sizeof *specs; t++) {
            gs_nurbs_model tm, tb;
            char tp[1024];
            gs_nurbs_model_init(&tm);
            gs_nurbs_model_init(&tb);
            snprintf(tp, sizeof tp, "%s/target.igs", gt_tmpdir());
            st = gs_target_build_nurbs(specs[t], &tm, &e);
            if (!st)
                st = gs_iges_write(tp, &tm, &e);
            if (!st)
                st = gs_iges_read(tp, &tb, NULL, NULL, NULL, &e);
            if (gt_check(st == GS_OK && tb.nfaces == tm.nfaces, "target %s: NURBS form written and read back: %s, %d "
                         "faces -> %d", specs[t], st ? e.msg : "ok", tm.nfaces, tb.nfaces)) {
                printf("  target %s:\n", specs[t]);
                for (f = 0; f < tm.nfaces; f++)
                    cmp_face(f, &tm.faces[f], &tb.faces[f], gs_nurbs_model_size(&tm));
            }
            gs_nurbs_model_release(&tm);
            gs_nurbs_model_release(&tb);
        }
    }
    stl_roundtrip(&md);
    gs_nurbs_model_release(&back);
    gs_nurbs_model_release(&md);
    gt_cleanup_tmpdir();
    return gt_finish("test_iges_roundtrip");
}
