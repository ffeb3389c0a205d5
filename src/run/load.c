/* The target of a run: a built-in spec or a model file, tessellated as the commands do
 * (include/grecosim/load.h).  The CLI (cli_load_target) and the flat API (simple.c) both call it. */
#include "grecosim/load.h"

#include <string.h>

#include "grecosim/file.h"
#include "grecosim/greco.h"
#include "grecosim/targets.h"

int gs_load_unit(const char *name, double *mul, double *div)
{
    static const struct {
        const char *name;
        double mul, div;
    } units[] = {{"m", 1, 1}, {"cm", 1, 100}, {"mm", 1, 1000}, {"in", 0.0254, 1}, {"ft", 0.3048, 1}};
    size_t k;
    for (k = 0; k < sizeof units / sizeof *units; k++)
        if (strcmp(name, units[k].name) == 0) {
            *mul = units[k].mul;
            *div = units[k].div;
            return 0;
        }
    return -1;
}

double gs_load_nurbs_chord(const gs_nurbs_model *md, double chord_m, double fmax_hz)
{
    double size;
    if (chord_m > 0)
        return chord_m;
    if (fmax_hz > 0)
        return GS_C0 / fmax_hz * GS_DEFAULT_CHORD_WAVELENGTHS;
    size = gs_nurbs_model_size(md);
    return size > 0 ? size / 2000.0 : 1e-3;
}

gs_status gs_load_iges(const char *path, double chord_m, double fmax_hz, gs_mesh *m, gs_nurbs_model *keep,
                       gs_tess_report *rep, gs_warn_fn warn, void *ud, gs_err *err)
{
    gs_nurbs_model md;
    gs_status st;
    gs_nurbs_model_init(&md);
    if ((st = gs_iges_read(path, &md, NULL, warn, ud, err)))
        return st;
    st = gs_nurbs_model_tessellate(&md, gs_load_nurbs_chord(&md, chord_m, fmax_hz), m, rep, err);
    if (!st && keep)
        *keep = md;
    else
        gs_nurbs_model_release(&md);
    return st;
}

gs_status gs_load_target(const char *spec, const char *model, double fmax_hz, double chord_m, double mul, double div,
                         gs_warn_fn warn, void *ud, gs_mesh *m, gs_err *err)
{
    double chord = chord_m;
    gs_status st;
    if (!spec == !model)
        return gs_err_set(err, GS_ERR_ARG, "give exactly one of a built-in target or a model file");
    if (model && gs_is_iges_path(model)) {
        if (mul != 1 || div != 1)
            return gs_err_set(err, GS_ERR_ARG, "%s: an IGES file carries its own unit: give no --unit or --scale", model);
        return gs_load_iges(model, chord_m, fmax_hz, m, NULL, NULL, warn, ud, err);
    }
    if (model) {
        size_t i;
        if ((st = gs_model_load(model, m, err)))
            return st;
        if (mul != 1 || div != 1)
            for (i = 0; i < m->nverts; i++) {
                m->pos[i].x = m->pos[i].x * mul / div;
                m->pos[i].y = m->pos[i].y * mul / div;
                m->pos[i].z = m->pos[i].z * mul / div;
            }
        return GS_OK;
    }
    if (chord <= 0 && fmax_hz > 0)
        chord = GS_C0 / fmax_hz * GS_DEFAULT_CHORD_WAVELENGTHS;
    if (chord <= 0) {
        /* no frequency: a coarse build gives the size, then 1/2000 of its diagonal */
        gs_vec3 lo, hi;
        st = gs_target_build(spec, 1e9, m, err);
        if (st)
            return st;
        gs_mesh_bounds(m, &lo, &hi);
        chord = gs_v3_norm(gs_v3_sub(hi, lo)) / 2000.0;
        gs_mesh_release(m);
        gs_mesh_init(m);
        if (!(chord > 0))
            chord = 1e-3;
    }
    return gs_target_build(spec, chord, m, err);
}
