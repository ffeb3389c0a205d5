/*
 * The radar's view of the target: orthographic camera on +r, screen axes per REFERENCES
 * section 1, image sized from pixels per wavelength (or a fixed resolution), depth range fitted
 * to the target.
 */
#include "grecosim/render.h"

#include <math.h>
#include <string.h>

/* Fraction of the depth range added on each side so that float rounding in the geometry engine
 * can neither clip a vertex at depth 0 nor push the farthest point onto the clear code.  It costs
 * 2^-9 of the depth precision (about 0.002 of one bit). */
#define GS_VIEW_DEPTH_GUARD (1.0 / 1024.0)

static void view_axes(gs_view *v, double t, double p)
{
    v->theta_rad = t;
    v->phi_rad = p;
    v->ez = gs_radar_dir(t, p);
    v->ex = gs_phi_hat(t, p);
    v->ey = gs_v3_scale(gs_theta_hat(t, p), -1.0);
}

long gs_view_pixel_floor(double x)
{
    x = floor(x);
    if (!(x > -GS_VIEW_MAX_PIXELS))
        return -(long)GS_VIEW_MAX_PIXELS;
    if (x > GS_VIEW_MAX_PIXELS)
        return (long)GS_VIEW_MAX_PIXELS;
    return (long)x;
}

/*
 * PURPOSE  Size the image: pixel side, width, height and the window's lower-left corner.
 * INPUT    xlo..yhi: the extent to cover in screen units (metres orthographic, tangent units in
 *          perspective); len_m: metres one screen unit spans where pixels are counted per
 *          wavelength (1 orthographic, the farthest eye distance in perspective); req: ppw or res,
 *          max_res, margin.
 * OUTPUT   v->pixel_m (screen units), width, height, x0_m, y0_m; *capped as gs_view_fit says.
 */
static gs_status view_size(gs_view *v, double xlo, double xhi, double ylo, double yhi, double len_m,
                           const gs_view_req *req, int *capped, gs_err *err)
{
    double wx, wy, d;
    long w, h;
    int margin = req->margin_px < 0 ? 0 : req->margin_px;
    wx = xhi - xlo;
    wy = yhi - ylo;
    if (req->res > 0) {
        d = fmax(wx, wy) / req->res;
    } else {
        if (!(req->freq_hz > 0) || !(req->ppw > 0))
            return gs_err_set(err, GS_ERR_ARG, "view: need a frequency and pixels per wavelength, or a resolution");
        d = GS_C0 / req->freq_hz / req->ppw / len_m;
    }
    if (!(d > 0))
        return gs_err_set(err, GS_ERR_ARG, "view: target has no extent seen from this direction");
    if (!(fmax(wx, wy) / d <= GS_VIEW_MAX_PIXELS))
        return gs_err_set(err, GS_ERR_RANGE, "view: the image would be %.3g pixels across (limit %g; docs/limits.md)",
                          fmax(wx, wy) / d, GS_VIEW_MAX_PIXELS);
    w = (long)ceil(wx / d) + 2 * margin;
    h = (long)ceil(wy / d) + 2 * margin;
    if (w < 1 + 2 * margin)
        w = 1 + 2 * margin;
    if (h < 1 + 2 * margin)
        h = 1 + 2 * margin;
    if (req->max_res > 0 && (w > req->max_res || h > req->max_res)) {
        long avail = req->max_res - 2 * margin;
        if (avail < 1)
            return gs_err_set(err, GS_ERR_RANGE, "view: max resolution %d leaves no room inside the margin", req->max_res);
        d = fmax(wx, wy) / (double)avail * (1.0 + 1e-12);
        w = (long)ceil(wx / d) + 2 * margin;
        h = (long)ceil(wy / d) + 2 * margin;
        if (w > req->max_res) w = req->max_res;
        if (h > req->max_res) h = req->max_res;
        if (capped)
            *capped = 1;
    }
    v->pixel_m = d;
    v->width = (int)w;
    v->height = (int)h;
    v->x0_m = 0.5 * (xlo + xhi) - 0.5 * w * d;
    v->y0_m = 0.5 * (ylo + yhi) - 0.5 * h * d;
    return GS_OK;
}

