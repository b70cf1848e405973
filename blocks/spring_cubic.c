/* spring_cubic.c - `spring.cubic`: a hardening (k3 > 0) or softening (k3 < 0)
 * spring between two ring2 ports, the nonlinear test block of the jump and
 * bifurcation tests.
 *
 * With d = q_a - q_b and r = |d|, the force on port a is (netlist-schema §9)
 *   law radial:  f_a = -(k + k3 r^2) d        (isotropic: a circular orbit stays circular)
 *   law x:       f_a = -(k d_x + k3 d_x^3, k d_y + k3 d_y^3)   (two uncoupled Duffing springs)
 * and f_b = -f_a. Residual r = -f (engine/netlist/block.h): r_a = -f_a, r_b = f_a.
 *
 * Why two laws: under a synchronous unbalance load the radial law admits the
 * exact circular orbit x + iy = R e^{i(w t - lag)}, so a Jeffcott rotor on it
 * has the closed-form frequency response
 *   [(k + k3 R^2) - m w^2]^2 R^2 + (c w R)^2 = (m_u e w^2)^2,
 * with no harmonic-balance truncation; the x law is the textbook Duffing
 * oscillator, whose first-order harmonic balance has the 3/4 k3 A^3 term.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "blocks/two_port.h"
#include "base/rd_status.h"

enum { LAW_RADIAL = 0, LAW_X = 1 };

typedef struct spring_cubic {
    double k;  /* linear stiffness [N/m] */
    double k3; /* cubic stiffness [N/m^3] */
    int law;   /* LAW_RADIAL or LAW_X, from the `law` key in setup() */
} spring_cubic;

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "k", .dim = RD_DIMI_STIFFNESS, .unit = "N/m",
                       .offset = offsetof(spring_cubic, k), .range = RD_RANGE_NONNEG,
                       .doc = "linear stiffness [0]"),
    RD_PARAM_REAL_SPEC(.name = "k3", .dim = RD_DIMI(-4, 2, -4, 0) /* N/m^3 */, .unit = "N/m^3",
                       .offset = offsetof(spring_cubic, k3),
                       .doc = "cubic stiffness, > 0 hardening, < 0 softening [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "law", .unit = "",
                         .doc = "radial: f = -(k + k3 |d|^2) d; x: f_i = -(k d_i + k3 d_i^3) "
                                "per axis [radial]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"a", RD_PORT_RING2, "first end (x, y); feels f_a (see law)"},
    {"b", RD_PORT_RING2, "second end (x, y); feels -f_a (put it in a ground set for a support)"},
    {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

/* setup - parse `law` (radial or x). */
static int setup(rd_block *b, const rd_node *pn, rd_diag *d)
{
    spring_cubic *s = b->inst;
    s->law = LAW_RADIAL;
    const rd_node *ln = pn ? rd_node_get(pn, "law") : NULL;
    if (!ln)
        return RD_OK;
    if (ln->kind == RD_NODE_SCALAR && strcmp(ln->text, "radial") == 0)
        return RD_OK;
    if (ln->kind == RD_NODE_SCALAR && strcmp(ln->text, "x") == 0) {
        s->law = LAW_X;
        return RD_OK;
    }
    rd_node_error(d, ln, "%s.law: expected radial or x", b->name);
    return RD_EINVAL;
}

/* The 2x2 stiffness force g(d) = -f_a and its derivative G = dg/dd. */
static void law(const spring_cubic *s, const double *d, double *g, double *G)
{
    if (s->law == LAW_X) {
        for (int i = 0; i < 2; i++) {
            g[i] = s->k * d[i] + s->k3 * d[i] * d[i] * d[i];
            if (G) /* diagonal: G_ii = k + 3 k3 d_i^2 */
                G[3 * i] = s->k + 3.0 * s->k3 * d[i] * d[i];
        }
        if (G)
            G[1] = G[2] = 0.0;
        return;
    }
    /* radial: g = (k + k3 r^2) d, G = (k + k3 r^2) I + 2 k3 d d^T */
    const double kr = s->k + s->k3 * (d[0] * d[0] + d[1] * d[1]);
    g[0] = kr * d[0];
    g[1] = kr * d[1];
    if (G) {
        G[0] = kr + 2.0 * s->k3 * d[0] * d[0];
        G[1] = G[2] = 2.0 * s->k3 * d[0] * d[1];
        G[3] = kr + 2.0 * s->k3 * d[1] * d[1];
    }
}

/* r_a = g(q_a - q_b), r_b = -r_a. */
static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    (void)c, (void)v, (void)a;
    const double d[2] = {q[0] - q[2], q[1] - q[3]};
    double g[2];
    law(b->inst, d, g, NULL);
    r[0] = g[0], r[1] = g[1], r[2] = -g[0], r[3] = -g[1];
    return 0;
}

/* dr/dq = [G -G; -G G], dr/dv = dr/da = 0. */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    (void)c, (void)v, (void)a, (void)C, (void)M;
    const double d[2] = {q[0] - q[2], q[1] - q[3]};
    double g[2], G[4];
    law(b->inst, d, g, G);
    rd__two_port_stamp(G, K);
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

const rd_block_type rd_block_spring_cubic = {
    .abi = RD_BLOCK_ABI,
    .name = "spring.cubic",
    .doc =
        "Cubic spring between ring2 ports a and b (a test block: hardening or softening "
        "support with closed-form responses). With d = q_a - q_b: law radial, "
        "f_a = -(k + k3 |d|^2) d (circular orbits under unbalance, exact frequency response); "
        "law x, f_a = -(k d_x + k3 d_x^3, k d_y + k3 d_y^3) (two Duffing springs). b feels -f_a.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(spring_cubic),
    .setup = setup,
    .residual = residual,
    .jacobian = jacobian,
    .shapes = shapes,
};
