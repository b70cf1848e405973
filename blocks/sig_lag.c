/* sig_lag.c - `lag`: a first-order lag, tau y' + y = k u (netlist-schema §9, signal blocks).
 *
 * One internal state port `s` (the output y). The residual on it is the state
 * equation r = tau v + y - k u: no mass and damping tau, so the model makes
 * v = y' algebraic and IDA solves y with the rest of the DAE. Step response
 * from y(0) = 0: y = k u (1 - exp(-t/tau)).
 */
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/sig_state.h"
#include "blocks/blocks.h"

typedef struct sig_lag {
    double tau; /* [s] */
    double k;   /* [-] */
} sig_lag;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "tau", .dim = RD_DIMI_TIME, .unit = "s",
                       .offset = offsetof(sig_lag, tau), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE, .doc = "time constant tau"),
    RD_PARAM_REAL_SPEC(.name = "gain", .unit = "", .offset = offsetof(sig_lag, k), .def = 1.0,
                       .doc = "static gain k [1]"),
    {NULL}};

static const rd_port_spec ports[] = {{"s", RD_PORT_STATE, "internal state y (not connectable)"},
                                     {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "the lagged value y (unit of the input)"},
                                         {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "u", .unit = "1", .required = true, .doc = "the input (any unit)"}, {NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const sig_lag *s = b->inst;
    (void)c, (void)a;
    r[0] = s->tau * v[0] + q[0] - s->k * rd_block_in(b, 0, 0.0);
    return 0;
}

static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const sig_lag *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)M;
    K[0] = 1.0;
    C[0] = s->tau;
    return 0;
}

static int input_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *J)
{
    const sig_lag *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    J[0] = -s->k;
    return 0;
}

const rd_block_type rd_block_sig_lag = {
    .abi = RD_BLOCK_ABI,
    .name = "lag",
    .doc = "First-order lag tau y' + y = k u on a signal; output out = y (a state: it breaks "
           "algebraic loops). y(0) = 0 from rest.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(sig_lag),
    .residual = residual,
    .jacobian = jacobian,
    .output = rd_sig_state_output,
    .inputs = inputs,
    .state_outputs = 1ul,
    .input_jacobian = input_jacobian,
    .output_jacobian = rd_sig_state_output_jacobian,
};
