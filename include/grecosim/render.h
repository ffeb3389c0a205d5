/*
 * The view the radar sees, and the renderers that produce a gs_frame from a mesh.
 *
 * Screen axes (REFERENCES section 1): screen x = phi-hat, screen y = -theta-hat, screen z = r
 * (toward the radar); orthographic camera on +r looking along -r.  "Height" h = r . x is the
 * screen z of a point, metres.
 */
#ifndef GRECOSIM_RENDER_H
#define GRECOSIM_RENDER_H

#include "grecosim/hw.h"
#include "grecosim/mesh.h"

typedef struct gs_view {
    double theta_rad, phi_rad;  /* radar direction */
    gs_vec3 ex, ey, ez;          /* screen axes in the target frame (ez = r) */
    double pixel_m;              /* side of one pixel, metres */
    int width, height;           /* image size, pixels */
    double x0_m, y0_m;           /* screen x,y of the window's lower-left corner (window 0,0), m */
    double hmin_m, hmax_m;       /* depth range: window depth 0 at hmax (nearest), 1 at hmin */
    /* Perspective (gs_view_fit_persp; 0 from gs_view_fit): the eye at eye_m looking along -ez;
     * pixel_m, x0_m, y0_m are then in tangent units (screen x / eye distance), and the window
     * depth is hyperbolic, 0 at eye distance near_m and 1 at far_m; theta/phi_rad give ez's
     * direction, for reports. */
    int perspective;
    gs_vec3 eye_m;
    double near_m, far_m;
} gs_view;

/* Widest half-angle from the axis a perspective view may span (tangent-plane projection). */
#define GS_VIEW_MAX_HALF_ANGLE_DEG 85.0

/* How to size the image. */
typedef struct gs_view_req {
    double freq_hz;      /* highest frequency of the sweep (used with ppw) */
    double ppw;          /* pixels per wavelength (used if res == 0) */
    int res;             /* pixels across the larger projected extent (0: use ppw) */
    int max_res;         /* cap on width and height */
    int margin_px;       /* empty pixels on each side */
} gs_view_req;

/* Fit the view to the mesh for radar direction (theta, phi): pixel size from the request, image
 * covering the projected extent plus the margin, depth range fitted to the projected heights with
 * a small guard so that no surface point gets the clear code.  *capped is set to 1 if max_res
 * limited the size (the pixel size then grows, lowering the pixels per wavelength). */
gs_status gs_view_fit(gs_view *v, const gs_mesh *m, double theta_rad, double phi_rad,
                      const gs_view_req *req, int *capped, gs_err *err);

/* Images at most GS_VIEW_MAX_PIXELS across before the max_res cap, and coordinates within
 * GS_MESH_MAX_COORD_M (docs/limits.md). */
#define GS_VIEW_MAX_PIXELS 1e9
/* floor(x) as a long, clamped to +-GS_VIEW_MAX_PIXELS (NaN gives -GS_VIEW_MAX_PIXELS): a pixel
 * index from a position, never undefined behaviour whatever the position. */
long gs_view_pixel_floor(double x);

/* The perspective view of m from eye looking along aim (see view.c); ortho fields unused. */
gs_status gs_view_fit_persp(gs_view *v, const gs_mesh *m, gs_vec3 eye, gs_vec3 aim, const gs_view_req *req,
                            int *capped, gs_err *err);

/* One face of a cube map about eye: a perspective view along axis with x along xdir (made normal
 * to the axis), the tangent window [-1, 1]^2 (90 deg a side) plus req's margin, an even number of
 * pixels a side (no pixel centre on the face's axes), pixels per
 * wavelength counted on the farthest vertex's plane (req->res ignored; max_res caps), near/far
 * fitted to the vertices in front.  GS_ERR_ARG when no vertex is in front of the eye. */
gs_status gs_view_persp_face(gs_view *v, const gs_mesh *m, gs_vec3 eye, gs_vec3 axis, gs_vec3 xdir,
                             const gs_view_req *req, gs_err *err);

/* Perspective decoding.  Pixel (i,j)'s ray from the eye: unit direction *dir, and *sec =
 * sqrt(1 + tx^2 + ty^2) (distance along the ray per unit eye depth).  A depth code's eye depth w
 * (m, along -ez): the point is eye + w sec dir.  The pixel's solid angle, sr:
 * pixel^2 / (1 + tx^2 + ty^2)^(3/2). */
