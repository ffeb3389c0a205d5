/*
 * The radar's view of the target: orthographic camera on +r, screen axes per REFERENCES
 * section 1, image sized from pixels per wavelength (or a fixed resolution), depth range fitted
 * to the target.
 */
#include "grecosim/render.h"

#include <math.h>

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

gs_status gs_view_fit(gs_view *v, const gs_mesh *m, double theta_rad, double phi_rad,
                      const gs_view_req *req, int *capped, gs_err *err)
{
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    double hlo = INFINITY, hhi = -INFINITY, wx, wy, d, range, guard;
    long w, h;
    int margin = req->margin_px < 0 ? 0 : req->margin_px;
    size_t i;

    if (capped)
        *capped = 0;
    if (!m || m->nverts == 0)
        return gs_err_set(err, GS_ERR_ARG, "view: empty mesh (a model with no vertices)");
    if (!isfinite(theta_rad) || !isfinite(phi_rad))
        return gs_err_set(err, GS_ERR_ARG, "view: non-finite angle");
    view_axes(v, theta_rad, phi_rad);
    {
        gs_status st = gs_mesh_check_coords(m, "view", err);
        if (st)
            return st;
    }
    for (i = 0; i < m->nverts; i++) {
        double sx = gs_v3_dot(m->pos[i], v->ex), sy = gs_v3_dot(m->pos[i], v->ey);
        double sz = gs_v3_dot(m->pos[i], v->ez);
        xlo = fmin(xlo, sx), xhi = fmax(xhi, sx);
        ylo = fmin(ylo, sy), yhi = fmax(yhi, sy);
        hlo = fmin(hlo, sz), hhi = fmax(hhi, sz);
    }
    wx = xhi - xlo;
    wy = yhi - ylo;
    if (req->res > 0) {
        d = fmax(wx, wy) / req->res;
    } else {
        if (!(req->freq_hz > 0) || !(req->ppw > 0))
            return gs_err_set(err, GS_ERR_ARG, "view: need a frequency and pixels per wavelength, or a resolution");
        d = GS_C0 / req->freq_hz / req->ppw;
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
    range = hhi - hlo;
    if (range < d * 1e-3)
        range = d * 1e-3; /* a flat target seen face-on still needs a depth range */
    guard = range * GS_VIEW_DEPTH_GUARD;
    v->hmin_m = hlo - guard;
    v->hmax_m = hhi + guard;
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
    int r;
    st->width = v->width;
    st->height = v->height;
    for (r = 0; r < 3; r++) {
        st->xform[r][0] = (float)ax[r]->x;
        st->xform[r][1] = (float)ax[r]->y;
        st->xform[r][2] = (float)ax[r]->z;
        st->xform[r][3] = (float)(-off[r]);
        st->nxform[r][0] = (float)ax[r]->x;
        st->nxform[r][1] = (float)ax[r]->y;
        st->nxform[r][2] = (float)ax[r]->z;
    }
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
