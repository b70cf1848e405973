/* unbalance.c - `unbalance`: the force of an eccentric mass on a rotor4 port.
 *
 * The mass m sits at radius e and angle phi + psi from +x (phi = ctx->phi, the
 * spin angle; psi = phase). Its position relative to the node is
 *     (e cos(phi+psi), e sin(phi+psi)),
 * so with phi' = omega and phi'' = omega_dot its acceleration is
 *     e (-omega^2 cos - omega_dot sin, -omega^2 sin + omega_dot cos),
 * and the force it exerts on the rotor (minus its inertia force) is
 *     F = m e (omega^2 cos + omega_dot sin, omega^2 sin - omega_dot cos)
 * (physics-spec §3, "Unbalance"; the omega_dot part acts during a run-up).
 * The block adds no inertia (the disc carries the mass, netlist-schema §5), so
 * the residual depends on time only: its Jacobian is zero.
 */
#include <math.h>
#include <stddef.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "base/rd_status.h"

typedef struct unbalance {
    double m;     /* [kg] */
    double e;     /* [m] */
    double phase; /* [rad] */
} unbalance;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "mass", .dim = RD_DIMI_MASS, .unit = "kg",
                       .offset = offsetof(unbalance, m), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "unbalance mass m (physics-spec §3: the disc mass m_d)"),
    RD_PARAM_REAL_SPEC(.name = "eccentricity", .dim = RD_DIMI_LENGTH, .unit = "m",
                       .offset = offsetof(unbalance, e), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "radius e of the mass (physics-spec §3: 1.5e-4 m)"),
    RD_PARAM_REAL_SPEC(.name = "phase", .dim = RD_DIMI_ANGLE, .unit = "rad",
                       .offset = offsetof(unbalance, phase),
                       .doc = "angle psi of the mass from +x at phi = 0 [0]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"at", RD_PORT_ROTOR4, "the shaft node the force acts on (translations only)"}, {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const unbalance *s = b->inst;
    (void)q, (void)v, (void)a;
    const double ang = c->phi + s->phase;
    const double co = cos(ang), si = sin(ang), w2 = c->omega * c->omega;
    const double me = s->m * s->e;
    r[0] = -me * (w2 * co + c->omega_dot * si);
    r[1] = -me * (w2 * si - c->omega_dot * co);
    r[2] = 0.0;
    r[3] = 0.0;
    return 0;
}

/* No state dependence: K = C = M = 0 (the engine zeroes them). */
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

/* At constant speed the force above is m e omega^2 at angle omega t + psi. */
static int harmonic_load(const rd_block *b, double omega, rd_harmonic_load *f)
{
    const unbalance *s = b->inst;
    f->port = 0;
    f->amplitude = s->m * s->e * omega * omega;
    f->phase = s->phase;
    return RD_OK;
}

const rd_block_type rd_block_unbalance = {
    .abi = RD_BLOCK_ABI,
    .name = "unbalance",
    .doc = "Unbalance force on a rotor4 node: a mass m at radius e and angle phi + phase, "
           "F = m e (omega^2 cos + omega_dot sin, omega^2 sin - omega_dot cos). Force only: it "
           "adds no inertia (the disc already carries the mass).",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(unbalance),
    .residual = residual,
    .jacobian = jacobian,
    .pattern = pattern,
    .harmonic_load = harmonic_load,
};
