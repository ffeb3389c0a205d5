/*
 * Reflector antennas by graphical processing (src/antenna/, docs/antennas.md; REFERENCES
 * section 8; the thesis's chapter 6.4): the reflector rendered from the feed's phase centre with
 * the accelerator's perspective mode, each covered pixel giving a point on the reflector (eye
 * depth along the pixel's ray) and its normal (colour); physical-optics currents J = 2 n x H_inc
 * from the feed's spherical wave; blockage of the feed's illumination (blockers in the feed's
 * view) and of the reflected field (blockers rendered from the boresight); the radiation integral
 * over the lit, unblocked pixels plus the feed's direct radiation.
 *
 * Antenna frame: the reflector specs put the aperture's axis on +z with the reflector facing +z
 * (a paraboloid's vertex at the origin, focus (0, 0, f)); pattern angles (theta, phi) are the
 * standard spherical angles of this frame, boresight theta = 0.  Time convention e^{+j w t}; the
 * feed's field is e(dir) e^{-jkr}/r.  Co- and cross-polar components are Ludwig's third
 * definition for the feed's polarisation (x in the feed's frame, which maps to the antenna's x).
 *
 * Units: metres, hertz, radians; fields in volts (r E at large r, the e^{-jkR} factor removed).
 */
#ifndef GRECOSIM_ANTENNA_H
#define GRECOSIM_ANTENNA_H

#include <complex.h>

#include "grecosim/common.h"
#include "grecosim/mesh.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/render.h"

#define GS_ETA0 376.730313668 /* free-space impedance, ohm */

/* ---- reflectors ------------------------------------------------------------------------ */

typedef enum gs_reflector_kind {
    GS_REFL_PLANE = 0,     /* plane:a=,b=            a x b rectangle in z = 0, centred */
    GS_REFL_DISC,          /* disc:d=                disc of diameter d in z = 0 */
    GS_REFL_CORNER,        /* corner:a=,b=,angle=    two a x b plates joined along the y axis
                                                     (the fold, length b), opening angle (deg)
                                                     about +z */
    GS_REFL_PARCYL,        /* parabolic-cylinder:w=,l=,f=   z = x^2/(4f), |x| <= w/2, |y| <= l/2 */
    GS_REFL_PARABOLOID,    /* paraboloid:d=,f=[,offset=h]   z = rho^2/(4f); aperture the circle of
                                                     diameter d centred at (0, h) */
    GS_REFL_SPHERECAP      /* sphere-cap:d=,r=       sphere of radius r through the origin, centre
                                                     (0, 0, r), aperture diameter d */
} gs_reflector_kind;

typedef struct gs_reflector {
    gs_reflector_kind kind;
    double a_m, b_m, d_m, f_m, h_m, r_m, w_m, l_m; /* the spec's sizes (those of its kind) */
    double angle_rad;                             /* corner: opening angle */
    int has_focus;                                /* 1: focus_m is the default feed position */
    gs_vec3 focus_m;                              /* paraboloid and cylinder: (0,0,f); sphere-cap:
                                                     the paraxial focus (0,0,r/2) */
    gs_vec3 centre_m;                             /* the point the default feed aims at */
    double aperture_m2;                           /* projected aperture area (0: from the pixels) */
    double aperture_d_m;                          /* aperture diameter for eps_ap (0: from the area) */
} gs_reflector;

/* Parse a reflector spec (the kinds above; sizes in metres, angle in degrees).  GS_ERR_ARG
 * "reflector 'SPEC': why" for an unknown kind or key, a missing, non-positive or non-finite
 * size, an offset paraboloid that contains the axis badly (|h| must leave the aperture finite:
 * any h), a sphere cap wider than the sphere (d >= 2 r) or an angle outside (0, 180). */
gs_status gs_reflector_parse(const char *spec, gs_reflector *r, gs_err *err);
/* The reflector as an exact NURBS model (nurbs_model.h): paraboloid and sphere cap revolved
 * profiles (the offset paraboloid a bi-quadratic patch trimmed by its aperture circle), the
 * parabolic cylinder a (2, 1) patch, plane, disc and corner flat faces.  md init'ed, empty. */
gs_status gs_reflector_nurbs(const gs_reflector *r, gs_nurbs_model *md, gs_err *err);
/* gs_reflector_nurbs tessellated to chordal error chord_m (gs_nurbs_model_tessellate) into out
 * (init'ed, empty). */
