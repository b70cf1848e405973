/* ub_outputs.c - the columns of `unbalance_response`: output signals, probes
 * and orbit ellipses (netlist-schema §9, docs/unbalance.md). */
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "analyses/ub_outputs.h"
#include "base/rd_status.h"
#include "model/model.h"
#include "netlist/netlist.h"

#define UB_PI 3.14159265358979323846

void rd_ub_set_free(rd_ub_set *s)
{
    if (!s)
        return;
    free(s->col);
    free(s->out);
    free(s->orb);
    memset(s, 0, sizeof(*s));
}

/* The x and y translations of node text (a port, "BLOCK.PORT" or "BLOCK"),
 * both free; errors at n. */
static int node_dofs(const rd_an_env *env, const rd_node *n, const char *text, int dof[2],
                     rd_diag *d)
{
    rd_diag_at at = {n->file, n->line, n->col, NULL, NULL};
    for (int k = 0; k < 2; k++) {
        char name[128];
        rd_signal s;
        snprintf(name, sizeof(name), "%s.%s", text, k ? "y" : "x");
        if (rd_signal_parse(env->m, name, &s, d, &at) != RD_OK)
            return RD_EINVAL;
        if (s.kind != RD_SIG_Q || s.dof >= env->m->ndof) {
            rd_node_error(d, n, "probe node '%s': '%s' is %s", text, name,
                          s.kind != RD_SIG_Q ? "not a displacement" : "grounded");
            return RD_EINVAL;
        }
        dof[k] = (int)s.dof;
    }
    return RD_OK;
}

static const char *const probe_keys[] = {"node", "angle", "name", NULL};

/* Probe k of the list: {node, angle, name} into column col and solver output o. */
static int parse_probe(const rd_an_env *env, const rd_node *it, size_t k, rd_ub_col *col,
                       rd_unbalance_output *o, rd_diag *d)
{
    if (it->kind != RD_NODE_MAP) {
        rd_node_error(d, it, "a probe is {node: NODE, angle: ANGLE, name: NAME}");
        return RD_EINVAL;
    }
    if (rd_node_check_keys(it, probe_keys, "probe", d))
        return RD_EINVAL;
    const rd_node *node = rd_node_get(it, "node"), *ang = rd_node_get(it, "angle");
    if (!node || node->kind != RD_NODE_SCALAR || !ang) {
        rd_node_error(d, node ? node : it,
                      "a probe needs 'node: NODE' (a shaft or disc port, e.g. disc.at) and "
                      "'angle: ANGLE' (from +x towards +y, e.g. 45 deg)");
        return RD_EINVAL;
    }
    int dof[2];
    int rc = node_dofs(env, node, node->text, dof, d);
    double a = 0;
    if (rd_netlist_quantity(env->nl, ang, RD_ANGLE, &a, NULL, d) != RD_OK)
        rc = RD_EINVAL;
    if (rc != RD_OK)
        return rc;
    *o = (rd_unbalance_output){.ix = dof[0], .iy = dof[1], .angle = a};
    const char *nm = rd_an_string(it, "name", NULL);
    if (nm && (!*nm || strlen(nm) >= sizeof(col->name) || strpbrk(nm, ",\"\n"))) {
        rd_node_error(d, rd_node_get(it, "name"),
                      "a probe name needs 1 to %zu characters and no comma or quote",
                      sizeof(col->name) - 1);
        return RD_EINVAL;
    }
    if (nm)
        snprintf(col->name, sizeof(col->name), "%s", nm);
    else
        snprintf(col->name, sizeof(col->name), "probe%zu", k + 1);
    snprintf(col->unit, sizeof(col->unit), "m");
    return RD_OK;
}

/* The index of the single-DOF solver output of dof, appended (no peak
 * search) when missing. */
static int output_of(rd_ub_set *s, int dof)
{
    for (size_t j = 0; j < s->nout; j++)
        if (s->out[j].iy < 0 && s->out[j].ix == dof)
            return (int)j;
    s->out[s->nout] = (rd_unbalance_output){.ix = dof, .iy = -1, .no_peaks = true};
    return (int)s->nout++;
}

/* Add the orbit of node (its x and y DOFs) unless it is there already. */
static void add_orbit(rd_ub_set *s, const char *node, const int dof[2])
{
    for (size_t j = 0; j < s->norb; j++)
        if (s->out[s->orb[j].jx].ix == dof[0])
            return;
    rd_ub_orbit *o = &s->orb[s->norb++];
    snprintf(o->node, sizeof(o->node), "%s", node);
    o->jx = output_of(s, dof[0]);
    o->jy = output_of(s, dof[1]);
}

/* The orbit of an output signal's node: a translation named NODE.x or
 * NODE.y whose partner is free. */