gs_status gs_view_fit(gs_view *v, const gs_mesh *m, double theta_rad, double phi_rad,
                      const gs_view_req *req, int *capped, gs_err *err)
{
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    double hlo = INFINITY, hhi = -INFINITY, range, guard, d;
    gs_status rc;
    size_t i;

    if (capped)
        *capped = 0;
    if (!m || m->nverts == 0)
        return gs_err_set(err, GS_ERR_ARG, "view: empty mesh (a model with no vertices)");
    if (!isfinite(theta_rad) || !isfinite(phi_rad))
        return gs_err_set(err, GS_ERR_ARG, "view: non-finite angle");
    if ((rc = gs_mesh_check_coords(m, "view", err)) != GS_OK)
        return rc;
    view_axes(v, theta_rad, phi_rad);
    v->perspective = 0;
    v->eye_m = gs_v3(0, 0, 0);
    v->near_m = v->far_m = 0;
    for (i = 0; i < m->nverts; i++) {
        double sx = gs_v3_dot(m->pos[i], v->ex), sy = gs_v3_dot(m->pos[i], v->ey);
        double sz = gs_v3_dot(m->pos[i], v->ez);
        xlo = fmin(xlo, sx), xhi = fmax(xhi, sx);
        ylo = fmin(ylo, sy), yhi = fmax(yhi, sy);
        hlo = fmin(hlo, sz), hhi = fmax(hhi, sz);
    }
    if ((rc = view_size(v, xlo, xhi, ylo, yhi, 1.0, req, capped, err)) != GS_OK)
        return rc;
    d = v->pixel_m;
    range = hhi - hlo;
    if (range < d * 1e-3)
        range = d * 1e-3; /* a flat target seen face-on still needs a depth range */
    guard = range * GS_VIEW_DEPTH_GUARD;
    v->hmin_m = hlo - guard;
    v->hmax_m = hhi + guard;
    return GS_OK;
}

/*
 * PURPOSE  Fit a perspective view (the feed's view of an antenna) to a mesh.
 * INPUT    m: the scene; eye: the eye (the feed's phase centre), m; aim: the direction it looks
 *          along (any length > 0); req: as gs_view_fit, the pixels per wavelength counted on the
 *          plane through the farthest vertex normal to the axis.
 * OUTPUT   v: ez = -aim (the camera looks along -ez), ex, ey completing a right-handed frame
 *          (ex horizontal when aim is not vertical); pixel_m, x0_m, y0_m in tangent units
 *          (screen x / eye distance); near_m, far_m the eye distances of depth 0 and 1 (the
 *          nearest and farthest vertex in front of the eye with a 2^-10 guard; near at least
 *          far / 4096, so that what is nearer, or behind the eye, is cut by the near plane).
 *          GS_ERR_ARG: empty mesh, non-finite or zero input, nothing in front of the eye, or a
 *          view wider than GS_VIEW_MAX_HALF_ANGLE_DEG from the axis.
 */
