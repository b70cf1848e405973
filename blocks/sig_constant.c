/* sig_constant.c - `constant`: a signal source of constant value (netlist-schema §9, signal
 * blocks). */
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"

typedef struct sig_constant {
    double value;
} sig_constant;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "value", .unit = "", .offset = offsetof(sig_constant, value),
                       .flags = RD_PF_REQUIRED,
                       .doc = "the value, dimensionless or in the SI unit of what it drives"),
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "the value"}, {NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)r;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const sig_constant *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    out[0] = s->value;
    return 0;
}

static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)Dq, (void)Dv, (void)Da, (void)Du;
    return 0;
}

const rd_block_type rd_block_sig_constant = {
    .abi = RD_BLOCK_ABI,
    .name = "constant",
    .doc = "Signal source: out = value (no ports, no state). The value is a plain number in the "
           "SI unit of the input it drives (A for a damper current).",
    .params = params,
    .ports = (const rd_port_spec[]){{NULL}},
    .signals = signals,
    .inst_size = sizeof(sig_constant),
    .residual = residual,
    .output = output,
    .output_jacobian = output_jacobian,
};
