/* IGES import of the small hand-made files in tests/data/iges (made by mkiges.py there, each
 * entity written out by hand): units to metres, a 144 with a hole, 124 chains, 314 colours, the
 * tolerated variants (no line breaks, zero-padded sequence numbers with CRLF, a slightly
 * decreasing knot vector) each with its warning, blanked and dependent surfaces, a B-rep face
 * whose loop is projected from model space, a 143 with a projected hole, a 144 whose 142 has only
 * a model-space curve, an unsupported type; then malformed files, each a GS_ERR_PARSE
 * "FILE:LINE: why" at the expected line, and a few more made here. The references are
 * hand-worked: the corners' coordinates in the file times the unit, the transforms applied by
 * hand. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "grecosim/nurbs_model.h"
#include "testutil.h"

#define DATA "tests/data/iges/"

typedef struct warns {
    int n;
    char all[4096];
} warns;

static void on_warn(const char *msg, void *ud)
{
    warns *w = ud;
    size_t l = strlen(w->all);
    w->n++;
    snprintf(w->all + l, sizeof w->all - l, "%s\n", msg);
    printf("    warning: %s\n", msg);
}

static gs_status load(const char *path, gs_nurbs_model *md, gs_iges_info *info, warns *w, gs_err *err)
{
    memset(w, 0, sizeof *w);
    gs_nurbs_model_init(md);
    return gs_iges_read(path, md, info, on_warn, w, err);
}

static double vdist(gs_vec3 a, gs_vec3 b) { return gs_v3_norm(gs_v3_sub(a, b)); }

/* S at the domain's corner (iu, iv) in {0,1}^2 against the expected point. */
static void corner(const char *what, const gs_nurbs_face *f, int iu, int iv, gs_vec3 want, double tol)
{
    double u0, u1, v0, v1;
    gs_vec3 p;
    gs_nurbs_surface_domain(&f->surf, &u0, &u1, &v0, &v1);
    p = gs_nurbs_surface_point(&f->surf, iu ? u1 : u0, iv ? v1 : v0);
    gt_check(vdist(p, want) <= tol, "%s: S(%c, %c) = (%.17g, %.17g, %.17g), expected (%.17g, %.17g, %.17g), |d| %.3g <= %.1g",
             what, iu ? '1' : '0', iv ? '1' : '0', p.x, p.y, p.z, want.x, want.y, want.z, vdist(p, want), tol);
}

static void inch_plate(const char *file, const char *warning)
{
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    const double in = 0.0254; /* m per inch: 10 x 5 inch plate */
    if (!gt_check(st == GS_OK, "%s: read (%s)", file, st ? err.msg : "ok")) {
        gs_nurbs_model_release(&md);
        return;
    }
    gt_check(md.nfaces == 1 && info.unit_m == in, "%s: %d face, unit %.17g m (inch = %.17g m)", file, md.nfaces,
             info.unit_m, in);
    corner(file, &md.faces[0], 0, 0, gs_v3(0, 0, 0), 1e-16);
    corner(file, &md.faces[0], 1, 1, gs_v3(10 * in, 5 * in, 0), 1e-16);
    corner(file, &md.faces[0], 1, 0, gs_v3(10 * in, 0, 0), 1e-16);
    if (warning)
        gt_check(w.n == 1 && strstr(w.all, warning) && strstr(w.all, file) == w.all,
                 "%s: %d warning(s), expected one \"FILE:LINE: ...%s...\"", file, w.n, warning);
    else
        gt_check(w.n == 0, "%s: %d warnings (expected none)", file, w.n);
    gs_nurbs_model_release(&md);
}

