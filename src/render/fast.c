/*
 * The fast functional renderer: the accelerator's units (hw/func/) chained directly, with no
 * timing.  The cycle-level model calls the same unit functions, so its buffers are identical.
 */
#include "grecosim/render.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>


/* Make fb a cleared width x height buffer in m's formats, reusing its arrays when they match. */
static gs_status frame_prepare(gs_frame *fb, int width, int height, const gs_machine *m)
{
    if (fb->z && fb->rgb && fb->width == width && fb->height == height &&
        fb->z_bits == m->z_bits && fb->colour_bits == m->colour_bits) {
        gs_frame_clear(fb);
        return GS_OK;
    }
    gs_frame_release(fb);
    return gs_frame_alloc(fb, width, height, m);
}

/* A frame's per-vertex work, done once per vertex rather than once per corner: the transformed
 * vertices cv; their snapped positions sw (with the colour codes too for a lit smooth mesh,
 * whose corners carry the vertex colour); in[i] = 1 where vertex i is finite and inside every
 * clip plane (gs_hw_clip_inside) of an orthographic frame (never in perspective, whose clipper
 * also divides by w), so that a face of three such corners is passed through the
 * clipper unchanged and its snapped corners are sw's (plus the face's colour codes for a flat or
 * colour-index frame): the same bits as clip + snap per face. */
typedef struct frame_verts {
    gs_hw_cvert *cv;
    gs_hw_wvert *sw;
    unsigned char *in;
} frame_verts;

static void frame_verts_free(frame_verts *fv)
{
    free(fv->cv);
    free(fv->sw);
    free(fv->in);
    fv->cv = NULL;
    fv->sw = NULL;
    fv->in = NULL;
}

/* The start of a frame: the view checked, its state in *st, fb cleared (or allocated) in m's
 * formats, and fv's arrays for the mesh's vertices (NULL for none). */
static gs_status render_begin(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                              gs_hw_state *st, frame_verts *fv, gs_err *err)
{
    gs_status rc;
    fv->cv = NULL;
    fv->sw = NULL;
    fv->in = NULL;
    if (v->width < 1 || v->height < 1 || v->width > GS_HW_MAX_VIEWPORT || v->height > GS_HW_MAX_VIEWPORT)
        return gs_err_set(err, GS_ERR_RANGE, "render: view size %dx%d out of range (1..%d a side)",
                          v->width, v->height, GS_HW_MAX_VIEWPORT);
    gs_view_state(v, st);
    rc = frame_prepare(fb, v->width, v->height, m);
    if (rc == GS_ERR_RANGE)
        return gs_err_set(err, rc, "render: machine formats out of range (z %d bits, colour %d bits)",
                          m->z_bits, m->colour_bits);
    if (rc != GS_OK)
        return gs_err_set(err, rc, "render: cannot allocate a %dx%d frame buffer (z %d, colour %d bits)",
                          v->width, v->height, m->z_bits, m->colour_bits);
    if (mesh->nverts > 0) {
        if (mesh->nverts > SIZE_MAX / sizeof *fv->sw)
            return gs_err_set(err, GS_ERR_NOMEM, "render: %zu vertices: out of memory", mesh->nverts);
        fv->cv = malloc(mesh->nverts * sizeof *fv->cv);
        fv->sw = malloc(mesh->nverts * sizeof *fv->sw);
        fv->in = malloc(mesh->nverts);
        if (!fv->cv || !fv->sw || !fv->in) {
            frame_verts_free(fv);
            return gs_err_set(err, GS_ERR_NOMEM, "render: %zu vertices: out of memory", mesh->nverts);
        }
    }
    return GS_OK;
}

/* Rasterise rows ya..yb (within t's box) of set-up triangle t into fb; updates the counters.  (An
 * incremental edge walk, two divisions per edge and triangle instead of one per edge and row,
 * gave the same spans but took 2.1 x gs_hw_edge_span's CPU time on 6-row triangles on this
 * machine's Xeon, whose 64-bit division is fast: docs/performance.md.) */
static void raster_rows(const gs_machine *m, const gs_hw_tri *t, int ya, int yb, gs_frame *fb, gs_render_stats *s)
{
    int y, x0, x1;
    for (y = ya; y <= yb; y++) {
        if (!gs_hw_edge_span(t, y, &x0, &x1))
            continue;
        s->fragments += (uint64_t)(x1 - x0 + 1);
        s->writes += (uint64_t)gs_hw_raster_span(m, t, y, x0, x1, fb);
    }
}

