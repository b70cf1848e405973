/* coil_rl.c - `coil.rl`: the damper coil as an R-L circuit driven by a voltage
 * command (netlist-schema §9, signal blocks):
 *     L di/dt + R i = clip(u, -u_max, u_max)                        (1)
 * and, optionally, the MR fluid's own response as a first-order lag of the
 * effective (field-making) current on the coil current:
 *     tau_f di_f/dt + i_f = i                                       (2)
 * States: port `i` (1), and port `f` (2) when fluid_time > 0. Output current
 * = i_f (or i without (2)); coil_current = i; power = R i^2 [W]. Step from
 * rest without limit: i = (u/R)(1 - exp(-R t/L)).
 * A command in amperes (a current amplifier with this coil as its load) is a
 * `gain` of k = R in front: i then follows i_cmd with the time constant L/R.
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "base/rd_status.h"

typedef struct coil_rl {
    double L, R, umax, tau_f; /* [H], [Ohm], [V] (0 = none), [s] (0 = none) */
} coil_rl;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "inductance", .dim = RD_DIMI(4, 2, -4, -4), .unit = "H",
                       .offset = offsetof(coil_rl, L), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE, .doc = "coil inductance L"),
    RD_PARAM_REAL_SPEC(.name = "resistance", .dim = RD_DIMI(4, 2, -6, -4), .unit = "Ohm",
                       .offset = offsetof(coil_rl, R), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE, .doc = "coil resistance R"),
    RD_PARAM_REAL_SPEC(.name = "voltage_limit", .dim = RD_DIMI(4, 2, -6, -2), .unit = "V",
                       .offset = offsetof(coil_rl, umax), .range = RD_RANGE_NONNEG,
                       .doc = "supply limit |u| <= u_max [0 = none]"),
    RD_PARAM_REAL_SPEC(.name = "fluid_time", .dim = RD_DIMI_TIME, .unit = "s",
                       .offset = offsetof(coil_rl, tau_f), .range = RD_RANGE_NONNEG,
                       .doc = "MR fluid response time tau_f, a lag of the effective current [0 = "
                              "none]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"i", RD_PORT_STATE, "internal state: coil current i (not connectable)"},
    {"f", RD_PORT_STATE, "internal state: effective current i_f, with fluid_time > 0 only"},
    {NULL}};

static const rd_signal_spec signals[] = {
    {"current", "A", "effective current: i_f with fluid_time, else the coil current i"},
    {"coil_current", "A", "coil current i"},
    {"power", "W", "resistive power R i^2"},
    {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "u", .unit = "V", .required = true, .doc = "voltage command u"}, {NULL}};

static int setup(rd_block *b, const rd_node *params, rd_diag *d)
{
    const coil_rl *s = b->inst;
    (void)params, (void)d;
    size_t n = s->tau_f > 0 ? 2 : 1;
    int rc = rd_block_set_ports(b, n);
    if (rc == RD_OK)
        rc = rd_block_set_port(b, 0, RD_PORT_STATE, "i");
    if (rc == RD_OK && n == 2)
        rc = rd_block_set_port(b, 1, RD_PORT_STATE, "f");
    return rc;
}

static double command(const coil_rl *s, double u, double *slope)
{
    *slope = 1.0;
    if (s->umax > 0 && fabs(u) > s->umax) {
        *slope = 0.0;
        return copysign(s->umax, u);
    }
    return u;
}

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const coil_rl *s = b->inst;
    (void)c, (void)a;
    double sl;
    r[0] = s->L * v[0] + s->R * q[0] - command(s, rd_block_in(b, 0, 0.0), &sl);
    if (b->ndof == 2)
        r[1] = s->tau_f * v[1] + q[1] - q[0];
    return 0;
}

static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const coil_rl *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)M;
    size_t n = b->ndof;
    K[0] = s->R;
    C[0] = s->L;
    if (n == 2) {
        K[2] = -1.0, K[3] = 1.0;
        C[3] = s->tau_f;
    }
    return 0;
}

static int input_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *J)
{
    const coil_rl *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    double sl;
    command(s, rd_block_in(b, 0, 0.0), &sl);
    J[0] = -sl;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const coil_rl *s = b->inst;
    (void)c, (void)v, (void)a;
    out[0] = b->ndof == 2 ? q[1] : q[0];
    out[1] = q[0];
    out[2] = s->R * q[0] * q[0];
    return 0;
}

static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    const coil_rl *s = b->inst;
    (void)c, (void)v, (void)a, (void)Dv, (void)Da, (void)Du;
    size_t n = b->ndof;
    Dq[0 * n + (n == 2 ? 1 : 0)] = 1.0;
    Dq[1 * n + 0] = 1.0;
    Dq[2 * n + 0] = 2.0 * s->R * q[0];
    return 0;
}

const rd_block_type rd_block_coil_rl = {
    .abi = RD_BLOCK_ABI,
    .name = "coil.rl",
    .doc = "Damper coil: L di/dt + R i = clip(u, +-voltage_limit), optionally the MR fluid's "
           "response tau_f di_f/dt + i_f = i; output current (i_f or i) lags the voltage "
           "command as a real coil does. Wire current into mrd.squeeze_film's current input.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(coil_rl),
    .setup = setup,
    .residual = residual,
    .jacobian = jacobian,
    .output = output,
    .inputs = inputs,
    .state_outputs = 7ul,
    .input_jacobian = input_jacobian,
    .output_jacobian = output_jacobian,
};
