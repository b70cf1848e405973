/* bearing_ball.c - `bearing.ball`: Hertzian deep-groove ball bearing (physics-spec §4).
 *
 * Ports: inner (rotor4, the journal; acts on x, y only) and outer (ring2, the
 * outer ring). Local DOFs: inner (x, y, tx, ty) = 0..3, outer (x, y) = 4, 5.
 * The contact force uses the RELATIVE displacement d = q_inner - q_outer
 * (physics-spec §8 item 8) and the cage angle theta_cage = r_i/(r_i + r_o) phi,
 * with phi = ctx->phi, so it is right for any speed profile. F (models/
 * hertz_ball.h) is the force on the outer ring; the journal feels -F. An
 * opt-in linear damping c acts on the relative velocity: -c (v_i - v_o) on
 * the inner ring, the opposite on the outer. Residual r = -(force):
 *     r_inner = F + c dv,   r_outer = -F - c dv.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "models/hertz_ball.h"
#include "base/rd_status.h"

#define RD_HALF_PI 1.57079632679489661923

typedef struct bearing_ball {
    int balls;
    double r_inner, r_outer; /* raceway radii [m] */
    double cb;               /* C_b [N/m^1.5] */
    double clearance;        /* r_0 [m] */
    double alpha;            /* contact angle [rad] */
    double c;                /* relative damping [N s/m] */
    int averaged;            /* cage: averaged (1) or rotating (0), from setup() */
    rd_hertz_avg quad;       /* the averaged force's quadrature (averaged only) */
} bearing_ball;

/* Upper bound on N_b: real bearings have tens of balls, and every force
 * evaluation of the rotating cage costs O(N_b), so a netlist from
 * someone else cannot make `check` or a run spin for minutes. */
#define RD_BALL_MAX 1000

static const rd_param_spec params[] = {
    RD_PARAM_INT_SPEC(.name = "balls", .offset = offsetof(bearing_ball, balls),
                      .flags = RD_PF_REQUIRED, .range = RD_RANGE_CLOSED, .lo = 1, .hi = RD_BALL_MAX,
                      .doc = "number of balls N_b (Sec. 3.2: 8)"),
    RD_PARAM_REAL_SPEC(.name = "r_inner", .dim = RD_DIMI_LENGTH, .unit = "m",
                       .offset = offsetof(bearing_ball, r_inner), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "inner raceway radius r_i (Sec. 3.2: 59.2 mm)"),
    RD_PARAM_REAL_SPEC(.name = "r_outer", .dim = RD_DIMI_LENGTH, .unit = "m",
                       .offset = offsetof(bearing_ball, r_outer), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "outer raceway radius r_o (Sec. 3.2: 70.9 mm)"),
    RD_PARAM_REAL_SPEC(.name = "contact_stiffness", .dim = RD_DIMI_HERTZ_K, .unit = "N/m^1.5",
                       .offset = offsetof(bearing_ball, cb), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "Hertz contact stiffness C_b (Sec. 3.2: 1.33e10 N/m^1.5)"),
    RD_PARAM_REAL_SPEC(.name = "clearance", .dim = RD_DIMI_LENGTH, .unit = "m",
                       .offset = offsetof(bearing_ball, clearance), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "radial clearance r_0 (Sec. 3.2: 3e-5 m)"),
    RD_PARAM_REAL_SPEC(.name = "contact_angle", .dim = RD_DIMI_ANGLE, .unit = "rad",
                       .offset = offsetof(bearing_ball, alpha), .range = RD_RANGE_HALFOPEN,
                       .hi = RD_HALF_PI, .doc = "contact angle alpha, 0 <= alpha < pi/2 [0]"),
    RD_PARAM_REAL_SPEC(.name = "damping", .dim = RD_DIMI_DAMPING, .unit = "N*s/m",
                       .offset = offsetof(bearing_ball, c), .range = RD_RANGE_NONNEG,
                       .doc = "linear damping on the relative velocity, opt-in [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "cage", .unit = "",
                         .doc = "rotating: balls at the cage angle r_i/(r_i + r_o) phi; averaged: "
                                "the contact force averaged over the cage angle (one ball pitch, "
                                "independent of phi; required by `periodic`) [rotating]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"inner", RD_PORT_ROTOR4, "the journal node (shaft); the bearing acts on its x, y"},
    {"outer", RD_PORT_RING2, "the outer ring (x, y)"},
    {NULL}};

static const rd_signal_spec signals[] = {{"contacts", "1", "number of loaded balls (delta_i > 0)"},
                                         {NULL}};

/* setup - parse `cage` (rotating or averaged). */
static int setup(rd_block *b, const rd_node *pn, rd_diag *d)
{
    bearing_ball *s = b->inst;
    s->averaged = 0;
    const rd_node *n = pn ? rd_node_get(pn, "cage") : NULL;
    if (!n || (n->kind == RD_NODE_SCALAR && strcmp(n->text, "rotating") == 0))
        return RD_OK;
    if (n->kind == RD_NODE_SCALAR && strcmp(n->text, "averaged") == 0) {
        s->averaged = 1;
        rd_hertz_avg_init(&s->quad);
        return RD_OK;
    }
    rd_node_error(d, n, "%s.cage: expected rotating or averaged", b->name);
    return RD_EINVAL;
}

/* The contact force of relative displacement (dx, dy) at spin angle phi:
 * the rotating cage's balls, or their cage-angle average (hertz_ball.h). */
static int contact(const bearing_ball *s, const rd_ctx *c, double dx, double dy, double F[2],
                   double dF[2][2], int *contacts)
{
    const rd_hertz_ball h = {s->balls, s->cb, s->clearance, s->alpha};
    if (s->averaged)
        return rd_hertz_ball_force_avg(&h, &s->quad, dx, dy, F, dF, contacts);
    const double cage = rd_hertz_ball_cage_ratio(s->r_inner, s->r_outer) * c->phi;
    return rd_hertz_ball_force(&h, dx, dy, cage, F, dF, contacts);
}

/* The ball passes of a rotating cage come at N_b omega r_i/(r_i + r_o),
 * incommensurate with omega in general: no strictly periodic forcing. */
static const char *spin_model(const rd_block *b, bool *periodic)
{
    const bearing_ball *s = b->inst;
    *periodic = s->averaged != 0;
    return s->averaged ? "cage: averaged (contact forces averaged over one ball pitch)"
                       : "cage: rotating (the ball passes at N_b r_i/(r_i + r_o) omega make the "
                         "forcing quasi-periodic; set `cage: averaged` in its params for a "
                         "periodic orbit)";
}

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const bearing_ball *s = b->inst;
    double F[2];
    (void)a;
    if (contact(s, c, q[0] - q[4], q[1] - q[5], F, NULL, NULL) != 0)
        return RD_EINVAL;
    for (int i = 0; i < 2; i++) {
        const double f = F[i] + s->c * (v[i] - v[4 + i]);
        r[i] = f;
        r[4 + i] = -f;
    }
    return 0;
}

