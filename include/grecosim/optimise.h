/*
 * The RCS shape optimisation problem (src/run/optimise.c): targets whose specs hold $NAME
 * variables, IGES control points as variables, objectives over sectors evaluated through the
 * run layer (gs_eval: the same view fit, frames and chain as `rcs`), constraints from the
 * geometric measures of include/grecosim/measure.h.  It gives the methods of
 * include/grecosim/optim.h their batch evaluation (gs_optp_eval).  docs/optimisation.md.
 *
 * Parts: each a target template, "SPEC" or "SPEC@KEY=V,...": the spec after substitution of the
 * variables ($NAME written with %.17g) goes to gs_target_build unchanged; after '@' a rigid
 * placement of the part: rx, ry, rz (degrees, about x, then y, then z) then tx, ty, tz (m).  A
 * part whose substituted spec did not change since an earlier evaluation is not built again
 * (a cache of GS_OPTP_PART_CACHE specs per part).  The model is the union of the parts.
 *
 * Or an IGES model (--model FILE.igs) with control-point bindings "NAME=FILE#DE:I,J:COMP": the
 * variable NAME is added to coordinate COMP (x, y, z, m; w adds to the weight; ryz, rxz, rxy
 * multiply the point's two coordinates in that plane by 1 + the value: its distance from the
 * axis normal to the plane grows by that fraction, and a ring of a surface of revolution about
 * that axis stays a circle) of control point (I, J) (either may be '*': every index) of the
 * surface of IGES entity DE (the face's or its surface's DE number).
 *
 * Sectors: "KEY=V,..." with theta=A:B:S and phi=A:B:S (a grid, degrees), or cone=HALF
 * (degrees) with axis=x|y|z|-x|-y|-z (default x) and step=S (default HALF/2): the axis and rings
 * at psi = k S (k >= 1, psi <= HALF), ring k with max(1, round(2 pi sin(psi) / S_rad)) points
 * at azimuths 2 pi m / n about the axis (azimuth 0 toward +z for an x or y axis, +x for z);
 * freq=F (Hz, a sweep), pol=VV|HH|HV|VH joined by '+', or all (default VV), weight=W (default 1),
 * below=X (dBsm: the sector's term is the mean excess over X, in dB, 0 when met).
 *
 * Objective (dB): sum over sectors of weight x the sector's term: mean = 10 log10 of the mean
 * sigma (m^2) over aspects x frequencies x polarisations, mean-db = the mean of dBsm (sigma
 * floored at 1e-30 m^2), max = 10 log10 of the largest, pNN = 10 log10 of the NN-th percentile
 * (nearest rank).
 *
 * Constraint measures: volume, area (from the NURBS model by quadrature when the model is an
 * untrimmed NURBS one -- IGES, or every part repr=nurbs -- else from the tessellation),
 * length:x|y|z (extent of the tessellation), gap:I:J (parts I and J, from 1), depth:X:Y:Z (signed
 * distance of the point inside the model, positive inside).
 */
#ifndef GRECOSIM_OPTIMISE_H
#define GRECOSIM_OPTIMISE_H

#include "grecosim/machine.h"
#include "grecosim/measure.h"
#include "grecosim/nurbs_model.h"
#include "grecosim/optim.h"
#include "grecosim/run.h"

#define GS_OPTP_MAX_PARTS 16
#define GS_OPTP_MAX_SECTORS 16
#define GS_OPTP_MAX_BINDINGS 256
#define GS_OPTP_SPEC_MAX 512
#define GS_OPTP_PART_CACHE 8
#define GS_OPTP_MAX_ASPECTS 100000

typedef enum gs_optp_agg { GS_OPTP_MEAN, GS_OPTP_MEAN_DB, GS_OPTP_MAX, GS_OPTP_PCT } gs_optp_agg;

typedef struct gs_optp_sector {
    char text[256];
    size_t naspects;
    double *theta_deg, *phi_deg; /* naspects each, malloc'd */
    gs_sweep freq_hz;
    int pol[GS_NPOL];
    double weight;
    double below_dbsm;           /* NAN: none */
} gs_optp_sector;

typedef struct gs_optp_binding {
    int var;      /* variable index */
    int face;     /* face index in the model */
    int i, j;     /* control point, -1 for every index */
    char comp[4]; /* x y z w ryz rxz rxy */
} gs_optp_binding;

typedef struct gs_optp_part_cache gs_optp_part_cache;

typedef struct gs_optp {
    gs_opt_problem prob;          /* variables and constraints (method etc. set by the caller) */
    int nparts;
    char parts[GS_OPTP_MAX_PARTS][GS_OPTP_SPEC_MAX];
    int have_model;               /* an IGES model instead of parts */
    char model_path[1024];
    gs_nurbs_model model;         /* as read */
    int nbind;
    gs_optp_binding bind[GS_OPTP_MAX_BINDINGS];
    int nsectors;
    gs_optp_sector sectors[GS_OPTP_MAX_SECTORS];
    gs_optp_agg agg;
    double pct;                   /* pNN: NN */
    gs_rcs_job job;               /* the chain, renderer, machine, view request: as rcs (mesh unused) */
    gs_machine machine;           /* job.machine points here by default (the built-in machine) */
    double chord_m;               /* tessellation; 0: lambda/300 at the highest frequency */
    int threads;
    gs_optp_part_cache *cache;    /* internal */
    char last_failure[GS_ERR_MSG_MAX]; /* why the last failed point failed (its model did not build) */
} gs_optp;

/* Defaults: no parts, mean objective, job from gs_rcs_job_init, threads the cores. */
void gs_optp_init(gs_optp *P);
void gs_optp_release(gs_optp *P);

/* Add a variable, part, sector, binding or constraint (parsed and checked; GS_ERR_ARG). */
gs_status gs_optp_add_var(gs_optp *P, const char *text, gs_err *err);
gs_status gs_optp_add_part(gs_optp *P, const char *tmpl, gs_err *err);
gs_status gs_optp_load_model(gs_optp *P, const char *path, gs_err *err);
gs_status gs_optp_add_binding(gs_optp *P, const char *text, gs_err *err);
gs_status gs_optp_add_sector(gs_optp *P, const char *text, gs_err *err);
gs_status gs_optp_add_constraint(gs_optp *P, const char *text, gs_err *err);
gs_status gs_optp_set_objective(gs_optp *P, const char *text, gs_err *err);
/* After everything is added: the model at the start values builds, every variable is used by
 * some part or binding, there is a sector.  Sets prob.eval to gs_optp_eval. */
gs_status gs_optp_finish(gs_optp *P, gs_err *err);

/* The batch callback of gs_opt_problem. */
gs_status gs_optp_eval(void *P, int n, gs_opt_point *pts, gs_err *err);

/* The model at x: its mesh (init'ed, empty) and, for an IGES model, the edited NURBS model in md
 * (init'ed; may be NULL). */
gs_status gs_optp_build(gs_optp *P, const double *x, gs_mesh *mesh, gs_nurbs_model *md, gs_err *err);
/* The measures of the constraints of the model at x (values and bounds, prob.ncons each). */
gs_status gs_optp_measure(gs_optp *P, const double *x, double *vals, double *bounds, gs_err *err);
/* Sector s of the model at x: sigma (m^2) per aspect (the first selected polarisation, the first
 * frequency) in sig (naspects values). */
gs_status gs_optp_sector_sigma(gs_optp *P, const double *x, int s, double *sig, gs_err *err);

#endif
