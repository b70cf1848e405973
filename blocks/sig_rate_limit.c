/* sig_rate_limit.c - `rate_limit`: y' = clip((u - y)/T_f, -r, r) (netlist-schema §9, signal
 * blocks).
 *
 * A first-order follower whose slope is limited to r: far from u it ramps at
 * exactly +-r, near u it is a lag of time constant T_f. State port `s`; the
 * state equation is the residual r = v - clip((u - y)/T_f, -r, r) (damping 1,
 * no mass: v algebraic).
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/sig_state.h"
#include "blocks/blocks.h"

typedef struct sig_rl {
    double tf, rate;
} sig_rl;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "time", .dim = RD_DIMI_TIME, .unit = "s",
                       .offset = offsetof(sig_rl, tf), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE, .doc = "follower time constant T_f"),
    RD_PARAM_REAL_SPEC(.name = "rate", .unit = "", .offset = offsetof(sig_rl, rate),
                       .flags = RD_PF_REQUIRED, .range = RD_RANGE_POSITIVE,
                       .doc = "largest |y'|, in units of the input per second (a plain number)"),
    {NULL}};

static const rd_port_spec ports[] = {{"s", RD_PORT_STATE, "internal state y (not connectable)"},
                                     {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "the rate-limited value y"}, {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "u", .unit = "1", .required = true, .doc = "the target"}, {NULL}};

/* clip((u - y)/T_f) and its slope d/d((u - y)/T_f) (1 inside, 0 clipped). */
static double slope(const sig_rl *s, double u, double y, double *d)
{
    double z = (u - y) / s->tf;
    *d = fabs(z) < s->rate ? 1.0 : 0.0;
    return fmin(fmax(z, -s->rate), s->rate);
}

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const sig_rl *s = b->inst;
    (void)c, (void)a;
    double d;
    r[0] = v[0] - slope(s, rd_block_in(b, 0, 0.0), q[0], &d);
    return 0;
}

static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const sig_rl *s = b->inst;
    (void)c, (void)v, (void)a, (void)M;
    double d;
    slope(s, rd_block_in(b, 0, 0.0), q[0], &d);
    K[0] = d / s->tf;
    C[0] = 1.0;
    return 0;
}

static int input_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *J)
{
    const sig_rl *s = b->inst;
    (void)c, (void)v, (void)a;
    double d;
    slope(s, rd_block_in(b, 0, 0.0), q[0], &d);
    J[0] = -d / s->tf;
    return 0;
}

const rd_block_type rd_block_sig_rate_limit = {
    .abi = RD_BLOCK_ABI,
    .name = "rate_limit",
    .doc = "Rate limiter: y' = clip((u - y)/T_f, -rate, rate); output out = y (a state).",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(sig_rl),
    .residual = residual,
    .jacobian = jacobian,
    .output = rd_sig_state_output,
    .inputs = inputs,
    .state_outputs = 1ul,
    .input_jacobian = input_jacobian,
    .output_jacobian = rd_sig_state_output_jacobian,
};
