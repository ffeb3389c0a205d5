/*
 * The material ID pass (include/grecosim/idpass.h): a copy of the mesh whose face "normals"
 * encode a material class, rendered through the same renderer and view as the GRECO frame.
 */
#include "grecosim/idpass.h"
#include "grecosim/osmesa.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Largest squared in-plane length of a code's normal: its screen z stays >= sqrt(0.1). */
#define ID_MAX_R2 0.9

static int code_bits(int colour_bits) { return colour_bits < 8 ? colour_bits : 8; }
static int code_step(int e) { return e >= 8 ? 4 : e >= 6 ? 2 : 1; }

/* The channel value in [-1, 1] of grid index a (code s a in e bits). */
static double grid_value(int e, int s, int a) { return 2.0 * (double)(s * a) / (double)((1 << e) - 1) - 1.0; }

static int grid_ok(int e, int s, int a, int b)
{
    double x = grid_value(e, s, a), y = grid_value(e, s, b);
    return x * x + y * y <= ID_MAX_R2;
}

int gs_idpass_capacity(int colour_bits)
{
    int e = code_bits(colour_bits), s = code_step(e), n = ((1 << e) - 1) / s + 1, a, b, c = 0;
    for (a = 0; a < n; a++)
        for (b = 0; b < n; b++)
            c += grid_ok(e, s, a, b);
    return c;
}

void gs_idpass_init(gs_idpass *ip)
{
    memset(ip, 0, sizeof *ip);
    gs_mesh_init(&ip->mesh);
}

void gs_idpass_release(gs_idpass *ip)
{
    gs_mesh_release(&ip->mesh);
    gs_frame_release(&ip->fb);
    gs_frame_release(&ip->ffb);
    free(ip->face);
    free(ip->cell);
    free(ip->code);
    gs_idpass_init(ip);
}

/* The code grid for colour_bits and nclass classes: classes in scan order of the grid. */
static gs_status make_grid(gs_idpass *ip, int colour_bits, int nclass, gs_err *err)
{
    int e = code_bits(colour_bits), s = code_step(e), n = ((1 << e) - 1) / s + 1, a, b, k = 0;
    if (ip->cell && ip->ebits == e && ip->nclass == nclass)
        return GS_OK;
    free(ip->cell);
    free(ip->code);
    ip->cell = malloc((size_t)n * (size_t)n * sizeof *ip->cell);
    ip->code = malloc((size_t)(nclass > 0 ? nclass : 1) * sizeof *ip->code);
    if (!ip->cell || !ip->code) {
        free(ip->cell);
        free(ip->code);
        ip->cell = NULL;
        ip->code = NULL;
        return gs_err_set(err, GS_ERR_NOMEM, "material ID pass: out of memory");
    }
    for (a = 0; a < n; a++)
        for (b = 0; b < n; b++) {
            int c = -1;
            if (k < nclass && grid_ok(e, s, a, b)) {
                ip->code[k][0] = a;
                ip->code[k][1] = b;
                c = k++;
            }
            ip->cell[a * n + b] = c;
        }
    ip->ebits = e;
    ip->step = s;
    ip->ngrid = n;
    ip->nclass = nclass;
    return GS_OK;
}

/* The copy of mesh: three vertices of its own per face, positions as the source's. */
static gs_status build_copy(gs_idpass *ip, const gs_mesh *mesh, gs_err *err)
{
    size_t f;
    int k;
    gs_mesh_release(&ip->mesh);
    gs_mesh_init(&ip->mesh);
    ip->src_faces = 0;
    ip->src = NULL;
    if (mesh->nfaces > (size_t)UINT32_MAX / 3)
        return gs_err_set(err, GS_ERR_RANGE, "material ID pass: %zu faces is too many", mesh->nfaces);
    if (gs_mesh_reserve(&ip->mesh, 3 * mesh->nfaces, mesh->nfaces, 1))
        return gs_err_set(err, GS_ERR_NOMEM, "material ID pass: out of memory for %zu faces", mesh->nfaces);
    for (f = 0; f < mesh->nfaces; f++) {
        uint32_t ix[3];
        for (k = 0; k < 3; k++) {
            uint32_t src = mesh->tri[f][k];
            if (src >= mesh->nverts)
                return gs_err_set(err, GS_ERR_ARG, "material ID pass: face %zu has a vertex index out of range", f);
            if (gs_mesh_add_vertex(&ip->mesh, mesh->pos[src], gs_v3(0, 0, 1), &ix[k]))
                return gs_err_set(err, GS_ERR_NOMEM, "material ID pass: out of memory");
        }
        if (gs_mesh_add_face(&ip->mesh, ix[0], ix[1], ix[2], 0))
            return gs_err_set(err, GS_ERR_NOMEM, "material ID pass: out of memory");
    }
    ip->src_faces = mesh->nfaces;
    ip->src = mesh;
    return GS_OK;
}

