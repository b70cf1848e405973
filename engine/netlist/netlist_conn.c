/* netlist_conn.c - connection sets of a netlist (netlist-schema §4).
 *
 * A set is a list of `block.port` names, optionally with `ground`; each port
 * must exist on its block (from the type's port spec; a type whose ports are
 * set at setup, like the shaft's n0..nN, accepts any `n<integer>` and the
 * engine checks the range) and may appear in at most one set.
 */
#include <ctype.h>
#include <stdlib.h>
#include <string.h>

#include "netlist/block.h"
#include "netlist/netlist.h"
#include "netlist/netlist_impl.h"
#include "base/rd_status.h"
#include "base/rd_string.h"

typedef struct ref_key {
    const rd_port_ref *r;
    size_t order;
} ref_key;

static int ref_cmp(const void *a, const void *b)
{
    const ref_key *x = a, *y = b;
    int c = strcmp(x->r->block, y->r->block);
    if (!c)
        c = strcmp(x->r->port, y->r->port);
    if (!c)
        c = (x->order > y->order) - (x->order < y->order);
    return c;
}

/* node_port_ok - "n0", "n12": a node name of a type with setup-defined ports. */
static bool node_port_ok(const char *p)
{
    if (p[0] != 'n' || !isdigit((unsigned char)p[1]) || (p[1] == '0' && p[2]))
        return false;
    size_t k = 1;
    while (isdigit((unsigned char)p[k]))
        k++;
    return p[k] == '\0' && k <= 6;
}

/* check_port - report a port that block b's type does not have. */
static bool check_port(const rd_netlist *nl, const rd_netlist_block *b, const char *port,
                       const rd_node *at, rd_diag *d)
{
    const rd_block_type *t = b->type ? rd_block_type_find(nl->types, b->type) : NULL;
    if (!t)
        return true; /* unknown type: already reported */
    if (!t->ports) {
        /* n0..nN, or a name of the block's `stations:` (shaft.timoshenko; docs/shaft.md) */
        const rd_node *st = rd_node_get(b->params, "stations");
        if (node_port_ok(port) || (st && st->kind == RD_NODE_MAP && rd_node_get(st, port)))
            return true;
        rd_node_error(d, at, "block '%s' (%s) has no port '%s' (its ports are n0..nN%s)", b->name,
                      t->name, port, st ? " and its stations" : "");
        return false;
    }
    size_t np = 0;
    while (t->ports[np].name)
        np++;
    const char **names = malloc((np + 1) * sizeof(*names));
    char list[256] = "";
    for (size_t n = 0; n < np; n++) {
        if (strcmp(t->ports[n].name, port) == 0) {
            free(names);
            if (t->ports[n].kind != RD_PORT_STATE)
                return true;
            rd_node_error(d, at,
                          "block '%s' (%s): port '%s' is the block's internal signal state; it "
                          "cannot be connected (wire its output in signals:)",
                          b->name, t->name, port);
            return false;
        }
        if (names)
            names[n] = t->ports[n].name;
        size_t used = strlen(list);
        snprintf(list + used, sizeof(list) - used, "%s%s", n ? ", " : "", t->ports[n].name);
    }
    if (names)
        names[np] = NULL;
    const char *s = names ? rd_suggest(port, names) : NULL;
    free(names);
    if (s)
        rd_node_error(d, at, "block '%s' (%s) has no port '%s'; did you mean '%s'? (ports: %s)",
                      b->name, t->name, port, s, list);
    else
        rd_node_error(d, at, "block '%s' (%s) has no port '%s' (ports: %s)", b->name, t->name, port,
                      list);
    return false;
}

static long find_block(const rd_netlist *nl, const char *name, size_t len)
{
    for (size_t i = 0; i < nl->nblocks; i++) {
        const char *bn = nl->blocks[i].name;
        if (bn && strlen(bn) == len && strncmp(bn, name, len) == 0)
            return (long)i;
    }
    return -1;
}

static void unknown_block(const rd_netlist *nl, const rd_node *at, const char *name, size_t len,
                          rd_diag *d)
{
    const char **names = malloc((nl->nblocks + 1) * sizeof(*names));
    char word[128];
    snprintf(word, sizeof(word), "%.*s", (int)(len < 127 ? len : 127), name);
    const char *s = NULL;
    if (names) {
        size_t k = 0;
        for (size_t i = 0; i < nl->nblocks; i++)
            if (nl->blocks[i].name)
                names[k++] = nl->blocks[i].name;
        names[k] = NULL;
        s = rd_suggest(word, names);
    }
    if (s)
        rd_node_error(d, at, "unknown block '%s' in connection; did you mean '%s'?", word, s);
    else
        rd_node_error(d, at, "unknown block '%s' in connection", word);
    free(names);
}

