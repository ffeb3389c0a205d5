/* Flat calls for bindings (the Python module, src/python; ctypes needs no structs): plain
 * arguments, strings as the command line takes them, arrays malloc'd by the library and freed
 * with gs_simple_free.  Each returns GS_OK or a status with the message in err (a gs_err, or any
 * buffer of GS_ERR_MSG_MAX bytes).  The numbers are those of the commands: gs_simple_rcs's rows
 * equal `grecosim rcs`'s with the same target, sweeps and threads (docs/python.md). */
#ifndef GRECOSIM_SIMPLE_H
#define GRECOSIM_SIMPLE_H

#include <stddef.h>
#include <stdint.h>

#include "grecosim/common.h"

/* Columns of a gs_simple_rcs row: theta_deg, phi_deg, freq_hz, then for VV, HH, HV, VH (the
 * order of gs_pol) re S, im S (metres), sigma (m^2), dBsm (-inf for 0). */
#define GS_SIMPLE_RCS_COLS 19

/* RCS as `grecosim rcs` with its default chain: exactly one of target (a spec) or model (a file
 * path); freq, theta, phi sweeps (START:STOP:STEP or one value; freq with Hz/kHz/MHz/GHz; theta,
 * phi NULL: 0); unit "m", "cm", "mm", "in", "ft" or NULL for an STL/OBJ model; threads <= 0: the
 * cores.  *rows: *nrows x GS_SIMPLE_RCS_COLS doubles, theta-major, then phi, then frequency. */
gs_status gs_simple_rcs(const char *target, const char *model, const char *unit, const char *freq, const char *theta,
                        const char *phi, int threads, double **rows, size_t *nrows, gs_err *err);

/* The frame rcs sums at one aspect (the same view fit and re-render): width x height pixels, row
 * 0 at the bottom; *rgb 3 colour codes per pixel (the encoded normal, colour_bits each), *z a
 * depth code per pixel (2^z_bits - 1 where uncovered), *height_m the height toward the radar
 * per pixel (m, NaN where uncovered), *pixel_m the pixel size. */
gs_status gs_simple_render(const char *target, const char *model, const char *unit, double freq_hz, double theta_deg,
                           double phi_deg, int *width, int *height, uint16_t **rgb, uint32_t **z, double **height_m,
                           double *pixel_m, int *z_bits, int *colour_bits, gs_err *err);

/* The i-th built-in target's name and one-line description, NULL past the last. */
const char *gs_simple_target_name(size_t i);
const char *gs_simple_target_help(size_t i);

/* A model file as a mesh: *pos 3 x nverts metres (x * unit), *tri 3 x nfaces vertex indices,
 * *mat nfaces material ids; the material names through gs_simple_model_material. */
gs_status gs_simple_load_model(const char *path, const char *unit, double **pos, size_t *nverts, uint32_t **tri,
                               uint16_t **mat, size_t *nfaces, char ***mat_names, size_t *nmats, gs_err *err);

void gs_simple_free(void *p);
/* Free the name list of gs_simple_load_model. */
void gs_simple_free_names(char **names, size_t n);

#endif
