/* sig_pid.c - `pid`: a PID controller with output limits and back-calculation
 * anti-windup (netlist-schema §9, signal blocks; Astrom & Hagglund, Advanced PID Control,
 * 2006, sec. 3.5).
 *
 * Error e = setpoint - u (u the measurement). Derivative on the measurement:
 * d = -u_rate when the input u_rate (u's derivative, e.g. a velocity) is
 * wired, else the filtered derivative d = -w' of a state w with
 * T_d w' + w = u. Output
 *     v = kp e + I + kd d,       out = clip(v, out_min, out_max),
 *     I' = ki e + (out - v)/T_t                       (back-calculation).
 * States: port `i` (I), port `d` (w) when u_rate is not wired. Without limits
 * out = v and the controller is linear: on m x'' + k x = out with u = x,
 * u_rate = x' the closed loop is m s^3 + kd s^2 + (k + kp) s + ki = 0.
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "base/rd_status.h"

typedef struct sig_pid {
    double kp, ki, kd, sp, lo, hi, tt, td;
    int has_lo, has_hi; /* given flags of the limits */
} sig_pid;

enum { P_KP, P_KI, P_KD, P_SP, P_LO, P_HI, P_TT, P_TD };

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "kp", .unit = "", .offset = offsetof(sig_pid, kp),
                       .doc = "proportional gain [0]"),
    RD_PARAM_REAL_SPEC(.name = "ki", .unit = "1/s", .offset = offsetof(sig_pid, ki),
                       .doc = "integral gain, out per (error s) [0]"),
    RD_PARAM_REAL_SPEC(.name = "kd", .unit = "s", .offset = offsetof(sig_pid, kd),
                       .doc = "derivative gain, out per (error/s) [0]"),
    RD_PARAM_REAL_SPEC(.name = "setpoint", .unit = "", .offset = offsetof(sig_pid, sp),
                       .doc = "target of the measurement u [0]"),
    RD_PARAM_REAL_SPEC(.name = "out_min", .unit = "", .offset = offsetof(sig_pid, lo),
                       .flags = RD_PF_OPTIONAL, .doc = "lower output limit [none]"),
    RD_PARAM_REAL_SPEC(.name = "out_max", .unit = "", .offset = offsetof(sig_pid, hi),
                       .flags = RD_PF_OPTIONAL, .doc = "upper output limit [none]"),
    RD_PARAM_REAL_SPEC(.name = "tracking_time", .dim = RD_DIMI_TIME, .unit = "s",
                       .offset = offsetof(sig_pid, tt), .def = 0.01, .range = RD_RANGE_POSITIVE,
                       .doc = "anti-windup back-calculation time T_t [0.01 s]"),
    RD_PARAM_REAL_SPEC(.name = "derivative_time", .dim = RD_DIMI_TIME, .unit = "s",
                       .offset = offsetof(sig_pid, td), .def = 1e-3, .range = RD_RANGE_POSITIVE,
                       .doc = "filter T_d of the derivative when u_rate is not wired [1 ms]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"i", RD_PORT_STATE, "internal state: the integral I (not connectable)"},
    {"d", RD_PORT_STATE, "internal state: the derivative filter w, when u_rate is not wired"},
    {NULL}};

static const rd_signal_spec signals[] = {{"out", "1", "the limited controller output"},
                                         {"integral", "1", "the integral state I"},
                                         {NULL}};

static const rd_input_spec inputs[] = {
    {.name = "u", .unit = "1", .required = true, .doc = "the measurement"},
    {.name = "u_rate", .unit = "1/s", .doc = "the measurement's derivative [filtered derivative]"},
    {NULL}};

static int setup(rd_block *b, const rd_node *pn, rd_diag *d)
{
    sig_pid *s = b->inst;
    s->has_lo = b->given[P_LO], s->has_hi = b->given[P_HI];
    if (s->has_lo && s->has_hi && s->hi < s->lo) {
        rd_node_error(d, pn, "%s: out_max (%g) is below out_min (%g)", b->name, s->hi, s->lo);
        return RD_EINVAL;
    }
    bool filt = !(b->wired && b->wired[1]);
    int rc = rd_block_set_ports(b, filt ? 2 : 1);
    if (rc == RD_OK)
        rc = rd_block_set_port(b, 0, RD_PORT_STATE, "i");
    if (rc == RD_OK && filt)
        rc = rd_block_set_port(b, 1, RD_PORT_STATE, "d");
    return rc;
}

