/*
 * Curvature from the pixel image and the geometrical-optics (GO) check at specular points.
 *
 * The frame holds, per covered pixel, the height h toward the radar (depth) and the screen-space
 * unit normal n (colour).  The slopes of the surface z = h(x, y) are p = z_x = -n_x/n_z and
 * q = z_y = -n_y/n_z (docs/conventions.md); with the second derivatives of z, REFERENCES section 2:
 *     K = (z_xx z_yy - z_xy^2) / (1 + p^2 + q^2)^2
 *     H = [(1 + q^2) z_xx - 2 p q z_xy + (1 + p^2) z_yy] / [2 (1 + p^2 + q^2)^{3/2}]
 * and the principal curvatures are H +- sqrt(H^2 - K).  Here they are reported for the surface
 * -h, i.e. POSITIVE where the surface bends away from the radar (a convex body seen from outside:
 * a sphere of radius r gives +1/r twice); radii R = 1/k keep the sign.
 *
 * The second derivatives come from least-squares fits, not finite differences: a colour code
 * rounds each normal component by up to 1/(2^b - 1) (0.0039 at 8 bits), so a difference of
 * neighbouring pixels' slopes is mostly rounding.  At a point, the slopes n_x/n_z, n_y/n_z are
 * fitted with a full cubic in (x, y) (a quintic where the cubic leaves residuals above the colour
 * rounding) over the connected smooth patch inside an ellipse aligned with the principal
 * directions (their gradient gives z_xx, z_xy, z_yy), and the depth with the same polynomial (a
 * check; see docs/validation.md for why the normals lead).  The semi-axes come from the noise
 * analysis (docs/validation.md, "Curvature and the GO check"): GS_CURV_ALPHA / |k| along each
 * principal direction, shortened while the curvature changes by more than GS_CURV_RHO_MAX of
 * itself along it but kept long enough for GS_CURV_NOISE_CODES colour codes of change, between
 * GS_CURV_MIN_PX and GS_CURV_MAX_PX pixels, found by iterating from GS_CURV_START_PX.
 *
 * Specular points: pixels where the decoded normal is closest to the radar direction (local minima
 * of n_x^2 + n_y^2 below GS_CURV_SPEC_TOL^2, plateaus of equal codes taken as one), each refined
 * to the stationary point of the fitted slopes (sub-pixel).  GO there: sigma = pi |R1 R2|.  A
 * curvature below the window's resolution (a change of the normal across the semi-axis below the
 * largest colour rounding 1/(2^b - 1), or GS_CURV_SE_FACTOR standard errors of the fit) counts as
 * zero: its radius is infinite, and the
 * GO of a singly curved (cylinder) or flat (plate) specular region is undefined, not a number.
 */
#ifndef GRECOSIM_CURVATURE_H
#define GRECOSIM_CURVATURE_H

#include "grecosim/render.h"

#define GS_CURV_ALPHA 0.3        /* window semi-axis times the |curvature| along it */
#define GS_CURV_RHO_MAX 0.5      /* largest relative change of that curvature along the semi-axis */
#define GS_CURV_NOISE_CODES 32.0 /* ... unless the normal would change by less than this many of its
                                    largest roundings 1/(2^b - 1) (32: 16 colour codes) */
#define GS_CURV_START_PX 16      /* first window radius, pixels */
#define GS_CURV_MIN_PX 4         /* smallest window radius, pixels */
#define GS_CURV_MAX_PX 96        /* largest window radius, pixels (cost: pi 96^2 pixels a fit) */
#define GS_CURV_NZ_MIN 0.5       /* pixels more oblique than this (n_z below) are left out of fits */
#define GS_CURV_SPEC_TOL 0.1     /* specular candidates: |(n_x, n_y)| at most this */
#define GS_CURV_SE_FACTOR 4.0    /* curvatures within this many standard errors of 0 count as 0 */
#define GS_CURV_MAX_POINTS 16    /* specular points kept */

