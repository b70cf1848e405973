/* spring_squirrel_cage.c - `spring.squirrel_cage`: isotropic spring-damper between ring2 ports.
 *
 * The squirrel cage k_a of physics-spec §5 (to ground: port b in a ground set).
 * Force on a: f_a = -k (q_a - q_b) - c (v_a - v_b); b feels -f_a.
 * Local DOFs: a (x, y), b (x, y); residual r = -f (engine/netlist/block.h).
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "blocks/two_port.h"

typedef struct squirrel_cage {
    double k; /* [N/m] */
    double c; /* [N s/m] */
} squirrel_cage;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "stiffness", .dim = RD_DIMI_STIFFNESS, .unit = "N/m",
                       .offset = offsetof(squirrel_cage, k), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc =
                           "radial stiffness k_a, the same in x and y (physics-spec §5: 1e7 N/m)"),
    RD_PARAM_REAL_SPEC(.name = "damping", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(squirrel_cage, c), .range = RD_RANGE_NONNEG,
                       .doc = "viscous damping in parallel with the stiffness [0]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"a", RD_PORT_RING2, "cage end on the bearing outer ring (x, y)"},
    {"b", RD_PORT_RING2, "cage end on the housing (x, y); usually in a ground set"},
    {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const squirrel_cage *s = b->inst;
    (void)c, (void)a;
    const double k[4] = {s->k, 0.0, 0.0, s->k}, cc[4] = {s->c, 0.0, 0.0, s->c};
    rd__two_port_residual(k, cc, q, v, r);
    return 0;
}

/* dr/dq = k [I -I; -I I], dr/dv = c [I -I; -I I] (4x4 row-major). */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const squirrel_cage *s = b->inst;
    (void)c, (void)q, (void)v, (void)a, (void)M;
    const double k[4] = {s->k, 0.0, 0.0, s->k}, cc[4] = {s->c, 0.0, 0.0, s->c};
    rd__two_port_stamp(k, K);
    rd__two_port_stamp(cc, C);
    return 0;
}

/* Only x couples with x and y with y. */
static void pattern(const rd_block *b, unsigned char *P)
{
    (void)b;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            P[i * 4 + j] = (i % 2) == (j % 2);
}

/* Drawn as a spring between its two ports' nodes (rotordyn draw). */
static int shapes(const rd_block *b, rd_block_shape *out, size_t cap)
{
    (void)b;
    if (cap > 0)
        out[0] = (rd_block_shape){RD_SHAPE_SPRING, 0, 1, 0.0, NAN, NAN, NAN, NAN};
    return 1;
}

const rd_block_type rd_block_spring_squirrel_cage = {
    .abi = RD_BLOCK_ABI,
    .name = "spring.squirrel_cage",
    .doc = "Isotropic squirrel-cage spring (stiffness k, optional damping c) between ring2 ports "
           "a and b: f_a = -k(q_a - q_b) - c(v_a - v_b), b feels -f_a. Put b in a ground set for "
           "the cage of physics-spec §5 (outer ring to housing).",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(squirrel_cage),
    .residual = residual,
    .jacobian = jacobian,
    .pattern = pattern,
    .shapes = shapes,
};
