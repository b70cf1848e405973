/* shaft_timoshenko.c - `shaft.timoshenko`: a chain of Timoshenko elements (physics-spec §3).
 *
 * Ports n0..nN (rotor4), set in setup(). Local DOFs of node k: 4k + (x, y, tx,
 * ty). Plane 1 of element e is (x, tx) at nodes e, e+1, plane 2 is (y, ty).
 * Per element, with q1/q2 the plane-1/plane-2 element DOFs (models/timoshenko.h):
 *     r1 = M q1'' + omega J q2' + omega_dot J q2 + K q1 - f1
 *     r2 = M q2'' - omega J q1' - omega_dot J q1 + K q2 - f2
 * The omega_dot terms are the distributed form of the disc's spin-acceleration
 * term (disc_rigid.c): J = integral of the polar inertia 2 rho I over the
 * rotation shape functions, so they vanish at constant speed. f is the
 * consistent load of the element weight rho A l g: m_e [1, 0, 1, 0]^T g =
 * rho A l g [1/2, l/12, 1/2, -l/12] (independent of phi, tested).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netlist/block.h"
#include "blocks/blocks.h"
#include "base/rd_status.h"
#include "models/timoshenko.h"

/* The engine keeps a block's local matrices dense: 41 n^2 bytes of scratch
 * for n = 4 (N + 1) local DOFs, 0.66 GB at N = 1000 elements. A longer shaft
 * is several shaft blocks in a row (their end nodes in one net). */
#define MAX_EL 1000

typedef struct shaft {
    double length, diameter; /* uniform form [m] */
    int segments;
    double E, nu, rho, kappa, d_inner;
    size_t nel;
    double *l;           /* [nel] element lengths [m] (owned) */
    rd_timo_element *el; /* [nel] K, M, J per element (owned) */
} shaft;

enum { P_LENGTH, P_DIAMETER, P_SEGMENTS, P_E, P_NU, P_RHO, P_KAPPA, P_INNER, P_SECTIONS };

static const rd_param_spec params[] = {
    RD_PARAM_REAL_SPEC(.name = "length", .dim = RD_DIMI_LENGTH, .unit = "m",
                       .offset = offsetof(shaft, length), .flags = RD_PF_OPTIONAL,
                       .range = RD_RANGE_POSITIVE,
                       .doc = "total length (uniform form, with diameter and segments)"),
    RD_PARAM_REAL_SPEC(.name = "diameter", .dim = RD_DIMI_LENGTH, .unit = "m",
                       .offset = offsetof(shaft, diameter), .flags = RD_PF_OPTIONAL,
                       .range = RD_RANGE_POSITIVE, .doc = "outer diameter (uniform form)"),
    RD_PARAM_INT_SPEC(.name = "segments", .offset = offsetof(shaft, segments),
                      .flags = RD_PF_OPTIONAL, .range = RD_RANGE_CLOSED, .lo = 1, .hi = MAX_EL,
                      .doc = "number of equal elements (uniform form)"),
    RD_PARAM_REAL_SPEC(.name = "E", .dim = RD_DIMI_PRESSURE, .unit = "Pa",
                       .offset = offsetof(shaft, E), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_POSITIVE, .doc = "Young's modulus"),
    RD_PARAM_REAL_SPEC(.name = "poisson", .unit = "", .offset = offsetof(shaft, nu),
                       .flags = RD_PF_REQUIRED, .range = RD_RANGE_HALFOPEN, .hi = 0.5,
                       .doc = "Poisson's ratio, 0 <= nu < 0.5 (G = E/(2(1+nu)))"),
    RD_PARAM_REAL_SPEC(.name = "rho", .dim = RD_DIMI_DENSITY, .unit = "kg/m^3",
                       .offset = offsetof(shaft, rho), .flags = RD_PF_REQUIRED,
                       .range = RD_RANGE_NONNEG, .doc = "density"),
    RD_PARAM_REAL_SPEC(.name = "shear_coefficient", .unit = "", .offset = offsetof(shaft, kappa),
                       .flags = RD_PF_OPTIONAL, .range = RD_RANGE_POSITIVE,
                       .doc = "shear coefficient kappa [Cowper: 6(1+nu)/(7+6nu) for a solid "
                              "section, the tube formula for a hollow one]"),
    RD_PARAM_REAL_SPEC(.name = "inner_diameter", .dim = RD_DIMI_LENGTH, .unit = "m",
                       .offset = offsetof(shaft, d_inner), .range = RD_RANGE_NONNEG,
                       .doc = "bore diameter, < diameter; the default of every section [0]"),
    RD_PARAM_CUSTOM_SPEC(.name = "sections", .dim = RD_DIMI_LENGTH, .unit = "m",
                         .flags = RD_PF_OPTIONAL,
                         .doc = "instead of length/diameter/segments: a list of {length, diameter, "
                                "inner_diameter}, one element each (1..1000)"),
    {NULL}};