gs_status gs_reflector_build(const gs_reflector *r, double chord_m, gs_mesh *out, gs_err *err);

/* Blockers, added to a model: a disc of diameter d centred at `at`, in the plane normal to z
 * ("disc:d=D,at=X,Y,Z"), or a strut, a circular cylinder of diameter w around the segment
 * from -> to ("from=X,Y,Z,to=X,Y,Z,w=W").  GS_ERR_ARG "blocker 'SPEC': why". */
gs_status gs_blocker_add(const char *spec, gs_nurbs_model *md, gs_err *err);
gs_status gs_strut_add(const char *spec, gs_nurbs_model *md, gs_err *err);

/* ---- feeds ----------------------------------------------------------------------------- */

typedef enum gs_feed_kind {
    GS_FEED_DIPOLE = 0, /* dipole:l=      a dipole of length l along the feed's x (short: l << lambda) */
    GS_FEED_COS,        /* cos:n=[,q=]    E-plane cos^n, H-plane cos^q power (q = n: balanced) */
    GS_FEED_GAUSSIAN,   /* gaussian:taper=DB,angle=DEG   power -taper dB at angle, Gaussian in angle */
    GS_FEED_TABLE       /* table:FILE     E_theta, E_phi on a theta x phi grid (docs/antennas.md) */
} gs_feed_kind;

typedef struct gs_feed {
    gs_feed_kind kind;
    double n, q;               /* cos exponents */
    double len_m;              /* dipole length */
    double taper_db, angle_rad;/* gaussian */
    int nt, np;                /* table: nt thetas (0 .. (nt-1) dt) x np phis (0 .. 2 pi, step dp) */
    double dt_rad, dp_rad;
    double complex *tab;       /* table: 2 nt np values, (E_theta, E_phi) at (it, ip), malloc'd */
    double k;                  /* wavenumber, rad/m (gs_feed_place) */
    double amp;                /* field scale that makes the radiated power 1 W (gs_feed_place) */
    gs_vec3 pos_m;             /* phase centre, antenna frame */
    gs_vec3 ex, ey, ez;        /* feed frame: ez the aim, ex the polarisation */
} gs_feed;

/* Parse a feed spec (table: FILE read here; "FILE:LINE: why" on a parse error, GS_ERR_PARSE). */
gs_status gs_feed_parse(const char *spec, gs_feed *f, gs_err *err);
void gs_feed_release(gs_feed *f);
/* Put the feed at `at` aimed along `aim` (ex = the antenna's x projected normal to the aim, or y
 * when the aim is along x), at freq_hz; normalise to 1 W radiated (closed forms for cos, numerical
 * integrals for the others).  GS_ERR_ARG for a zero aim or a bad frequency. */
gs_status gs_feed_place(gs_feed *f, gs_vec3 at, gs_vec3 aim, double freq_hz, gs_err *err);
/* The feed's far field towards unit dir (antenna frame): E = e e^{-jkr}/r, e in V; the power
 * gain is 2 pi |e|^2 / eta0. */
void gs_feed_field(const gs_feed *f, gs_vec3 dir, double complex e[3]);
double gs_feed_gain(const gs_feed *f, gs_vec3 dir);

/* ---- the analysis ---------------------------------------------------------------------- */

typedef enum gs_ant_backend { GS_ANT_C = 0, GS_ANT_OPENCL = 1 } gs_ant_backend;

/* The lit pixels of the feed's view, ready for the radiation integral. */
typedef struct gs_ant_pixels {
    size_t n;                 /* pixels on the reflector (covered in the reflector's frame) */
    double *x, *y, *z;        /* the point, m */
    double *ar[3], *ai[3];    /* 2 n x (s x e_feed) rho dOmega / |n . s| (re, im), V m: the current
                                 times area times eta (phase e^{-jk rho} not included) */
    double *kr;               /* k rho: the feed-to-point phase, rad */
    double *da_m2;            /* the pixel's area on the surface r^2 dOmega / |n . s| */
    double *nz;               /* the normal's z component (facing the feed) */
    double *g_domega;         /* feed gain times the pixel's solid angle (spillover sum) */
    unsigned char *blk_feed;  /* 1: a blocker is nearer the feed along the pixel's ray */
    unsigned char *blk_out;   /* 1: a blocker covers the point seen from the boresight */
} gs_ant_pixels;

