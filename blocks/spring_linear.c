/* spring_linear.c - `spring.linear`: a 2x2 stiffness and damping between two ring2 ports.
 *
 * Force on port a (netlist-schema §5):  f_a = -K (q_a - q_b) - C (v_a - v_b),
 * and f_b = -f_a on port b. Local DOFs: a (x, y), b (x, y). Residual
 * r = -f (engine/netlist/block.h), so r_a = K d + C dd, r_b = -r_a with d = q_a - q_b.
 * A support to ground is this block with b in a `ground` set.
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "blocks/two_port.h"
#include "base/rd_status.h"

typedef struct spring_linear {
    double k[4]; /* kxx kxy kyx kyy [N/m], row-major */
    double c[4]; /* cxx cxy cyx cyy [N s/m], row-major */
} spring_linear;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "kxx", .dim = RD_DIMI_STIFFNESS, .unit = "N/m",
                       .offset = offsetof(spring_linear, k[0]), .range = RD_RANGE_NONNEG,
                       .doc = "direct stiffness, x force per x deflection [0]"),
    RD_PARAM_REAL_SPEC(.name = "kxy", .dim = RD_DIMI_STIFFNESS, .unit = "N/m",
                       .offset = offsetof(spring_linear, k[1]),
                       .doc = "cross stiffness, x force per y deflection [0]"),
    RD_PARAM_REAL_SPEC(.name = "kyx", .dim = RD_DIMI_STIFFNESS, .unit = "N/m",
                       .offset = offsetof(spring_linear, k[2]),
                       .doc = "cross stiffness, y force per x deflection [0]"),
    RD_PARAM_REAL_SPEC(.name = "kyy", .dim = RD_DIMI_STIFFNESS, .unit = "N/m",
                       .offset = offsetof(spring_linear, k[3]), .range = RD_RANGE_NONNEG,
                       .doc = "direct stiffness, y force per y deflection [0]"),
    RD_PARAM_REAL_SPEC(.name = "cxx", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(spring_linear, c[0]), .range = RD_RANGE_NONNEG,
                       .doc = "direct damping, x force per x velocity [0]"),
    RD_PARAM_REAL_SPEC(.name = "cxy", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(spring_linear, c[1]),
                       .doc = "cross damping, x force per y velocity [0]"),
    RD_PARAM_REAL_SPEC(.name = "cyx", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(spring_linear, c[2]),
                       .doc = "cross damping, y force per x velocity [0]"),
    RD_PARAM_REAL_SPEC(.name = "cyy", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(spring_linear, c[3]), .range = RD_RANGE_NONNEG,
                       .doc = "direct damping, y force per y velocity [0]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"a", RD_PORT_RING2, "first end (x, y); f_a = -K(q_a - q_b) - C(v_a - v_b)"},
    {"b", RD_PORT_RING2, "second end (x, y); feels -f_a (put it in a ground set for a support)"},
    {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

/* r_a = K d + C dd, r_b = -r_a (physics: equal and opposite, netlist-schema §5). */
static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const spring_linear *s = b->inst;
    (void)c, (void)a;
    rd__two_port_residual(s->k, s->c, q, v, r);
    return 0;
}

/* dr/dq = [K -K; -K K], dr/dv = [C -C; -C C], dr/da = 0 (4x4 row-major). */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const spring_linear *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)M;
    rd__two_port_stamp(s->k, K);
    rd__two_port_stamp(s->c, C);
    return 0;
}

/* Drawn as a spring between its two ports' nodes (rotordyn draw). */
static int shapes(const rd_block *b, rd_block_shape *out, size_t cap)
{
    (void)b;
    if (cap > 0)
        out[0] = (rd_block_shape){RD_SHAPE_SPRING, 0, 1, 0.0, NAN, NAN, NAN, NAN};
    return 1;
}

const rd_block_type rd_block_spring_linear = {
    .abi = RD_BLOCK_ABI,
    .name = "spring.linear",
    .doc = "Linear 2x2 stiffness K and damping C between ring2 ports a and b (a linear bearing, "
           "a pinned or elastic support when b is grounded). Force on a: "
           "f_a = -K(q_a - q_b) - C(v_a - v_b); b feels -f_a. Acts on translations only.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(spring_linear),
    .residual = residual,
    .jacobian = jacobian,
    .shapes = shapes,
};
