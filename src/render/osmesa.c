/*
 * Reference renderer through Mesa's off-screen OpenGL (OSMesa; llvmpipe on Debian 12).  See
 * include/grecosim/osmesa.h for the contract and REFERENCES section 6 for the Mesa facts used.
 */
#include "grecosim/osmesa.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <math.h>

#define OSM_NO "renderer osmesa: this build has no OSMesa (install libosmesa6-dev)"

/* Depth of pixel i of fb in LSB of `bits` bits. */
static double cmp_depth(const gs_frame *fb, size_t i, int bits)
{
    double full = (double)(((uint64_t)1 << bits) - 1);
    if (fb->z_bits == bits)
        return (double)fb->z[i];
    return gs_hw_decode_depth(fb, fb->z[i]) * full;
}

/* Colour code of channel c of pixel i scaled to 8 bits. */
static double cmp_colour(const gs_frame *fb, size_t i, int c)
{
    double v = fb->rgb[3 * i + (size_t)c];
    if (fb->colour_bits == 8)
        return v;
    return v * 255.0 / (double)((1u << fb->colour_bits) - 1);
}

/* 1 if some 8-neighbour of (x, y) has coverage cov in fb (outside the image counts as uncovered). */
static int cmp_neighbour(const gs_frame *fb, int x, int y, int cov)
{
    int dx, dy;
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++) {
            int xx = x + dx, yy = y + dy, c;
            if (!dx && !dy)
                continue;
            if (xx < 0 || yy < 0 || xx >= fb->width || yy >= fb->height)
                c = 0;
            else
                c = gs_frame_covered(fb, (size_t)yy * (size_t)fb->width + (size_t)xx);
            if (c == cov)
                return 1;
        }
    return 0;
}

/* Local depth slope of pixel (x, y) in LSB per pixel: the largest difference to a 4-neighbour
 * that both frames cover, in either frame. */