static void hole(void)
{
    const char *file = DATA "hole.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    const gs_nurbs_face *f;
    double worst = 0;
    int k, in_hole, in_plate, outside;
    if (!gt_check(st == GS_OK && md.nfaces == 1, "%s: read, %d face (%s)", file, md.nfaces, st ? err.msg : "ok"))
        goto out;
    f = &md.faces[0];
    gt_check(info.unit_m == 1e-3 && f->de == 19 && f->surf_de == 1 && info.blanked == 0,
             "hole.igs: unit %.17g m (mm), face DE %d (144 at 19), surface DE %d (1), %d blanked (the base is the "
             "144's, not counted)", info.unit_m, f->de, f->surf_de, info.blanked);
    corner("hole.igs (100 mm plate)", f, 1, 1, gs_v3(0.1, 0.1, 0), 1e-17);
    if (!gt_check(f->nloops == 2 && f->loops[0].ncurves == 4 && f->loops[1].ncurves == 1,
                  "hole.igs: %d loops (2), outer of %d curves (4 lines of the 102), hole of %d (1 circle)", f->nloops,
                  f->nloops > 0 ? f->loops[0].ncurves : 0, f->nloops > 1 ? f->loops[1].ncurves : 0))
        goto out;
    for (k = 0; k <= 64; k++) {
        const gs_nurbs_curve *c = &f->loops[1].curves[0];
        double t0, t1, d;
        gs_vec3 p;
        gs_nurbs_curve_domain(c, &t0, &t1);
        p = gs_nurbs_curve_point(c, t0 + (t1 - t0) * k / 64);
        d = fabs(hypot(p.x - 0.5, p.y - 0.5) - 0.25);
        worst = fmax(worst, d);
    }
    gt_check(worst < 1e-15, "hole.igs: the hole (100 arc, centre (0.5, 0.5), start (0.75, 0.5)) stays at radius 0.25 "
             "in (u, v): worst |r - 0.25| %.3g over 65 points", worst);
    in_hole = gs_nurbs_face_contains(f, 0.5, 0.5);
    in_plate = gs_nurbs_face_contains(f, 0.1, 0.1);
    outside = gs_nurbs_face_contains(f, 0.5, 0.74);
    gt_check(!in_hole && in_plate && !outside, "hole.igs: contains (0.5, 0.5) %d (0: hole), (0.1, 0.1) %d (1), "
             "(0.5, 0.74) %d (0: inside radius 0.25)", in_hole, in_plate, outside);
    gt_check(w.n == 0, "hole.igs: %d warnings (none)", w.n);
out:
    gs_nurbs_model_release(&md);
}

static void xform(void)
{
    const char *file = DATA "xform.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    if (gt_check(st == GS_OK && md.nfaces == 1, "%s: read (%s)", file, st ? err.msg : "ok")) {
        /* (x, y, z) -> rotate 90 deg about z: (-y, x, z) -> + (10, 20, 30) */
        corner("xform.igs", &md.faces[0], 0, 0, gs_v3(10, 20, 30), 1e-14);
        corner("xform.igs", &md.faces[0], 1, 0, gs_v3(10, 21, 30), 1e-14);
        corner("xform.igs", &md.faces[0], 0, 1, gs_v3(9, 20, 30), 1e-14);
        corner("xform.igs", &md.faces[0], 1, 1, gs_v3(9, 21, 30), 1e-14);
    }
    gs_nurbs_model_release(&md);
}

static void colour(void)
{
    const char *file = DATA "colour.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    if (gt_check(st == GS_OK && md.nfaces == 2, "%s: read, %d faces (%s)", file, md.nfaces, st ? err.msg : "ok")) {
        const char *a = md.mat_names[md.faces[0].material], *b = md.mat_names[md.faces[1].material];
        gt_check(strcmp(a, "RED_PAINT") == 0 && strcmp(b, "iges_color_3") == 0 && md.nmats == 3,
                 "colour.igs: materials '%s' (the 314's CNAME RED_PAINT), '%s' (unnamed 314 at DE 3: iges_color_3), "
                 "%d names with default", a, b, md.nmats);
    }
    gs_nurbs_model_release(&md);
}

