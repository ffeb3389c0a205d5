/*
 * Multiple reflections by shooting and bouncing rays (SBR) seeded from the frame buffer.
 *
 * Every lit pixel launches rays at its 3-D point (screen x, y of the pixel centre, height from
 * the z-buffer) reflected about its decoded normal, traced against the mesh (include/grecosim/
 * bvh.h: the own BVH or Embree) for bounces 2..N.  Each ray carries, per transmitted polarisation
 * (V, H), a complex field vector, reflected at every hit with the hit face's material
 * (gs_material_reflection: E_r = Gamma_TE (E.s) s + Gamma_TM (E.p_i) M(p_i)) about the hit
 * triangle's interpolated vertex normal, and its ray tube: the pixel's square (side delta) as two
 * ray differentials (Igehy, SIGGRAPH 1999: position dP and direction dD per edge), transferred
 * from surface to surface and reflected with the derivative of the smooth normal (from the mesh's
 * vertex normals; at the launch point from the face a ray from the radar meets there), so the
 * tube spreads or focuses on curved surfaces: the field scales as sqrt(delta^2 / cross-section),
 * and each caustic passed (a sign change of the cross-section beyond the mirrors') turns it by
 * e^{+j pi/2}.  On flat faces the tube keeps its section.
 *
 * The radiated field: at each hit of bounce b >= 2 (the PO integral over the ray tube's footprint
 * on the hit face, so the last bounce of every ray is integrated as PO and so is every earlier
 * one), with A the arriving field (direction d), B the reflected one (direction d'), n the normal
 * facing the ray,
 *     eta J = n x (d x A + d' x B),   M = -n x (A + B),
 *     S_pq += -j k / (2 sqrt(pi)) p . (eta J + M x r) dA e^{j k P} sinc(k a1 delta/2) sinc(k a2 delta/2)
 * with the footprint dA = |dP_1 x dP_2| (delta^2 / |n . d| on a flat face) times the spreading
 * factor, the path phase P = r.x_0 + r.x_b - L (x_0 the launch point, x_b the hit, L the ray's
 * length from x_0 to x_b: for one bounce this is the 2 r.x of the PO phase e^{j 2 k h}) and the
 * exact integral of the phase over the parallelogram footprint, a_i delta = g . dP_i, g = r - d.
 * For a PEC at the first bounce this is
 * -j (2 sqrt(pi)/lambda) D^2 per pixel, the PO of greco.h, so the terms add coherently.  A hit
 * that the radar cannot see (its face turned away from r, or a shadow ray toward r blocked)
 * radiates nothing, but its reflection is still traced.
 *
 * Ray density: each lit pixel launches nsub x nsub rays, nsub = ceil(rays_per_wavelength D /
 * lambda_min) (at least 1, at most GS_SBR_MAX_SUB), so the launch grid has at least
 * rays_per_wavelength (default GS_SBR_RAYS_PER_WAVELENGTH) rays per wavelength of the highest
 * frequency along each screen axis; at the default 16 pixels per wavelength that is one ray per
 * pixel.  Sub-pixel rays start on the pixel's tangent plane.
 *
 * Per aspect the rays are traced once (gs_sbr_trace) and each contribution stored with its
 * frequency-independent amplitude, path and footprint; every frequency then costs one complex
 * exponential and two sines per contribution (gs_sbr_add).
 *
 * Ownership: gs_sbr_init, gs_sbr_release; the arrays are reused from aspect to aspect.
 */
#ifndef GRECOSIM_SBR_H
#define GRECOSIM_SBR_H

#include "grecosim/bvh.h"
#include "grecosim/greco.h"

#define GS_SBR_MAX_BOUNCES 16
#define GS_SBR_RAYS_PER_WAVELENGTH 10.0
#define GS_SBR_MAX_SUB 16
/* Rays launched for one frame, at most (covered pixels x sub-rays squared): beyond, GS_ERR_RANGE
 * before any is traced (docs/limits.md: about a minute of tracing on two cores). */
#define GS_SBR_MAX_RAYS 5e7

typedef struct gs_sbr {
    size_t n, cap;             /* contributions (one per visible hit of bounce >= 2) */
    double *path_m;            /* n path phases P, m: e^{j k P} */
    double *fx_m, *fy_m;       /* n footprint sinc arguments per unit k, m: sinc(k fx) sinc(k fy) */
    double complex *amp;       /* 4 n amplitudes, m^2, indexed [4 i + gs_pol]: p . (eta J + M x r) dA */
    unsigned char *bounce;     /* n bounce numbers (2..) */
    uint32_t *face;            /* n mesh faces hit (where each term radiates from) */
    /* the last trace */
    size_t rays;               /* rays launched */
    int sub;                   /* rays per pixel side (nsub) */
    size_t reached[GS_SBR_MAX_BOUNCES + 1]; /* [b]: rays that made bounce b (b >= 2) */
    size_t hidden;             /* hits that the radar does not see (no contribution) */
    size_t self_hits;          /* launch rays that met their own face from behind (passed through) */
} gs_sbr;

void gs_sbr_init(gs_sbr *s);
void gs_sbr_release(gs_sbr *s);

/* Trace the rays of one frame: fb and v as rendered, m the mesh the tracer was built on, mats
 * indexed by m->mat (NULL: every face PEC), bounces >= 2 (at most GS_SBR_MAX_BOUNCES),
 * lambda_min_m the shortest wavelength of the sweep, rays_per_wavelength <= 0 for the default.
 * Replaces s's contributions.  GS_ERR_ARG for a bad count or wavelength, GS_ERR_NOMEM. */
gs_status gs_sbr_trace(gs_sbr *s, const gs_tracer *tr, const gs_mesh *m, const gs_material *mats, const gs_frame *fb,
                       const gs_view *v, int bounces, double lambda_min_m, double rays_per_wavelength, gs_err *err);

/* Add the contributions at frequency freq_hz to S (m). */
void gs_sbr_add(const gs_sbr *s, double freq_hz, gs_smatrix *S);

/* The same at f0_hz + i df_hz for i < nf, added to rows[i].S, by recurrences in the frequency index
 * (e^{j k P} and the footprint sines advanced by one complex product per step, reseeded from libm
 * every GS_SBR_SWEEP_RESEED steps): a complex multiply-add per contribution, frequency and
 * polarisation instead of a sincos and two sines.  Relative rounding error per term about
 * 1e-16 GS_SBR_SWEEP_RESEED.  GS_ERR_ARG for a frequency that is not positive, GS_ERR_NOMEM. */
#define GS_SBR_SWEEP_RESEED 256
gs_status gs_sbr_add_sweep(const gs_sbr *s, double f0_hz, double df_hz, size_t nf, gs_rcs_row *rows, gs_err *err);

#endif