static double cmp_slope(const gs_frame *a, const gs_frame *b, int x, int y, int bits)
{
    static const int off[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    size_t w = (size_t)a->width, i = (size_t)y * w + (size_t)x;
    double g = 0;
    int k;
    for (k = 0; k < 4; k++) {
        int xx = x + off[k][0], yy = y + off[k][1];
        size_t j;
        if (xx < 0 || yy < 0 || xx >= a->width || yy >= a->height)
            continue;
        j = (size_t)yy * w + (size_t)xx;
        if (!gs_frame_covered(a, j) || !gs_frame_covered(b, j))
            continue;
        g = fmax(g, fabs(cmp_depth(a, j, bits) - cmp_depth(a, i, bits)));
        g = fmax(g, fabs(cmp_depth(b, j, bits) - cmp_depth(b, i, bits)));
    }
    return g;
}

gs_status gs_frame_compare(const gs_frame *a, const gs_frame *b, gs_frame_diff *d, gs_err *err)
{
    int bits, x, y, c;
    double dsum = 0, csum[3] = {0, 0, 0}, sq = 0;
    size_t n;

    memset(d, 0, sizeof *d);
    if (a->width != b->width || a->height != b->height || !a->z || !b->z)
        return gs_err_set(err, GS_ERR_ARG, "compare: frames of different sizes (%dx%d, %dx%d)", a->width,
                          a->height, b->width, b->height);
    bits = a->z_bits > b->z_bits ? a->z_bits : b->z_bits;
    d->depth_bits = bits;
    n = (size_t)a->width * (size_t)a->height;
    for (y = 0; y < a->height; y++)
        for (x = 0; x < a->width; x++) {
            size_t i = (size_t)y * (size_t)a->width + (size_t)x;
            int ca = gs_frame_covered(a, i), cb = gs_frame_covered(b, i);
            for (c = 0; c < 3; c++) {
                double e = cmp_colour(a, i, c) - cmp_colour(b, i, c);
                sq += e * e;
            }
            d->covered_a += (size_t)ca;
            d->covered_b += (size_t)cb;
            if (ca && cb) {
                double dz = fabs(cmp_depth(a, i, bits) - cmp_depth(b, i, bits));
                int big = 0;
                d->both++;
                dsum += dz;
                if (dz > d->depth_max_lsb)
                    d->depth_max_lsb = dz;
                if (dz > 1.0)
                    d->depth_over1++;
                if (dz > GS_CMP_DEPTH_FLOAT_LSB) {
                    double g = cmp_slope(a, b, x, y, bits), q = g > 0 ? (dz - GS_CMP_DEPTH_FLOAT_LSB) / g : INFINITY;
                    d->depth_over_float++;
                    if (q > d->depth_excess_px)
                        d->depth_excess_px = q;
                }
                for (c = 0; c < 3; c++) {
                    double e = fabs(cmp_colour(a, i, c) - cmp_colour(b, i, c));
                    unsigned ue = (unsigned)lround(e);
                    csum[c] += e;
                    if (ue > d->colour_max[c])
                        d->colour_max[c] = ue;
                    big |= e > 1.0;
                }
                d->colour_over1 += (size_t)big;
            } else if (ca || cb) {
                const gs_frame *in = ca ? a : b, *out = ca ? b : a;
                if (ca)
                    d->only_a++;
                else
                    d->only_b++;
                d->only_edge += (size_t)(cmp_neighbour(in, x, y, 0) && cmp_neighbour(out, x, y, 1));
            }
        }
    if (d->both) {
        d->depth_mean_lsb = dsum / (double)d->both;
        for (c = 0; c < 3; c++)
            d->colour_mean[c] = csum[c] / (double)d->both;
    }
    sq /= 3.0 * (double)n;
    d->psnr_db = sq > 0 ? 10.0 * log10(255.0 * 255.0 / sq) : INFINITY;
    return GS_OK;
}

#ifndef GS_HAVE_OSMESA

gs_status gs_render_osmesa(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                           gs_render_stats *stats, gs_err *err)
{
    (void)m, (void)mesh, (void)v, (void)fb;
    if (stats)
        memset(stats, 0, sizeof *stats);
    return gs_err_set(err, GS_ERR_ARG, OSM_NO);
}

gs_status gs_render_osmesa_gl(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                              gs_render_stats *stats, gs_err *err)
{
    return gs_render_osmesa(m, mesh, v, fb, stats, err);
}

gs_status gs_render_osmesa_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                 gs_render_stats *stats, gs_err *err)
{
    return gs_render_osmesa(m, mesh, v, fb, stats, err);
}

gs_status gs_render_osmesa_gl_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                    gs_render_stats *stats, gs_err *err)
{
    return gs_render_osmesa(m, mesh, v, fb, stats, err);
}

const char *gs_osmesa_version(void) { return NULL; }

#else

#include <GL/osmesa.h>

static void to_float(gs_vec3 v, float f[3])
{
    f[0] = (float)v.x;
    f[1] = (float)v.y;
    f[2] = (float)v.z;
}

/* An RGBA8 context with (at least) 24 depth bits bound to buf (w x h, row 0 bottom). */
static OSMesaContext osm_open(void *buf, int w, int h)
{
    OSMesaContext ctx = OSMesaCreateContextExt(OSMESA_RGBA, 32, 0, 0, NULL);
    if (!ctx)
        return NULL;
    if (!OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, w, h)) {
        OSMesaDestroyContext(ctx);
        return NULL;
    }
    OSMesaPixelStore(OSMESA_Y_UP, 1);
    return ctx;
}

static void osm_close(OSMesaContext ctx)
{
    OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    OSMesaDestroyContext(ctx);
}

static char osm_version[256];