void gs_view_pixel_ray(const gs_view *v, int i, int j, gs_vec3 *dir, double *sec);
double gs_view_eye_depth(const gs_view *v, const gs_frame *fb, uint32_t code);
double gs_view_pixel_solid_angle(const gs_view *v, int i, int j);

/* Register state for the accelerator from the view (orthographic or perspective). */
void gs_view_state(const gs_view *v, gs_hw_state *st);

/* Height toward the radar (m) of a depth code / screen x,y (m) of a pixel centre. */
double gs_view_height(const gs_view *v, const gs_frame *fb, uint32_t code);
void gs_view_pixel_xy(const gs_view *v, int i, int j, double *x_m, double *y_m);

/* Functional (fast) renderer: the hw/func units chained directly.  fb is (re)allocated to the
 * view's size and the machine's formats.  Counts, if non-NULL: triangles set up, fragments. */
typedef struct gs_render_stats {
    uint64_t tris_in, tris_setup, fragments, writes;
    uint64_t sim_cycles;  /* cycle-level renderer: simulated core cycles (0 for the fast path) */
    double sim_frame_s;   /* cycle-level renderer: simulated frame time, s (0 for the fast path) */
} gs_render_stats;

/* A renderer: fills fb (allocating it) with the frame of mesh seen through v. */
typedef gs_status (*gs_renderer_fn)(const gs_machine *m, const gs_mesh *mesh, const gs_view *v,
                                    gs_frame *fb, gs_render_stats *stats, gs_err *err);
gs_status gs_render_fast(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                         gs_render_stats *stats, gs_err *err);
/* gs_render_fast on up to `threads` threads (at most GS_RENDER_MAX_THREADS): the triangles set up
 * in shares of the faces, then rasterised in bands of rows in face order, so the frame and the
 * counts are the same, bit for bit.  Small jobs (threads <= 1, under 1024 faces, or fewer than
 * 2 rows a thread) go to gs_render_fast. */
#define GS_RENDER_MAX_THREADS 64
gs_status gs_render_fast_mt(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                            gs_render_stats *stats, int threads, gs_err *err);
/* The cycle-level renderer (src/render/sim_render.c), gs_renderer_fn-compatible: encode the GRECO
 * frame (gs_driver_encode, driver.h) and simulate it (gs_sim_run, sim.h); stats (if non-NULL) get
 * the counts as gs_render_fast gives them and the simulated cycles and frame time. */
gs_status gs_render_sim(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                        gs_render_stats *stats, gs_err *err);

/* ---- the face-ID frame: face indices through the colour path in colour-index mode ----
 * The same coverage and depth codes as the GRECO frame (the positions go through the same float
 * transform, snap and setup), each covered pixel's colour codes the index f + 1 of the face it
 * shows (0: none), packed low bits first into R, G, B (gs_hw_snap_index), decoded by
 * gs_hw_decode_index.  A machine names gs_render_face_capacity faces: 2^index_bits - 1 with
 * index_bits = min([colourindex] index_bits, 3 colour_bits), 16,777,215 at 24 bits (and never
 * more: the index travels as a float, exact to 2^24).  A mesh with more faces is GS_ERR_RANGE. */
#define GS_FACE_ID_MAX 16777215u
uint32_t gs_render_face_capacity(const gs_machine *m);
/* GS_OK, or GS_ERR_RANGE "face-ID frame: N faces, but B index bits name at most C". */
gs_status gs_render_face_check(const gs_machine *m, const gs_mesh *mesh, gs_err *err);
gs_status gs_render_fast_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                               gs_render_stats *stats, gs_err *err);
gs_status gs_render_fast_faces_mt(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                                  gs_render_stats *stats, int threads, gs_err *err);
gs_status gs_render_sim_faces(const gs_machine *m, const gs_mesh *mesh, const gs_view *v, gs_frame *fb,
                              gs_render_stats *stats, gs_err *err);

/* The geometry engine's work for a mesh, shared by the renderers that draw meshes directly:
 * every vertex transformed and lit into cv (mesh->nverts entries, the caller's array; a flat mesh's
 * vertices, and every vertex in colour-index mode, are transformed unlit, grey: their colour is set
 * per face), and face f's three corners
 * (for a flat mesh coloured by its face normal).  gs_render_face_corners returns 0 if the face has
 * a vertex index out of range. */
void gs_render_transform_mesh(const gs_hw_state *st, const gs_mesh *mesh, gs_hw_cvert *cv);
int gs_render_face_corners(const gs_hw_state *st, const gs_mesh *mesh, const gs_hw_cvert *cv, size_t f,
                           gs_hw_cvert tri[3]);

#endif