typedef enum gs_go_kind {
    GS_GO_NONE = 0,   /* no specular point in the image: no GO term */
    GS_GO_POINT = 1,  /* every specular point doubly curved: GO = sum of pi |R1 R2| */
    GS_GO_SINGLY = 2, /* a specular point with one radius infinite (a cylinder's line): undefined */
    GS_GO_FLAT = 3    /* a specular point with both radii infinite (a plate facing the radar): undefined */
} gs_go_kind;

/* "point", "none", "singly", "flat". */
const char *gs_go_kind_name(gs_go_kind k);

/* Curvature fitted at one point of the image. */
typedef struct gs_curv_point {
    int i, j;               /* the fit's centre pixel (window coordinates) */
    double x_m, y_m;        /* specular point (sub-pixel; the centre pixel elsewhere), screen m */
    double h_m;             /* height toward the radar at the centre pixel, m */
    double k1, k2;          /* principal curvatures from the normals, 1/m, |k1| >= |k2| (sign above) */
    double R1_m, R2_m;      /* 1/k1, 1/k2; INFINITY where |k| < kres */
    double k1_depth, k2_depth; /* the same from the depth fit (a check), 1/m */
    double kres;            /* smallest |curvature| the fit resolves, 1/m */
    double window_m;        /* radius L of the fit's disc, m */
    size_t npix;            /* pixels in the fit */
    int fit_order;          /* degree of the fitted polynomials: 3, or 5 where the cubic leaves
                               residuals above twice the colour rounding's, or 2 with few pixels */
    double go_m2;           /* pi |R1 R2|, m^2; NAN unless both radii are finite */
    gs_go_kind kind;        /* GS_GO_POINT, GS_GO_SINGLY or GS_GO_FLAT */
} gs_curv_point;

/* The GO estimate of one frame. */
typedef struct gs_go_est {
    size_t n;                           /* specular points found (at most GS_CURV_MAX_POINTS) */
    gs_curv_point pt[GS_CURV_MAX_POINTS]; /* sorted by GO, largest first (undefined ones first) */
    double go_m2;                       /* incoherent sum of the points' GO, m^2; NAN unless
                                           kind == GS_GO_POINT */
    gs_go_kind kind;                    /* NONE if n == 0, else the worst of the points' kinds
                                           (FLAT over SINGLY over POINT) */
} gs_go_est;

/* Find the specular points of the frame fb rendered through v, fit the curvature at each and
 * fill go.  GS_ERR_NOMEM; an empty frame gives n = 0, kind GS_GO_NONE. */
gs_status gs_go_estimate(const gs_frame *fb, const gs_view *v, gs_go_est *go, gs_err *err);

/* The curvature fit at pixel (i, j) of fb as gs_go_estimate does it at a specular point (window
 * chosen the same way, no search and no move to a stationary point).  Returns 0 if the pixel is
 * not covered or too few pixels around it fit (pt untouched), 1 otherwise. */
int gs_curv_at(const gs_frame *fb, const gs_view *v, int i, int j, gs_curv_point *pt);

/* Per-pixel principal radii (m, sign as above; INFINITY for a zero curvature, NAN where no fit):
 * at every covered pixel, a linear least-squares fit of the slopes over the (2 half_px + 1)^2
 * square around it (all of it covered, n_z >= GS_CURV_NZ_MIN, no depth or normal jump; else NAN),
 * then K and H of REFERENCES section 2.  R1 and R2 hold width*height values (|R1| <= |R2|;
 * uncovered pixels NAN).  Biased in small windows: the colour codes alias against the pixel
 * lattice, and where the normal changes by nearly a whole number of codes per pixel the rounding
 * error drifts slowly across the window, a false gradient; the relative error of a curvature k is
 * up to about 1 / N, N = k half_px D (2^b - 1) / 2 the codes the normal changes by across the
 * half window (D the pixel side; measured on a sphere of 0.5 m at D = 3.75 mm, 8 bits: -4.6% and
 * +2.6% with half_px 4, -1% with 16).  The linear fit has its own bias, about (k half_px D)^2 / 3,
 * so half_px near 0.27 / (k D) balances the two at about 3%.  GS_ERR_ARG for half_px outside
 * 1..32. */
gs_status gs_curv_radii_map(const gs_frame *fb, const gs_view *v, int half_px, float *R1, float *R2, gs_err *err);

#endif