static void knots_fix(void)
{
    const char *file = DATA "knots_fix.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    if (gt_check(st == GS_OK && md.nfaces == 1, "%s: read (%s)", file, st ? err.msg : "ok")) {
        const gs_nurbs_surface *s = &md.faces[0].surf;
        gt_check(w.n == 1 && strstr(w.all, "knot vector decreases") && strstr(w.all, DATA "knots_fix.igs:6:"),
                 "knots_fix.igs: %d warning (1, at line 6, about the decreasing knot vector)", w.n);
        gt_check(s->knots_u[3] == 1.0 && s->knots_u[4] == 1.0, "knots_fix.igs: u knots 3, 4 = %.17g, %.17g (1, 1: "
                 "0.9999999999999 raised to the one before)", s->knots_u[3], s->knots_u[4]);
        corner("knots_fix.igs", &md.faces[0], 1, 1, gs_v3(1, 1, 0), 1e-15);
    }
    gs_nurbs_model_release(&md);
}

static void blanked(void)
{
    const char *file = DATA "blanked.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    if (gt_check(st == GS_OK, "%s: read (%s)", file, st ? err.msg : "ok"))
        gt_check(md.nfaces == 1 && info.blanked == 2 && md.faces[0].de == 1,
                 "blanked.igs: %d face (1: DE 1; DE 3 blanked, DE 5 physically dependent), %d not rendered (2), "
                 "face DE %d", md.nfaces, info.blanked, md.nfaces ? md.faces[0].de : 0);
    gs_nurbs_model_release(&md);
}

static void brep(void)
{
    const char *file = DATA "brep.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    const gs_nurbs_face *f;
    double worst = 0;
    int c, k;
    if (!gt_check(st == GS_OK && md.nfaces == 1, "%s: read, %d face (%s)", file, md.nfaces, st ? err.msg : "ok"))
        goto out;
    f = &md.faces[0];
    if (!gt_check(f->de == 17 && f->surf_de == 1 && f->nloops == 1 && f->loops[0].ncurves == 4 && !f->reversed,
                  "brep.igs: the 186's face: DE %d (510 at 17), surface DE %d (1), %d loop of %d curves (1, 4), "
                  "reversed %d (0)", f->de, f->surf_de, f->nloops, f->nloops ? f->loops[0].ncurves : 0, f->reversed))
        goto out;
    /* the model-space edges (the 2 x 1 m plane's sides) projected: on the domain's boundary */
    for (c = 0; c < 4; c++)
        for (k = 0; k < f->loops[0].curves[c].ncp; k++) {
            gs_vec3 p = gs_nurbs_curve_get_point(&f->loops[0].curves[c], k, NULL);
            double d = fmin(fmin(fabs(p.x), fabs(p.x - 1)), fmin(fabs(p.y), fabs(p.y - 1)));
            worst = fmax(worst, d);
        }
    gt_check(worst < 1e-12, "brep.igs: projected loop points off the (u, v) square's sides by at most %.3g (< 1e-12)",
             worst);
    gt_check(gs_nurbs_face_contains(f, 0.5, 0.5) == 1, "brep.igs: (0.5, 0.5) inside the projected loop");
out:
    gs_nurbs_model_release(&md);
}

static void bounded(void)
{
    const char *file = DATA "bounded.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    const gs_nurbs_face *f;
    double worst = 0;
    int c, k, n = 0;
    if (!gt_check(st == GS_OK && md.nfaces == 1, "%s: read, %d face (%s)", file, md.nfaces, st ? err.msg : "ok"))
        goto out;
    f = &md.faces[0];
    if (!gt_check(f->de == 25 && f->nloops == 2 && f->loops[0].ncurves == 4,
                  "bounded.igs: the 143 (DE %d, 25), %d loops (2), the outer first although listed second: %d curves "
                  "(4)", f->de, f->nloops, f->nloops ? f->loops[0].ncurves : 0))
        goto out;
    /* the hole: the model-space circle projected, a polyline with its vertices on the circle */
    for (c = 0; c < f->loops[1].ncurves; c++)
        for (k = 0; k < f->loops[1].curves[c].ncp; k++, n++) {
            gs_vec3 p = gs_nurbs_curve_get_point(&f->loops[1].curves[c], k, NULL);
            worst = fmax(worst, fabs(hypot(p.x - 0.5, p.y - 0.5) - 0.2));
        }
    gt_check(f->loops[1].curves[0].degree == 1 && n >= 17 && worst < 1e-12,
             "bounded.igs: hole projected from the model-space 100 arc: degree %d polyline, %d points, worst |r - 0.2| "
             "%.3g (< 1e-12)", f->loops[1].curves[0].degree, n, worst);
    gt_check(!gs_nurbs_face_contains(f, 0.5, 0.5) && gs_nurbs_face_contains(f, 0.1, 0.9),
             "bounded.igs: (0.5, 0.5) in the hole, (0.1, 0.9) on the plate");
out:
    gs_nurbs_model_release(&md);
}

