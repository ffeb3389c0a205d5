/*
 * The tracer's Embree 3 back end (Intel Embree's C API, rtcore.h; Debian's libembree-dev 3.13):
 * one device and one scene per tracer, the mesh's triangles as one triangle geometry (primitive
 * id = face index), robust mode (no cracks between triangles sharing an edge), high build
 * quality.  Embree traverses in single precision, so the vertices are shifted to the centre of
 * the mesh's bounding box (the rays with them) to keep the float coordinates small; the caller
 * (gs_tracer_intersect) recomputes the hit on the face Embree found in double precision.
 *
 * Built only with GS_HAVE_EMBREE (Makefile: WITH_EMBREE=yes|no|auto); otherwise the functions
 * say Embree is absent.
 */
#include "bvh_embree.h"

#include <math.h>
#include <stdlib.h>

#ifdef GS_HAVE_EMBREE
#include <embree3/rtcore.h>

typedef struct embree_ctx {
    RTCDevice dev;
    RTCScene scene;
    gs_vec3 centre; /* subtracted from the vertices and ray origins, m */
} embree_ctx;

int gs_embree_available(void)
{
    return 1;
}

gs_status gs_embree_open(void **out, const gs_mesh *m, gs_err *err)
{
    embree_ctx *c;
    RTCGeometry geo;
    float *vb;
    unsigned *ib;
    size_t i;
    gs_vec3 lo, hi;

    *out = NULL;
    if (m->nfaces >= UINT32_MAX || m->nverts >= UINT32_MAX)
        return gs_err_set(err, GS_ERR_ARG, "Embree: mesh too large (%zu faces)", m->nfaces);
    for (i = 0; i < m->nfaces; i++)
        if (m->tri[i][0] >= m->nverts || m->tri[i][1] >= m->nverts || m->tri[i][2] >= m->nverts)
            return gs_err_set(err, GS_ERR_ARG, "Embree: face %zu has a vertex index out of range", i);
    c = calloc(1, sizeof *c);
    if (!c)
        return gs_err_set(err, GS_ERR_NOMEM, "Embree: out of memory");
    gs_mesh_bounds(m, &lo, &hi);
    c->centre = gs_v3_scale(gs_v3_add(lo, hi), 0.5);
    c->dev = rtcNewDevice(NULL);
    if (!c->dev) {
        free(c);
        return gs_err_set(err, GS_ERR_INTERNAL, "Embree: cannot create a device (error %d)", (int)rtcGetDeviceError(NULL));
    }
    c->scene = rtcNewScene(c->dev);
    rtcSetSceneFlags(c->scene, RTC_SCENE_FLAG_ROBUST);
    rtcSetSceneBuildQuality(c->scene, RTC_BUILD_QUALITY_HIGH);
    geo = rtcNewGeometry(c->dev, RTC_GEOMETRY_TYPE_TRIANGLE);
    vb = rtcSetNewGeometryBuffer(geo, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                 m->nverts ? m->nverts : 1);
    ib = rtcSetNewGeometryBuffer(geo, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                 m->nfaces ? m->nfaces : 1);
    if (!vb || !ib) {
        rtcReleaseGeometry(geo);
        gs_embree_close(c);
        return gs_err_set(err, GS_ERR_NOMEM, "Embree: out of memory for %zu faces", m->nfaces);
    }
    for (i = 0; i < m->nverts; i++) {
        gs_vec3 p = gs_v3_sub(m->pos[i], c->centre);
        vb[3 * i] = (float)p.x;
        vb[3 * i + 1] = (float)p.y;
        vb[3 * i + 2] = (float)p.z;
    }
    for (i = 0; i < m->nfaces; i++) {
        ib[3 * i] = m->tri[i][0];
        ib[3 * i + 1] = m->tri[i][1];
        ib[3 * i + 2] = m->tri[i][2];
    }
    if (m->nfaces == 0)
        ib[0] = ib[1] = ib[2] = 0; /* one degenerate triangle: never hit */
    if (m->nverts == 0)
        vb[0] = vb[1] = vb[2] = 0;
    rtcCommitGeometry(geo);
    rtcAttachGeometry(c->scene, geo);
    rtcReleaseGeometry(geo);
    rtcCommitScene(c->scene);
    if (rtcGetDeviceError(c->dev) != RTC_ERROR_NONE) {
        int e = (int)rtcGetDeviceError(c->dev);
        gs_embree_close(c);
        return gs_err_set(err, GS_ERR_INTERNAL, "Embree: scene build failed (error %d)", e);
    }
    *out = c;
    return GS_OK;
}

void gs_embree_close(void *ctx)
{
    embree_ctx *c = ctx;
    if (!c)
        return;
    if (c->scene)
        rtcReleaseScene(c->scene);
    if (c->dev)
        rtcReleaseDevice(c->dev);
    free(c);
}

static void fill_ray(const embree_ctx *c, gs_vec3 org, gs_vec3 dir, double tmax, struct RTCRay *r)
{
    gs_vec3 o = gs_v3_sub(org, c->centre);
    r->org_x = (float)o.x;
    r->org_y = (float)o.y;
    r->org_z = (float)o.z;
    r->tnear = 0.0f;
    r->dir_x = (float)dir.x;
    r->dir_y = (float)dir.y;
    r->dir_z = (float)dir.z;
    r->time = 0.0f;
    r->tfar = tmax > 3e38 ? INFINITY : (float)tmax;
    r->mask = 0xFFFFFFFFu;
    r->id = 0;
    r->flags = 0;
}

int gs_embree_intersect(const void *ctx, gs_vec3 org, gs_vec3 dir, double tmax, uint32_t *face, double *t,
                        double *b1, double *b2)
{
    const embree_ctx *c = ctx;
    struct RTCIntersectContext ic;
    struct RTCRayHit rh;
    rtcInitIntersectContext(&ic);
    fill_ray(c, org, dir, tmax, &rh.ray);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(c->scene, &ic, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID)
        return 0;
    *face = rh.hit.primID;
    *t = rh.ray.tfar;
    *b1 = rh.hit.u;
    *b2 = rh.hit.v;
    return 1;
}

int gs_embree_occluded(const void *ctx, gs_vec3 org, gs_vec3 dir, double tmax)
{
    const embree_ctx *c = ctx;
    struct RTCIntersectContext ic;
    struct RTCRay r;
    rtcInitIntersectContext(&ic);
    fill_ray(c, org, dir, tmax, &r);
    rtcOccluded1(c->scene, &ic, &r);
    return r.tfar == -INFINITY;
}

#else /* no Embree in this build */

int gs_embree_available(void)
{
    return 0;
}

gs_status gs_embree_open(void **out, const gs_mesh *m, gs_err *err)
{
    (void)m;
    *out = NULL;
    return gs_err_set(err, GS_ERR_ARG, "tracer: this build has no Embree (install libembree-dev and rebuild)");
}

void gs_embree_close(void *ctx)
{
    (void)ctx;
}

int gs_embree_intersect(const void *ctx, gs_vec3 org, gs_vec3 dir, double tmax, uint32_t *face, double *t,
                        double *b1, double *b2)
{
    (void)ctx, (void)org, (void)dir, (void)tmax, (void)face, (void)t, (void)b1, (void)b2;
    return 0;
}

int gs_embree_occluded(const void *ctx, gs_vec3 org, gs_vec3 dir, double tmax)
{
    (void)ctx, (void)org, (void)dir, (void)tmax;
    return 0;
}

#endif