static void to_float(gs_vec3 v, float f[3])
{
    f[0] = (float)v.x;
    f[1] = (float)v.y;
    f[2] = (float)v.z;
}

/* Vertices [v0, v1) of mesh transformed and lit into cv.  Where no vertex colour is used (a flat
 * mesh, whose faces are lit one by one, or the colour-index mode) the position alone: the
 * geometry engine's transform without its lighting, the same bits (gs_hw_transform_colour). */
static void transform_range(const gs_hw_state *st, const gs_mesh *mesh, gs_hw_cvert *cv, size_t v0, size_t v1)
{
    static const float grey[3] = {0.5f, 0.5f, 0.5f}; /* what a flat vertex's default normal would light */
    size_t i;
    if (!mesh->nrm || st->colour_index) {
        for (i = v0; i < v1; i++) {
            float p[3];
            to_float(mesh->pos[i], p);
            gs_hw_transform_colour(st, p, grey, &cv[i]);
        }
        return;
    }
    for (i = v0; i < v1; i++) {
        float p[3], n[3];
        to_float(mesh->pos[i], p);
        to_float(mesh->nrm[i], n);
        gs_hw_transform_light(st, p, n, &cv[i]);
    }
}

/* Vertices [v0, v1) transformed (transform_range), snapped and tested against the clip planes
 * into fv (see frame_verts). */
static void prepare_range(const gs_machine *m, const gs_hw_state *st, const gs_mesh *mesh, const frame_verts *fv,
                          size_t v0, size_t v1)
{
    size_t i;
    int lit = mesh->nrm && !st->colour_index;
    transform_range(st, mesh, fv->cv, v0, v1);
    for (i = v0; i < v1; i++) {
        /* perspective: the clipper divides by w on the way through, so every face goes through it */
        fv->in[i] = (unsigned char)(!st->perspective && gs_hw_clip_inside(&fv->cv[i]));
        if (lit)
            gs_hw_snap(m, &fv->cv[i], &fv->sw[i]);
        else
            gs_hw_snap_pos(m, &fv->cv[i], &fv->sw[i]);
    }
}

void gs_render_transform_mesh(const gs_hw_state *st, const gs_mesh *mesh, gs_hw_cvert *cv)
{
    transform_range(st, mesh, cv, 0, mesh->nverts);
}

int gs_render_face_corners(const gs_hw_state *st, const gs_mesh *mesh, const gs_hw_cvert *cv, size_t f,
                           gs_hw_cvert tri[3])
{
    const uint32_t *ix = mesh->tri[f];
    int k;
    if (ix[0] >= mesh->nverts || ix[1] >= mesh->nverts || ix[2] >= mesh->nverts)
        return 0;
    for (k = 0; k < 3; k++)
        tri[k] = cv[ix[k]];
    if (!mesh->nrm) {
        /* flat: the face normal lit once; the window positions do not depend on the normal */
        gs_hw_cvert lit;
        float p[3], n[3];
        to_float(mesh->pos[ix[0]], p);
        to_float(gs_mesh_face_normal(mesh, f), n);
        gs_hw_transform_light(st, p, n, &lit);
        for (k = 0; k < 3; k++)
            memcpy(tri[k].col, lit.col, sizeof lit.col);
    }
    return 1;
}

/* Face f's corners for the frame being drawn: lit (gs_render_face_corners), or in colour-index
 * mode (st->colour_index) carrying the index f + 1, their window positions the same bits
 * (gs_hw_transform_index computes them as gs_hw_transform_light does). */
static int frame_corners(const gs_hw_state *st, const gs_mesh *mesh, const gs_hw_cvert *cv, size_t f,
                         gs_hw_cvert tri[3])
{
    const uint32_t *ix = mesh->tri[f];
    int k;
    if (!st->colour_index)
        return gs_render_face_corners(st, mesh, cv, f, tri);
    if (ix[0] >= mesh->nverts || ix[1] >= mesh->nverts || ix[2] >= mesh->nverts)
        return 0;
    for (k = 0; k < 3; k++) {
        tri[k] = cv[ix[k]];
        tri[k].col[0] = (float)(f + 1);
        tri[k].col[1] = tri[k].col[2] = 0.0f;
    }
    return 1;
}