static void cptr(void)
{
    const char *file = DATA "cptr.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9}, off = 0;
    int c, k;
    if (!gt_check(st == GS_OK && md.nfaces == 1 && md.faces[0].nloops == 1, "%s: read (%s)", file,
                  st ? err.msg : "ok"))
        goto out;
    for (c = 0; c < md.faces[0].loops[0].ncurves; c++)
        for (k = 0; k < md.faces[0].loops[0].curves[c].ncp; k++) {
            gs_vec3 p = gs_nurbs_curve_get_point(&md.faces[0].loops[0].curves[c], k, NULL);
            lo[0] = fmin(lo[0], p.x);
            lo[1] = fmin(lo[1], p.y);
            hi[0] = fmax(hi[0], p.x);
            hi[1] = fmax(hi[1], p.y);
            /* every point on the rectangle's sides */
            off = fmax(off, fmin(fmin(fabs(p.x - 0.1), fabs(p.x - 0.9)), fmin(fabs(p.y - 0.2), fabs(p.y - 0.8))));
        }
    gt_check(fabs(lo[0] - 0.1) < 1e-12 && fabs(hi[0] - 0.9) < 1e-12 && fabs(lo[1] - 0.2) < 1e-12 &&
                 fabs(hi[1] - 0.8) < 1e-12 && off < 1e-12,
             "cptr.igs: the 142's model-space loop (mm) projected: (u, v) box [%.15g, %.15g] x [%.15g, %.15g] "
             "([0.1, 0.9] x [0.2, 0.8]), points off its sides by %.3g", lo[0], hi[0], lo[1], hi[1], off);
out:
    gs_nurbs_model_release(&md);
}

static void unsupported(void)
{
    const char *file = DATA "unsupported.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    gt_check(st == GS_OK && md.nfaces == 1 && info.skipped == 1 && w.n == 1 && strstr(w.all, "entity type 120") &&
                 strstr(w.all, "unsupported.igs:4: "),
             "unsupported.igs: %d face (1), %d skipped (1), %d warning (1, \"FILE:4: entity type 120 ...\")",
             md.nfaces, info.skipped, w.n);
    gs_nurbs_model_release(&md);
}

/* A unit cube as a B-rep with projected edge loops and one inward surface flagged by its shell:
 * the tessellation must be closed (no boundary edge) and enclose volume +1 m^3 (divergence
 * theorem over the triangles, wound about their outward normals). */
static void cube(void)
{
    const char *file = DATA "cube_brep.igs";
    gs_nurbs_model md;
    gs_iges_info info;
    gs_tess_report rep;
    gs_mesh m;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    int k, nrev = 0, rev_de = 0;
    gs_mesh_init(&m);
    if (!gt_check(st == GS_OK && md.nfaces == 6, "%s: read, %d faces (6) (%s)", file, md.nfaces, st ? err.msg : "ok"))
        goto out;
    for (k = 0; k < 6; k++)
        if (md.faces[k].reversed) {
            nrev++;
            rev_de = md.faces[k].de;
        }
    gt_check(nrev == 1 && rev_de == 55, "cube_brep.igs: %d reversed face (1: the x = 1 face, 510 at DE 55, its 514 "
             "flag 0), DE %d", nrev, rev_de);
    st = gs_nurbs_model_tessellate(&md, 1e-3, &m, &rep, &err);
    if (gt_check(st == GS_OK, "cube_brep.igs: tessellate (%s)", st ? err.msg : "ok")) {
        double vol = 0;
        size_t f, nb = gt_count_edges(&m, GS_EDGE_BOUNDARY);
        for (f = 0; f < m.nfaces; f++) {
            gs_vec3 a = m.pos[m.tri[f][0]], b = m.pos[m.tri[f][1]], c = m.pos[m.tri[f][2]];
            vol += gs_v3_dot(a, gs_v3_cross(b, c)) / 6;
        }
        gt_check(nb == 0 && fabs(vol - 1) < 1e-12, "cube_brep.igs: %zu triangles, %zu boundary edges (0: closed), "
                 "volume %.15g m^3 (1, outward)", m.nfaces, nb, vol);
    }
out:
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
}

