/* damper_linear.c - `damper.linear`: a 2x2 viscous damping between two ring2 ports.
 *
 * The journal damping c_e of physics-spec §5 (port b grounded). Force on a:
 * f_a = -C (v_a - v_b); b feels -f_a. Local DOFs: a (x, y), b (x, y).
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "blocks/two_port.h"

typedef struct damper_linear {
    double c[4]; /* cxx cxy cyx cyy [N s/m], row-major */
} damper_linear;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "cxx", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(damper_linear, c[0]), .range = RD_RANGE_NONNEG,
                       .doc = "direct damping, x force per x velocity [0]"),
    RD_PARAM_REAL_SPEC(.name = "cxy", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(damper_linear, c[1]),
                       .doc = "cross damping, x force per y velocity [0]"),
    RD_PARAM_REAL_SPEC(.name = "cyx", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(damper_linear, c[2]),
                       .doc = "cross damping, y force per x velocity [0]"),
    RD_PARAM_REAL_SPEC(.name = "cyy", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(damper_linear, c[3]), .range = RD_RANGE_NONNEG,
                       .doc = "direct damping, y force per y velocity [0]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"a", RD_PORT_RING2, "first end (x, y); f_a = -C(v_a - v_b)"},
    {"b", RD_PORT_RING2, "second end (x, y); feels -f_a (ground it for a grounded dashpot)"},
    {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static const rd_input_spec inputs[] = {
    {.name = "scale",
     .unit = "1",
     .def = 1.0,
     .doc = "factor on the damping, C scale (a semi-active damper's command) [1]"},
    {NULL}};

/* r for the damping C scaled by the input s: r = s r_C, linear in s. */
static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const damper_linear *s = b->inst;
    (void)c, (void)a;
    rd__two_port_residual(NULL, s->c, q, v, r);
    double k = rd_block_in(b, 0, 1.0);
    if (k != 1.0)
        for (int i = 0; i < 4; i++)
            r[i] *= k;
    return 0;
}

/* dr/dv = s [C -C; -C C]; dr/dq = dr/da = 0. */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const damper_linear *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)K, (void)M;
    rd__two_port_stamp(s->c, C);
    double k = rd_block_in(b, 0, 1.0);
    if (k != 1.0)
        for (int i = 0; i < 16; i++)
            C[i] *= k;
    return 0;
}

/* dr/ds = r_C, the unscaled residual. */
static int input_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *J)
{
    const damper_linear *s = b->inst;
    (void)c, (void)a;
    rd__two_port_residual(NULL, s->c, q, v, J);
    return 0;
}

/* Drawn as a damper between its two ports' nodes (rotordyn draw). */
static int shapes(const rd_block *b, rd_block_shape *out, size_t cap)
{
    (void)b;
    if (cap > 0)
        out[0] = (rd_block_shape){RD_SHAPE_DAMPER, 0, 1, 0.0, NAN, NAN, NAN, NAN};
    return 1;
}

const rd_block_type rd_block_damper_linear = {
    .abi = RD_BLOCK_ABI,
    .name = "damper.linear",
    .doc = "Linear 2x2 viscous damping C between ring2 ports a and b: f_a = -C(v_a - v_b), b "
           "feels -f_a. With b grounded it is the journal damping c_e of physics-spec §5.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(damper_linear),
    .residual = residual,
    .jacobian = jacobian,
    .inputs = inputs,
    .input_jacobian = input_jacobian,
    .shapes = shapes,
};
