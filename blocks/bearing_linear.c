/* bearing_linear.c - `bearing.linear`: a linear bearing or seal between two
 * ring2 ports whose coefficients may depend on the spin speed (netlist-schema §9).
 *
 * Force on port a, with d = q_a - q_b:
 *     f_a = -K(omega) d - C(omega) d' - M(omega) d'',   f_b = -f_a,
 * K, C, M the 2x2 stiffness, damping and mass coefficients (row-major xx xy yx
 * yy). Each coefficient is a scalar, or a list against `speeds:` (strictly
 * ascending) interpolated linearly in omega; outside the table the end values
 * hold, and `extrapolate: error` (the default) makes the analyses refuse such
 * speeds at parse time (block.h speed_table). In the time domain the
 * coefficients follow the current spin speed c->omega: a run-up passes
 * through the table quasi-statically (no d K / d omega term: the force of a
 * linear bearing depends on the speed, not on its rate).
 */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "blocks/two_port.h"
#include "base/rd_status.h"

#define NCOEF 12 /* kxx kxy kyx kyy, cxx cxy cyx cyy, mxx mxy myx myy */

typedef struct bearing_linear {
    size_t n;           /* table points, 1 without `speeds:` */
    double *w;          /* n speeds [rad/s], owned (NULL when n = 1 and none given) */
    double *coef;       /* NCOEF x n values [SI], owned: coefficient i at w[j] is
                           coef[i * n + j] */
    bool table, strict; /* speeds given; extrapolate: error */
    int line, col;      /* of `speeds:` */
    bool has_mass;      /* some mass coefficient is non-zero */
} bearing_linear;

static const char *const names[NCOEF] = {"kxx", "kxy", "kyx", "kyy", "cxx", "cxy",
                                         "cyx", "cyy", "mxx", "mxy", "myx", "myy"};