static const rd_signal_spec signals[] = {{NULL}};

static const char *bname(const rd_block *b)
{
    return b->name ? b->name : "shaft";
}

static bool given(const rd_block *b, int i)
{
    return b->given != NULL && b->given[i] != 0;
}

/* Element matrices for element e from its geometry and the block material. */
static int add_element(rd_block *b, size_t e, double l, double dout, double din, const rd_node *at,
                       rd_diag *d)
{
    shaft *s = b->inst;
    const rd_timo_section sec = {
        l, dout, din, s->E, s->nu, s->rho, given(b, P_KAPPA) ? s->kappa : 0.0};
    if (!(din < dout)) {
        rd_node_error(d, at, "%s: inner_diameter must be < diameter (%g m), got %g m", bname(b),
                      dout, din);
        return RD_EINVAL;
    }
    if (rd_timoshenko_element(&sec, &s->el[e]) != 0) {
        rd_node_error(d, at, "%s: element %zu is not physical", bname(b), e);
        return RD_EINVAL;
    }
    s->l[e] = l;
    return RD_OK;
}

/* Room for n elements (setup runs once per block). RD_OK or RD_ENOMEM. */
static int alloc_elements(shaft *s, size_t n)
{
    s->l = calloc(n, sizeof(*s->l));
    s->el = calloc(n, sizeof(*s->el));
    return s->l && s->el ? RD_OK : RD_ENOMEM;
}

/* A positive length-valued key of a section map; `def` < 0 means required. */
static int section_length(const rd_block *b, const rd_node *item, const char *key, double def,
                          bool positive, double *out, rd_diag *d)
{
    const rd_node *n = rd_node_get(item, key);
    if (!n) {
        if (def >= 0.0) {
            *out = def;
            return RD_OK;
        }
        rd_node_error(d, item, "%s: section needs '%s'", bname(b), key);
        return RD_EINVAL;
    }
    if (rd_netlist_quantity(b->nl, n, RD_LENGTH, out, NULL, d) != RD_OK)
        return RD_EINVAL;
    if (positive ? !(*out > 0.0) : !(*out >= 0.0)) {
        rd_node_error(d, n, "%s: section %s must be %s 0 m, got %g m", bname(b), key,
                      positive ? ">" : ">=", *out);
        return RD_EINVAL;
    }
    return RD_OK;
}

static int setup_sections(rd_block *b, const rd_node *list, rd_diag *d)
{
    static const char *const keys[] = {"length", "diameter", "inner_diameter", NULL};
    shaft *s = b->inst;
    int rc = RD_OK;
    if (list->kind != RD_NODE_SEQ || list->n < 1 || list->n > MAX_EL) {
        rd_node_error(d, list,
                      "%s: sections must be a list of 1..%d {length, diameter, "
                      "inner_diameter} maps (a longer shaft is several shaft blocks)",
                      bname(b), MAX_EL);
        return RD_EINVAL;
    }
    if (alloc_elements(s, list->n) != RD_OK)
        return RD_ENOMEM;
    for (size_t e = 0; e < list->n; e++) {
        const rd_node *it = list->items[e];
        double l = 0.0, dout = 0.0, din = 0.0;
        if (it->kind != RD_NODE_MAP) {
            rd_node_error(d, it, "%s: a section is a map {length, diameter, inner_diameter}",
                          bname(b));
            rc = RD_EINVAL;
            continue;
        }
        if (rd_node_check_keys(it, keys, "shaft section", d) > 0 ||
            section_length(b, it, "length", -1.0, true, &l, d) != RD_OK ||
            section_length(b, it, "diameter", -1.0, true, &dout, d) != RD_OK ||
            section_length(b, it, "inner_diameter", s->d_inner, false, &din, d) != RD_OK ||
            add_element(b, e, l, dout, din, it, d) != RD_OK)
            rc = RD_EINVAL;
    }
    s->nel = list->n;
    return rc;
}

