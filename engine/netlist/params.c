/* params.c - generic block parameters from the type's spec table
 * (rd_params_apply, block.h; validity rules of netlist-schema §2). */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "netlist/block.h"
#include "base/rd_status.h"

/* si_unit - the SI unit of a dimension for messages ("m", "N/m", "" when
 * dimensionless), taken from the bracket of rd_dim_name. */
static const char *si_unit(rd_dim dim, char *buf, size_t len)
{
    char name[96];
    rd_dim_name(dim, name, sizeof(name));
    const char *open = strchr(name, '[');
    if (rd_dim_eq(dim, RD_DIMLESS))
        snprintf(buf, len, "%s", "");
    else if (open)
        snprintf(buf, len, "%.*s", (int)strcspn(open + 1, "]"), open + 1);
    else {
        size_t k = strlen(name) < len ? strlen(name) : len - 1;
        memcpy(buf, name, k);
        buf[k] = '\0';
    }
    return buf;
}

static bool in_range(const rd_param_spec *s, double v)
{
    switch (s->range) {
    case RD_RANGE_ANY: return true;
    case RD_RANGE_POSITIVE: return v > 0;
    case RD_RANGE_NONNEG: return v >= 0;
    case RD_RANGE_CLOSED: return v >= s->lo && v <= s->hi;
    case RD_RANGE_HALFOPEN: return v >= s->lo && v < s->hi;
    }
    return false;
}

/* range_error - "brg_l.clearance: must be > 0 m, got -3e-05 m". */
static void range_error(const rd_block *b, const rd_param_spec *s, const rd_node *at, double v,
                        rd_diag *d)
{
    char ubuf[64], rule[160];
    const char *u = s->type == RD_PARAM_REAL ? si_unit(s->dim, ubuf, sizeof(ubuf)) : "";
    const char *sp = *u ? " " : "";
    switch (s->range) {
    case RD_RANGE_POSITIVE: snprintf(rule, sizeof(rule), "> 0%s%s", sp, u); break;
    case RD_RANGE_NONNEG: snprintf(rule, sizeof(rule), ">= 0%s%s", sp, u); break;
    case RD_RANGE_CLOSED:
        snprintf(rule, sizeof(rule), "in [%g, %g]%s%s", s->lo, s->hi, sp, u);
        break;
    case RD_RANGE_HALFOPEN:
        snprintf(rule, sizeof(rule), "in [%g, %g)%s%s", s->lo, s->hi, sp, u);
        break;
    case RD_RANGE_ANY: snprintf(rule, sizeof(rule), "finite"); break;
    }
    rd_node_error(d, at, "%s.%s: must be %s, got %g%s%s", b->name, s->name, rule, v, sp, u);
}

static void write_defaults(rd_block *b, size_t n)
{
    const rd_param_spec *spec = b->type->params;
    for (size_t i = 0; i < n; i++) {
        const rd_param_spec *s = &spec[i];
        if (s->type == RD_PARAM_CUSTOM || (s->flags & (RD_PF_REQUIRED | RD_PF_OPTIONAL)))
            continue;
        char *dst = (char *)b->inst + s->offset;
        if (s->type == RD_PARAM_REAL)
            memcpy(dst, &s->def, sizeof(double));
        else {
            int iv = (int)s->def;
            memcpy(dst, &iv, sizeof(int));
        }
    }
}

/* apply_one - one key of the params map that the spec knows as s. */
static void apply_one(rd_block *b, const rd_param_spec *s, const rd_node *val, rd_diag *d)
{
    char what[160];
    double v;
    snprintf(what, sizeof(what), "%s.%s", b->name, s->name);
    rd_dim dim = s->type == RD_PARAM_REAL ? s->dim : RD_DIMLESS;
    if (rd_netlist_quantity_named(b->nl, val, what, dim, &v, NULL, d) != RD_OK)
        return;
    const rd_node *at = val;
    if (s->type == RD_PARAM_INT && (v != floor(v) || fabs(v) > INT_MAX)) {
        rd_node_error(d, at, "%s: must be an integer, got %g", what, v);
        return;
    }
    if (s->type == RD_PARAM_INT && s->range == RD_RANGE_POSITIVE && v < 1) {
        rd_node_error(d, at, "%s: must be an integer >= 1, got %g", what, v);
        return;
    }
    if (!in_range(s, v)) {
        range_error(b, s, at, v, d);
        return;
    }
    char *dst = (char *)b->inst + s->offset;
    if (s->type == RD_PARAM_REAL) {
        memcpy(dst, &v, sizeof(double));
    } else {
        int iv = (int)v;
        memcpy(dst, &iv, sizeof(int));
    }
}