/* Face f set up for the frame: its triangles (a clipped polygon gives up to 7, a fan) into
 * t[0 .. *nt - 1].  Returns 0, or -1 if a vertex index is out of range.  A face whose three
 * corners are inside every clip plane takes its snapped corners from fv (the same bits as the
 * clipper's pass-through and gs_hw_snap / gs_hw_snap_index per corner); others are clipped and
 * snapped corner by corner. */
static int face_tris(const gs_machine *m, const gs_hw_state *st, const gs_mesh *mesh, const frame_verts *fv,
                     size_t f, gs_hw_tri t[7], int *nt)
{
    const uint32_t *ix = mesh->tri[f];
    gs_hw_cvert tri[3], poly[9];
    gs_hw_wvert w[9], t3[3];
    int i, k, np;
    *nt = 0;
    if (ix[0] >= mesh->nverts || ix[1] >= mesh->nverts || ix[2] >= mesh->nverts)
        return -1;
    if (fv->in[ix[0]] && fv->in[ix[1]] && fv->in[ix[2]]) {
        int32_t c[3];
        for (k = 0; k < 3; k++)
            w[k] = fv->sw[ix[k]];
        if (st->colour_index || !mesh->nrm) {
            if (st->colour_index) {
                gs_hw_index_codes(m, (float)(f + 1), c); /* frame_corners' index, exact in float */
            } else {
                if (!gs_render_face_corners(st, mesh, fv->cv, f, tri))
                    return -1;
                gs_hw_snap_colour(m, tri[0].col, c); /* the face's one lit colour */
            }
            for (k = 0; k < 3; k++)
                memcpy(w[k].c, c, sizeof c);
        }
        *nt = gs_hw_setup(m, st, w, &t[0]);
        return 0;
    }
    if (!frame_corners(st, mesh, fv->cv, f, tri))
        return -1;
    np = gs_hw_clip_triangle(st, tri, poly);
    if (np < 3)
        return 0;
    for (i = 0; i < np; i++)
        if (st->colour_index)
            gs_hw_snap_index(m, &poly[i], &w[i]);
        else
            gs_hw_snap(m, &poly[i], &w[i]);
    t3[0] = w[0];
    for (i = 1; i + 1 < np; i++) {
        t3[1] = w[i];
        t3[2] = w[i + 1];
        *nt += gs_hw_setup(m, st, t3, &t[*nt]);
    }
    return 0;
}

uint32_t gs_render_face_capacity(const gs_machine *m)
{
    uint32_t n = (uint32_t)(((uint64_t)1 << gs_hw_index_bits(m)) - 1);
    return n < GS_FACE_ID_MAX ? n : GS_FACE_ID_MAX;
}

gs_status gs_render_face_check(const gs_machine *m, const gs_mesh *mesh, gs_err *err)
{
    if (mesh->nfaces > gs_render_face_capacity(m))
        return gs_err_set(err, GS_ERR_RANGE, "face-ID frame: %zu faces, but %d index bits name at most %lu",
                          mesh->nfaces, gs_hw_index_bits(m), (unsigned long)gs_render_face_capacity(m));
    return GS_OK;
}

/*
 * PURPOSE  Render a mesh as the radar sees it into fb: depth codes and normal colours.
 * INPUT    m: machine formats; mesh: triangles (smooth if mesh->nrm, else flat); v: the view
 *          (size 1..8192 pixels a side); fb: zero-initialised or a frame from an earlier call
 *          (its arrays are reused when size and formats match, else reallocated).
 * OUTPUT   fb cleared and rendered (the caller frees it with gs_frame_release); stats (may be
 *          NULL): tris_in faces, tris_setup triangles set up (after clipping), fragments covered
 *          pixels, writes fragments that passed the z test.  GS_ERR_RANGE for a bad view size,
 *          GS_ERR_ARG for a face index out of range, GS_ERR_NOMEM.
 * METHOD   Transform, snap and clip-test every vertex once per frame into scratch arrays
 *          (frame_verts; flat meshes: the face normal from gs_mesh_face_normal is lit once per
 *          face and given to its three corners; their window positions do not depend on the
 *          normal), then per face: clip (or the pass-through of a face inside every plane),
 *          snap, setup, span and raster, as the hardware does, the same bits.
 */