gs_status gs_idpass_render(gs_idpass *ip, const gs_machine *m, const gs_mesh *mesh, const uint16_t *face_class,
                           int nclass, const gs_view *v, gs_renderer_fn render, gs_err *err)
{
    gs_vec3 *dir = NULL;
    gs_status st;
    size_t f;
    int cap = gs_idpass_capacity(m->colour_bits), c, k;

    if (nclass < 1 || nclass > cap)
        return gs_err_set(err, GS_ERR_RANGE,
                          "material ID pass: %d distinct materials, but %d colour bits tell at most %d apart", nclass,
                          m->colour_bits, cap);
    if ((st = make_grid(ip, m->colour_bits, nclass, err)))
        return st;
    if ((ip->src != mesh || ip->src_faces != mesh->nfaces) && (st = build_copy(ip, mesh, err)))
        return st;
    dir = malloc((size_t)nclass * sizeof *dir);
    if (!dir)
        return gs_err_set(err, GS_ERR_NOMEM, "material ID pass: out of memory");
    /* the object-space normal whose screen image is the class's code direction */
    for (c = 0; c < nclass; c++) {
        double x = grid_value(ip->ebits, ip->step, ip->code[c][0]);
        double y = grid_value(ip->ebits, ip->step, ip->code[c][1]);
        double z = sqrt(1.0 - x * x - y * y);
        dir[c] = gs_v3_add(gs_v3_add(gs_v3_scale(v->ex, x), gs_v3_scale(v->ey, y)), gs_v3_scale(v->ez, z));
    }
    for (f = 0; f < mesh->nfaces; f++) {
        int cl = face_class[f];
        if (cl >= nclass) {
            free(dir);
            return gs_err_set(err, GS_ERR_INTERNAL, "material ID pass: face %zu has class %d of %d", f, cl, nclass);
        }
        for (k = 0; k < 3; k++)
            ip->mesh.nrm[3 * f + (size_t)k] = dir[cl];
    }
    free(dir);
    memset(&ip->stats, 0, sizeof ip->stats);
    return render(m, &ip->mesh, v, &ip->fb, &ip->stats, err);
}

int gs_idpass_class(const gs_idpass *ip, size_t pix)
{
    const gs_frame *fb = &ip->fb;
    const uint16_t *rgb = fb->rgb + 3 * pix;
    double full = (double)((1u << fb->colour_bits) - 1), scale = (double)((1 << ip->ebits) - 1) / full;
    double q[3];
    long a, b;
    int k;
    if (!gs_frame_covered(fb, pix))
        return -1;
    for (k = 0; k < 3; k++)
        q[k] = rgb[k];
    if (2.0 * q[2] < full) {
        /* a back face: the complemented codes */
        for (k = 0; k < 3; k++)
            q[k] = full - q[k];
    }
    a = lround(q[0] * scale / ip->step);
    b = lround(q[1] * scale / ip->step);
    if (a < 0 || b < 0 || a >= ip->ngrid || b >= ip->ngrid)
        return -1;
    return ip->cell[a * ip->ngrid + b];
}

void gs_idpass_classes(const gs_idpass *ip, int16_t *cls)
{
    size_t i, n = (size_t)ip->fb.width * (size_t)ip->fb.height;
    for (i = 0; i < n; i++)
        cls[i] = (int16_t)gs_idpass_class(ip, i);
}

/* ---- the face-ID frame ---- */

gs_renderer_fn gs_idpass_face_renderer(gs_renderer_fn render)
{
    if (render == gs_render_fast)
        return gs_render_fast_faces;
    if (render == gs_render_sim)
        return gs_render_sim_faces;
    if (render == gs_render_osmesa)
        return gs_render_osmesa_faces;
    if (render == gs_render_osmesa_gl)
        return gs_render_osmesa_gl_faces;
    return NULL;
}

gs_status gs_idpass_render_faces(gs_idpass *ip, const gs_machine *m, const gs_mesh *mesh, const gs_view *v,
                                 gs_renderer_fn render, int threads, gs_err *err)
{
    gs_status st;
    size_t n, i;
    memset(&ip->fstats, 0, sizeof ip->fstats);
    st = render == gs_render_fast_faces && threads > 1
             ? gs_render_fast_faces_mt(m, mesh, v, &ip->ffb, &ip->fstats, threads, err)
             : render(m, mesh, v, &ip->ffb, &ip->fstats, err);
    if (st)
        return st;
    n = (size_t)ip->ffb.width * (size_t)ip->ffb.height;
    if (n > ip->face_cap) {
        int32_t *p = realloc(ip->face, n * sizeof *p);
        if (!p)
            return gs_err_set(err, GS_ERR_NOMEM, "face-ID frame: out of memory");
        ip->face = p;
        ip->face_cap = n;
    }
    {
        /* the frame's own format (OSMesa's is 8 bits a channel whatever the machine's) */
        gs_machine fm = *m;
        fm.colour_bits = ip->ffb.colour_bits;
        if (fm.colour_bits != m->colour_bits)
            fm.colourindex.index_bits = 24;
        for (i = 0; i < n; i++) {
            uint32_t id = gs_frame_covered(&ip->ffb, i) ? gs_hw_decode_index(&fm, ip->ffb.rgb + 3 * i) : 0;
            ip->face[i] = id >= 1 && id <= mesh->nfaces ? (int32_t)(id - 1) : -1;
        }
    }
    return GS_OK;
}
