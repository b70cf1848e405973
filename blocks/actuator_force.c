/* actuator_force.c - `actuator.force`: a force on a ring2 port from two signal
 * inputs (netlist-schema §9, signal blocks): f = (fx, fy), so r = -(fx, fy). */
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"

static const rd_port_spec ports[] = {{"p", RD_PORT_RING2, "the node the force acts on (x, y)"},
                                     {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static const rd_input_spec inputs[] = {{.name = "fx", .unit = "N", .doc = "x force [0 N]"},
                                       {.name = "fy", .unit = "N", .doc = "y force [0 N]"},
                                       {NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)c, (void)q, (void)v, (void)a;
    r[0] = -rd_block_in(b, 0, 0.0);
    r[1] = -rd_block_in(b, 1, 0.0);
    return 0;
}

static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)K, (void)C, (void)M;
    return 0;
}

static int input_jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                          const double *a, double *J)
{
    (void)b, (void)c, (void)q, (void)v, (void)a;
    J[0] = -1.0; /* J[k*2 + j] */
    J[3] = -1.0;
    return 0;
}

static void pattern(const rd_block *b, unsigned char *P)
{
    (void)b;
    P[0] = P[3] = 1;
    P[1] = P[2] = 0;
}

const rd_block_type rd_block_actuator_force = {
    .abi = RD_BLOCK_ABI,
    .name = "actuator.force",
    .doc = "Force (fx, fy) from signal inputs on a ring2 node: an active actuator, or the "
           "output of a controller (pid) acting on the rotor.",
    .params = (const rd_param_spec[]){{NULL}},
    .ports = ports,
    .signals = signals,
    .residual = residual,
    .jacobian = jacobian,
    .pattern = pattern,
    .inputs = inputs,
    .input_jacobian = input_jacobian,
};
