/* source_step.c - `source.step`: a step of a signal at an exact time (netlist-schema §9, events).
 *
 * out = initial before `time`, final from it. The step is a discrete state
 * (fired or not) that changes at a time event: the driver makes `time` IDA's
 * stop time, so the last step before it ends exactly there and no step
 * straddles the jump, then re-initialises IDA with the final value
 * (solvers/ida_driver.h). No input, no DOF.
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"

typedef struct src_step {
    double t_step, initial, final;
    int fired; /* discrete state: out = final */
} src_step;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "time", .dim = RD_DIMI_TIME, .unit = "s",
                       .offset = offsetof(src_step, t_step), .flags = RD_PF_REQUIRED,
                       .doc = "time of the step"),
    RD_PARAM_REAL_SPEC(.name = "initial", .unit = "", .offset = offsetof(src_step, initial),
                       .doc = "value before the step, plain SI [0]"),
    RD_PARAM_REAL_SPEC(.name = "final", .unit = "", .offset = offsetof(src_step, final),
                       .flags = RD_PF_REQUIRED, .doc = "value from the step on, plain SI"),
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "initial before time, final after"}, {NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)r;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const src_step *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    out[0] = s->fired ? s->final : s->initial;
    return 0;
}

static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)Dq, (void)Dv, (void)Da, (void)Du;
    return 0;
}

static double event_time(const rd_block *b)
{
    const src_step *s = b->inst;
    return s->fired ? INFINITY : s->t_step;
}

static bool event_apply(rd_block *b, const rd_ctx *c, int root, int dir)
{
    src_step *s = b->inst;
    (void)c, (void)dir;
    if (root != -1 || s->fired)
        return false;
    s->fired = 1;
    return s->final != s->initial;
}

/* a run that starts at or after the step time starts with the final value */
static void event_reset(rd_block *b, double t0)
{
    src_step *s = b->inst;
    s->fired = s->t_step <= t0;
}

/* the state of a run from t = 0 (for the analyses without a run) */
static int setup(rd_block *b, const rd_node *params, rd_diag *d)
{
    (void)params, (void)d;
    event_reset(b, 0.0);
    return 0;
}

const rd_block_type rd_block_source_step = {
    .abi = RD_BLOCK_ABI,
    .name = "source.step",
    .doc = "Signal step: out = initial before `time`, final from it on. IDA stops exactly at "
           "the step time (its stop time) and is re-initialised there, so the jump is never "
           "inside a step.",
    .params = params,
    .ports = (const rd_port_spec[]){{NULL}},
    .signals = signals,
    .inst_size = sizeof(src_step),
    .setup = setup,
    .residual = residual,
    .output = output,
    .output_jacobian = output_jacobian,
    .event_time = event_time,
    .event_apply = event_apply,
    .event_reset = event_reset,
};
