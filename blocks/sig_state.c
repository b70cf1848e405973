/* sig_state.c - out = q[0] for the signal blocks whose output is a state
 * (sig_state.h). */
#include "blocks/sig_state.h"

int rd_sig_state_output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                        const double *a, double *out)
{
    (void)b, (void)c, (void)v, (void)a;
    out[0] = q[0];
    return 0;
}

int rd_sig_state_output_jacobian(const rd_block *b, const rd_ctx *c, const double *q,
                                 const double *v, const double *a, double *Dq, double *Dv,
                                 double *Da, double *Du)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)Dv, (void)Da, (void)Du;
    Dq[0] = 1.0;
    return 0;
}
