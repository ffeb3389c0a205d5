/*
 * grecosim ssi: the intersection of two surfaces within a guaranteed tolerance (src/geom/ssi.c,
 * docs/intersection.md): a summary per component, the interpolation points as CSV
 * (component,kind,x,y,z) and an SVG of the components in three orthographic views.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "grecosim/io.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/ssi.h"

static cli_opt ssi_opts[] = {
    {"a", "SURFACE",
     "first surface: FILE.igs#N (the surface entity with DE number N) | sphere:r=,cx=,cy=,cz= | "
     "cylinder:r=,cx=,cy=,cz=,ax=,ay=,az= | "
     "torus:R=,r=,cx=,cy=,cz=,ax=,ay=,az= | plane:nx=,ny=,nz=,d= | ellipsoid:a=,b=,c=,cx=,cy=,cz= "
     "(metres; centres default to the origin, axes to z)",
     NULL, NULL},
    {"b", "SURFACE", "second surface (as --a)", NULL, NULL},
    {"eps", "E", "tolerance: largest distance of the interpolant from the true curve, m (required)", NULL, NULL},
    {"eps-c", "E", "tolerance of the stage-1 constant-step polygon, m, below eps (default eps/10; linear: eps)", NULL,
     NULL},
    {"method", "M", "linear | adaptive-linear | cubic (default cubic)", NULL, NULL},
    {"out", "FILE.csv", "interpolation points: component,kind,x,y,z (kind point or control)", NULL, NULL},
    {"plot", "FILE.svg", "the components (and tangential points) in the xy, xz and yz projections", NULL, NULL},
    {NULL, NULL, NULL, NULL, NULL}};

cli_cmd cli_cmd_ssi = {
    "ssi",
    "--a SURFACE --b SURFACE --eps E [--eps-c E] [--method linear|adaptive-linear|cubic] [--out FILE.csv] "
    "[--plot FILE.svg]",
    "intersection curves of two surfaces within a guaranteed tolerance",
    "Intersect two surfaces (Olivencia and Quiroz): a constant-step marching from the global\n"
    "curvature bound K1 = (|k_a| + |k_b|)/c gives a polygon within eps-c of each curve; the adaptive\n"
    "linear or cubic Bezier interpolant is then kept within eps - eps-c of that polygon, so within eps\n"
    "of the curve.  Every component is measured against the true intersection (samples projected onto\n"
    "both surfaces by Newton); points where the surfaces are tangent (sine of the normals' angle below\n"
    "0.01) end a branch and are reported.  Infinite cylinders and planes are clipped to the other\n"
    "surface's bounding box.  Exit status 1 if a component could not be brought within eps.",
    ssi_opts,
    cmd_ssi};

/* SURFACE: FILE.igs#N (the surface entity with Directory Entry sequence number N, untrimmed,
 * over its whole domain; N may also name the face entity, a 144 say, whose base surface is
 * then used) or a built-in spec.  An IGES file is read into *md, which must outlive *s. */
static gs_status load_surface(const char *spec, gs_surface *s, gs_nurbs_model *md, gs_err *err)
{
    const char *hash = strrchr(spec, '#');
    char path[4096];
    long de;
    int i;
    size_t len;
    gs_status st;
    if (!hash)
        return gs_surface_parse(spec, s, err);
    len = (size_t)(hash - spec);
    if (len == 0 || len >= sizeof path)
        return gs_err_set(err, GS_ERR_ARG, "surface '%s': expected FILE.igs#N", spec);
    memcpy(path, spec, len);
    path[len] = 0;
    if (!gs_is_iges_path(path))
        return gs_err_set(err, GS_ERR_ARG, "surface '%s': '%s' is not an IGES file (.igs or .iges)", spec, path);
    if (gs_parse_int(hash + 1, &de) != 0 || de <= 0)
        return gs_err_set(err, GS_ERR_ARG, "surface '%s': '%s' is not a Directory Entry sequence number", spec,
                          hash + 1);
    if ((st = gs_iges_read(path, md, NULL, cli_iges_warn, NULL, err)) != GS_OK)
        return st;
    for (i = 0; i < md->nfaces; i++)
        if (md->faces[i].surf_de == de)
            break;
    if (i == md->nfaces)
        for (i = 0; i < md->nfaces; i++)
            if (md->faces[i].de == de)
                break;
    if (i == md->nfaces) {
        char list[256] = "";
        int k;
        for (k = 0; k < md->nfaces && strlen(list) + 16 < sizeof list; k++)
            snprintf(list + strlen(list), sizeof list - strlen(list), "%s%d", k ? ", " : "", md->faces[k].surf_de);
        return gs_err_set(err, GS_ERR_ARG, "%s: no surface entity with DE %ld (surface DEs: %s)", path, de,
                          md->nfaces ? list : "none");
    }
    return gs_surface_nurbs(s, &md->faces[i].surf, err);
}