/* The tessellated area of a trimmed file against the region's area: between area_lo and area_hi
 * (hand-worked: the exact region, and it plus the perimeter of the curved holes times the largest
 * sagitta their polygons may have). */
static void tess_area(const char *file, double chord, double area_lo, double area_hi)
{
    gs_nurbs_model md;
    gs_iges_info info;
    gs_tess_report rep;
    gs_mesh m;
    warns w;
    gs_err err;
    gs_status st = load(file, &md, &info, &w, &err);
    gs_mesh_init(&m);
    if (!st)
        st = gs_nurbs_model_tessellate(&md, chord, &m, &rep, &err);
    if (gt_check(st == GS_OK, "%s: tessellate at %g m (%s)", file, chord, st ? err.msg : "ok")) {
        double a = gt_mesh_area(&m);
        gt_check(a >= area_lo - 1e-12 * area_lo && a <= area_hi + 1e-12 * area_hi && rep.max_err_m <= chord,
                 "%s: %zu triangles, area %.10g m^2 in [%.10g, %.10g], max chordal error %.3g <= %g m", file, m.nfaces,
                 a, area_lo, area_hi, rep.max_err_m, chord);
    }
    gs_mesh_release(&m);
    gs_nurbs_model_release(&md);
}

/* A malformed file: GS_ERR_PARSE, "FILE:LINE: " and a phrase, the model left empty. */
static void bad(const char *file, int line, const char *phrase)
{
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    char prefix[512];
    gs_status st = load(file, &md, &info, &w, &err);
    snprintf(prefix, sizeof prefix, "%s:%d: ", file, line);
    gt_check(st == GS_ERR_PARSE && strncmp(err.msg, prefix, strlen(prefix)) == 0 && strstr(err.msg, phrase) &&
                 md.nfaces == 0 && !strchr(err.msg, '\n'),
             "%s: status %d (GS_ERR_PARSE %d), \"%s\" (expected line %d, \"%s\")", file, st, GS_ERR_PARSE,
             st ? err.msg : "", line, phrase);
    gs_nurbs_model_release(&md);
}

static char *slurp(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    char *b;
    long sz;
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    b = malloc((size_t)sz + 1);
    if (b && fread(b, 1, (size_t)sz, f) != (size_t)sz) {
        free(b);
        b = NULL;
    }
    fclose(f);
    if (b) {
        b[sz] = 0;
        *n = (size_t)sz;
    }
    return b;
}

/* Record k (0-based, 81 bytes with the newline) of a file made by mkiges.py. */
static char *rec(char *buf, int k) { return buf + 81 * k; }

static void spit(const char *path, const char *buf, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (f) {
        fwrite(buf, 1, n, f);
        fclose(f);
    }
}

/* More malformed and tolerated variants, edits of plane_inch.igs made here.  Its records: S 0,
 * G 1-2, D 3-4, P 5-6, T 7. */