gs_status gs_view_fit_persp(gs_view *v, const gs_mesh *m, gs_vec3 eye, gs_vec3 aim, const gs_view_req *req,
                            int *capped, gs_err *err)
{
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY, wlo = INFINITY, whi = 0;
    const double tmax = tan(GS_VIEW_MAX_HALF_ANGLE_DEG * GS_PI / 180.0);
    gs_vec3 up;
    gs_status rc;
    size_t i;

    if (capped)
        *capped = 0;
    if (!m || m->nverts == 0)
        return gs_err_set(err, GS_ERR_ARG, "view: empty mesh (a model with no vertices)");
    if ((rc = gs_mesh_check_coords(m, "view", err)) != GS_OK)
        return rc;
    if (!isfinite(eye.x + eye.y + eye.z) || !isfinite(aim.x + aim.y + aim.z) || !(gs_v3_norm(aim) > 0))
        return gs_err_set(err, GS_ERR_ARG, "view: eye or aim not finite, or a zero aim");
    memset(v, 0, sizeof *v);
    v->perspective = 1;
    v->eye_m = eye;
    v->ez = gs_v3_scale(gs_v3_unit(aim), -1.0);
    up = fabs(v->ez.z) < 0.9 ? gs_v3(0, 0, 1) : gs_v3(0, 1, 0);
    v->ex = gs_v3_unit(gs_v3_cross(up, v->ez));
    v->ey = gs_v3_cross(v->ez, v->ex);
    for (i = 0; i < m->nverts; i++) {
        gs_vec3 d = gs_v3_sub(m->pos[i], eye);
        double w = -gs_v3_dot(d, v->ez), tx, ty;
        if (!(w > 0))
            continue;
        tx = gs_v3_dot(d, v->ex) / w;
        ty = gs_v3_dot(d, v->ey) / w;
        xlo = fmin(xlo, tx), xhi = fmax(xhi, tx);
        ylo = fmin(ylo, ty), yhi = fmax(yhi, ty);
        wlo = fmin(wlo, w), whi = fmax(whi, w);
    }
    if (!(whi > 0))
        return gs_err_set(err, GS_ERR_ARG, "view: nothing of the scene is in front of the eye");
    if (fmax(fmax(-xlo, xhi), fmax(-ylo, yhi)) > tmax)
        return gs_err_set(err, GS_ERR_ARG, "view: the scene spans more than %g deg from the eye's axis",
                          GS_VIEW_MAX_HALF_ANGLE_DEG);
    if ((rc = view_size(v, xlo, xhi, ylo, yhi, whi, req, capped, err)) != GS_OK)
        return rc;
    v->far_m = whi * (1.0 + GS_VIEW_DEPTH_GUARD);
    v->near_m = fmax(wlo * (1.0 - GS_VIEW_DEPTH_GUARD), v->far_m / 4096.0);
    v->theta_rad = acos(fmax(-1.0, fmin(1.0, v->ez.z)));
    v->phi_rad = atan2(v->ez.y, v->ez.x);
    return GS_OK;
}

/* The transform rows: object -> screen axes ax, translated by -off; the normal rows the same axes. */
static void view_rows(gs_hw_state *st, const gs_vec3 *const ax[3], const double off[3])
{
    int r;
    for (r = 0; r < 3; r++) {
        st->xform[r][0] = (float)ax[r]->x;
        st->xform[r][1] = (float)ax[r]->y;
        st->xform[r][2] = (float)ax[r]->z;
        st->xform[r][3] = (float)(-off[r]);
        st->nxform[r][0] = (float)ax[r]->x;
        st->nxform[r][1] = (float)ax[r]->y;
        st->nxform[r][2] = (float)ax[r]->z;
    }
}

/* The perspective registers: object -> eye frame (translation -axis . eye), window x =
 * (tangent x - x0) / pixel, depth 0 at w = near, 1 at w = far (hw/func/geometry.c). */
static void view_state_persp(const gs_view *v, gs_hw_state *st)
{
    const gs_vec3 *ax[3] = {&v->ex, &v->ey, &v->ez};
    const double n = v->near_m, f = v->far_m;
    double off[3];
    int r;
    st->width = v->width;
    st->height = v->height;
    for (r = 0; r < 3; r++)
        off[r] = gs_v3_dot(*ax[r], v->eye_m);
    view_rows(st, ax, off);
    st->vp_scale[0] = (float)(1.0 / v->pixel_m);
    st->vp_off[0] = (float)(-v->x0_m / v->pixel_m);
    st->vp_scale[1] = (float)(1.0 / v->pixel_m);
    st->vp_off[1] = (float)(-v->y0_m / v->pixel_m);
    st->vp_scale[2] = (float)(-f / (f - n));
    st->vp_off[2] = (float)(-n * f / (f - n));
    st->two_sided = 1;
    st->perspective = 1;
}

