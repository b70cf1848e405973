/* netlist_values.c - `$name` references, quantities, solver and environment
 * sections of a netlist (netlist-schema §2-§3). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/fileio.h"
#include "netlist/netlist.h"
#include "netlist/netlist_impl.h"
#include "base/rd_status.h"

static bool is_ref(const rd_node *n)
{
    return n && n->kind == RD_NODE_SCALAR && n->text[0] == '$';
}

long rd_nl_param_index(const rd_netlist *nl, const char *name)
{
    if (!nl)
        return -1;
    for (size_t i = 0; i < nl->nparams; i++)
        if (strcmp(nl->params[i].name, name) == 0)
            return (long)i;
    return -1;
}

/* report_unknown - "unknown parameter '$X'; did you mean '$Y'?" at n. */
static void report_unknown(const rd_netlist *nl, const rd_node *n, rd_diag *d)
{
    size_t np = nl ? nl->nparams : 0;
    const char **names = malloc((np + 1) * sizeof(*names));
    const char *s = NULL;
    if (names && np) {
        for (size_t i = 0; i < nl->nparams; i++)
            names[i] = nl->params[i].name;
        names[nl->nparams] = NULL;
        s = rd_suggest(n->text + 1, names);
    }
    if (s)
        rd_node_error(d, n, "unknown parameter '%s'; did you mean '$%s'?", n->text, s);
    else
        rd_node_error(d, n, "unknown parameter '%s'%s", n->text,
                      np ? "" : " (the netlist has no parameters)");
    free(names);
}

const rd_node *rd_netlist_resolve(const rd_netlist *nl, const rd_node *n, rd_diag *d)
{
    const rd_node *cur = n;
    for (size_t steps = 0; is_ref(cur); steps++) {
        if (nl && steps > nl->nparams) {
            rd_node_error(d, n, "cyclic parameter reference through '%s'", n->text);
            return NULL;
        }
        long i = rd_nl_param_index(nl, cur->text + 1);
        if (i < 0) {
            report_unknown(nl, cur, d);
            return NULL;
        }
        cur = nl->params[i].value;
    }
    return cur;
}

/* joined - a + b + c, malloc'ed; NULL when out of memory (the message then
 * lacks that part). */
static char *joined(const char *a, const char *b, const char *c)
{
    size_t la = strlen(a), lb = strlen(b), lc = strlen(c);
    char *s = malloc(la + lb + lc + 1);
    if (s) {
        memcpy(s, a, la);
        memcpy(s + la, b, lb);
        memcpy(s + la + lb, c, lc + 1);
    }
    return s;
}

int rd_netlist_quantity_named(const rd_netlist *nl, const rd_node *n, const char *what,
                              rd_dim expect, double *out, bool *is_rev, rd_diag *d)
{
    const char *pre = what ? what : "", *sep = what ? ": " : "";
    if (!n) {
        rd_node_error(d, NULL, "%s%smissing value", pre, sep);
        return RD_EINVAL;
    }
    /* `-$name`: the negated value of a parameter (schema §9), e.g. the
     * skew-symmetric cross-coupling kxy: $q, kyx: -$q. */
    rd_node pos;
    double sign = 1;
    if (n->kind == RD_NODE_SCALAR && n->text[0] == '-' && n->text[1] == '$') {
        pos = *n;
        pos.text = n->text + 1;
        sign = -1;
    }
    const rd_node *s = rd_netlist_resolve(nl, sign < 0 ? &pos : n, d);
    if (!s)
        return RD_EINVAL;
    if (s->kind != RD_NODE_SCALAR) {
        rd_node_error(d, n, "%s%sexpected a quantity (a number or \"<number> <unit>\"), got a %s",
                      pre, sep, s->kind == RD_NODE_MAP ? "mapping" : "list");
        return RD_EINVAL;
    }
    /* Through a $reference: the error where it is used, a note where it is set. */
    char *lead = joined(pre, sep, ""), *via = s != n ? joined(", through '", n->text, "'") : NULL;
    rd_diag_at at = {n->file, n->line, n->col, lead, via};
    int rc = rd_quantity_parse(s->text, expect, out, is_rev, d, &at);
    if (rc != RD_OK && s != n)
        rd_diag_add(d, RD_SEV_NOTE, s->file, s->line, s->col, "the value is set here");
    free(lead);
    free(via);
    if (rc != RD_OK)
        return RD_EINVAL;
    *out *= sign;
    return RD_OK;
}

int rd_netlist_quantity(const rd_netlist *nl, const rd_node *n, rd_dim expect, double *out,
                        bool *is_rev, rd_diag *d)
{
    return rd_netlist_quantity_named(nl, n, NULL, expect, out, is_rev, d);
}

char *rd_netlist_path(const rd_netlist *nl, const char *rel)
{
    return rd_path_join(nl->dir, rel);
}

/* check_chain - follow the references from parameter i, marking state
 * (0 new, 1 on the current path, 2 done); report an unknown name or a cycle
 * once, at the value that closes it. */
