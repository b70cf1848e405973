/* load_point.c - `load.point`: a constant force and moment on a rotor4 node
 * (docs/shaft.md §5; issue 15), a user load besides gravity: the static
 * analysis solves for it, and the time-domain analyses apply it as a constant
 * load. Local DOFs (x, y, tx, ty); the moments are the generalised forces
 * conjugate to the slopes: mx does work on tx = dx/dz (the x-z plane), my on
 * ty = dy/dz. r = -(fx, fy, mx, my) (engine/netlist/block.h); no stiffness,
 * damping or mass, so the linear analyses do not see it. */
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"

typedef struct load_point {
    double f[4]; /* fx, fy [N], mx, my [N m] */
} load_point;

#define RD_DIMI_MOMENT RD_DIMI(4, 2, -4, 0) /* N*m */

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "fx", .dim = RD_DIMI_FORCE, .unit = "N",
                       .offset = offsetof(load_point, f[0]), .range = RD_RANGE_ANY,
                       .doc = "force along x [0]"),
    RD_PARAM_REAL_SPEC(.name = "fy", .dim = RD_DIMI_FORCE, .unit = "N",
                       .offset = offsetof(load_point, f[1]), .range = RD_RANGE_ANY,
                       .doc = "force along y [0]"),
    RD_PARAM_REAL_SPEC(.name = "mx", .dim = RD_DIMI_MOMENT, .unit = "N*m",
                       .offset = offsetof(load_point, f[2]), .range = RD_RANGE_ANY,
                       .doc = "moment in the x-z plane, the generalised force on tx = dx/dz [0]"),
    RD_PARAM_REAL_SPEC(.name = "my", .dim = RD_DIMI_MOMENT, .unit = "N*m",
                       .offset = offsetof(load_point, f[3]), .range = RD_RANGE_ANY,
                       .doc = "moment in the y-z plane, the generalised force on ty = dy/dz [0]"),
    {NULL}};

static const rd_port_spec ports[] = {{"at", RD_PORT_ROTOR4, "the node the load acts on"}, {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const load_point *s = b->inst;
    (void)c, (void)q, (void)v, (void)a;
    for (int i = 0; i < 4; i++)
        r[i] = -s->f[i];
    return 0;
}

static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    (void)b, (void)c, (void)q, (void)v, (void)a, (void)K, (void)C, (void)M;
    return 0;
}

static void pattern(const rd_block *b, unsigned char *P)
{
    (void)b;
    for (int i = 0; i < 16; i++)
        P[i] = 0;
}

const rd_block_type rd_block_load_point = {
    .abi = RD_BLOCK_ABI,
    .name = "load.point",
    .doc = "Constant force (fx, fy) and moment (mx on tx, my on ty) on a rotor4 node: a user load "
           "besides gravity for the static analysis (deflection, reactions, shear and moment), "
           "and a constant load in the time domain. No stiffness, damping or mass.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(load_point),
    .residual = residual,
    .jacobian = jacobian,
    .pattern = pattern,
};
