/* mass_point2.c - `mass.point2`: a lumped mass on a ring2 port.
 *
 * The bearing outer ring m_o (or a journal mass m_b) of physics-spec §5.
 * Residual r = m a - m g (engine/netlist/block.h: inertia included, gravity from ctx).
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"

typedef struct mass_point2 {
    double m; /* [kg] */
} mass_point2;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "mass", .dim = RD_DIMI_MASS, .unit = "kg",
                       .offset = offsetof(mass_point2, m), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "the lumped mass, the same in x and y (outer ring: 0.23 kg)"),
    {NULL}};

static const rd_port_spec ports[] = {{"p", RD_PORT_RING2, "the node carrying the mass (x, y)"},
                                     {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const mass_point2 *s = b->inst;
    (void)q, (void)v;
    r[0] = s->m * (a[0] - c->gravity[0]);
    r[1] = s->m * (a[1] - c->gravity[1]);
    return 0;
}

static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const mass_point2 *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)K, (void)C;
    M[0] = M[3] = s->m;
    return 0;
}

static void pattern(const rd_block *b, unsigned char *P)
{
    (void)b;
    P[0] = P[3] = 1;
    P[1] = P[2] = 0;
}

/* Drawn as a point mass at its node (rotordyn draw). */
static int shapes(const rd_block *b, rd_block_shape *out, size_t cap)
{
    (void)b;
    if (cap > 0)
        out[0] = (rd_block_shape){RD_SHAPE_MASS, 0, 0, 0.0, NAN, NAN, NAN, NAN};
    return 1;
}

const rd_block_type rd_block_mass_point2 = {
    .abi = RD_BLOCK_ABI,
    .name = "mass.point2",
    .doc = "Lumped mass m on a ring2 node (x, y), with gravity from the environment: the bearing "
           "outer ring m_o or a journal mass m_b (physics-spec §5).",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(mass_point2),
    .residual = residual,
    .jacobian = jacobian,
    .pattern = pattern,
    .shapes = shapes,
};