/* add_ref - parse one `block.port` or `ground` of a set into c. */
static int add_ref(rd_netlist *nl, rd_netlist_conn *c, const rd_node *it, rd_diag *d)
{
    if (it->kind != RD_NODE_SCALAR) {
        rd_node_error(d, it, "expected BLOCK.PORT or ground");
        return RD_OK;
    }
    rd_port_ref *r = &c->refs[c->n];
    *r = (rd_port_ref){NULL, NULL, it->line, it->col};
    if (strcmp(it->text, "ground") == 0) {
        if (!c->ground)
            c->n++;
        c->ground = true;
        return RD_OK;
    }
    const char *dot = strchr(it->text, '.');
    if (!dot || dot == it->text || !dot[1]) {
        rd_node_error(d, it, "expected BLOCK.PORT or ground, got '%s'", it->text);
        return RD_OK;
    }
    size_t bl = (size_t)(dot - it->text);
    long b = find_block(nl, it->text, bl);
    if (b < 0) {
        unknown_block(nl, it, it->text, bl, d);
        return RD_OK;
    }
    if (!check_port(nl, &nl->blocks[b], dot + 1, it, d))
        return RD_OK;
    r->block = rd_strdup(nl->blocks[b].name);
    r->port = rd_strdup(dot + 1);
    if (!r->block || !r->port) {
        free(r->block);
        free(r->port);
        return RD_ENOMEM;
    }
    c->n++;
    return RD_OK;
}

/* report_shared_ports - a port in two places: error at the second, note at the first. */
static void report_shared_ports(const rd_netlist *nl, const char *file, rd_diag *d)
{
    size_t total = 0;
    for (size_t i = 0; i < nl->nconns; i++)
        total += nl->conns[i].n;
    ref_key *k = malloc((total + 1) * sizeof(*k));
    size_t *first = malloc((total + 1) * sizeof(*first));
    const rd_port_ref **all = malloc((total + 1) * sizeof(*all));
    size_t n = 0;
    if (!k || !first || !all)
        goto done;
    for (size_t i = 0; i < nl->nconns; i++)
        for (size_t j = 0; j < nl->conns[i].n; j++)
            if (nl->conns[i].refs[j].block) {
                all[n] = &nl->conns[i].refs[j];
                k[n] = (ref_key){all[n], n};
                first[n] = n;
                n++;
            }
    qsort(k, n, sizeof(*k), ref_cmp);
    for (size_t i = 1; i < n; i++)
        if (strcmp(k[i].r->block, k[i - 1].r->block) == 0 &&
            strcmp(k[i].r->port, k[i - 1].r->port) == 0)
            first[k[i].order] = first[k[i - 1].order];
    for (size_t i = 0; i < n; i++) {
        if (first[i] == i)
            continue;
        const rd_port_ref *r = all[i], *f = all[first[i]];
        rd_diag_add(d, RD_SEV_ERROR, file, r->line, r->col,
                    "port '%s.%s' is already in a connection set", r->block, r->port);
        rd_diag_add(d, RD_SEV_NOTE, file, f->line, f->col, "'%s.%s' first connected here", f->block,
                    f->port);
    }
done:
    free(k);
    free(first);
    free(all);
}

void rd_nl_parse_connections(rd_netlist *nl, const rd_node *list, rd_diag *d)
{
    if (!list || (list->kind == RD_NODE_SCALAR && list->text[0] == '\0' && !list->quoted))
        return;
    if (list->kind != RD_NODE_SEQ) {
        rd_node_error(d, list, "'connections' must be a list of connection sets");
        nl->conns_lost = true;
        return;
    }
    nl->conns = calloc(list->n ? list->n : 1, sizeof(*nl->conns));
    if (!nl->conns)
        goto oom;
    for (size_t i = 0; i < list->n; i++) {
        const rd_node *s = list->items[i];
        if (s->kind != RD_NODE_SEQ || s->n == 0) {
            rd_node_error(d, s,
                          "a connection set must be a non-empty list of BLOCK.PORT "
                          "names (or ground)");
            nl->conns_lost = true;
            continue;
        }
        rd_netlist_conn *c = &nl->conns[nl->nconns++];
        c->line = s->line;
        c->col = s->col;
        c->refs = calloc(s->n, sizeof(*c->refs));
        if (!c->refs)
            goto oom;
        size_t errors0 = d->nerrors;
        for (size_t j = 0; j < s->n; j++)
            if (add_ref(nl, c, s->items[j], d) != RD_OK)
                goto oom;
        c->incomplete = d->nerrors > errors0;
    }
    report_shared_ports(nl, list->file, d);
    return;
oom:
    rd_diag_add(d, RD_SEV_ERROR, nl->path, 0, 0, "out of memory");
}
