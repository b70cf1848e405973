/* sig_onoff.c - `onoff`: a threshold switch with hysteresis (netlist-schema §9, events).
 *
 * A discrete state s in {off, on}, kept in the instance: off -> on when the
 * input u rises through `on`, on -> off when it falls through `off` (off <
 * on, so an input that wanders by less than on - off about a threshold
 * switches once, not at every wiggle). out = low when off, high when on.
 * The switch happens exactly at an IDA root of g = u - on (while off) or
 * g = u - off (while on), and the driver re-initialises IDA there
 * (solvers/ida_driver.h). The output depends on s only, never directly on
 * u: onoff breaks algebraic loops like a state does.
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "base/rd_status.h"

typedef struct sig_onoff {
    double on, off, low, high;
    int initial;     /* the state at the start: 0 off, 1 on */
    int state;       /* discrete state: 0 off, 1 on */
    double switches; /* since the start */
    double t_switch; /* [s] time of the last switch (the start time before any) */
} sig_onoff;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "on", .unit = "", .offset = offsetof(sig_onoff, on),
                       .flags = RD_PF_REQUIRED,
                       .doc = "switch on when the input rises through it (unit of the input)"),
    RD_PARAM_REAL_SPEC(.name = "off", .unit = "", .offset = offsetof(sig_onoff, off),
                       .flags = RD_PF_REQUIRED,
                       .doc = "switch off when the input falls through it, < on"),
    RD_PARAM_REAL_SPEC(.name = "low", .unit = "", .offset = offsetof(sig_onoff, low),
                       .doc = "output when off [0]"),
    RD_PARAM_REAL_SPEC(.name = "high", .unit = "", .offset = offsetof(sig_onoff, high), .def = 1.0,
                       .doc = "output when on [1]"),
    RD_PARAM_INT_SPEC(.name = "initial", .offset = offsetof(sig_onoff, initial),
                      .range = RD_RANGE_CLOSED, .lo = 0, .hi = 1,
                      .doc = "the state at the start of a run: 0 off, 1 on [0]"),
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "low when off, high when on"},
                                         {"state", "1", "0 off, 1 on"},
                                         {"switches", "1", "switches since the start of the run"},
                                         {"t_switch", "s", "time of the last switch (start: t0)"},
                                         {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "u", .unit = "1", .required = true, .doc = "the switched input (any unit)"}, {NULL}};

static void event_reset(rd_block *b, double t0);

/* the discrete state starts as a run from t = 0 does (for the analyses
 * without a run: static, linear) */
static int setup(rd_block *b, const rd_node *params, rd_diag *d)
{
    const sig_onoff *s = b->inst;
    event_reset(b, 0.0);
    if (!(s->off < s->on)) {
        rd_node_error(d, params,
                      "%s: off (%g) must be below on (%g): without hysteresis the switch "
                      "chatters on a noisy input",
                      b->name, s->off, s->on);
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
    const sig_onoff *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    out[0] = s->state ? s->high : s->low;
    out[1] = s->state;
    out[2] = s->switches;
    out[3] = s->t_switch;
    return 0;
}

/* piecewise constant between events: every derivative 0 */
static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)Dq, (void)Dv, (void)Da, (void)Du;
    return 0;
}

static int event_roots(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                       const double *a, double *g)
{
    const sig_onoff *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    g[0] = rd_block_in(b, 0, 0.0) - (s->state ? s->off : s->on);
    return 0;
}

/* only the crossing that leaves the present state switches: rising while
 * off, falling while on */
static bool event_apply(rd_block *b, const rd_ctx *c, int root, int dir)
{
    sig_onoff *s = b->inst;
    if (root != 0 || (s->state ? dir > 0 : dir < 0))
        return false;
    s->state = !s->state;
    s->switches += 1;
    s->t_switch = c->t;
    return true;
}

static void event_reset(rd_block *b, double t0)
{
    sig_onoff *s = b->inst;
    s->state = s->initial;
    s->switches = 0;
    s->t_switch = t0;
}

const rd_block_type rd_block_sig_onoff = {
    .abi = RD_BLOCK_ABI,
    .name = "onoff",
    .doc = "Threshold switch with hysteresis: on when u rises through `on`, off when it falls "
           "through `off` (< on); out = high / low. Switched exactly at IDA root events, IDA "
           "re-initialised after each switch. The output depends on the switch state only (it "
           "breaks algebraic loops).",
    .params = params,
    .ports = (const rd_port_spec[]){{NULL}},
    .signals = signals,
    .inst_size = sizeof(sig_onoff),
    .setup = setup,
    .residual = residual,
    .output = output,
    .inputs = inputs,
    .state_outputs = 0xful,
    .output_jacobian = output_jacobian,
    .event_nroots = 1,
    .event_roots = event_roots,
    .event_apply = event_apply,
    .event_reset = event_reset,
};