/* With k = dF/dd (2x2): dr/dq = [k, -k; -k, k] on rows/cols (0, 1 | 4, 5),
 * dr/dv the same with c I; the slope DOFs 2, 3 stay zero. */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const bearing_ball *s = b->inst;
    static const int idx[2][2] = {{0, 1}, {4, 5}};
    double F[2], k[2][2];
    (void)v, (void)a, (void)M;
    if (contact(s, c, q[0] - q[4], q[1] - q[5], F, k, NULL) != 0)
        return RD_EINVAL;
    for (int p = 0; p < 2; p++)
        for (int o = 0; o < 2; o++) {
            const double sg = p == o ? 1.0 : -1.0;
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++) {
                    const int ij = idx[p][i] * 6 + idx[o][j];
                    K[ij] = sg * k[i][j];
                    C[ij] = i == j ? sg * s->c : 0.0;
                }
        }
    return 0;
}

static void pattern(const rd_block *b, unsigned char *P)
{
    (void)b;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++)
            P[i * 6 + j] = (i < 2 || i > 3) && (j < 2 || j > 3);
}

static int output(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                  const double *a, double *out)
{
    const bearing_ball *s = b->inst;
    double F[2];
    int n = 0;
    (void)v, (void)a;
    if (contact(s, c, q[0] - q[4], q[1] - q[5], F, NULL, &n) != 0)
        return RD_EINVAL;
    out[0] = n;
    return 0;
}

/* Inside the clearance every ball is unloaded: the tangent is zero, and a
 * linear model there is a rotor without this support. */
static const char *smoothness(const rd_block *b, const rd_ctx *c, const double *q, const double *v)
{
    const bearing_ball *s = b->inst;
    double F[2], k[2][2];
    int n = 0;
    (void)v;
    if (contact(s, c, q[0] - q[4], q[1] - q[5], F, k, &n) != 0)
        return "its contact law cannot be evaluated here";
    if (n == 0)
        return "inside its clearance: every ball is unloaded, so it has no stiffness here (use "
               "about: static with gravity, or a load that seats the rotor)";
    /* one loaded ball (or all in a line): rank-one tangent, no stiffness across the load */
    double tr = k[0][0] + k[1][1], det = k[0][0] * k[1][1] - k[0][1] * k[1][0];
    if (!(fabs(det) > 1e-9 * tr * tr))
        return "with its balls loaded along one line only: no stiffness across the load here "
               "(the tangent depends on the cage angle)";
    return NULL;
}

/* Drawn as a bearing between its two ports' nodes (rotordyn draw). */
static int shapes(const rd_block *b, rd_block_shape *out, size_t cap)
{
    (void)b;
    if (cap > 0)
        out[0] = (rd_block_shape){RD_SHAPE_BEARING, 0, 1, 0.0, NAN, NAN, NAN, NAN};
    return 1;
}

const rd_block_type rd_block_bearing_ball = {
    .abi = RD_BLOCK_ABI,
    .name = "bearing.ball",
    .doc = "Deep-groove ball bearing with Hertz contacts and radial clearance (physics-spec §4): "
           "delta_i = (dx cos theta_i + dy sin theta_i) cos alpha - r_0 from the displacement of "
           "inner relative to outer, theta_i = 2 pi (i-1)/N_b + r_i/(r_i + r_o) phi, force "
           "C_b sum delta_i^1.5 H(delta_i) (cos, sin) on the outer ring, the opposite on the "
           "journal. Optional linear damping on the relative velocity. Journal mass and damping "
           "are separate mass.point2 and damper.linear blocks.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(bearing_ball),
    .setup = setup,
    .residual = residual,
    .jacobian = jacobian,
    .pattern = pattern,
    .output = output,
    .smoothness = smoothness,
    .spin_model = spin_model,
    .shapes = shapes,
};