static const rd_param_spec params[] = {
    RD_PARAM_CUSTOM_SPEC(.name = "kxx", .unit = "N/m",
                         .doc = "direct stiffness, x force per x deflection: a value or a list "
                                "against speeds [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "kxy", .unit = "N/m", .doc = "cross stiffness, x per y [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "kyx", .unit = "N/m", .doc = "cross stiffness, y per x [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "kyy", .unit = "N/m", .doc = "direct stiffness, y per y [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "cxx", .unit = "N*s/m", .doc = "direct damping, x per x [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "cxy", .unit = "N*s/m", .doc = "cross damping, x per y [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "cyx", .unit = "N*s/m", .doc = "cross damping, y per x [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "cyy", .unit = "N*s/m", .doc = "direct damping, y per y [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "mxx", .unit = "kg", .doc = "direct added mass, x per x [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "mxy", .unit = "kg", .doc = "cross added mass, x per y [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "myx", .unit = "kg", .doc = "cross added mass, y per x [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "myy", .unit = "kg", .doc = "direct added mass, y per y [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "speeds", .unit = "rad/s",
                         .doc = "[w1, w2, ...] strictly ascending: the speeds of the listed "
                                "coefficients (none: every coefficient is a value)"),
    RD_PARAM_CUSTOM_SPEC(.name = "extrapolate", .unit = "",
                         .doc = "error: analyses at a speed outside speeds are refused; clamp: "
                                "the end values hold [error]"),
    {NULL}};

static const rd_port_spec ports[] = {
    {"a", RD_PORT_RING2, "journal side (x, y); f_a = -K d - C d' - M d'', d = q_a - q_b"},
    {"b", RD_PORT_RING2, "housing side (x, y); feels -f_a (ground it for a bearing to ground)"},
    {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static rd_dim coef_dim(int i)
{
    return i < 4 ? RD_STIFFNESS : i < 8 ? RD_DAMPING : RD_MASS;
}

/* `speeds:` into s->w (s->n points), strictly ascending. */
static int parse_speeds(rd_block *b, const rd_node *sp, rd_diag *d)
{
    bearing_linear *s = b->inst;
    if (sp->kind != RD_NODE_SEQ || sp->n == 0) {
        rd_node_error(d, sp, "%s.speeds: expected a list of speeds", b->name);
        return RD_EINVAL;
    }
    s->w = calloc(sp->n, sizeof(double));
    if (!s->w)
        return RD_ENOMEM;
    s->n = sp->n;
    s->table = true;
    s->line = sp->line;
    s->col = sp->col;
    int rc = RD_OK;
    for (size_t j = 0; j < sp->n; j++) {
        if (rd_netlist_quantity_named(b->nl, sp->items[j], "speeds", RD_ANG_SPEED, &s->w[j], NULL,
                                      d) != RD_OK)
            rc = RD_EINVAL;
        else if (j > 0 && !(s->w[j] > s->w[j - 1])) {
            rd_node_error(d, sp->items[j],
                          "%s.speeds: must be strictly ascending (%g after %g "
                          "rad/s)",
                          b->name, s->w[j], s->w[j - 1]);
            rc = RD_EINVAL;
        }
    }
    return rc;
}

/* Coefficient i: a value (repeated over the table) or a list of s->n values. */
static int parse_coef(rd_block *b, const rd_node *pn, int i, rd_diag *d)
{
    bearing_linear *s = b->inst;
    const rd_node *v = rd_node_get(pn, names[i]);
    double *row = s->coef + (size_t)i * s->n;
    if (!v)
        return RD_OK;
    if (v->kind != RD_NODE_SEQ) {
        if (rd_netlist_quantity_named(b->nl, v, names[i], coef_dim(i), &row[0], NULL, d) != RD_OK)
            return RD_EINVAL;
        for (size_t j = 1; j < s->n; j++)
            row[j] = row[0];
        return RD_OK;
    }
    if (!s->table || v->n != s->n) {
        if (s->table)
            rd_node_error(d, v, "%s.%s: %zu values for %zu speeds", b->name, names[i], v->n, s->n);
        else
            rd_node_error(d, v, "%s.%s: a list needs `speeds:` (the speed of each value)", b->name,
                          names[i]);
        return RD_EINVAL;
    }
    int rc = RD_OK;
    for (size_t j = 0; j < s->n; j++)
        if (rd_netlist_quantity_named(b->nl, v->items[j], names[i], coef_dim(i), &row[j], NULL,
                                      d) != RD_OK)
            rc = RD_EINVAL;
    return rc;
}

static int setup(rd_block *b, const rd_node *pn, rd_diag *d)
{
    bearing_linear *s = b->inst;
    s->n = 1;
    s->strict = true;
    const rd_node *sp = pn ? rd_node_get(pn, "speeds") : NULL;
    const rd_node *ex = pn ? rd_node_get(pn, "extrapolate") : NULL;
    int rc = sp ? parse_speeds(b, sp, d) : RD_OK;
    if (rc == RD_ENOMEM)
        return rc;
    if (ex && (ex->kind != RD_NODE_SCALAR ||
               (strcmp(ex->text, "error") != 0 && strcmp(ex->text, "clamp") != 0))) {
        rd_node_error(d, ex, "%s.extrapolate: expected error or clamp", b->name);
        rc = RD_EINVAL;
    }
    s->strict = !ex || ex->kind != RD_NODE_SCALAR || strcmp(ex->text, "clamp") != 0;
    s->coef = calloc((size_t)NCOEF * s->n, sizeof(double));
    if (!s->coef)
        return RD_ENOMEM;
    for (int i = 0; i < NCOEF && rc != RD_ENOMEM; i++)
        rc |= parse_coef(b, pn, i, d);
    for (size_t k = 8 * s->n; k < (size_t)NCOEF * s->n; k++)
        s->has_mass = s->has_mass || s->coef[k] != 0.0;
    return rc == RD_OK ? RD_OK : rc == RD_ENOMEM ? RD_ENOMEM : RD_EINVAL;
}

static void destroy(rd_block *b)
{
    bearing_linear *s = b->inst;
    free(s->w);
    free(s->coef);
    s->w = s->coef = NULL;
}

/* The 12 coefficients at speed omega into out: linear between the two table
 * points around omega, the end values outside. */
static void coefs_at(const bearing_linear *s, double omega, double out[NCOEF])
{
    size_t lo = 0, hi = 0;
    double t = 0.0;
    if (s->n > 1 && omega > s->w[0]) {
        if (omega >= s->w[s->n - 1])
            lo = hi = s->n - 1;
        else {
            lo = 0, hi = s->n - 1; /* w[lo] < omega < w[hi] */
            while (hi - lo > 1) {
                size_t mid = (lo + hi) / 2;
                if (s->w[mid] <= omega)
                    lo = mid;
                else
                    hi = mid;
            }
            t = (omega - s->w[lo]) / (s->w[hi] - s->w[lo]);
        }
    }
    for (int i = 0; i < NCOEF; i++) {
        const double *row = s->coef + (size_t)i * s->n;
        out[i] = row[lo] + t * (row[hi] - row[lo]);
    }
}

/* r_a = K d + C d' + M d'', r_b = -r_a (r = -force, engine/netlist/block.h). */
static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const bearing_linear *s = b->inst;
    double k[NCOEF];
    coefs_at(s, c->omega, k);
    rd__two_port_residual(k, k + 4, q, v, r);
    if (s->has_mass) {
        const double dd[2] = {a[0] - a[2], a[1] - a[3]};
        for (int i = 0; i < 2; i++) {
            const double f = k[8 + 2 * i] * dd[0] + k[8 + 2 * i + 1] * dd[1];
            r[i] += f;
            r[2 + i] -= f;
        }
    }
    return 0;
}

/* dr/dq = [K -K; -K K], dr/dv the same with C, dr/da with M (4x4 row-major). */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const bearing_linear *s = b->inst;
    double k[NCOEF];
    (void)q, (void)v, (void)a;
    coefs_at(s, c->omega, k);
    rd__two_port_stamp(k, K);
    rd__two_port_stamp(k + 4, C);
    rd__two_port_stamp(k + 8, M);
    return 0;
}

static bool speed_table(const rd_block *b, rd_speed_table *t)
{
    const bearing_linear *s = b->inst;
    if (!s->table)
        return false;
    *t = (rd_speed_table){
        .lo = s->w[0], .hi = s->w[s->n - 1], .strict = s->strict, .line = s->line, .col = s->col};
    return true;
}

const rd_block_type rd_block_bearing_linear = {
    .abi = RD_BLOCK_ABI,
    .name = "bearing.linear",
    .doc = "Linear bearing or seal between ring2 ports a and b with 2x2 stiffness K, damping C "
           "and added mass M: f_a = -K d - C d' - M d'' (d = q_a - q_b), b feels -f_a. Each of "
           "kxx..kyy, cxx..cyy, mxx..myy is a value or a list against `speeds:`, linear in the "
           "spin speed between them; `extrapolate: error` (default) refuses analyses at speeds "
           "outside the table, `clamp` holds the end values. In the time domain the "
           "coefficients follow the current spin speed.",
    .params = params,
    .ports = ports,
    .signals = signals,
    .inst_size = sizeof(bearing_linear),
    .setup = setup,
    .residual = residual,
    .jacobian = jacobian,
    .destroy = destroy,
    .speed_table = speed_table,
};