static void edits(void)
{
    size_t n = 0;
    char *base = slurp(DATA "plane_inch.igs", &n), *b, path[1024];
    gs_nurbs_model md;
    gs_iges_info info;
    warns w;
    gs_err err;
    gs_status st;
    int k;
    if (!gt_check(base && n == 8 * 81, "plane_inch.igs: %zu bytes (8 records of 81)", base ? n : 0))
        return;
    b = malloc(n + 81);
    snprintf(path, sizeof path, "%s/edit.igs", gt_tmpdir());
    /* odd number of DE records: drop record 4 */
    memcpy(b, base, 4 * 81);
    memcpy(b + 4 * 81, base + 5 * 81, 3 * 81);
    spit(path, b, 7 * 81);
    {
        char pre[1100];
        snprintf(pre, sizeof pre, "%s:4: ", path);
        st = load(path, &md, &info, &w, &err);
        gt_check(st == GS_ERR_PARSE && strncmp(err.msg, pre, strlen(pre)) == 0 && strstr(err.msg, "odd number"),
                 "odd number of DE records: \"%s\"", st ? err.msg : "read");
        gs_nurbs_model_release(&md);
    }
    /* one field patched: the error names the record's line and what is wrong */
    {
        static const struct {
            int rec, off;
            const char *bytes, *line, *what, *label;
        } patch[] = {
            {3, 8, "      99", "edit.igs:4: ", "outside the P section", "PD pointer 99"},
            {4, 0, "     126", "edit.igs:5: ", "differs", "DE type mismatch"},
            {3, 64, "0000x000", "edit.igs:4: ", "status", "status 0000x000"},
            {5, 73, "   1x  ", "edit.igs:6: ", "sequence number", "sequence '   1x  '"},
        };
        for (k = 0; k < (int)(sizeof patch / sizeof *patch); k++) {
            memcpy(b, base, n);
            memcpy(rec(b, patch[k].rec) + patch[k].off, patch[k].bytes, strlen(patch[k].bytes));
            spit(path, b, n);
            st = load(path, &md, &info, &w, &err);
            gt_check(st == GS_ERR_PARSE && strstr(err.msg, patch[k].line) && strstr(err.msg, patch[k].what), "%s: \"%s\"",
                     patch[k].label, st ? err.msg : "read");
            gs_nurbs_model_release(&md);
        }
    }
    /* sections out of order: swap a G and the S record */
    memcpy(b, base, n);
    memcpy(rec(b, 0), base + 81, 81);
    memcpy(rec(b, 1), base, 81);
    spit(path, b, n);
    st = load(path, &md, &info, &w, &err);
    gt_check(st == GS_ERR_PARSE && strstr(err.msg, "edit.igs:2: ") && strstr(err.msg, "order"),
             "S after G: \"%s\"", st ? err.msg : "read");
    gs_nurbs_model_release(&md);
    /* a wrong T count: tolerated with a warning */
    memcpy(b, base, n);
    memcpy(rec(b, 7) + 25, "9", 1);
    spit(path, b, n);
    st = load(path, &md, &info, &w, &err);
    gt_check(st == GS_OK && w.n == 1 && strstr(w.all, "edit.igs:8: ") && strstr(w.all, "Terminate"),
             "wrong T count: status %d, %d warning (1, at line 8)", st, w.n);
    gs_nurbs_model_release(&md);
    /* unit flag 3 with a name: "3, 2HMM" for metres per mm */
    memcpy(b, base, n);
    {
        char *g = rec(b, 1), *q = strstr(g, "1.0,1,");
        char *r2 = rec(b, 2);
        if (q && strncmp(r2, "2HIN,", 5) == 0) {
            q[4] = '3';
            memcpy(r2, "2HMM,", 5);
        }
    }
    spit(path, b, n);
    st = load(path, &md, &info, &w, &err);
    gt_check(st == GS_OK && info.unit_m == 1e-3 && w.n == 0, "unit flag 3 with 2HMM: status %d, unit %.17g m (0.001)",
             st, info.unit_m);
    gs_nurbs_model_release(&md);
    /* unit flag 9 (microns) disagreeing with the unit name IN */
    memcpy(b, base, n);
    {
        char *q = strstr(rec(b, 1), "1.0,1,");
        if (q)
            memcpy(q, "1.0,9,", 6); /* 9: microns */
    }
    spit(path, b, n);
    st = load(path, &md, &info, &w, &err);
    gt_check(st == GS_OK && info.unit_m == 1e-6 && w.n == 1 && strstr(w.all, "disagrees"),
             "unit flag 9 (microns) with name IN: unit %.17g m (1e-6, the flag wins), %d warning", info.unit_m, w.n);
    gs_nurbs_model_release(&md);
    /* CR line ends (old Macintosh): read as lines */
    memcpy(b, base, n);
    for (k = 0; k < (int)n; k++)
        if (b[k] == '\n')
            b[k] = '\r';
    spit(path, b, n);
    st = load(path, &md, &info, &w, &err);
    gt_check(st == GS_OK && md.nfaces == 1 && w.n == 0, "CR line ends: status %d, %d face, %d warnings", st,
             md.nfaces, w.n);
    gs_nurbs_model_release(&md);
    /* an empty file */
    spit(path, "", 0);
    st = load(path, &md, &info, &w, &err);
    gt_check(st == GS_ERR_PARSE && strstr(err.msg, "empty"), "empty file: \"%s\"", st ? err.msg : "read");
    gs_nurbs_model_release(&md);
    /* a missing file */
    st = load(DATA "no_such_file.igs", &md, &info, &w, &err);
    gt_check(st == GS_ERR_IO, "missing file: status %d (GS_ERR_IO %d): \"%s\"", st, GS_ERR_IO, err.msg);
    gs_nurbs_model_release(&md);
    free(b);
    free(base);
}