const char *gs_osmesa_version(void)
{
    unsigned char px[4];
    OSMesaContext ctx;
    if (osm_version[0])
        return osm_version;
    ctx = osm_open(px, 1, 1);
    if (!ctx)
        return NULL;
    {
        const char *ver = (const char *)glGetString(GL_VERSION);
        const char *ren = (const char *)glGetString(GL_RENDERER);
        snprintf(osm_version, sizeof osm_version, "%s; %s", ver ? ver : "?", ren ? ren : "?");
    }
    osm_close(ctx);
    return osm_version;
}

/* Twice the signed window area of the snapped triangle (the hardware's facing test); falls back
 * to the float area when the snapped one is zero. */
static int osm_back(const gs_machine *m, const gs_hw_cvert c[3])
{
    gs_hw_wvert w[3];
    int64_t a;
    double af;
    int k;
    for (k = 0; k < 3; k++)
        gs_hw_snap(m, &c[k], &w[k]);
    a = (int64_t)(w[1].x - w[0].x) * (w[2].y - w[0].y) - (int64_t)(w[2].x - w[0].x) * (w[1].y - w[0].y);
    if (a != 0)
        return a < 0;
    af = ((double)c[1].win[0] - c[0].win[0]) * ((double)c[2].win[1] - c[0].win[1]) -
         ((double)c[2].win[0] - c[0].win[0]) * ((double)c[1].win[1] - c[0].win[1]);
    return af < 0;
}

/*
 * PURPOSE  Render the GRECO frame of mesh through OSMesa into fb (z 24 bits, colour 8 bits).
 * METHOD   Host: every vertex through gs_hw_transform_light for its colour and window position
 *          (flat meshes: the face normal lit at the face's first corner); per face, facing from
 *          the snapped winding, back faces get the complemented colour 1 - c; three vertices per
 *          face (object metres, float) into one array drawn with glDrawArrays(GL_TRIANGLES) in
 *          face order.  GL: modelview = gs_view_state's xform, projection = its viewport scale
 *          and offset composed with window -> NDC, so window = vp_scale * screen + vp_off.
 *          Read-back: the RGBA8 buffer, and OSMesaGetDepthBuffer's 4-byte values & 0xFFFFFF.
 */