static gs_status write_csv(const char *path, const gs_ssi_result *r, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    size_t c, i;
    if ((st = gs_outfile_open(&o, path, err)) != GS_OK)
        return st;
    fprintf(o.f, "component,kind,x,y,z\n");
    for (c = 0; c < r->ncomp; c++) {
        const gs_ssi_component *k = &r->comp[c];
        for (i = 0; i < k->npts; i++) {
            fprintf(o.f, "%zu,point,%.12g,%.12g,%.12g\n", c + 1, k->pts[i].x, k->pts[i].y, k->pts[i].z);
            if (k->ctrl && i + 1 < k->npts) {
                int j;
                for (j = 0; j < 2; j++) {
                    gs_vec3 p = k->ctrl[2 * i + j];
                    fprintf(o.f, "%zu,control,%.12g,%.12g,%.12g\n", c + 1, p.x, p.y, p.z);
                }
            }
        }
    }
    return gs_outfile_commit(&o, err);
}

/* ---- SVG: three orthographic views ----------------------------------------------------- */

#define VIEW_PX 300.0 /* side of one view, px */
#define VIEW_GAP 40.0
#define TOP_PX 50.0

static const char *colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

static double coord(gs_vec3 p, int axis)
{
    return axis == 0 ? p.x : axis == 1 ? p.y : p.z;
}