static void signal_orbit(const rd_an_env *env, const rd_signal *sg, rd_ub_set *s)
{
    const rd_dof_kind k = env->m->dof_kind[sg->dof];
    size_t len = strlen(sg->name);
    if ((k != RD_DOF_X && k != RD_DOF_Y) || len < 3 || sg->name[len - 2] != '.')
        return;
    char node[96];
    snprintf(node, sizeof(node), "%.*s", (int)(len - 2), sg->name);
    int dof[2];
    for (int j = 0; j < 2; j++) {
        char name[128];
        rd_signal p;
        snprintf(name, sizeof(name), "%s.%s", node, j ? "y" : "x");
        if (rd_signal_parse(env->m, name, &p, NULL, NULL) != RD_OK || p.kind != RD_SIG_Q ||
            p.dof >= env->m->ndof)
            return; /* a grounded partner: no orbit (docs/unbalance.md) */
        dof[j] = (int)p.dof;
    }
    add_orbit(s, node, dof);
}

int rd_ub_set_build(const rd_an_env *env, const rd_node *an, const rd_signal *sig, size_t nsig,
                    rd_ub_set *s, rd_diag *d)
{
    memset(s, 0, sizeof(*s));
    const rd_node *pl = rd_node_get(an, "probes");
    if (pl && pl->kind != RD_NODE_SEQ) {
        rd_node_error(d, pl, "'probes' must be a list of {node: NODE, angle: ANGLE, name: NAME}");
        return RD_EINVAL;
    }
    size_t np = pl ? pl->n : 0, ncol = nsig + np;
    s->col = calloc(ncol + 1, sizeof(*s->col));
    s->out = calloc(3 * ncol + 1, sizeof(*s->out)); /* columns + two per orbit */
    s->orb = calloc(ncol + 1, sizeof(*s->orb));
    if (!s->col || !s->out || !s->orb)
        return RD_ENOMEM;
    s->nsig = nsig;
    for (size_t k = 0; k < nsig; k++) {
        snprintf(s->col[k].name, sizeof(s->col[k].name), "%s", sig[k].name);
        snprintf(s->col[k].unit, sizeof(s->col[k].unit), "%s", sig[k].unit);
        s->out[k] = (rd_unbalance_output){.ix = (int)sig[k].dof, .iy = -1};
    }
    int rc = RD_OK;
    for (size_t k = 0; k < np; k++) {
        if (parse_probe(env, pl->items[k], k, &s->col[nsig + k], &s->out[nsig + k], d) != RD_OK) {
            rc = RD_EINVAL;
            continue;
        }
        for (size_t j = 0; j < nsig + k; j++)
            if (strcmp(s->col[j].name, s->col[nsig + k].name) == 0) {
                rd_node_error(d, pl->items[k], "probe name '%s' is already a column's name",
                              s->col[j].name);
                rc = RD_EINVAL;
            }
    }
    if (rc != RD_OK)
        return rc;
    s->ncol = s->nout = ncol;
    for (size_t k = 0; k < nsig; k++)
        signal_orbit(env, &sig[k], s);
    for (size_t k = 0; k < np; k++) {
        const rd_node *nd = rd_node_get(pl->items[k], "node");
        const int dof[2] = {s->out[nsig + k].ix, s->out[nsig + k].iy};
        add_orbit(s, nd->text, dof);
    }
    return RD_OK;
}

rd_ub_ellipse rd_ub_ellipse_of(double complex X, double complex Y)
{
    const double complex F = 0.5 * (X + I * Y), B = 0.5 * conj(X - I * Y);
    const double f = cabs(F), b = cabs(B);
    rd_ub_ellipse e = {.major = f + b, .minor = fabs(f - b)};
    e.kappa = e.major > 0 ? (f - b) / e.major : 0.0;
    /* a circle (one of F, B at round-off against the other) has no major
     * axis: 0 */
    if (b > 1e-9 * f && f > 1e-9 * b) {
        double t = 0.5 * (carg(F) + carg(B)); /* in (-pi, pi]; the axis is mod pi */
        t -= UB_PI * floor((t + 0.5 * UB_PI) / UB_PI);
        e.attitude = t <= -0.5 * UB_PI ? t + UB_PI : t;
    }
    return e;
}

void rd_ub_header(const rd_ub_set *s, FILE *fp)
{
    for (size_t k = 0; k < s->ncol; k++)
        fprintf(fp, ",%s.amplitude[%s],%s.phase[rad]", s->col[k].name, s->col[k].unit,
                s->col[k].name);
    for (size_t j = 0; j < s->norb; j++) {
        const char *n = s->orb[j].node;
        fprintf(fp, ",%s.semi_major[m],%s.semi_minor[m],%s.attitude[rad],%s.kappa", n, n, n, n);
    }
}

void rd_ub_row(const rd_ub_set *s, const rd_unbalance_result *r, int i, FILE *fp)
{
    for (size_t k = 0; k < s->ncol; k++)
        fprintf(fp, ",%.10g,%.10g", r->amplitude[i * r->nout + (int)k],
                r->phase[i * r->nout + (int)k]);
    for (size_t j = 0; j < s->norb; j++) {
        const rd_ub_ellipse e = rd_ub_ellipse_of(r->amp[i * r->nout + s->orb[j].jx],
                                                 r->amp[i * r->nout + s->orb[j].jy]);
        fprintf(fp, ",%.10g,%.10g,%.10g,%.10g", e.major, e.minor, e.attitude, e.kappa);
    }
}