static gs_status osm_render(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                            gs_render_stats *stats, gs_err *err, int snapped, int faces)
{
    gs_render_stats s;
    gs_hw_state st;
    gs_machine fm;
    gs_hw_cvert *cv = NULL;
    float *vpos = NULL, *vcol = NULL;
    unsigned char *rgba = NULL;
    OSMesaContext ctx = NULL;
    gs_status rc = GS_OK;
    size_t i, f, npix, ndraw = 0;
    GLfloat mv[16], pr[16];
    GLint dbits = 0, dw = 0, dh = 0, dbytes = 0;
    void *dbuf = NULL;
    int r;

    memset(&s, 0, sizeof s);
    if (stats)
        *stats = s;
    if (v->width < 1 || v->height < 1 || v->width > GS_HW_MAX_VIEWPORT || v->height > GS_HW_MAX_VIEWPORT)
        return gs_err_set(err, GS_ERR_RANGE, "renderer osmesa: view size %dx%d out of range (1..%d a side)",
                          v->width, v->height, GS_HW_MAX_VIEWPORT);
    if (faces && mesh->nfaces > GS_FACE_ID_MAX)
        return gs_err_set(err, GS_ERR_RANGE, "face-ID frame: %zu faces, but 24 index bits name at most %lu",
                          mesh->nfaces, (unsigned long)GS_FACE_ID_MAX);
    gs_view_state(v, &st);
    fm = *m;
    fm.z_bits = 24;
    fm.colour_bits = 8;
    gs_frame_release(fb);
    rc = gs_frame_alloc(fb, v->width, v->height, &fm);
    if (rc != GS_OK)
        return gs_err_set(err, rc, "renderer osmesa: cannot allocate a %dx%d frame buffer", v->width, v->height);
    npix = (size_t)v->width * (size_t)v->height;

    if (mesh->nverts > SIZE_MAX / sizeof *cv || mesh->nfaces > SIZE_MAX / (9 * sizeof *vpos)) {
        rc = gs_err_set(err, GS_ERR_NOMEM, "renderer osmesa: mesh too large");
        goto done;
    }
    cv = malloc((mesh->nverts ? mesh->nverts : 1) * sizeof *cv);
    vpos = malloc((mesh->nfaces ? mesh->nfaces : 1) * 9 * sizeof *vpos);
    vcol = malloc((mesh->nfaces ? mesh->nfaces : 1) * 9 * sizeof *vcol);
    rgba = calloc(npix, 4);
    if (!cv || !vpos || !vcol || !rgba) {
        rc = gs_err_set(err, GS_ERR_NOMEM, "renderer osmesa: out of memory (%zu faces, %dx%d)", mesh->nfaces,
                        v->width, v->height);
        goto done;
    }
    gs_render_transform_mesh(&st, mesh, cv);
    for (f = 0; f < mesh->nfaces; f++) {
        gs_hw_cvert tri[3];
        int k, c, back;
        if (!gs_render_face_corners(&st, mesh, cv, f, tri)) {
            rc = gs_err_set(err, GS_ERR_ARG, "renderer osmesa: face %zu has a vertex index out of range", f);
            goto done;
        }
        back = !faces && osm_back(m, tri) && st.two_sided;
        for (k = 0; k < 3; k++) {
            float *pp = &vpos[9 * ndraw + 3 * k], *cc = &vcol[9 * ndraw + 3 * k];
            if (snapped) {
                /* NDC of the snapped window position; the GL matrices are identities */
                gs_hw_wvert w;
                double sub = (double)(1L << m->subpixel_bits);
                gs_hw_snap(m, &tri[k], &w);
                pp[0] = (float)(2.0 * (w.x / sub) / v->width - 1.0);
                pp[1] = (float)(2.0 * (w.y / sub) / v->height - 1.0);
                pp[2] = (float)(2.0 * (double)tri[k].win[2] - 1.0);
            } else {
                to_float(mesh->pos[mesh->tri[f][k]], pp);
            }
            for (c = 0; c < 3; c++)
                cc[c] = faces  ? (float)(((f + 1) >> (8 * c)) & 255u) / 255.0f /* the index's bytes, R low */
                        : back ? 1.0f - tri[k].col[c]
                               : tri[k].col[c];
        }
        ndraw++;
    }

    ctx = osm_open(rgba, v->width, v->height);
    if (!ctx) {
        rc = gs_err_set(err, GS_ERR_INTERNAL, "renderer osmesa: cannot create a %dx%d OSMesa context",
                        v->width, v->height);
        goto done;
    }
    glGetIntegerv(GL_DEPTH_BITS, &dbits);
    if (dbits != 24) {
        rc = gs_err_set(err, GS_ERR_INTERNAL, "renderer osmesa: context has %d depth bits (need 24)", (int)dbits);
        goto done;
    }
    /* modelview: object -> screen metres about the view centre (column-major) */
    memset(mv, 0, sizeof mv);
    for (r = 0; r < 3; r++) {
        int c;
        for (c = 0; c < 4; c++)
            mv[4 * c + r] = st.xform[r][c];
    }
    mv[15] = 1.0f;
    /* projection: screen metres -> window (vp_scale, vp_off) -> NDC (2 win / size - 1; z: 2 win - 1) */
    memset(pr, 0, sizeof pr);
    pr[0] = (GLfloat)(2.0 * st.vp_scale[0] / v->width);
    pr[12] = (GLfloat)(2.0 * st.vp_off[0] / v->width - 1.0);
    pr[5] = (GLfloat)(2.0 * st.vp_scale[1] / v->height);
    pr[13] = (GLfloat)(2.0 * st.vp_off[1] / v->height - 1.0);
    pr[10] = (GLfloat)(2.0 * st.vp_scale[2]);
    pr[14] = (GLfloat)(2.0 * st.vp_off[2] - 1.0);
    pr[15] = 1.0f;

    if (snapped) {
        memset(mv, 0, sizeof mv);
        mv[0] = mv[5] = mv[10] = mv[15] = 1.0f;
        memcpy(pr, mv, sizeof pr);
    }
    glViewport(0, 0, v->width, v->height);
    glDepthRange(0.0, 1.0);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(pr);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(mv);
    glDisable(GL_LIGHTING);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    glDisable(GL_MULTISAMPLE);
    glDisable(GL_BLEND);
    glShadeModel(faces ? GL_FLAT : GL_SMOOTH);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (ndraw > 0) {
        size_t done_n = 0;
        glEnableClientState(GL_VERTEX_ARRAY);
        glEnableClientState(GL_COLOR_ARRAY);
        glVertexPointer(3, GL_FLOAT, 0, vpos);
        glColorPointer(3, GL_FLOAT, 0, vcol);
        while (done_n < ndraw) { /* GLsizei-sized batches, in face order */
            size_t nb = ndraw - done_n;
            if (nb > 0x10000000u)
                nb = 0x10000000u;
            glDrawArrays(GL_TRIANGLES, (GLint)(3 * done_n), (GLsizei)(3 * nb));
            done_n += nb;
        }
        glDisableClientState(GL_COLOR_ARRAY);
        glDisableClientState(GL_VERTEX_ARRAY);
    }
    glFinish();
    if (glGetError() != GL_NO_ERROR) {
        rc = gs_err_set(err, GS_ERR_INTERNAL, "renderer osmesa: OpenGL reported an error");
        goto done;
    }
    if (!OSMesaGetDepthBuffer(ctx, &dw, &dh, &dbytes, &dbuf) || !dbuf || dw != v->width || dh != v->height ||
        dbytes != 4) {
        rc = gs_err_set(err, GS_ERR_INTERNAL, "renderer osmesa: unexpected depth buffer (%dx%d, %d bytes a value)",
                        (int)dw, (int)dh, (int)dbytes);
        goto done;
    }
    {
        const uint32_t *dz = dbuf;
        uint32_t zc = gs_frame_zclear(fb);
        for (i = 0; i < npix; i++) {
            uint32_t z = dz[i] & 0xFFFFFFu;
            fb->z[i] = z;
            if (z != zc) {
                for (r = 0; r < 3; r++)
                    fb->rgb[3 * i + (size_t)r] = rgba[4 * i + (size_t)r];
                s.fragments++;
            }
        }
    }
    s.writes = s.fragments;
    s.tris_in = mesh->nfaces;
    s.tris_setup = ndraw;
    rc = GS_OK;
done:
    if (ctx)
        osm_close(ctx);
    free(cv);
    free(vpos);
    free(vcol);
    free(rgba);
    if (rc != GS_OK)
        gs_frame_release(fb);
    if (stats)
        *stats = s;
    return rc;
}

gs_status gs_render_osmesa(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                           gs_render_stats *stats, gs_err *err)
{
    return osm_render(m, mesh, v, fb, stats, err, 1, 0);
}

/* The face-ID frame through OSMesa: flat colours, the bytes of f + 1 (R low), no complement; the
 * frame is 8 bits a channel, decoded as 24 index bits. */
gs_status gs_render_osmesa_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                 gs_render_stats *stats, gs_err *err)
{
    return osm_render(m, mesh, v, fb, stats, err, 1, 1);
}

gs_status gs_render_osmesa_gl_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                    gs_render_stats *stats, gs_err *err)
{
    return osm_render(m, mesh, v, fb, stats, err, 0, 1);
}

gs_status gs_render_osmesa_gl(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                              gs_render_stats *stats, gs_err *err)
{
    return osm_render(m, mesh, v, fb, stats, err, 0, 0);
}

#endif
