/* sig_state.h - the output of a signal block whose one output is its first
 * internal state (lag, rate_limit, envelope): out = q[0], so that the block
 * breaks algebraic loops. Shared by those blocks' type tables. */
#ifndef RD_SIG_STATE_H
#define RD_SIG_STATE_H

#include "netlist/block.h"

/* rd_sig_state_output - out[0] = q[0] (the block's first state). Returns 0. */
int rd_sig_state_output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                        const double *a, double *out);

/* rd_sig_state_output_jacobian - d out[0] / d q[0] = 1 (Dq is zeroed by the
 * caller; nothing depends on v, a or the inputs). Returns 0. */
int rd_sig_state_output_jacobian(const rd_block *b, const rd_ctx *c, const double *q,
                                 const double *v, const double *a, double *Dq, double *Dv,
                                 double *Da, double *Du);

#endif