gs_status gs_view_persp_face(gs_view *v, const gs_mesh *m, gs_vec3 eye, gs_vec3 axis, gs_vec3 xdir,
                             const gs_view_req *req, gs_err *err)
{
    double wlo = INFINITY, whi = 0;
    size_t i;
    memset(v, 0, sizeof *v);
    v->perspective = 1;
    v->eye_m = eye;
    v->ez = gs_v3_scale(gs_v3_unit(axis), -1.0);
    v->ex = gs_v3_unit(gs_v3_sub(xdir, gs_v3_scale(v->ez, gs_v3_dot(xdir, v->ez))));
    v->ey = gs_v3_cross(v->ez, v->ex);
    for (i = 0; m && i < m->nverts; i++) {
        double w = -gs_v3_dot(gs_v3_sub(m->pos[i], eye), v->ez);
        if (w > 0)
            wlo = fmin(wlo, w), whi = fmax(whi, w);
    }
    if (!(whi > 0))
        return gs_err_set(err, GS_ERR_ARG, "view: nothing of the scene is in front of the eye");
    {
        gs_view_req r = *req;
        gs_status st;
        r.res = 0;
        if ((st = view_size(v, -1, 1, -1, 1, whi, &r, NULL, err)) != GS_OK)
            return st;
        /* an even size puts no pixel centre on the face's axes tx = 0, ty = 0: a plane through the
         * eye (a reflector's rim at 90 deg from the aim) then falls between rows, not on one */
        v->width += v->width & 1;
        v->height += v->height & 1;
        v->x0_m = -0.5 * v->width * v->pixel_m;
        v->y0_m = -0.5 * v->height * v->pixel_m;
    }
    v->far_m = whi * (1.0 + GS_VIEW_DEPTH_GUARD);
    v->near_m = fmax(wlo * (1.0 - GS_VIEW_DEPTH_GUARD), v->far_m / 4096.0);
    v->theta_rad = acos(fmax(-1.0, fmin(1.0, v->ez.z)));
    v->phi_rad = atan2(v->ez.y, v->ez.x);
    return GS_OK;
}

void gs_view_state(const gs_view *v, gs_hw_state *st)
{
    /* Object -> screen metres relative to the view centre (keeps the float values small), then
     * window = screen / pixel + half the image; depth 0 at hmax, 1 at hmin. */
    double cx = v->x0_m + 0.5 * v->width * v->pixel_m;
    double cy = v->y0_m + 0.5 * v->height * v->pixel_m;
    double hc = 0.5 * (v->hmin_m + v->hmax_m);
    double range = v->hmax_m - v->hmin_m;
    const gs_vec3 *ax[3] = {&v->ex, &v->ey, &v->ez};
    double off[3] = {cx, cy, hc};
    if (v->perspective) {
        view_state_persp(v, st);
        return;
    }
    st->perspective = 0;
    st->width = v->width;
    st->height = v->height;
    view_rows(st, ax, off);
    st->vp_scale[0] = (float)(1.0 / v->pixel_m);
    st->vp_off[0] = (float)(0.5 * v->width);
    st->vp_scale[1] = (float)(1.0 / v->pixel_m);
    st->vp_off[1] = (float)(0.5 * v->height);
    st->vp_scale[2] = (float)(-1.0 / range);
    st->vp_off[2] = 0.5f;
    st->two_sided = 1;
    st->colour_index = 0;
}

double gs_view_height(const gs_view *v, const gs_frame *fb, uint32_t code)
{
    return v->hmax_m - gs_hw_decode_depth(fb, code) * (v->hmax_m - v->hmin_m);
}

void gs_view_pixel_xy(const gs_view *v, int i, int j, double *x_m, double *y_m)
{
    *x_m = v->x0_m + (i + 0.5) * v->pixel_m;
    *y_m = v->y0_m + (j + 0.5) * v->pixel_m;
}

void gs_view_pixel_ray(const gs_view *v, int i, int j, gs_vec3 *dir, double *sec)
{
    double tx, ty, s;
    gs_view_pixel_xy(v, i, j, &tx, &ty);
    s = sqrt(1.0 + tx * tx + ty * ty);
    *dir = gs_v3_scale(gs_v3_sub(gs_v3_add(gs_v3_scale(v->ex, tx), gs_v3_scale(v->ey, ty)), v->ez), 1.0 / s);
    if (sec)
        *sec = s;
}

double gs_view_eye_depth(const gs_view *v, const gs_frame *fb, uint32_t code)
{
    const double n = v->near_m, f = v->far_m;
    return n * f / (f - gs_hw_decode_depth(fb, code) * (f - n));
}

double gs_view_pixel_solid_angle(const gs_view *v, int i, int j)
{
    double tx, ty, q;
    gs_view_pixel_xy(v, i, j, &tx, &ty);
    q = 1.0 + tx * tx + ty * ty;
    return v->pixel_m * v->pixel_m / (q * sqrt(q));
}