static gs_status render_fast(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, int faces, gs_frame *fb,
                             gs_render_stats *stats, gs_err *err)
{
    gs_render_stats s;
    gs_hw_state st;
    frame_verts fv;
    gs_hw_tri t[7];
    gs_status rc;
    size_t f;

    memset(&s, 0, sizeof s);
    if (faces && (rc = gs_render_face_check(m, mesh, err)) != GS_OK)
        return rc;
    if ((rc = render_begin(m, mesh, v, fb, &st, &fv, err)) != GS_OK)
        return rc;
    st.colour_index = faces;
    prepare_range(m, &st, mesh, &fv, 0, mesh->nverts);

    for (f = 0; f < mesh->nfaces; f++) {
        int nt, k;
        if (face_tris(m, &st, mesh, &fv, f, t, &nt)) {
            rc = gs_err_set(err, GS_ERR_ARG, "render: face %zu has a vertex index out of range", f);
            goto done;
        }
        for (k = 0; k < nt; k++) {
            s.tris_setup++;
            raster_rows(m, &t[k], t[k].ymin, t[k].ymax, fb, &s);
        }
    }
    s.tris_in = mesh->nfaces;
    rc = GS_OK;
done:
    frame_verts_free(&fv);
    if (stats)
        *stats = s;
    return rc;
}

gs_status gs_render_fast(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                         gs_render_stats *stats, gs_err *err)
{
    return render_fast(m, mesh, v, 0, fb, stats, err);
}

/*
 * PURPOSE  The face-ID frame of a mesh: the same coverage and depth codes as gs_render_fast, each
 *          covered pixel's colour codes the index f + 1 of the face it shows (colour-index mode,
 *          gs_hw_snap_index's packing; 0 where none), decoded by gs_hw_decode_index.
 * OUTPUT   fb, stats as gs_render_fast.  GS_ERR_RANGE for more faces than
 *          gs_render_face_capacity(m).
 */
gs_status gs_render_fast_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                               gs_render_stats *stats, gs_err *err)
{
    return render_fast(m, mesh, v, 1, fb, stats, err);
}

/* ---- gs_render_fast_mt: the same frame on several threads ---- */

/* One thread's share: faces [f0, f1) set up into tris (phase 1), then rows [y0, y1) rasterised
 * from every share's triangles in face order (phase 2). */
typedef struct mt_share {
    const gs_machine *m;
    const gs_mesh *mesh;
    const gs_hw_state *st;
    const frame_verts *fv;
    size_t v0, v1, f0, f1;
    gs_hw_tri *tris;
    size_t ntris, cap;
    size_t bad_face; /* the first face of the share with an index out of range, or SIZE_MAX */
    int nomem;
    int y0, y1;
    struct mt_share *all;
    int nshare;
    gs_frame *fb;
    gs_render_stats s;
} mt_share;

static void *mt_transform(void *arg)
{
    mt_share *sh = arg;
    prepare_range(sh->m, sh->st, sh->mesh, sh->fv, sh->v0, sh->v1);
    return NULL;
}

static void *mt_triangles(void *arg)
{
    mt_share *sh = arg;
    size_t f;
    int nt;
    for (f = sh->f0; f < sh->f1; f++) {
        if (sh->ntris + 7 > sh->cap) {
            size_t nc = sh->cap ? 2 * sh->cap : 1024;
            gs_hw_tri *q = realloc(sh->tris, nc * sizeof *q);
            if (!q) {
                sh->nomem = 1;
                return NULL;
            }
            sh->tris = q;
            sh->cap = nc;
        }
        if (face_tris(sh->m, sh->st, sh->mesh, sh->fv, f, &sh->tris[sh->ntris], &nt)) {
            sh->bad_face = f;
            return NULL;
        }
        sh->ntris += (size_t)nt;
    }
    return NULL;
}

static void *mt_raster(void *arg)
{
    mt_share *sh = arg;
    int k;
    size_t i;
    for (k = 0; k < sh->nshare; k++) {
        const mt_share *o = &sh->all[k];
        for (i = 0; i < o->ntris; i++) {
            const gs_hw_tri *t = &o->tris[i];
            int ya = t->ymin > sh->y0 ? t->ymin : sh->y0, yb = t->ymax < sh->y1 - 1 ? t->ymax : sh->y1 - 1;
            raster_rows(sh->m, t, ya, yb, sh->fb, &sh->s);
        }
    }
    return NULL;
}