int main(void)
{
    inch_plate(DATA "plane_inch.igs", NULL);
    inch_plate(DATA "nobreak.igs", "no line breaks");
    inch_plate(DATA "zeropad.igs", "zero-padded");
    hole();
    xform();
    colour();
    knots_fix();
    blanked();
    brep();
    bounded();
    cube();
    cptr();
    unsupported();
    /* hole: 100 mm square less a circle of 25 mm, its polygon inside the circle by at most the
     * chord; bounded: 1 m square less a circle of 0.2 m drawn as a 65-point polyline (sagitta of
     * its longest step, under 0.2 (1 - cos(pi / 24)) = 1.7e-3 m); cptr: 80 x 60 mm; brep: 2 x 1 m */
    tess_area(DATA "hole.igs", 1e-5, 0.01 - GS_PI * 0.025 * 0.025, 0.01 - GS_PI * 0.025 * 0.025 + 2 * GS_PI * 0.025 * 1e-5);
    tess_area(DATA "bounded.igs", 1e-4, 1 - GS_PI * 0.04, 1 - GS_PI * 0.04 + 2 * GS_PI * 0.2 * 0.2 * (1 - cos(GS_PI / 24)));
    tess_area(DATA "cptr.igs", 1e-4, 0.08 * 0.06, 0.08 * 0.06);
    tess_area(DATA "brep.igs", 1e-3, 2.0, 2.0);
    bad(DATA "bad_truncated.igs", 6, "truncated");
    bad(DATA "bad_noterm.igs", 7, "no Terminate (T) section");
    bad(DATA "bad_section.igs", 4, "bad section letter 'X'");
    bad(DATA "bad_nan.igs", 7, "'NaN' is not a finite number");
    bad(DATA "bad_count.igs", 7, "needs 55 parameters");
    bad(DATA "bad_depointer.igs", 10, "pointer 41 is not a Directory Entry");
    bad(DATA "bad_backptr.igs", 8, "belongs to DE 1");
    bad(DATA "bad_hollerith.igs", 2, "Hollerith string of 999 characters");
    edits();
    gt_check(gs_is_iges_path("a.igs") && gs_is_iges_path("B.IGES") && gs_is_iges_path("x.Igs") &&
                 !gs_is_iges_path("a.stl") && !gs_is_iges_path("igs") && !gs_is_iges_path(".iges.stl"),
             "gs_is_iges_path: .igs/.iges any case, not .stl");
    gt_cleanup_tmpdir();
    return gt_finish("test_iges");
}