static int setup_uniform(rd_block *b, const rd_node *p, rd_diag *d)
{
    shaft *s = b->inst;
    if (!given(b, P_LENGTH) || !given(b, P_DIAMETER) || !given(b, P_SEGMENTS)) {
        rd_node_error(d, p, "%s: give length, diameter and segments, or sections", bname(b));
        return RD_EINVAL;
    }
    if (s->segments < 1 || s->segments > MAX_EL) {
        rd_node_error(d, rd_node_get(p, "segments"),
                      "%s: segments must be 1..%d, got %d (a longer shaft is several shaft "
                      "blocks)",
                      bname(b), MAX_EL, s->segments);
        return RD_EINVAL;
    }
    if (alloc_elements(s, (size_t)s->segments) != RD_OK)
        return RD_ENOMEM;
    s->nel = (size_t)s->segments;
    for (size_t e = 0; e < s->nel; e++)
        if (add_element(b, e, s->length / s->segments, s->diameter, s->d_inner, p, d) != RD_OK)
            return RD_EINVAL;
    return RD_OK;
}

/* Exactly one form; then ports n0..nN. */
static int setup(rd_block *b, const rd_node *p, rd_diag *d)
{
    shaft *s = b->inst;
    const rd_node *list = p ? rd_node_get(p, "sections") : NULL;
    int rc;
    s->nel = 0;
    if (list && (given(b, P_LENGTH) || given(b, P_DIAMETER) || given(b, P_SEGMENTS))) {
        rd_node_error(d, list, "%s: give either sections or length/diameter/segments, not both",
                      bname(b));
        return RD_EINVAL;
    }
    rc = list ? setup_sections(b, list, d) : setup_uniform(b, p, d);
    if (rc != RD_OK)
        return rc;
    rc = rd_block_set_ports(b, s->nel + 1);
    for (size_t k = 0; rc == RD_OK && k <= s->nel; k++) {
        char name[24];
        snprintf(name, sizeof name, "n%zu", k);
        rc = rd_block_set_port(b, k, RD_PORT_ROTOR4, name);
    }
    return rc;
}

static void destroy(rd_block *b)
{
    shaft *s = b->inst;
    free(s->l);
    free(s->el);
    s->l = NULL;
    s->el = NULL;
}

/* Global local-DOF index of element e, plane p (0: x, tx; 1: y, ty), element DOF i. */
static size_t dof(size_t e, int p, int i)
{
    return 4 * (e + (size_t)(i / 2)) + 2 * (size_t)(i % 2) + (size_t)p;
}

static size_t ndof_of(const shaft *s)
{
    return 4 * (s->nel + 1);
}

static int residual(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *r)
{
    const shaft *s = b->inst;
    for (size_t e = 0; e < s->nel; e++) {
        const rd_timo_element *el = &s->el[e];
        const double l = s->l[e];
        const double shape[4] = {0.5, l / 12.0, 0.5, -l / 12.0};
        for (int p = 0; p < 2; p++) {
            const int o = 1 - p;                   /* the other plane */
            const double sg = p == 0 ? 1.0 : -1.0; /* +omega J q2' in plane 1, - in plane 2 */
            for (int i = 0; i < 4; i++) {
                double acc = -el->mass * c->gravity[p] * shape[i];
                for (int j = 0; j < 4; j++) {
                    acc += el->M[i][j] * a[dof(e, p, j)] + el->K[i][j] * q[dof(e, p, j)];
                    acc += sg * el->J[i][j] *
                           (c->omega * v[dof(e, o, j)] + c->omega_dot * q[dof(e, o, j)]);
                }
                r[dof(e, p, i)] += acc;
            }
        }
    }
    return 0;
}

/* dr/dq = K (+ omega_dot J across planes), dr/dv = omega J across planes, dr/da = M. */
static int jacobian(const rd_block *b, const rd_ctx *c, const double *q, const double *v,
                    const double *a, double *K, double *C, double *M)
{
    const shaft *s = b->inst;
    const size_t n = ndof_of(s);
    (void)q, (void)v, (void)a;
    for (size_t e = 0; e < s->nel; e++) {
        const rd_timo_element *el = &s->el[e];
        for (int p = 0; p < 2; p++) {
            const int o = 1 - p;
            const double sg = p == 0 ? 1.0 : -1.0;
            for (int i = 0; i < 4; i++)
                for (int j = 0; j < 4; j++) {
                    const size_t ii = dof(e, p, i) * n;
                    K[ii + dof(e, p, j)] += el->K[i][j];
                    M[ii + dof(e, p, j)] += el->M[i][j];
                    K[ii + dof(e, o, j)] += sg * c->omega_dot * el->J[i][j];
                    C[ii + dof(e, o, j)] += sg * c->omega * el->J[i][j];
                }
        }
    }
    return 0;
}