typedef struct gs_ant_setup {
    const gs_machine *m;        /* machine formats */
    gs_renderer_fn render;      /* gs_render_fast or gs_render_sim */
    double freq_hz;
    double ppw;                 /* pixels per wavelength on the farthest plane of the feed's view */
    int res;                    /* or pixels across the view (0: ppw) */
    int max_res;                /* cap (0: GS_HW_MAX_VIEWPORT) */
} gs_ant_setup;

#define GS_ANT_MAX_VIEWS 6

typedef struct gs_antenna {
    gs_ant_setup set;
    const gs_mesh *refl;        /* the reflector, not owned */
    const gs_mesh *block;       /* blockers (may be NULL or empty), not owned */
    const gs_feed *feed;        /* placed, not owned */
    gs_view view;               /* the feed's view (the first face of a cube map, see nviews) */
    gs_frame fr_refl, fr_block; /* its frames: the reflector, the blockers (owned) */
    int nviews;                 /* 1: one view fitted to the reflector; 2..6: the reflector spans
                                   more than GS_VIEW_MAX_HALF_ANGLE_DEG from the aim, and the faces of
                                   a cube map about the feed that see it are used, each pixel ray
                                   counted in the one face whose window [-1, 1)^2 holds it */
    gs_view xview[GS_ANT_MAX_VIEWS - 1];  /* the other faces */
    gs_frame xrefl[GS_ANT_MAX_VIEWS - 1], xblock[GS_ANT_MAX_VIEWS - 1];
    gs_render_stats st_refl;
    gs_ant_pixels px;           /* owned */
    double eps_s;               /* spillover efficiency: the feed's power on the reflector */
    double area_m2;             /* the reflector's area, sum of the pixel areas */
    double aperture_m2;         /* its area projected on the plane normal to z */
    int capped;                 /* the view hit max_res */
} gs_antenna;

/* Render the feed's view and decode its pixels (the reflector; blockers in the same view for
 * the feed's blockage; blockers seen from +z for the outgoing blockage).  GS_ERR_ARG: the feed
 * behind the reflector (its pixels see the back: the feed must be on the side the normals
 * face... see antenna.c), nothing of the reflector in view. */
gs_status gs_antenna_prepare(gs_antenna *a, const gs_ant_setup *set, const gs_mesh *refl, const gs_mesh *block,
                             const gs_feed *feed, gs_err *err);
void gs_antenna_release(gs_antenna *a);

/* The far field r E e^{jkR} (V, antenna frame, cartesian) towards each of ndir unit directions:
 * the PO radiation of the lit pixels (those with a blocker in either mask dropped when `blocked`
 * is 1), plus the feed's direct radiation when `direct` is 1.  Back ends: C (threads pixels x
 * directions blocks) or OpenCL.  out: 3 ndir complex values. */
gs_status gs_antenna_field(const gs_antenna *a, const gs_vec3 *dir, size_t ndir, int blocked, int direct,
                           gs_ant_backend be, int threads, double complex *out, gs_err *err);

/* Gain (linear) of a field from gs_antenna_field: 2 pi |rE|^2 / eta0 (1 W fed). */
double gs_ant_gain(const double complex e[3]);
/* Ludwig 3 components of a field at (theta, phi): co = E_theta cos phi - E_phi sin phi,
 * cross = E_theta sin phi + E_phi cos phi. */
void gs_ant_ludwig3(const double complex e[3], double theta_rad, double phi_rad, double complex *co,
                    double complex *cx);
/* The polarisation efficiency of the aperture currents seen from +z (sum |J_co|^2 dA / sum |J|^2 dA
 * over the lit unblocked pixels, J the transverse current per projected area). */
double gs_antenna_eps_pol(const gs_antenna *a);

/* Figures of a cut (theta ascending, gain in dB): the half-power beamwidth about the cut's peak
 * (linear interpolation in dB; NAN if a side never drops 3 dB) and the first sidelobe level
 * relative to the peak: on each side, the first local maximum past the first local minimum, the
 * higher of the two (NAN if none inside the cut). */
void gs_ant_cut_figures(const double *theta_deg, const double *g_db, size_t n, double *hpbw_deg, double *sll_db);

#endif