static void check_chain(const rd_netlist *nl, size_t i, unsigned char *state, size_t *path,
                        rd_diag *d)
{
    size_t len = 0, j = i;
    for (;;) {
        state[j] = 1;
        path[len++] = j;
        const rd_node *v = nl->params[j].value;
        if (!is_ref(v))
            break;
        long k = rd_nl_param_index(nl, v->text + 1);
        if (k < 0) {
            report_unknown(nl, v, d);
            break;
        }
        if (state[k] == 1) {
            char chain[512] = "";
            size_t at = 0;
            while (path[at] != (size_t)k)
                at++;
            for (size_t m = at; m < len; m++) {
                size_t used = strlen(chain);
                snprintf(chain + used, sizeof(chain) - used, "$%s -> ", nl->params[path[m]].name);
            }
            size_t used = strlen(chain);
            snprintf(chain + used, sizeof(chain) - used, "$%s", nl->params[k].name);
            rd_node_error(d, v, "cyclic parameter reference: %s", chain);
            break;
        }
        if (state[k] == 2)
            break;
        j = (size_t)k;
    }
    for (size_t m = 0; m < len; m++)
        state[path[m]] = 2;
}

void rd_nl_check_params(const rd_netlist *nl, rd_diag *d)
{
    unsigned char *state = calloc(nl->nparams + 1, 1);
    size_t *path = malloc((nl->nparams + 1) * sizeof(*path));
    if (!state || !path) {
        rd_diag_add(d, RD_SEV_ERROR, nl->path, 0, 0, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < nl->nparams; i++) {
        const rd_node *v = nl->params[i].value;
        if (v->kind != RD_NODE_SCALAR) {
            rd_node_error(d, v,
                          "parameter '%s': expected a quantity (a number or "
                          "\"<number> <unit>\")",
                          nl->params[i].name);
            state[i] = 2;
        } else if (!is_ref(v)) {
            char *lead = joined("parameter '", nl->params[i].name, "': ");
            rd_diag_at at = {v->file, v->line, v->col, lead, NULL};
            rd_quantity_parse_any(v->text, NULL, NULL, NULL, d, &at);
            free(lead);
        }
    }
    for (size_t i = 0; i < nl->nparams; i++)
        if (state[i] == 0)
            check_chain(nl, i, state, path, d);
done:
    free(state);
    free(path);
}

void rd_nl_check_refs(const rd_netlist *nl, const rd_node *tree, rd_diag *d)
{
    if (!tree)
        return;
    if (tree->kind == RD_NODE_SCALAR) {
        if (is_ref(tree) && rd_nl_param_index(nl, tree->text + 1) < 0)
            report_unknown(nl, tree, d);
        return;
    }
    for (size_t i = 0; i < tree->n; i++)
        rd_nl_check_refs(nl, tree->kind == RD_NODE_MAP ? tree->pairs[i].val : tree->items[i], d);
}

/* ---- solver: (netlist-schema §3) ---- */

static void get_positive(const rd_netlist *nl, const rd_node *map, const char *key,
                         const char *what, rd_dim dim, double *dst, rd_diag *d)
{
    const rd_node *n = rd_node_get(map, key);
    double v;
    if (!n || rd_netlist_quantity_named(nl, n, what, dim, &v, NULL, d) != RD_OK)
        return;
    if (!(v > 0)) {
        rd_node_error(d, n, "%s: must be > 0, got %g", what, v);
        return;
    }
    *dst = v;
}

static void get_count(const rd_netlist *nl, const rd_node *map, const char *key, long lo, long hi,
                      long *dst, rd_diag *d)
{
    const rd_node *n = rd_node_get(map, key);
    char what[64];
    double v;
    snprintf(what, sizeof(what), "solver.%s", key);
    if (!n || rd_netlist_quantity_named(nl, n, what, RD_DIMLESS, &v, NULL, d) != RD_OK)
        return;
    if (v != floor(v) || v < (double)lo || v > (double)hi) {
        rd_node_error(d, n, "%s: must be an integer in [%ld, %ld], got %g", what, lo, hi, v);
        return;
    }
    *dst = (long)v;
}

static int get_choice(const rd_node *map, const char *key, const char *const *names, rd_diag *d)
{
    const rd_node *n = rd_node_get(map, key);
    if (!n)
        return -1;
    if (n->kind == RD_NODE_SCALAR)
        for (int i = 0; names[i]; i++)
            if (strcmp(n->text, names[i]) == 0)
                return i;
    const char *s = n->kind == RD_NODE_SCALAR ? rd_suggest(n->text, names) : NULL;
    char list[128] = "";
    for (int i = 0; names[i]; i++) {
        size_t used = strlen(list);
        snprintf(list + used, sizeof(list) - used, "%s%s", i ? ", " : "", names[i]);
    }
    if (s)
        rd_node_error(d, n, "solver.%s: unknown value '%s'; did you mean '%s'? (one of %s)", key,
                      n->text, s, list);
    else
        rd_node_error(d, n, "solver.%s: must be one of %s", key, list);
    return -1;
}

static void parse_atol(const rd_netlist *nl, const rd_node *atol, rd_solver_opts *o, rd_diag *d)
{
    static const char *const keys[] = {"displacement", "rotation", "velocity", "angular_velocity",
                                       NULL};
    if (atol->kind != RD_NODE_MAP) {
        rd_node_error(d, atol,
                      "solver.atol: expected a mapping {displacement, rotation, "
                      "velocity, angular_velocity}");
        return;
    }
    rd_node_check_keys(atol, keys, "solver.atol", d);
    get_positive(nl, atol, "displacement", "solver.atol.displacement", RD_LENGTH, &o->atol_disp, d);
    get_positive(nl, atol, "rotation", "solver.atol.rotation", RD_ANGLE, &o->atol_rot, d);
    get_positive(nl, atol, "velocity", "solver.atol.velocity", RD_VELOCITY, &o->atol_vel, d);
    get_positive(nl, atol, "angular_velocity", "solver.atol.angular_velocity", RD_ANG_SPEED,
                 &o->atol_angvel, d);
    static const unsigned bits[] = {RD_SOLVER_GIVEN_ATOL_DISP, RD_SOLVER_GIVEN_ATOL_ROT,
                                    RD_SOLVER_GIVEN_ATOL_VEL, RD_SOLVER_GIVEN_ATOL_ANGVEL};
    for (int i = 0; i < 4; i++)
        if (rd_node_get(atol, keys[i]))
            o->given |= bits[i];
}

void rd_nl_parse_solver(rd_netlist *nl, const rd_node *map, rd_diag *d)
{
    static const char *const keys[] = {"rtol",         "atol",      "linear",
                                       "jacobian",     "max_step",  "max_order",
                                       "initial_step", "max_steps", NULL};
    static const char *const lin[] = {"auto", "dense", "band", "klu", NULL};
    static const char *const jac[] = {"auto", "analytic", "fd", NULL};
    rd_solver_opts *o = &nl->solver;
    *o = (rd_solver_opts){1e-6, 1e-9, 1e-8, 1e-6,    1e-5, RD_LIN_AUTO, RD_JAC_AUTO,
                          0,    5,    0,    1000000, 0,    false};
    if (!map)
        return;
    if (map->kind != RD_NODE_MAP) {
        rd_node_error(d, map, "'solver' must be a mapping");
        return;
    }
    rd_node_check_keys(map, keys, "solver", d);
    get_positive(nl, map, "rtol", "solver.rtol", RD_DIMLESS, &o->rtol, d);
    const rd_node *rt = rd_node_get(map, "rtol");
    if (rt)
        o->given |= RD_SOLVER_GIVEN_RTOL;
    if (rt && o->rtol >= 1)
        rd_node_error(d, rt, "solver.rtol: must be < 1, got %g", o->rtol);
    const rd_node *atol = rd_node_get(map, "atol");
    if (atol)
        parse_atol(nl, atol, o, d);
    int c = get_choice(map, "linear", lin, d);
    if (c >= 0)
        o->linear = (rd_linear_kind)c;
    c = get_choice(map, "jacobian", jac, d);
    if (c >= 0)
        o->jacobian = (rd_jac_kind)c;
    get_positive(nl, map, "max_step", "solver.max_step", RD_TIME, &o->max_step, d);
    get_positive(nl, map, "initial_step", "solver.initial_step", RD_TIME, &o->initial_step, d);
    long order = o->max_order;
    get_count(nl, map, "max_order", 1, 5, &order, d);
    o->max_order = (int)order;
    if (rd_node_get(map, "max_order"))
        o->given |= RD_SOLVER_GIVEN_MAX_ORDER;
    get_count(nl, map, "max_steps", 1, 2000000000L, &o->max_steps, d);
}

void rd_nl_parse_environment(rd_netlist *nl, const rd_node *map, rd_diag *d)
{
    static const char *const keys[] = {"gravity", NULL};
    if (!map)
        return;
    if (map->kind != RD_NODE_MAP) {
        rd_node_error(d, map, "'environment' must be a mapping");
        return;
    }
    rd_node_check_keys(map, keys, "environment", d);
    const rd_node *g = rd_node_get(map, "gravity");
    if (!g)
        return;
    if (g->kind != RD_NODE_SEQ || g->n != 2) {
        rd_node_error(d, g, "environment.gravity: expected a list [gx, gy] of accelerations");
        return;
    }
    int rc = rd_netlist_quantity_named(nl, g->items[0], "environment.gravity[0]", RD_ACCEL,
                                       &nl->gravity[0], NULL, d);
    rc |= rd_netlist_quantity_named(nl, g->items[1], "environment.gravity[1]", RD_ACCEL,
                                    &nl->gravity[1], NULL, d);
    nl->has_gravity = rc == RD_OK;
}