static void mt_run(mt_share *sh, int n, void *(*fn)(void *)) { gs_run_parallel(n, fn, sh, sizeof *sh); }

/*
 * PURPOSE  gs_render_fast on up to `threads` threads, the same frame and counts bit for bit.
 * METHOD   Vertices transformed, snapped and tested against the clip planes in contiguous
 *          shares; then each thread sets up the triangles of a contiguous share of the faces
 *          (clip, snap, setup: the per-triangle cost) into its own list; then each thread
 *          rasterises a band of rows from all the lists in face order, so every pixel sees its
 *          fragments in the order of the one-thread renderer (the covered span of a row is
 *          computed from the row itself, gs_hw_edge_span).  A face index out of range is reported for the first such
 *          face, before anything is drawn.
 */
static gs_status render_fast_mt(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, int faces, gs_frame *fb,
                                gs_render_stats *stats, int threads, gs_err *err)
{
    mt_share sh[GS_RENDER_MAX_THREADS];
    gs_hw_state st;
    frame_verts fv;
    gs_render_stats s;
    gs_status rc;
    int n = threads > GS_RENDER_MAX_THREADS ? GS_RENDER_MAX_THREADS : threads, k;
    size_t bad = SIZE_MAX;
    if (n <= 1 || mesh->nfaces < 1024 || v->height < 2 * n)
        return render_fast(m, mesh, v, faces, fb, stats, err);
    memset(&s, 0, sizeof s);
    if (faces && (rc = gs_render_face_check(m, mesh, err)) != GS_OK)
        return rc;
    if ((rc = render_begin(m, mesh, v, fb, &st, &fv, err)) != GS_OK)
        return rc;
    memset(sh, 0, sizeof sh);
    for (k = 0; k < n; k++) {
        sh[k].m = m;
        sh[k].mesh = mesh;
        sh[k].st = &st;
        sh[k].fv = &fv;
        sh[k].v0 = mesh->nverts * (size_t)k / (size_t)n;
        sh[k].v1 = mesh->nverts * (size_t)(k + 1) / (size_t)n;
        sh[k].f0 = mesh->nfaces * (size_t)k / (size_t)n;
        sh[k].f1 = mesh->nfaces * (size_t)(k + 1) / (size_t)n;
        sh[k].bad_face = SIZE_MAX;
        sh[k].y0 = (int)((long)v->height * k / n);
        sh[k].y1 = (int)((long)v->height * (k + 1) / n);
        sh[k].all = sh;
        sh[k].nshare = n;
        sh[k].fb = fb;
    }
    st.colour_index = faces; /* the positions are the same bits either way */
    mt_run(sh, n, mt_transform);
    mt_run(sh, n, mt_triangles);
    for (k = 0; k < n; k++) {
        if (sh[k].bad_face < bad)
            bad = sh[k].bad_face;
        if (sh[k].nomem && bad == SIZE_MAX)
            rc = GS_ERR_NOMEM;
        s.tris_setup += sh[k].ntris;
    }
    if (bad != SIZE_MAX) {
        rc = gs_err_set(err, GS_ERR_ARG, "render: face %zu has a vertex index out of range", bad);
    } else if (rc == GS_ERR_NOMEM) {
        rc = gs_err_set(err, GS_ERR_NOMEM, "render: %zu faces: out of memory for the set-up triangles", mesh->nfaces);
    } else {
        mt_run(sh, n, mt_raster);
        for (k = 0; k < n; k++) {
            s.fragments += sh[k].s.fragments;
            s.writes += sh[k].s.writes;
        }
        s.tris_in = mesh->nfaces;
        rc = GS_OK;
    }
    for (k = 0; k < n; k++)
        free(sh[k].tris);
    frame_verts_free(&fv);
    if (stats)
        *stats = s;
    return rc;
}

gs_status gs_render_fast_mt(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                            gs_render_stats *stats, int threads, gs_err *err)
{
    return render_fast_mt(m, mesh, v, 0, fb, stats, threads, err);
}

gs_status gs_render_fast_faces_mt(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                  gs_render_stats *stats, int threads, gs_err *err)
{
    return render_fast_mt(m, mesh, v, 1, fb, stats, threads, err);
}
