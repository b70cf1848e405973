/* sig_saturation.c - `saturation`: out = min(max(u, lower), upper) (netlist-schema §9, signal
 * blocks). */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "base/rd_status.h"

typedef struct sig_sat {
    double lo, hi;
} sig_sat;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "lower", .unit = "", .offset = offsetof(sig_sat, lo),
                       .flags = RD_PF_REQUIRED, .doc = "lower limit"),
    RD_PARAM_REAL_SPEC(.name = "upper", .unit = "", .offset = offsetof(sig_sat, hi),
                       .flags = RD_PF_REQUIRED, .doc = "upper limit, >= lower"),
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "u clipped to [lower, upper]"}, {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "u", .unit = "1", .required = true, .doc = "the input"}, {NULL}};

static int setup(rd_block *b, const rd_node *params, rd_diag *d)
{
    const sig_sat *s = b->inst;
    if (s->hi < s->lo) {
        rd_node_error(d, params, "%s: upper (%g) is below lower (%g)", b->name, s->hi, s->lo);
        return RD_EINVAL;
    }
    return RD_OK;
}

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)r;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const sig_sat *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    out[0] = fmin(fmax(rd_block_in(b, 0, 0.0), s->lo), s->hi);
    return 0;
}

/* 1 strictly inside the limits, 0 outside (at a limit: the one-sided value inside). */
static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    const sig_sat *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)Dq, (void)Dv, (void)Da;
    double u = rd_block_in(b, 0, 0.0);
    Du[0] = (u >= s->lo && u <= s->hi) ? 1.0 : 0.0;
    return 0;
}

const rd_block_type rd_block_sig_saturation = {
    .abi = RD_BLOCK_ABI,
    .name = "saturation",
    .doc = "Signal limiter: out = min(max(u, lower), upper) (no state: direct feedthrough).",
    .params = params,
    .ports = (const rd_port_spec[]){{NULL}},
    .signals = signals,
    .inst_size = sizeof(sig_sat),
    .setup = setup,
    .residual = residual,
    .output = output,
    .inputs = inputs,
    .output_jacobian = output_jacobian,
};
