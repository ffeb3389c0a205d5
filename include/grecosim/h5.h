/*
 * RCS tables as HDF5 (src/io/h5.c; libhdf5, optional: GS_HAVE_HDF5).  docs/formats.md gives the
 * layout and a reader.  Written to a temporary beside the path and renamed when complete.
 *
 *   /theta_deg, /phi_deg   [aspect]                 each aspect's direction, degrees
 *   /rx_theta_deg, /rx_phi_deg [aspect]             the receiver's (bistatic runs only)
 *   /freq_hz               [freq]                   Hz
 *   /pol                   [pol]                    "VV", "HH", "HV", "VH" (those written)
 *   /S                     [aspect][freq][pol][2]   float64, re and im of S_pq, metres
 *   /warnings              [aspect][freq]           uint32 GS_WARN_* bits
 *   /go_m2, /go_kind       [aspect]                 with the GO check only
 * and string attributes on the root (version, command line, settings, target, conventions).
 * S, warnings chunked and deflated (shuffle + deflate level 4).
 */
#ifndef GRECOSIM_H5_H
#define GRECOSIM_H5_H

#include "grecosim/greco.h"

typedef struct gs_h5_attr {
    const char *name, *value; /* a string attribute of the root group */
} gs_h5_attr;

typedef struct gs_h5_rcs {
    size_t naspect, nfreq;
    const double *theta_deg, *phi_deg;       /* [naspect] each aspect's direction (the transmitter's) */
    const double *rx_theta_deg, *rx_phi_deg; /* [naspect], or NULL: monostatic (no datasets) */
    size_t ntheta, nphi;                     /* the grid when naspect = ntheta * nphi theta-major, else 0 */
    const double *freq_hz;                   /* [nfreq] */
    int npol;                                /* 1 .. GS_NPOL */
    int pol[GS_NPOL];                        /* GS_POL_* of the file's pol index */
    const char *pol_name[GS_NPOL];           /* their names ("VV") */
    const gs_rcs_row *rows;                  /* naspect * nfreq, aspect-major, then frequency */
    const char *warning_bits;                /* attribute of /warnings: the bits' names */
    int go;                                  /* 1: write /go_m2 and /go_kind */
    const char *go_kinds;                    /* attribute of /go_kind: the values' names */
    const gs_h5_attr *attrs;
    size_t nattrs;
} gs_h5_rcs;

/* 1 if this build writes HDF5. */
int gs_h5_available(void);
/* Write d to path (temporary + rename).  GS_ERR_ARG without HDF5 in the build; GS_ERR_IO when the
 * file cannot be written. */
gs_status gs_h5_write_rcs(const char *path, const gs_h5_rcs *d, gs_err *err);

#endif
