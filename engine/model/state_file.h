/* state_file.h - the state of a model at one time, as a small CSV, so a run can
 * continue another (`transient` writes NAME_state.csv; `initial: FILE`).
 *
 *   # rotordyn state 1: t=0.5 s, phi=250 rad, omega=500 rad/s, unknowns=96
 *   unknown,net,dof,y,yp
 *   0,shaft.n0,x,1.2e-05,...      (y: q or v of the DOF; yp: its time derivative)
 *
 * Unknowns are listed in the engine's order (y[2i] = q_i, y[2i+1] = v_i), each
 * with its net label and DOF, so a file written for another model is rejected. */
#ifndef RD_STATE_FILE_H
#define RD_STATE_FILE_H

#include <stddef.h>

#include "model/model.h"

typedef struct rd_state {
    size_t n;       /* 2N unknowns */
    double *y, *yp; /* n each, owned */
    double t, phi, omega;
} rd_state;

/* rd_state_write - write (t, phi, omega, y, yp) of model m to path atomically.
 * RD_OK or RD_EIO (the reason to sink, which may be NULL). */
int rd_state_write(const char *path, const rd_model *m, double t, double phi, double omega,
                   const double *y, const double *yp, const rd_sink *sink);

/* rd_state_read - read a state file for model m; RD_OK, or RD_EINVAL/RD_EIO
 * with the reason ("FILE:LINE: what": wrong model, malformed line) added to d
 * as an error at *at, the place that named the file (d NULL: no message).
 * The caller frees s with rd_state_free. */
int rd_state_read(const char *path, const rd_model *m, rd_state *s, rd_diag *d,
                  const rd_diag_at *at);

/* rd_state_free - release (NULL-safe). */
void rd_state_free(rd_state *s);

#endif
