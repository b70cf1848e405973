/* sig_gain.c - `gain`: out = k u + offset (netlist-schema §9, signal blocks), direct feedthrough.
 */
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"

typedef struct sig_gain {
    double k, offset;
} sig_gain;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "k", .unit = "", .offset = offsetof(sig_gain, k),
                       .flags = RD_PF_REQUIRED, .doc = "gain k (SI units out per SI unit in)"),
    RD_PARAM_REAL_SPEC(.name = "offset", .unit = "", .offset = offsetof(sig_gain, offset),
                       .doc = "added after the gain [0]"),
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "k u + offset"}, {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "u", .unit = "1", .required = true, .doc = "the input"}, {NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)r;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const sig_gain *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    out[0] = s->k * rd_block_in(b, 0, 0.0) + s->offset;
    return 0;
}

static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    const sig_gain *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)Dq, (void)Dv, (void)Da;
    Du[0] = s->k;
    return 0;
}

const rd_block_type rd_block_sig_gain = {
    .abi = RD_BLOCK_ABI,
    .name = "gain",
    .doc = "Signal gain: out = k u + offset (no state: direct feedthrough).",
    .params = params,
    .ports = (const rd_port_spec[]){{NULL}},
    .signals = signals,
    .inst_size = sizeof(sig_gain),
    .residual = residual,
    .output = output,
    .inputs = inputs,
    .output_jacobian = output_jacobian,
};