static void unknown_param(const rd_block *b, const rd_node *map, const rd_node_pair *p, size_t n,
                          rd_diag *d)
{
    const char **names = malloc((n + 1) * sizeof(*names));
    const char *s = NULL;
    if (names) {
        for (size_t i = 0; i < n; i++)
            names[i] = b->type->params[i].name;
        names[n] = NULL;
        s = rd_suggest(p->key, names);
    }
    if (s)
        rd_diag_add(d, RD_SEV_ERROR, map->file, p->line, p->col,
                    "%s: unknown parameter '%s' for %s; did you mean '%s'?", b->name, p->key,
                    b->type->name, s);
    else
        rd_diag_add(d, RD_SEV_ERROR, map->file, p->line, p->col,
                    "%s: unknown parameter '%s' for %s (`rotordyn blocks %s` lists them)", b->name,
                    p->key, b->type->name, b->type->name);
    free(names);
}

int rd_params_apply(rd_block *b, const rd_node *params, const rd_node *entry, rd_diag *d)
{

    if (!b || !b->type || !b->inst)
        return RD_EINVAL;
    size_t errors0 = d->nerrors, n = 0;
    const rd_param_spec *spec = b->type->params;
    while (spec && spec[n].name)
        n++;
    if (!b->given && !(b->given = calloc(n ? n : 1, 1)))
        return RD_ENOMEM;
    memset(b->given, 0, n);
    write_defaults(b, n);
    if (params && params->kind != RD_NODE_MAP) {
        rd_node_error(d, params, "%s: 'params' must be a mapping", b->name);
        return RD_EINVAL;
    }
    for (size_t k = 0; params && k < params->n; k++) {
        const rd_node_pair *p = &params->pairs[k];
        if (strcmp(p->key, "like") == 0)
            continue; /* expanded by the netlist loader */
        size_t i = 0;
        while (i < n && strcmp(spec[i].name, p->key) != 0)
            i++;
        if (i == n) {
            unknown_param(b, params, p, n, d);
            continue;
        }
        b->given[i] = 1;
        if (spec[i].type != RD_PARAM_CUSTOM)
            apply_one(b, &spec[i], p->val, d);
    }
    for (size_t i = 0; i < n; i++) {
        if ((spec[i].flags & RD_PF_REQUIRED) && !b->given[i] &&
            !rd_block_param_wired(b, spec[i].name)) {
            char ubuf[64];
            const char *u = spec[i].type == RD_PARAM_REAL ? si_unit(spec[i].dim, ubuf, 64) : "";
            rd_node_error(d, entry ? entry : params, "%s: missing required parameter '%s'%s%s%s",
                          b->name, spec[i].name, *u ? " [" : "", u, *u ? "]" : "");
        }
    }
    return d->nerrors > errors0 ? RD_EINVAL : RD_OK;
}

void rd_param_range_text(const rd_param_spec *p, char *buf, size_t n)
{
    const char *u = p->unit ? p->unit : "";
    switch (p->range) {
    case RD_RANGE_POSITIVE: snprintf(buf, n, "> 0"); break;
    case RD_RANGE_NONNEG: snprintf(buf, n, ">= 0"); break;
    case RD_RANGE_CLOSED: snprintf(buf, n, "%g..%g %s", p->lo, p->hi, u); break;
    case RD_RANGE_HALFOPEN: snprintf(buf, n, "%g <= v < %g %s", p->lo, p->hi, u); break;
    default: snprintf(buf, n, "any"); break;
    }
}
