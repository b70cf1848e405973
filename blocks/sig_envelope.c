/* sig_envelope.c - `envelope`: a running estimate of the vibration amplitude
 * of an x/y pair (netlist-schema §9, signal blocks): the radius
 * r = sqrt(x^2 + y^2), rectified by construction, through a first-order
 * low-pass, tau A' + A = r. For a synchronous circular whirl r is the
 * amplitude itself and A follows it with the lag tau; for an elliptic orbit A
 * is the mean radius, between the semi-axes (docs/postprocessing.md takes
 * the peak radius per revolution as the amplitude: this is the causal
 * estimate a controller can use). State port `s`.
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/sig_state.h"
#include "blocks/blocks.h"

typedef struct sig_env {
    double tau;
} sig_env;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "tau", .dim = RD_DIMI_TIME, .unit = "s",
                       .offset = offsetof(sig_env, tau), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "low-pass time constant (a few revolutions)"),
    {NULL}};

static const rd_port_spec ports[] = {{"s", RD_PORT_STATE, "internal state A (not connectable)"},
                                     {NULL}};

static const rd_signal_spec signals[] = {{"amplitude", "m", "the low-passed radius A"}, {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "x", .unit = "m", .required = true, .doc = "x displacement"},
    {.name = "y", .unit = "m", .doc = "y displacement [0]"},
    {NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const sig_env *s = b->inst;
    (void)c, (void)a;
    r[0] = s->tau * v[0] + q[0] - hypot(rd_block_in(b, 0, 0.0), rd_block_in(b, 1, 0.0));
    return 0;
}

static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const sig_env *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)M;
    K[0] = 1.0;
    C[0] = s->tau;
    return 0;
}

/* d r/d x = x / r (0 at the origin, where the radius has no derivative). */
static int input_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *J)
{
    (void)c, (void)q, (void)v, (void)a;
    double x = rd_block_in(b, 0, 0.0), y = rd_block_in(b, 1, 0.0), r = hypot(x, y);
    J[0] = r > 0 ? -x / r : 0.0;
    J[1] = r > 0 ? -y / r : 0.0;
    return 0;
}

const rd_block_type rd_block_sig_envelope = {
    .abi = RD_BLOCK_ABI,
    .name = "envelope",
    .doc = "Vibration amplitude estimate of an x/y pair: tau A' + A = sqrt(x^2 + y^2); output "
           "amplitude = A (a state).",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(sig_env),
    .residual = residual,
    .jacobian = jacobian,
    .output = rd_sig_state_output,
    .inputs = inputs,
    .state_outputs = 1ul,
    .input_jacobian = input_jacobian,
    .output_jacobian = rd_sig_state_output_jacobian,
};