static gs_status write_svg(const char *path, const gs_ssi_result *r, const char *title, gs_err *err)
{
    gs_outfile o;
    gs_status st;
    gs_vec3 lo = gs_v3(INFINITY, INFINITY, INFINITY), hi = gs_v3(-INFINITY, -INFINITY, -INFINITY);
    size_t c, i;
    int v;
    double span;
    const int ax[3][2] = {{0, 1}, {0, 2}, {1, 2}};
    const char *names[3] = {"x-y (top)", "x-z (front)", "y-z (side)"}, *an = "xyz";
    for (c = 0; c < r->ncomp; c++)
        for (i = 0; i < r->comp[c].npts; i++) {
            gs_vec3 p = r->comp[c].pts[i];
            lo = gs_v3(fmin(lo.x, p.x), fmin(lo.y, p.y), fmin(lo.z, p.z));
            hi = gs_v3(fmax(hi.x, p.x), fmax(hi.y, p.y), fmax(hi.z, p.z));
        }
    for (i = 0; i < r->ntangent; i++) {
        gs_vec3 p = r->tangent[i];
        lo = gs_v3(fmin(lo.x, p.x), fmin(lo.y, p.y), fmin(lo.z, p.z));
        hi = gs_v3(fmax(hi.x, p.x), fmax(hi.y, p.y), fmax(hi.z, p.z));
    }
    if (!isfinite(lo.x)) {
        lo = gs_v3(-1, -1, -1);
        hi = gs_v3(1, 1, 1);
    }
    span = fmax(hi.x - lo.x, fmax(hi.y - lo.y, hi.z - lo.z));
    if (!(span > 0))
        span = 1;
    span *= 1.1;
    if ((st = gs_outfile_open(&o, path, err)) != GS_OK)
        return st;
    fprintf(o.f,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" font-family=\"sans-serif\" "
            "font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
            3 * VIEW_PX + 4 * VIEW_GAP, TOP_PX + VIEW_PX + 90);
    fprintf(o.f, "<text x=\"%.0f\" y=\"24\" font-size=\"15\">", VIEW_GAP);
    for (; *title; title++) {
        if (*title == '<')
            fputs("&lt;", o.f);
        else if (*title == '>')
            fputs("&gt;", o.f);
        else if (*title == '&')
            fputs("&amp;", o.f);
        else
            fputc(*title, o.f);
    }
    fprintf(o.f, "</text>\n");
    for (v = 0; v < 3; v++) {
        double x0 = VIEW_GAP + v * (VIEW_PX + VIEW_GAP), y0 = TOP_PX;
        int a = ax[v][0], b = ax[v][1];
        double ca = 0.5 * (coord(lo, a) + coord(hi, a)), cb = 0.5 * (coord(lo, b) + coord(hi, b));
        double sc = VIEW_PX / span;
#define PX(p) (x0 + VIEW_PX / 2 + (coord(p, a) - ca) * sc)
#define PY(p) (y0 + VIEW_PX / 2 - (coord(p, b) - cb) * sc)
        fprintf(o.f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.0f\" height=\"%.0f\" fill=\"none\" stroke=\"#999\"/>\n", x0,
                y0, VIEW_PX, VIEW_PX);
        fprintf(o.f, "<text x=\"%.1f\" y=\"%.1f\">%s: %c right, %c up; side %.4g m</text>\n", x0, y0 + VIEW_PX + 18,
                names[v], an[a], an[b], span);
        for (c = 0; c < r->ncomp; c++) {
            const gs_ssi_component *k = &r->comp[c];
            if (k->npts == 0)
                continue;
            fprintf(o.f, "<path fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\" d=\"M %.2f %.2f", colours[c % 10],
                    PX(k->pts[0]), PY(k->pts[0]));
            for (i = 1; i < k->npts; i++) {
                if (k->ctrl)
                    fprintf(o.f, " C %.2f %.2f %.2f %.2f %.2f %.2f", PX(k->ctrl[2 * i - 2]), PY(k->ctrl[2 * i - 2]),
                            PX(k->ctrl[2 * i - 1]), PY(k->ctrl[2 * i - 1]), PX(k->pts[i]), PY(k->pts[i]));
                else
                    fprintf(o.f, " L %.2f %.2f", PX(k->pts[i]), PY(k->pts[i]));
            }
            fprintf(o.f, "\"/>\n");
            for (i = 0; i < k->npts; i++)
                fprintf(o.f, "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"1.8\" fill=\"%s\"/>\n", PX(k->pts[i]), PY(k->pts[i]),
                        colours[c % 10]);
        }
        for (i = 0; i < r->ntangent; i++)
            fprintf(o.f,
                    "<circle cx=\"%.2f\" cy=\"%.2f\" r=\"5\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n",
                    PX(r->tangent[i]), PY(r->tangent[i]));
#undef PX
#undef PY
    }
    for (c = 0; c < r->ncomp && c < 12; c++)
        fprintf(o.f, "<text x=\"%.0f\" y=\"%.0f\" fill=\"%s\">component %zu: %s, %zu points</text>\n",
                VIEW_GAP + (double)(c % 4) * 230, TOP_PX + VIEW_PX + 42 + 16 * (double)(c / 4), colours[c % 10], c + 1,
                r->comp[c].closed ? "closed" : "open", gs_ssi_component_points(&r->comp[c]));
    if (r->ntangent)
        fprintf(o.f, "<text x=\"%.0f\" y=\"%.0f\">black rings: tangential points</text>\n", 3 * VIEW_PX,
                TOP_PX + VIEW_PX + 42);
    fprintf(o.f, "</svg>\n");
    return gs_outfile_commit(&o, err);
}