/* Element-banded: each element couples the 8 DOFs of its two nodes. */
static void pattern(const rd_block *b, unsigned char *P)
{
    const shaft *s = b->inst;
    const size_t n = ndof_of(s);
    memset(P, 0, n * n);
    for (size_t e = 0; e < s->nel; e++)
        for (size_t i = 4 * e; i < 4 * e + 8; i++)
            for (size_t j = 4 * e; j < 4 * e + 8; j++)
                P[i * n + j] = 1;
}

/* Axial position of node `port`: the sum of the element lengths before it, from n0 at z = 0. */
static int port_position(const rd_block *b, size_t port, double *z)
{
    const shaft *s = b->inst;
    if (port > s->nel)
        return -1;
    double acc = 0.0;
    for (size_t e = 0; e < port; e++)
        acc += s->l[e];
    *z = acc;
    return 0;
}

/* Cuts per element: both ends and three points between (the moment is a
 * parabola in z under the element's weight). */
#define CUTS_PER_EL 5

/* The internal loads from each element's end forces: the nodes exert
 * g = K q_e - f_e on the element (its residual; f_e the consistent weight).
 * A cut at distance s from the element's left end sees, from the free body
 * [z_a, z_a + s] loaded by g_a and the weight w per length,
 *     V(s) = g_0 + w s,   M(s) = -g_1 + g_0 s + w s^2 / 2,
 * where -g_1 is the moment at z_a (the slender limit of K gives g_1 = -E I
 * x'' at the left end); element equilibrium makes M(l) = g_3 and V(l) = -g_2. */
static int beam_cuts(const rd_block *b, const rd_ctx *c, const double *q, rd_beam_cut *out,
                     size_t cap)
{
    const shaft *s = b->inst;
    size_t k = 0;
    double za = 0.0;
    for (size_t e = 0; e < s->nel; e++) {
        const rd_timo_element *el = &s->el[e];
        const double l = s->l[e];
        const double shape[4] = {0.5, l / 12.0, 0.5, -l / 12.0};
        double g[2][2], w[2];
        for (int p = 0; p < 2; p++) {
            w[p] = el->mass * c->gravity[p] / l;
            for (int i = 0; i < 2; i++) {
                double acc = -el->mass * c->gravity[p] * shape[i];
                for (int j = 0; j < 4; j++)
                    acc += el->K[i][j] * q[dof(e, p, j)];
                g[p][i] = acc;
            }
        }
        for (int j = 0; j < CUTS_PER_EL; j++, k++) {
            const double sz = l * j / (CUTS_PER_EL - 1);
            if (k >= cap)
                continue;
            out[k].z = za + sz;
            for (int p = 0; p < 2; p++) {
                out[k].shear[p] = g[p][0] + w[p] * sz;
                out[k].moment[p] = -g[p][1] + g[p][0] * sz + 0.5 * w[p] * sz * sz;
            }
        }
        za += l;
    }
    return (int)k;
}

const rd_block_type rd_block_shaft_timoshenko = {
    .abi = RD_BLOCK_ABI,
    .name = "shaft.timoshenko",
    .doc = "Flexible shaft of Timoshenko beam elements (Nelson 1980; physics-spec §3): shear "
           "deformation, rotary inertia, gyroscopic coupling omega J (and the spin-acceleration "
           "term omega_dot J), consistent gravity load. Ports n0..nN (rotor4: x, y, tx = dx/dz, "
           "ty = dy/dz), N = segments or the number of sections. Give length, diameter, segments "
           "(equal elements) or a sections list; material E, poisson, rho, shear_coefficient.",
    .params = params,
    .ports = NULL,
    .signals = signals,
    .inst_size = sizeof(shaft),
    .setup = setup,
    .residual = residual,
    .jacobian = jacobian,
    .pattern = pattern,
    .destroy = destroy,
    .port_position = port_position,
    .beam_cuts = beam_cuts,
};