/* v and its partial derivatives dv/du, dv/du_rate, dv/dI, dv/dw. */
typedef struct pid_eval {
    double v, out, sat; /* sat = dout/dv (1 inside the limits, 0 clipped) */
    double dv_u, dv_ur, dv_w;
} pid_eval;

static pid_eval eval(const rd_block *b, const double *q, const double *v)
{
    const sig_pid *s = b->inst;
    pid_eval e = {0};
    double u = rd_block_in(b, 0, 0.0);
    double d;
    if (b->ndof == 2) { /* w' = (u - w)/T_d, d = -w' */
        d = -(u - q[1]) / s->td;
        e.dv_u = -s->kp - s->kd / s->td;
        e.dv_w = s->kd / s->td;
    } else {
        d = -rd_block_in(b, 1, 0.0);
        e.dv_u = -s->kp;
        e.dv_ur = -s->kd;
    }
    (void)v;
    e.v = s->kp * (s->sp - u) + q[0] + s->kd * d;
    e.out = e.v, e.sat = 1.0;
    if (s->has_lo && e.v < s->lo)
        e.out = s->lo, e.sat = 0.0;
    if (s->has_hi && e.v > s->hi)
        e.out = s->hi, e.sat = 0.0;
    return e;
}

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const sig_pid *s = b->inst;
    (void)c, (void)a;
    pid_eval e = eval(b, q, v);
    double u = rd_block_in(b, 0, 0.0);
    r[0] = v[0] - s->ki * (s->sp - u) - (e.out - e.v) / s->tt;
    if (b->ndof == 2)
        r[1] = s->td * v[1] + q[1] - u;
    return 0;
}

/* d(out - v)/dx = (sat - 1) dv/dx. */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const sig_pid *s = b->inst;
    (void)c, (void)a, (void)M;
    pid_eval e = eval(b, q, v);
    size_t n = b->ndof;
    double g = -(e.sat - 1.0) / s->tt;
    K[0] = g; /* dv/dI = 1 */
    C[0] = 1.0;
    if (n == 2) {
        K[1] = g * e.dv_w;
        K[3] = 1.0;
        C[3] = s->td;
    }
    return 0;
}

static int input_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *J)
{
    const sig_pid *s = b->inst;
    (void)c, (void)a;
    pid_eval e = eval(b, q, v);
    double g = -(e.sat - 1.0) / s->tt;
    J[0] = s->ki + g * e.dv_u; /* J[k*2 + j] */
    J[1] = g * e.dv_ur;
    if (b->ndof == 2)
        J[2] = -1.0;
    return 0;
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    (void)c, (void)a;
    pid_eval e = eval(b, q, v);
    out[0] = e.out;
    out[1] = q[0];
    return 0;
}

static int output_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                           const double *a, double *Dq, double *Dv, double *Da, double *Du)
{
    (void)c, (void)a, (void)Dv, (void)Da;
    pid_eval e = eval(b, q, v);
    size_t n = b->ndof;
    Dq[0] = e.sat;
    if (n == 2)
        Dq[1] = e.sat * e.dv_w;
    Du[0] = e.sat * e.dv_u;
    Du[1] = e.sat * e.dv_ur;
    Dq[n + 0] = 1.0;
    return 0;
}

const rd_block_type rd_block_sig_pid = {
    .abi = RD_BLOCK_ABI,
    .name = "pid",
    .doc = "PID controller on the error setpoint - u with derivative on the measurement (the "
           "wired u_rate, else a filtered derivative), output limits out_min/out_max and "
           "back-calculation anti-windup; out = clip(kp e + I + kd d).",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(sig_pid),
    .setup = setup,
    .residual = residual,
    .jacobian = jacobian,
    .output = output,
    .inputs = inputs,
    .state_outputs = 2ul,
    .input_jacobian = input_jacobian,
    .output_jacobian = output_jacobian,
};