int cmd_ssi(cli_cmd *cmd)
{
    const char *sa = cli_get(cmd, "a"), *sb = cli_get(cmd, "b"), *meth = cli_get(cmd, "method");
    const char *out = cli_get(cmd, "out"), *plot = cli_get(cmd, "plot");
    gs_surface a, b;
    gs_nurbs_model ma, mb;
    gs_ssi_opts o;
    gs_ssi_result r;
    gs_err err;
    gs_status st;
    size_t c, i;
    int rc, bad = 0;
    char title[512];
    memset(&o, 0, sizeof o);
    gs_nurbs_model_init(&ma);
    gs_nurbs_model_init(&mb);
    if (!sa || !sb)
        return cli_usage_error("ssi: --a SURFACE and --b SURFACE are required (see 'grecosim ssi --help')");
    if (!cli_get(cmd, "eps"))
        return cli_usage_error("ssi: --eps E is required (the tolerance in metres)");
    if ((rc = cli_double(cmd, "eps", 0, 1, &o.eps_m)) != 0)
        return rc;
    if ((rc = cli_double(cmd, "eps-c", 0, 1, &o.eps_c_m)) != 0)
        return rc;
    o.method = GS_SSI_CUBIC;
    if (meth && gs_ssi_method_parse(meth, &o.method) != 0)
        return cli_usage_error("--method: '%s' is not one of linear, adaptive-linear, cubic", meth);
    if (o.method != GS_SSI_LINEAR && o.eps_c_m > 0 && !(o.eps_c_m < o.eps_m))
        return cli_usage_error("--eps-c: %g must be below --eps %g", o.eps_c_m, o.eps_m);
    if (o.method == GS_SSI_LINEAR && o.eps_c_m > 0)
        cli_warn("--eps-c is not used by --method linear (the polygon is built at --eps)");
    if (out && !gs_path_has_ext(out, ".csv"))
        return cli_usage_error("--out: '%s' must end in .csv", out);
    if (plot && !gs_path_has_ext(plot, ".svg"))
        return cli_usage_error("--plot: '%s' must end in .svg", plot);
    {
        const char *outs[2];
        outs[0] = out, outs[1] = plot;
        if ((rc = cli_check_outputs(outs, 2)))
            return rc;
    }
    if ((st = load_surface(sa, &a, &ma, &err)) != GS_OK || (st = load_surface(sb, &b, &mb, &err)) != GS_OK ||
        (st = gs_ssi(&a, &b, &o, &r, &err)) != GS_OK) {
        gs_nurbs_model_release(&ma);
        gs_nurbs_model_release(&mb);
        return cli_fail(st, &err);
    }
    gs_nurbs_model_release(&ma);
    gs_nurbs_model_release(&mb);
    printf("ssi: method %s, eps %g m, eps-c %g m, curvature bounds %.6g and %.6g 1/m, %zu seed points\n",
           gs_ssi_method_name(o.method), r.eps_m, r.eps_c_m, r.kmax_a, r.kmax_b, r.nseeds);
    printf("%zu component%s, %zu tangential point%s\n", r.ncomp, r.ncomp == 1 ? "" : "s", r.ntangent,
           r.ntangent == 1 ? "" : "s");
    for (c = 0; c < r.ncomp; c++) {
        const gs_ssi_component *k = &r.comp[c];
        char ends[64];
        if (k->closed)
            snprintf(ends, sizeof ends, "closed");
        else
            snprintf(ends, sizeof ends, "open (ends: %s, %s)", gs_ssi_end_name(k->end0), gs_ssi_end_name(k->end1));
        printf("component %zu: %s, %zu points, length %.9g m, max error %.3g m%s\n", c + 1, ends,
               gs_ssi_component_points(k), k->length_m, k->max_err_m, k->within_eps ? "" : " EXCEEDS eps");
        printf("  stage 1: %zu points, step %.4g m, c %.4g, K1 %.5g 1/m, polygon error %.3g m, smallest sine %.4g",
               k->ndense, k->step_m, k->c_min, k->k1_bound, k->dense_err_m, k->min_sin);
        if (k->refinements)
            printf(" (rebuilt %d time%s with smaller tolerances)", k->refinements, k->refinements == 1 ? "" : "s");
        printf("\n");
        bad |= !k->within_eps;
        if (k->end0 == GS_SSI_END_FAIL || k->end1 == GS_SSI_END_FAIL)
            cli_warn("component %zu: the marching found no next point at an end (the curve may go on there)", c + 1);
    }
    for (i = 0; i < r.ntangent && i < 20; i++)
        printf("tangential point %zu: (%.9g, %.9g, %.9g) m, sine of the normals' angle %.3g\n", i + 1, r.tangent[i].x,
               r.tangent[i].y, r.tangent[i].z, r.tangent_sin[i]);
    if (r.ntangent > 20)
        printf("... and %zu more tangential points (the surfaces touch along a curve; all are in the SVG)\n",
               r.ntangent - 20);
    if (r.ntangent)
        printf("  (near a tangential point the tolerance cannot be guaranteed: branches stop where the sine "
               "falls below %g)\n",
               GS_SSI_SIN_TANGENT);
    if (out && (st = write_csv(out, &r, &err)) != GS_OK) {
        gs_ssi_result_release(&r);
        return cli_fail(st, &err);
    }
    snprintf(title, sizeof title, "%s  x  %s  (%s, eps %g m)", sa, sb, gs_ssi_method_name(o.method), o.eps_m);
    if (plot && (st = write_svg(plot, &r, title, &err)) != GS_OK) {
        gs_ssi_result_release(&r);
        return cli_fail(st, &err);
    }
    gs_ssi_result_release(&r);
    if (bad) {
        cli_warn("a component's measured error exceeds eps (see above)");
        return CLI_EXIT_FAIL;
    }
    return 0;
}
